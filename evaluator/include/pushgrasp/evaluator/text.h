// Text checks for what goes into JSON output, which holds only UTF-8, and the excerpts of user text
// that messages quote.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace pushgrasp {

// True if `text` is well-formed UTF-8 (no overlong forms, surrogates or code points past U+10FFFF).
bool IsUtf8(std::string_view text);

// Bytes of user text a message quotes at most (configs/README.md, "Errors").
inline constexpr std::size_t kExcerptBytes = 60;

// User text as a message may quote it: at most `max_bytes` bytes shown, cut between characters, then
// "... (N bytes)"; bytes that are not UTF-8 and control characters (C0, DEL, C1, line and paragraph
// separators, bidirectional and zero-width controls) are shown escaped (\xNN, \u202e), so that one
// line of a message stays one readable line whatever file it came from.
std::string Excerpt(std::string_view text, std::size_t max_bytes = kExcerptBytes);

}  // namespace pushgrasp
