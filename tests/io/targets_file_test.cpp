// Targets CSV files: valid files parse (any column order, names, segments, normals normalised);
// every bad file names the source, the line and what was expected.
#include "sphereguard/io/targets_file.hpp"

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "sphereguard/core/error.hpp"

namespace sphereguard {
namespace {

std::string targets_error_of(const std::string& text) {
  try {
    parse_targets_csv(text, "t.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// The message starts with "t.csv:<line>:" (or "t.csv:" for line 0) and holds `detail`.
void expect_targets_error(const std::string& text, int line, const std::string& detail) {
  const std::string message = targets_error_of(text);
  ASSERT_FALSE(message.empty()) << "parsed without error:\n" << text;
  const std::string where = line > 0 ? "t.csv:" + std::to_string(line) + ":" : "t.csv:";
  EXPECT_EQ(message.rfind(where, 0), 0u) << "expected " << where << " in: " << message;
  EXPECT_NE(message.find(detail), std::string::npos)
      << "expected '" << detail << "' in: " << message;
}

TEST(TargetsFile, ColumnsInAnyOrderNamesSegmentsAndNormalisedNormals) {
  const std::vector<PathTarget> t = parse_targets_csv(
      "\xEF\xBB\xBFsegment, nz,ny,nx,z,y,x,name\n"
      "web,0,-2,0,1.0,0.694,0.0,first\n"
      "\n"
      "web, -1, 0, 0, 0.9, 0.694, 0.1 ,\n",
      "t.csv");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].position, Vec3(0.0, 0.694, 1.0));
  EXPECT_EQ(t[0].normal, Vec3(0, -1, 0));  // (0, -2, 0) normalised
  EXPECT_EQ(t[0].name, "first");
  EXPECT_EQ(t[0].segment, "web");
  EXPECT_EQ(t[1].position, Vec3(0.1, 0.694, 0.9));
  EXPECT_EQ(t[1].normal, Vec3(0, 0, -1));  // columns nz, ny, nx
  EXPECT_EQ(t[1].name, "");
}

TEST(TargetsFile, RandomTargetsRoundTripThroughText) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  std::vector<Vec3> p, n;
  std::string text = "x,y,z,nx,ny,nz\n";
  char row[256];
  for (int i = 0; i < 50; ++i) {
    p.emplace_back(u(rng), u(rng), u(rng));
    n.emplace_back(u(rng), u(rng), u(rng));
    std::snprintf(row, sizeof row, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", p.back().x(),
                  p.back().y(), p.back().z(), n.back().x(), n.back().y(), n.back().z());
    text += row;
  }
  const std::vector<PathTarget> t = parse_targets_csv(text, "t.csv");
  ASSERT_EQ(t.size(), p.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_EQ(t[i].position, p[i]);  // %.17g round-trips exactly
    EXPECT_LT((t[i].normal - n[i] / n[i].norm()).norm(), 1e-15);
    EXPECT_NEAR(t[i].normal.norm(), 1.0, 1e-15);
  }
}

TEST(TargetsFile, BadFilesNameTheLineAndWhatWasExpected) {
  const std::string head = "x,y,z,nx,ny,nz\n";
  expect_targets_error("", 0, "empty file: expected the columns x,y,z,nx,ny,nz");
  expect_targets_error("\n  \n", 0, "empty file");
  expect_targets_error("x,y,z,nx,ny\n0,0,0,0,1\n", 1, "missing column 'nz'");
  expect_targets_error("x;y;z;nx;ny;nz\n", 1, "(separated by commas)");
  expect_targets_error("x,y,z,nx,ny,nz,speed\n", 1, "unknown column 'speed'");
  expect_targets_error("x,y,z,nx,ny,nz,x\n", 1, "column 'x' twice");
  expect_targets_error(head, 1, "expected at least 2 targets after the header, got 0");
  expect_targets_error(head + "0,0,0,0,0,1\n", 1, "got 1");
  expect_targets_error(head + "0,0,0,0,0,1\n0,0,abc,0,0,1\n", 3,
                       "column z: expected a finite number (m), got 'abc'");
  expect_targets_error(head + "0,0,0,0,0,1\n0,0,nan,0,0,1\n", 3,
                       "column z: expected a finite number");
  expect_targets_error(head + "0,0,0,0,0,1\n0,0,1,0,0,\n", 3,
                       "column nz: expected a finite number");
  expect_targets_error(head + "0,0,0,0,0,1\n\n0,0,0,0,0,0\n", 4, "normal (nx, ny, nz) is zero");
  expect_targets_error(head + "0,0,0,0,0,1\n0,0,0,0,1\n", 3, "expected 6 comma-separated cells");
  expect_targets_error(head + "0,0,0,0,0,1\n2e7,0,0,0,0,1\n", 3, "outside the accepted range");
  // Controls: the same files made right parse.
  EXPECT_EQ(parse_targets_csv(head + "0,0,0,0,0,1\n0,0,1,0,0,1e-9\n", "t.csv").size(), 2u);
  EXPECT_EQ(parse_targets_csv("x,y,z,nx,ny,nz,segment\n0,0,0,0,0,1,a\n0,0,1,0,0,1,b\n", "t.csv")
                .back()
                .segment,
            "b");
}

TEST(TargetsFile, MissingFileNamesIt) {
  try {
    load_targets_csv("/nonexistent/targets.csv");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/targets.csv"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace sphereguard
