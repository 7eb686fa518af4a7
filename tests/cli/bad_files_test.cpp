// The bad-input corpus (tests/data/bad/MANIFEST.tsv): every file is refused with exit code 2, a
// message naming the file and the expected fragment, and no output left behind.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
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
    const auto run = run_cli(args);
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

}  // namespace
