// SHA-256 against the FIPS 180-4 / NIST example vectors and against coreutils' sha256sum on random
// inputs of every length around the block and padding boundaries.
#include "sphereguard/core/sha256.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

namespace sphereguard {
namespace {

TEST(Sha256, KnownVectors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(
      sha256_hex("abcdefghbcdefghicdefghijdefghijkefghijklfghijklmghijklmnhijklmnoijklmnopjklm"
                 "nopqklmnopqrlmnopqrsmnopqrstnopqrstu"),
      "cf5b16a778af8380036ce59e7b0492370b249b11e8f07a51afac45037afee9d1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, OneChangedByteChangesTheDigest) {  // negative control for the checksum's use
  std::string text(300, 'x');
  const std::string digest = sha256_hex(text);
  for (std::size_t at : {std::size_t{0}, std::size_t{63}, std::size_t{64}, std::size_t{299}}) {
    std::string changed = text;
    changed[at] = 'y';
    EXPECT_NE(sha256_hex(changed), digest) << at;
  }
}

// sha256sum of `bytes` through a file; "" when the tool is missing.
std::string sha256sum(const std::string& bytes) {
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("sphereguard_sha256_" + std::to_string(::getpid()));
  std::ofstream(file, std::ios::binary) << bytes;
  FILE* pipe = ::popen(("sha256sum '" + file.string() + "' 2>/dev/null").c_str(), "r");
  char digest[65] = {};
  const std::size_t n = pipe != nullptr ? std::fread(digest, 1, 64, pipe) : 0;
  if (pipe != nullptr) ::pclose(pipe);
  std::filesystem::remove(file);
  return n == 64 ? std::string(digest, 64) : std::string();
}

TEST(Sha256, MatchesSha256sumOnRandomInputs) {
  if (sha256sum("abc").empty()) GTEST_SKIP() << "sha256sum (coreutils) not found";
  std::mt19937 rng(::testing::UnitTest::GetInstance()->random_seed());
  std::uniform_int_distribution<int> byte(0, 255);
  for (std::size_t length : {1, 54, 55, 56, 57, 63, 64, 65, 119, 120, 127, 128, 129, 1000, 4099}) {
    std::string bytes(length, '\0');
    for (char& c : bytes) c = static_cast<char>(byte(rng));
    EXPECT_EQ(sha256_hex(bytes), sha256sum(bytes)) << "length " << length;
  }
}

}  // namespace
}  // namespace sphereguard
