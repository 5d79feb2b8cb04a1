// Text checks for JSON output and excerpts of user text for messages.
#include "pushgrasp/evaluator/text.h"

#include <cstdint>
#include <cstdio>

namespace pushgrasp {
namespace {

// The length of the well-formed UTF-8 character at text[i] and its code point; 0 if there is none.
int DecodeUtf8(std::string_view text, std::size_t i, std::uint32_t* code) {
  const auto byte = static_cast<unsigned char>(text[i]);
  const int length = byte < 0x80 ? 1 : (byte >> 5) == 0x6 ? 2 : (byte >> 4) == 0xE ? 3 : (byte >> 3) == 0x1E ? 4 : 0;
  if (length == 0 || i + length > text.size()) return 0;
  *code = length == 1 ? byte : byte & (0x7F >> length);
  for (int k = 1; k < length; ++k) {
    const auto next = static_cast<unsigned char>(text[i + k]);
    if ((next >> 6) != 0x2) return 0;
    *code = (*code << 6) | (next & 0x3F);
  }
  const std::uint32_t smallest[] = {0, 0, 0x80, 0x800, 0x10000};
  if (*code < smallest[length] || *code > 0x10FFFF || (*code >= 0xD800 && *code <= 0xDFFF)) return 0;
  return length;
}

// Characters that would break a message's line or change how a terminal shows what follows.
bool IsControl(std::uint32_t code) {
  return code < 0x20 || (code >= 0x7F && code <= 0x9F) || (code >= 0x200B && code <= 0x200F) ||
         (code >= 0x2028 && code <= 0x202E) || (code >= 0x2060 && code <= 0x206F) || code == 0xFEFF;
}

}  // namespace

bool IsUtf8(std::string_view text) {
  std::uint32_t code = 0;
  for (std::size_t i = 0; i < text.size();) {
    const int length = DecodeUtf8(text, i, &code);
    if (length == 0) return false;
    i += length;
  }
  return true;
}

std::string Excerpt(std::string_view text, std::size_t max_bytes) {
  std::string out;
  std::size_t i = 0;
  while (i < text.size()) {
    std::uint32_t code = 0;
    const int length = DecodeUtf8(text, i, &code);
    char escaped[16];
    std::string_view piece = text.substr(i, length);
    if (length == 0 || IsControl(code)) {
      if (length == 0 || code < 0x80)
        std::snprintf(escaped, sizeof escaped, "\\x%02x", static_cast<unsigned char>(text[i]));
      else
        std::snprintf(escaped, sizeof escaped, "\\u%04x", static_cast<unsigned>(code));
      piece = escaped;
    }
    if (out.size() + piece.size() > max_bytes) break;  // cut between characters
    out.append(piece);
    i += length == 0 ? 1 : length;
  }
  if (i < text.size()) out += "... (" + std::to_string(text.size()) + " bytes)";
  return out;
}

}  // namespace pushgrasp
