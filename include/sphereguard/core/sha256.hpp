#pragma once
// SHA-256 (FIPS 180-4) of a byte string, for the checksums that tie an output set's files together.
#include <string>
#include <string_view>

namespace sphereguard {

/// The SHA-256 digest of `bytes` as 64 lowercase hexadecimal digits.
std::string sha256_hex(std::string_view bytes);

}  // namespace sphereguard
