#include "common/message_text.h"

#include <cstdio>

namespace voltex {

namespace {
// Length of the valid UTF-8 sequence at text[i] (1-4), or 0 if it is not one (a stray
// continuation byte, an overlong or surrogate form, a code point above U+10FFFF, a cut-off end).
size_t utf8Length(std::string_view text, size_t i) {
    const auto byte = [&](size_t k) { return static_cast<unsigned char>(text[k]); };
    const unsigned char lead = byte(i);
    size_t n = lead >= 0xF0 ? 4 : lead >= 0xE0 ? 3 : lead >= 0xC2 ? 2 : 0;
    if (n == 0 || lead > 0xF4 || i + n > text.size()) return 0;
    for (size_t k = 1; k < n; ++k)
        if ((byte(i + k) & 0xC0) != 0x80) return 0;
    const unsigned char second = byte(i + 1);
    if ((lead == 0xE0 && second < 0xA0) || (lead == 0xED && second >= 0xA0) || (lead == 0xF0 && second < 0x90) ||
        (lead == 0xF4 && second >= 0x90))
        return 0;
    return n;
}
}  // namespace

bool isUtf8(std::string_view text) {
    for (size_t i = 0; i < text.size();) {
        const size_t n = static_cast<unsigned char>(text[i]) < 0x80 ? 1 : utf8Length(text, i);
        if (n == 0) return false;
        i += n;
    }
    return true;
}

std::string messageLine(std::string_view text, size_t maxBytes) {
    const size_t start = text.find_first_not_of(" \t\r\n");
    if (start == std::string_view::npos) return {};
    text = text.substr(start, text.find_first_of("\r\n", start) - start);
    while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
    std::string out;
    size_t i = 0;
    while (i < text.size()) {
        const unsigned char c = static_cast<unsigned char>(text[i]);
        std::string piece;
        size_t used = 1;
        if (c >= 0x20 && c < 0x7F) {
            piece.assign(1, char(c));
        } else if (size_t n = c >= 0x80 ? utf8Length(text, i) : 0; n > 0) {
            piece.assign(text.substr(i, n));
            used = n;
        } else {
            char escaped[5];
            std::snprintf(escaped, sizeof escaped, "\\x%02x", c);
            piece = escaped;
        }
        if (out.size() + piece.size() > maxBytes) break;
        out += piece;
        i += used;
    }
    if (const size_t left = text.size() - i; left > 0)
        out += "... (" + std::to_string(left) + (left == 1 ? " more byte)" : " more bytes)");
    return out;
}

}  // namespace voltex
