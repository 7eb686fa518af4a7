// The bad-input corpus (tests/data/bad/MANIFEST.tsv): every file is refused with exit code 2, a
// message naming the file and the expected fragment, in bounded time, and no output left behind.
// Files too large to commit (a 40,000-level URDF, a large FLT_MAX STL) are written at run time.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli_runner.hpp"

namespace {

namespace fs = std::filesystem;
using sphereguard::testing::run_cli;
using sphereguard::testing::TempDir;

struct BadFile {
  std::string file, args, expect;
  int line = 0;
};

const fs::path kBadDir = fs::path(SPHEREGUARD_TEST_DATA) / "bad";
// Every refusal ends well within this (seconds); a hang ends the run with kTimedOut instead.
constexpr int kRefusalSeconds = 120;

std::vector<BadFile> read_manifest() {
  std::ifstream in(kBadDir / "MANIFEST.tsv");
  std::vector<BadFile> rows;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    if (text.empty() || text[0] == '#') continue;
    std::istringstream fields(text);
    BadFile row;
    row.line = line;
    std::getline(fields, row.file, '\t');
    std::getline(fields, row.args, '\t');
    std::getline(fields, row.expect, '\t');
    rows.push_back(row);
  }
  return rows;
}

std::string replace_all(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = 0; (at = text.find(from, at)) != std::string::npos; at += to.size())
    text.replace(at, from.size(), to);
  return text;
}

TEST(BadFiles, ManifestListsEveryFileOnce) {
  std::set<std::string> listed;
  for (const BadFile& row : read_manifest()) {
    EXPECT_FALSE(row.args.empty() || row.expect.empty()) << "MANIFEST.tsv:" << row.line;
    EXPECT_TRUE(listed.insert(row.file).second) << row.file << " listed twice";
    EXPECT_TRUE(fs::exists(kBadDir / row.file)) << row.file << " missing";
  }
  for (const auto& entry : fs::directory_iterator(kBadDir)) {
    const std::string name = entry.path().filename().string();
    if (name == "MANIFEST.tsv" || entry.is_directory()) continue;
    EXPECT_TRUE(listed.count(name)) << name << " is not in MANIFEST.tsv";
  }
  EXPECT_GE(listed.size(), 6u);
}

TEST(BadFiles, EachIsRefusedWithItsNameAndExitCode2) {
  for (const BadFile& row : read_manifest()) {
    SCOPED_TRACE(row.file);
    TempDir out("bad_" + std::to_string(row.line));
    const std::string path = (kBadDir / row.file).string();
    std::string args = replace_all(row.args, "{file}", "'" + path + "'");
    args = replace_all(args, "{out}", out.quoted());
    const auto run = run_cli(args, kRefusalSeconds);
    EXPECT_NE(run.code, sphereguard::testing::kTimedOut)
        << "no answer in " << kRefusalSeconds << " s";
    EXPECT_EQ(run.code, 2) << run.out;
    EXPECT_NE(run.out.find(row.file), std::string::npos) << "message must name the file:\n"
                                                         << run.out;
    EXPECT_NE(run.out.find(row.expect), std::string::npos)
        << "expected '" << row.expect << "' in:\n"
        << run.out;
    const bool wrote = fs::exists(out.path()) && !fs::is_empty(out.path());
    EXPECT_FALSE(wrote) << "output left behind in " << out.path();
  }
}

// Runs one generated bad file: exit 2 in bounded time, the file and `expect` named.
void expect_refused(const std::string& args, const std::string& file, const std::string& expect) {
  const auto run = run_cli(args, kRefusalSeconds);
  EXPECT_NE(run.code, sphereguard::testing::kTimedOut)
      << "no answer in " << kRefusalSeconds << " s";
  EXPECT_EQ(run.code, 2) << run.out;
  EXPECT_NE(run.out.find(file), std::string::npos) << "message must name the file:\n" << run.out;
  EXPECT_NE(run.out.find(expect), std::string::npos) << "expected '" << expect << "' in:\n"
                                                     << run.out;
}

TEST(BadFiles, DeeplyNestedUrdfIsRefusedBeforeTinyxmlRecursesIntoIt) {
  TempDir dir("bad_deep_urdf");
  fs::create_directories(dir.path());
  const fs::path file = dir.path() / "deep.urdf";
  {
    std::ofstream out(file);
    out << "<?xml version=\"1.0\"?>\n<robot name=\"deep\">\n<link name=\"link2\">\n";
    for (int i = 0; i < 40000; ++i) out << "<a>";
    for (int i = 0; i < 40000; ++i) out << "</a>";
    out << "\n</link>\n</robot>\n";
  }
  expect_refused(
      "robot --urdf '" + file.string() + "' --tip-link link2 --out " + dir.quoted() + "/out",
      "deep.urdf:4: XML nesting deeper than 256 levels", "levels");
  // The negative control: 200 levels are read (and refused for what they are, not their depth).
  {
    std::ofstream out(file);
    out << "<robot name=\"deep\">\n<link name=\"link2\">";
    for (int i = 0; i < 200; ++i) out << "<a>";
    for (int i = 0; i < 200; ++i) out << "</a>";
    out << "</link>\n</robot>\n";
  }
  const auto run = run_cli(
      "robot --urdf '" + file.string() + "' --tip-link link2 --out " + dir.quoted() + "/out",
      kRefusalSeconds);
  EXPECT_EQ(run.out.find("nesting deeper"), std::string::npos) << run.out;
}

TEST(BadFiles, StlOfHugeCoordinatesEndsAtOnce) {
  TempDir dir("bad_flt_max_stl");
  fs::create_directories(dir.path());
  const fs::path file = dir.path() / "flt_max.stl";
  {
    // 20,000 triangles spanning +-FLT_MAX: refused by the coordinate rule before any geometry.
    std::ofstream out(file, std::ios::binary);
    out << std::string(80, ' ');
    const std::uint32_t count = 20000;
    out.write(reinterpret_cast<const char*>(&count), 4);
    const float m = std::numeric_limits<float>::max();
    for (std::uint32_t i = 0; i < count; ++i) {
      const float s = (i % 2) ? 1.0f : -1.0f;
      const float facet[12] = {0, 0, 0, m, -m, s * m, -m, m, m, m, s * m, -m};
      out.write(reinterpret_cast<const char*>(facet), sizeof facet);
      out.write("\0\0", 2);
    }
  }
  expect_refused("spherize --mesh '" + file.string() + "' --out " + dir.quoted() + "/out",
                 "flt_max.stl", "outside the accepted range |x| <= 1e7 m");
}

}  // namespace
