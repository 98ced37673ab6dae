#include "common/json_read.h"

#include <set>
#include <stdexcept>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/message_text.h"

namespace voltex {

nlohmann::ordered_json parseJsonDocument(const std::string& text, const std::string& source) {
    using Json = nlohmann::ordered_json;
    // nlohmann keeps the last of duplicate keys without a word; the parser callback sees every
    // key as it is read, in the innermost open object.
    std::vector<std::set<std::string>> openObjects;
    auto checkKeys = [&](int, Json::parse_event_t event, Json& parsed) {
        if (event == Json::parse_event_t::object_start) {
            openObjects.emplace_back();
        } else if (event == Json::parse_event_t::object_end) {
            openObjects.pop_back();
        } else if (event == Json::parse_event_t::key &&
                   !openObjects.back().insert(parsed.get<std::string>()).second) {
            throw std::runtime_error(source + ": the key \"" + parsed.get<std::string>() +
                                     "\" appears twice in one object.");
        }
        return true;
    };
    try {
        return Json::parse(text, checkKeys);
    } catch (const Json::exception& e) {
        // what() is "[json.exception.parse_error.101] parse error at line 2, column 6: ...":
        // the bracketed id means nothing to a user.
        const std::string what = e.what();
        throw std::runtime_error(source + ": " + messageLine(what.substr(what.find(']') + 2)) + ".");
    }
}

}  // namespace voltex
