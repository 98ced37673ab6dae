#include "scene/mtl_statements.h"

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <cmath>
#include <sstream>

namespace voltex {

namespace {

bool isBlank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

// [begin, end) of each token of `text`, so that a file name keeps the spaces inside it.
std::vector<std::pair<size_t, size_t>> tokenSpans(std::string_view text) {
    std::vector<std::pair<size_t, size_t>> spans;
    for (size_t i = 0; i < text.size();) {
        while (i < text.size() && isBlank(text[i])) ++i;
        const size_t start = i;
        while (i < text.size() && !isBlank(text[i])) ++i;
        if (i > start) spans.emplace_back(start, i);
    }
    return spans;
}

bool isNumber(std::string_view token) {
    if (!token.empty() && token[0] == '+') token.remove_prefix(1);
    double value = 0.0;
    auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    return ec == std::errc() && end == token.data() + token.size();
}

// The options of the MTL specification's texture statements: how many arguments each takes
// (at least, at most); -o, -s and -t take one to three numbers, the others a fixed count.
// -colorspace is tinyobjloader's own.
bool optionArity(std::string_view name, size_t& least, size_t& most, bool& numeric) {
    struct Arity {
        const char* name;
        size_t least, most;
        bool numeric;
    };
    static const Arity kOptions[] = {
        {"-blendu", 1, 1, false}, {"-blendv", 1, 1, false}, {"-bm", 1, 1, true},     {"-boost", 1, 1, true},
        {"-cc", 1, 1, false},     {"-clamp", 1, 1, false},  {"-imfchan", 1, 1, false}, {"-mm", 1, 2, true},
        {"-o", 1, 3, true},       {"-s", 1, 3, true},       {"-t", 1, 3, true},       {"-texres", 1, 1, true},
        {"-type", 1, 1, false},   {"-colorspace", 1, 1, false}};
    for (const Arity& a : kOptions) {
        if (name == a.name) {
            least = a.least;
            most = a.most;
            numeric = a.numeric;
            return true;
        }
    }
    return false;
}

}  // namespace

std::string_view withoutByteOrderMark(std::string_view text) {
    if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
    return text;
}

std::string objText(std::string_view bytes) {
    bytes = withoutByteOrderMark(bytes);
    std::string text;
    text.reserve(bytes.size());
    for (size_t i = 0; i < bytes.size(); ++i) {
        if (bytes[i] != '\r') {
            text += bytes[i];
        } else if (i + 1 == bytes.size() || bytes[i + 1] != '\n') {
            text += '\n';  // "\r\n" becomes the "\n" that follows
        }
    }
    return text;
}

MtlTextureStatement parseTextureStatement(std::string_view arguments) {
    MtlTextureStatement statement;
    const std::vector<std::pair<size_t, size_t>> spans = tokenSpans(arguments);
    auto token = [&](size_t i) { return arguments.substr(spans[i].first, spans[i].second - spans[i].first); };
    size_t nameBegin = std::string_view::npos, nameEnd = 0;
    for (size_t i = 0; i < spans.size();) {
        size_t least = 0, most = 0;
        bool numeric = false;
        if (!optionArity(token(i), least, most, numeric)) {
            // Part of the file name; an unknown "-x" too (a file may start with '-').
            if (nameBegin == std::string_view::npos) nameBegin = spans[i].first;
            nameEnd = spans[i].second;
            ++i;
            continue;
        }
        MtlTextureOption option{std::string(token(i)), {}, nameBegin != std::string_view::npos};
        ++i;
        while (i < spans.size() && option.arguments.size() < most &&
               (option.arguments.size() < least || (numeric && isNumber(token(i))))) {
            option.arguments.emplace_back(token(i));
            ++i;
        }
        statement.options.push_back(std::move(option));
    }
    if (nameBegin != std::string_view::npos) statement.file = std::string(arguments.substr(nameBegin, nameEnd - nameBegin));
    return statement;
}

std::map<std::string, MtlMaterialStatements> scanMtl(std::string_view text) {
    std::map<std::string, MtlMaterialStatements> materials;
    MtlMaterialStatements* current = nullptr;
    text = withoutByteOrderMark(text);
    for (size_t pos = 0; pos < text.size();) {
        size_t end = text.find('\n', pos);
        if (end == std::string_view::npos) end = text.size();
        std::string_view line = text.substr(pos, end - pos);
        pos = end + 1;
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        size_t start = 0;
        while (start < line.size() && (line[start] == ' ' || line[start] == '\t')) ++start;
        line.remove_prefix(start);
        if (line.empty() || line[0] == '#') continue;
        size_t cut = 0;
        while (cut < line.size() && !isBlank(line[cut])) ++cut;
        const std::string keyword(line.substr(0, cut));
        // tinyobjloader's rules: the name is the rest of the line after "newmtl" and one blank.
        if (keyword == "newmtl") {
            current = &materials[std::string(line.substr(std::min(line.size(), cut + 1)))];
            continue;
        }
        if (!current) continue;
        current->keywords.insert(keyword);
        const bool texture = keyword.rfind("map_", 0) == 0 || keyword == "bump" || keyword == "disp" ||
                             keyword == "decal" || keyword == "refl" || keyword == "norm";
        if (texture) current->textures[keyword] = parseTextureStatement(line.substr(cut));
    }
    return materials;
}

namespace {

std::string number(double value) {
    std::ostringstream out;
    out << value;
    return out.str();
}

void append(std::string& list, const std::string& item, const char* separator = ", ") {
    list += (list.empty() ? "" : separator) + item;
}

// Whether an option, as written, asks for nothing beyond what is drawn anyway.
bool changesNothing(const MtlTextureOption& option) {
    auto is = [&](std::initializer_list<const char*> args) {
        if (option.arguments.size() != args.size()) return false;
        size_t i = 0;
        for (const char* a : args)
            if (option.arguments[i++] != a) return false;
        return true;
    };
    if (option.name == "-blendu" || option.name == "-blendv") return is({"on"});
    if (option.name == "-cc" || option.name == "-clamp") return is({"off"});
    if (option.name == "-mm") return is({"0", "1"}) || is({"0"});
    if (option.name == "-t") return std::all_of(option.arguments.begin(), option.arguments.end(), [](const std::string& a) {
        return isNumber(a) && std::strtod(a.c_str(), nullptr) == 0.0;
    });
    return false;
}

}  // namespace

const MtlTextureStatement* textureStatement(const MtlMaterialStatements& written, const std::string& keyword) {
    const std::vector<std::string> names =
        keyword == "bump" ? std::vector<std::string>{"bump", "map_Bump", "map_bump"} : std::vector<std::string>{keyword};
    for (const std::string& name : names)
        if (auto it = written.textures.find(name); it != written.textures.end()) return &it->second;
    return nullptr;
}

std::string ignoredMtlScalars(const tinyobj::material_t& m, const MtlMaterialStatements& written) {
    auto has = [&](const char* keyword) { return written.keywords.count(keyword) != 0; };
    std::string list;
    // illum 2 (a lit surface with highlights) is what every material is drawn as.
    static const char* const kIllum[] = {"a constant colour, unlit",
                                         "diffuse only, no highlights",
                                         "",
                                         "ray-traced reflection",
                                         "glass with ray-traced reflection",
                                         "Fresnel ray-traced reflection",
                                         "refraction",
                                         "refraction with Fresnel",
                                         "reflection",
                                         "glass",
                                         "shadows on an invisible surface"};
    const bool refracts = has("illum") && (m.illum == 4 || m.illum == 6 || m.illum == 7 || m.illum == 9);
    if (has("illum") && m.illum != 2) {
        const bool known = m.illum >= 0 && m.illum <= 10;
        append(list, "illum " + std::to_string(m.illum) + " (" + (known ? kIllum[m.illum] : "not an MTL illumination model") + ")");
    }
    const bool filter = (has("Tf") || has("Kt")) &&
                        !(m.transmittance[0] == 1 && m.transmittance[1] == 1 && m.transmittance[2] == 1);
    if (filter)
        append(list, "Tf " + number(m.transmittance[0]) + " " + number(m.transmittance[1]) + " " +
                         number(m.transmittance[2]) + " (transmission filter)");
    // Ni changes nothing without refraction (Voltex's dielectrics reflect like Ni 1.5).
    if (has("Ni") && (refracts || filter)) append(list, "Ni " + number(m.ior) + " (index of refraction)");
    if (has("Pc") && m.clearcoat_thickness != 0) append(list, "Pc " + number(m.clearcoat_thickness) + " (clear coat)");
    if (has("Pcr") && m.clearcoat_roughness != 0 && (m.clearcoat_thickness != 0 || !has("Pc")))
        append(list, "Pcr " + number(m.clearcoat_roughness) + " (clear-coat roughness)");
    if (has("Ps") && m.sheen != 0) append(list, "Ps " + number(m.sheen) + " (sheen)");
    if (has("aniso") && m.anisotropy != 0) append(list, "aniso " + number(m.anisotropy) + " (anisotropy)");
    if (has("anisor") && m.anisotropy_rotation != 0 && m.anisotropy != 0)
        append(list, "anisor " + number(m.anisotropy_rotation) + " (anisotropy rotation)");
    return list;
}

std::string unappliedTextureOptions(const MtlMaterialStatements& written, bool hasDiffuseMap) {
    std::string all;
    for (const char* keyword : {"map_Kd", "map_d", "bump", "norm", "map_Ke"}) {
        const MtlTextureStatement* statement = textureStatement(written, keyword);
        if (!statement) continue;
        const bool transformed = std::string(keyword) != "map_d" || !hasDiffuseMap;
        const bool bump = std::string(keyword) == "bump" || std::string(keyword) == "norm";
        std::string list;
        for (const MtlTextureOption& option : statement->options) {
            const bool applied = (transformed && (option.name == "-o" || option.name == "-s" || option.name == "-clamp")) ||
                                 (bump && option.name == "-bm");
            if (applied || changesNothing(option)) continue;
            std::string text = option.name;
            for (const std::string& a : option.arguments) text += " " + a;
            append(list, text);
        }
        if (!list.empty()) append(all, std::string(keyword) + " " + list, "; ");
    }
    return all;
}

void applyWrittenOptions(tinyobj::texture_option_t& option, const MtlTextureStatement& statement) {
    auto value = [](const MtlTextureOption& o, size_t i, double otherwise) {
        return i < o.arguments.size() ? std::strtod(o.arguments[i].c_str(), nullptr) : otherwise;
    };
    for (const MtlTextureOption& o : statement.options) {
        if (o.name == "-o" || o.name == "-s") {
            const double missing = o.name == "-s" ? 1.0 : 0.0;  // the specification's defaults for v, w
            tinyobj::real_t* target = o.name == "-s" ? option.scale : option.origin_offset;
            for (size_t k = 0; k < 3; ++k) target[k] = tinyobj::real_t(value(o, k, missing));
        } else if (o.name == "-clamp") {
            option.clamp = !o.arguments.empty() && o.arguments[0] == "on";
        } else if (o.name == "-bm") {
            option.bump_multiplier = tinyobj::real_t(value(o, 0, 1.0));
        }
    }
}

}  // namespace voltex
