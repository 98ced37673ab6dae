#include "common/cli_parse.h"

#include <charconv>
#include <cmath>
#include <optional>

#include <CLI/CLI.hpp>

#include "common/errors.h"

namespace voltex::cli {

namespace {

[[noreturn]] void bad(const std::string& msg) { throw UserError(msg, 2); }

std::string inQuotes(std::string_view text) { return "'" + std::string(text) + "'"; }

// std::from_chars is already strict about form: no leading whitespace or '+', no "0x", and
// for an unsigned type no '-'. What is left to check is that it used the whole text and that
// the value is finite and in range (it reports 1e999 as out of range, but accepts "nan"/"inf").
template <class T>
std::optional<T> parseWhole(std::string_view text) {
    T value{};
    const char* end = text.data() + text.size();
    const auto [stop, ec] = std::from_chars(text.data(), end, value);
    if (text.empty() || ec != std::errc() || stop != end) return std::nullopt;
    if constexpr (std::is_floating_point_v<T>)
        if (!std::isfinite(value)) return std::nullopt;
    return value;
}

template <class T>
T parseNumber(std::string_view flag, std::string_view text) {
    const std::optional<T> v = parseWhole<T>(text);
    if (!v) bad(std::string(flag) + " expects a finite number, got " + inQuotes(text));
    return *v;
}

// Comma-separated items, empty ones kept so that callers can reject them ("1,,3", "1,2,3,").
std::vector<std::string_view> split(std::string_view text) {
    std::vector<std::string_view> items;
    for (size_t start = 0;;) {
        const size_t comma = text.find(',', start);
        items.push_back(text.substr(start, comma - start));
        if (comma == std::string_view::npos) return items;
        start = comma + 1;
    }
}

template <class T>
std::vector<T> parseNumbers(std::string_view flag, std::string_view text, size_t count) {
    const std::vector<std::string_view> items = split(text);
    std::vector<T> out;
    for (std::string_view item : items) {
        const std::optional<T> v = parseWhole<T>(item);
        if (!v) break;
        out.push_back(*v);
    }
    if (items.size() != count || out.size() != count)
        bad(std::string(flag) + " expects " + std::to_string(count) + " comma-separated numbers, got " +
            inQuotes(text));
    return out;
}

}  // namespace

CommandLine::CommandLine() : app_(std::make_unique<CLI::App>()) {
    app_->set_help_flag();  // each app's --help prints its own usage text
    app_->allow_extras();   // so parse() words the "unknown option" sentence itself
}

CommandLine::~CommandLine() = default;

void CommandLine::option(const std::string& names, std::function<void(const std::string&)> handler) {
    // CLI11 takes the next argument as the value whatever it is, so "--out --auto-frame" would
    // write a file named --auto-frame and drop the flag. No value starts with "--" (negative
    // numbers have one dash): such a one is the next option, and this one's value is missing.
    const std::string name = names.substr(0, names.find(','));
    app_->add_option_function<std::string>(names, [name, handler = std::move(handler)](const std::string& value) {
            if (value.rfind("--", 0) == 0) bad(name + " needs a value, not the option " + inQuotes(value));
            handler(value);
        })->trigger_on_parse();
}

void CommandLine::flag(const std::string& names, std::function<void()> handler) {
    // CLI11 would read --flag=VALUE as a boolean; these flags take no value ("true" is what
    // CLI11 records for the bare flag).
    const std::string name = names.substr(0, names.find(','));
    app_->add_flag_callback(names, std::move(handler))
        ->check([name](const std::string& value) {
            if (value != "true") bad(name + " takes no value, got " + inQuotes(value));
            return std::string();
        })
        ->trigger_on_parse();
}

void CommandLine::parse(const std::vector<std::string>& args) {
    std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 consumes from the back
    try {
        app_->parse(reversed);
    } catch (const CLI::ArgumentMismatch&) {
        // CLI11 takes an option's value whatever it looks like, so a value can only be missing
        // when its option is the last argument.
        const std::string& last = args.back();
        bad(last.substr(0, last.find('=')) + " needs a value");
    } catch (const CLI::ParseError& e) {
        bad(e.what());  // not expected from the options CommandLine declares; still exit 2
    }
    const std::vector<std::string> extra = app_->remaining();
    if (!extra.empty()) {
        if (extra.front().rfind('-', 0) == 0) bad("unknown option " + inQuotes(extra.front()) + " (see --help)");
        bad("unexpected argument " + inQuotes(extra.front()) + " (see --help)");
    }
}

uint32_t parseUint(std::string_view flag, std::string_view text, uint32_t min, uint32_t max) {
    const std::optional<uint64_t> v = parseWhole<uint64_t>(text);
    if (!v || *v < min || *v > max)
        bad(std::string(flag) + " expects an integer from " + std::to_string(min) + " to " + std::to_string(max) +
            ", got " + inQuotes(text));
    return uint32_t(*v);
}

float parseFloat(std::string_view flag, std::string_view text) { return parseNumber<float>(flag, text); }

double parseDouble(std::string_view flag, std::string_view text) { return parseNumber<double>(flag, text); }

std::vector<float> parseFloats(std::string_view flag, std::string_view text, size_t count) {
    return parseNumbers<float>(flag, text, count);
}

glm::vec3 parseVec3(std::string_view flag, std::string_view text) {
    const std::vector<float> v = parseNumbers<float>(flag, text, 3);
    return {v[0], v[1], v[2]};
}

glm::dvec3 parseDVec3(std::string_view flag, std::string_view text) {
    const std::vector<double> v = parseNumbers<double>(flag, text, 3);
    return {v[0], v[1], v[2]};
}

std::vector<std::string> splitList(std::string_view flag, std::string_view text) {
    std::vector<std::string> items;
    for (std::string_view item : split(text)) {
        if (item.empty()) bad(std::string(flag) + " has an empty item in " + inQuotes(text));
        items.emplace_back(item);
    }
    return items;
}

size_t parseChoice(std::string_view flag, std::string_view text, std::span<const std::string_view> names) {
    for (size_t i = 0; i < names.size(); ++i)
        if (text == names[i]) return i;
    std::string list;
    for (size_t i = 0; i < names.size(); ++i)
        list += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + std::string(names[i]);
    bad(std::string(flag) + " must be " + list + ", not " + inQuotes(text));
}

bool parseOnOff(std::string_view flag, std::string_view text) {
    constexpr std::string_view kNames[] = {"on", "off"};
    return parseChoice(flag, text, kNames) == 0;
}

std::string parsePath(std::string_view flag, std::string_view text) {
    if (text.empty()) bad(std::string(flag) + ": empty path");
    return std::string(text);
}

}  // namespace voltex::cli
