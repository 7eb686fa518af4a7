#pragma once
// Reading a report page back in the tests: the viewer's JSON block and its base64 arrays (an RFC
// 4648 decoder written apart from the library's encoder).
#include <bit>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace sphereguard::testing {

/// The JSON block the viewer reads (<script type="application/json" id="sg-data">).
inline nlohmann::json page_data(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"sg-data\">";
  const std::size_t begin = html.find(open);
  EXPECT_NE(begin, std::string::npos);
  const std::size_t end = html.find("</script>", begin);
  return nlohmann::json::parse(html.substr(begin + open.size(), end - begin - open.size()));
}

/// RFC 4648 base64 (with padding) back to bytes.
inline std::string base64_decode(std::string_view text) {
  EXPECT_EQ(text.size() % 4, 0u);
  const std::string_view alphabet =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::uint32_t bits = 0;
  int held = 0;
  for (char ch : text) {
    if (ch == '=') break;
    const std::size_t value = alphabet.find(ch);
    EXPECT_NE(value, std::string_view::npos) << ch;
    bits = (bits << 6) | static_cast<std::uint32_t>(value);
    held += 6;
    if (held >= 8) {
      held -= 8;
      out.push_back(static_cast<char>((bits >> held) & 0xffu));
    }
  }
  return out;
}

/// Little-endian 32-bit words of a base64 array.
inline std::vector<std::uint32_t> decode_words(const nlohmann::json& base64) {
  const std::string bytes = base64_decode(base64.get<std::string>());
  EXPECT_EQ(bytes.size() % 4, 0u);
  std::vector<std::uint32_t> words(bytes.size() / 4);
  for (std::size_t i = 0; i < words.size(); ++i) {
    for (int k = 0; k < 4; ++k) {
      words[i] |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[4 * i + k]))
                  << (8 * k);
    }
  }
  return words;
}

/// Little-endian float32 values of a base64 array.
inline std::vector<float> decode_floats(const nlohmann::json& base64) {
  std::vector<float> values;
  for (std::uint32_t w : decode_words(base64)) values.push_back(std::bit_cast<float>(w));
  return values;
}

}  // namespace sphereguard::testing
