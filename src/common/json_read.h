// Reading the JSON files Voltex writes (voltex_bench --json reports, the demo's info.json),
// with one policy for both readers.
#pragma once

#include <string>

#include <nlohmann/json_fwd.hpp>

namespace voltex {

// Parses `text` as one strict RFC 8259 document (no comments, no trailing commas) and keeps
// object members in file order. A key that appears twice in one object is an error: RFC 8259
// leaves its meaning open and readers disagree (first wins, last wins), so such a file says
// nothing reliable. Throws std::runtime_error with one sentence that starts "SOURCE: ".
nlohmann::ordered_json parseJsonDocument(const std::string& text, const std::string& source);

}  // namespace voltex
