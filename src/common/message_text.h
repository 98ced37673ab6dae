// Text from a file or a library (a parser's "last read: '...'", a data URI) made fit for a
// one-sentence error message.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace voltex {

// The first non-blank line of `text`, printable: valid UTF-8 is kept, any other byte and
// every control character is written \xNN, and past `maxBytes` of output the rest is cut
// with "... (N more bytes)" (a truncated glTF's parse error quoted its whole 9 KB data URI;
// a broken .glb's, raw binary).
std::string messageLine(std::string_view text, size_t maxBytes = 300);

// Whether `text` is valid UTF-8 throughout (what a JSON string must hold).
bool isUtf8(std::string_view text);

}  // namespace voltex
