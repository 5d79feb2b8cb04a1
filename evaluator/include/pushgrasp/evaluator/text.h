// Text checks for what goes into JSON output, which holds only UTF-8.
#pragma once

#include <string_view>

namespace pushgrasp {

// True if `text` is well-formed UTF-8 (no overlong forms, surrogates or code points past U+10FFFF).
bool IsUtf8(std::string_view text);

}  // namespace pushgrasp
