// Wavefront OBJ (+ MTL) -> Scene through tinyobjloader.
//
// tinyobjloader is lenient: it reads "abc" as 0, keeps out-of-range face indices with only a
// warning and silently drops polygons that use them. A scene that renders wrongly without a
// word is worse than an error, so a light pre-scan checks every number and face index first,
// and the parsed indices are checked again before use.
//
// Polygons are triangulated here (by ear clipping, correct for concave faces) rather than by
// tinyobjloader, whose triangulation is quadratic in the face size and not reliable for
// concave faces; its face record holds at most 255 corners, so larger faces are refused by the
// pre-scan.
// mtl_statements.h includes tiny_obj_loader.h for its types: first, so that the implementation
// below is compiled once.
#include "scene/mtl_statements.h"
#define TINYOBJLOADER_IMPLEMENTATION
#include <tiny_obj_loader.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string_view>
#include <tuple>
#include <unordered_map>

#include "common/message_text.h"
#include "scene/file_io.h"
#include "scene/image_io.h"
#include "scene/mesh_util.h"
#include "scene/scene.h"

namespace voltex {
namespace {

namespace fs = std::filesystem;

// tinyobjloader stores a face's corner count in an unsigned char.
constexpr size_t kMaxFaceVertices = 255;

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

std::vector<std::string_view> splitTokens(std::string_view line) {
    std::vector<std::string_view> tokens;
    size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && isSpace(line[i])) ++i;
        size_t start = i;
        while (i < line.size() && !isSpace(line[i])) ++i;
        if (i > start) tokens.push_back(line.substr(start, i - start));
    }
    return tokens;
}

bool parseFiniteNumber(std::string_view token) {
    if (!token.empty() && token[0] == '+') token.remove_prefix(1);  // from_chars rejects '+'
    double value = 0.0;
    auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    return ec == std::errc() && end == token.data() + token.size() && std::isfinite(value);
}

// Checks one OBJ index ("3", "-1"): non-zero, and within the `total` elements of the file
// when positive or the `soFar` elements defined above this line when negative (relative).
bool checkIndex(std::string_view text, size_t soFar, size_t total) {
    long long index = 0;
    auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), index);
    if (ec != std::errc() || end != text.data() + text.size() || index == 0) return false;
    return index > 0 ? size_t(index) <= total : size_t(-index) <= soFar;
}

class ObjPrescan {
public:
    ObjPrescan(const fs::path& path, const std::string& text) : path_(path), text_(text) {}

    void run() {
        // Pass 1 checks coordinates and counts them, because positive face indices may refer
        // to vertices defined further down; pass 2 checks the faces.
        forEachLine([&](size_t lineNo, const std::vector<std::string_view>& t) {
            if (t[0] == "v") {
                checkNumbers(lineNo, t, 3, "vertex");
                ++total_[0];
                if (t.size() >= 7) ++coloredVertices_;  // "v x y z r g b", as tinyobjloader reads it
            } else if (t[0] == "vt") {
                checkNumbers(lineNo, t, 1, "texture coordinate");
                ++total_[1];
            } else if (t[0] == "vn") {
                checkNumbers(lineNo, t, 3, "normal");
                ++total_[2];
            } else if (t[0] == "s") {
                smoothingStatements_ = true;
            } else if (t[0] == "vw") {
                // The statement's text (a comment after it stays): withoutVertexWeights().
                const size_t from = size_t(t[0].data() - text_.data());
                vertexWeights_.emplace_back(from, size_t(t.back().data() + t.back().size() - text_.data()) - from);
            } else if (t[0] == "mtllib" && t.size() > 1) {
                // The whole rest of the line: tinyobjloader splits it at spaces into several
                // names, so "mtllib My Model.mtl" tries 'My' and 'Model.mtl'.
                mtllibs_.emplace_back(t[1].data(), size_t(t.back().data() + t.back().size() - t[1].data()));
            } else if (isFreeForm(t[0])) {
                if (std::find(freeForm_.begin(), freeForm_.end(), t[0]) == freeForm_.end())
                    freeForm_.emplace_back(t[0]);
                ++freeFormStatements_;
            }
        });
        size_t soFar[3] = {0, 0, 0};
        forEachLine([&](size_t lineNo, const std::vector<std::string_view>& t) {
            if (t[0] == "v") ++soFar[0];
            if (t[0] == "vt") ++soFar[1];
            if (t[0] == "vn") ++soFar[2];
            if (t[0] == "f") checkFace(lineNo, t, soFar);
        });
    }

    size_t vertices() const { return total_[0]; }
    size_t coloredVertices() const { return coloredVertices_; }
    bool hasSmoothingStatements() const { return smoothingStatements_; }
    const std::vector<std::string>& materialLibraries() const { return mtllibs_; }
    const std::vector<std::string>& freeFormKinds() const { return freeForm_; }
    size_t freeFormStatements() const { return freeFormStatements_; }
    size_t vertexWeightStatements() const { return vertexWeights_.size(); }
    // tinyobjloader's skin weights ("vw vertex joint weight ...", its own extension, not OBJ's):
    // Voltex does not skin OBJ meshes, and tinyobjloader converts each joint to int unchecked (a
    // joint of 1e40 is undefined behaviour, found by fuzz_obj). The text with those statements
    // blanked (every line where it was), for tinyobjloader to read; the loader says they were
    // ignored.
    std::string withoutVertexWeights() const {
        std::string out = text_;
        for (const auto& [from, length] : vertexWeights_) out.replace(from, length, length, ' ');
        return out;
    }

private:
    // Free-form curves and surfaces (and their parameter-space vertices), which tinyobjloader
    // skips.
    static bool isFreeForm(std::string_view keyword) {
        for (const char* k : {"vp", "cstype", "deg", "bmat", "step", "curv", "curv2", "surf", "parm", "trim",
                              "hole", "scrv", "sp", "end", "con"})
            if (keyword == k) return true;
        return false;
    }

    template <typename F>
    void forEachLine(F&& visit) const {
        std::string_view all(text_);
        size_t lineNo = 0;
        for (size_t pos = 0; pos < all.size();) {
            size_t end = all.find('\n', pos);
            if (end == std::string_view::npos) end = all.size();
            std::string_view line = all.substr(pos, end - pos);
            pos = end + 1;
            ++lineNo;
            if (size_t hash = line.find('#'); hash != std::string_view::npos) {
                line = line.substr(0, hash);
            }
            std::vector<std::string_view> tokens = splitTokens(line);
            if (!tokens.empty()) visit(lineNo, tokens);
        }
    }

    void checkNumbers(size_t lineNo, const std::vector<std::string_view>& t, size_t minCount,
                      const char* what) const {
        if (t.size() - 1 < minCount) {
            throw sceneError(path_, "line " + std::to_string(lineNo) + ": " + what + " needs " +
                                        std::to_string(minCount) + " numbers");
        }
        for (size_t i = 1; i < t.size(); ++i) {
            if (!parseFiniteNumber(t[i])) {
                throw sceneError(path_, "line " + std::to_string(lineNo) + ": malformed number '" +
                                            std::string(t[i]) + "' in a " + what);
            }
        }
    }

    void checkFace(size_t lineNo, const std::vector<std::string_view>& t,
                   const size_t soFar[3]) const {
        static const char* const kinds[3] = {"vertex", "texture coordinate", "normal"};
        if (t.size() - 1 > kMaxFaceVertices) {
            throw sceneError(path_, "line " + std::to_string(lineNo) + ": face has " +
                                        std::to_string(t.size() - 1) +
                                        " vertices, above the limit of " +
                                        std::to_string(kMaxFaceVertices) + " per face");
        }
        for (size_t i = 1; i < t.size(); ++i) {
            // "v", "v/vt", "v//vn" or "v/vt/vn"; empty parts are absent, except the vertex.
            std::string_view rest = t[i];
            for (int part = 0; part < 3 && !(part > 0 && rest.empty()); ++part) {
                size_t slash = rest.find('/');
                std::string_view text = rest.substr(0, slash);
                rest =
                    slash == std::string_view::npos ? std::string_view() : rest.substr(slash + 1);
                if (text.empty() && part > 0) continue;
                if (!checkIndex(text, soFar[part], total_[part])) {
                    throw sceneError(path_, "line " + std::to_string(lineNo) + ": face " +
                                                kinds[part] + " index '" + std::string(text) +
                                                "' is malformed or out of range (" +
                                                std::to_string(total_[part]) + " defined)");
                }
                if (slash == std::string_view::npos) break;
            }
        }
    }

    const fs::path& path_;
    const std::string& text_;
    size_t total_[3] = {0, 0, 0};  // v, vt, vn
    size_t coloredVertices_ = 0;
    bool smoothingStatements_ = false;
    std::vector<std::string> mtllibs_;
    std::vector<std::string> freeForm_;  // the kinds of statement, in order of first use
    size_t freeFormStatements_ = 0;
    std::vector<std::pair<size_t, size_t>> vertexWeights_;  // "vw" statements: offset, length in text_
};

// A backslash at the end of a line continues the statement on the next one (the OBJ
// specification's line continuation); tinyobjloader would read the backslash as a token and the
// pre-scan refuse it as a malformed index. Continued lines are joined, and after the joined
// line one empty line per join keeps every later line number as in the file. A backslash in a
// comment continues nothing.
std::string joinContinuedLines(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    size_t joined = 0;
    bool comment = false;
    for (size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (c == '#') comment = true;
        if (c == '\\' && !comment) {
            const size_t next = i + 1;  // objText() made every line end a '\n'
            if (next < text.size() && text[next] == '\n') {
                out += ' ';
                ++joined;
                i = next;
                continue;
            }
        }
        out += c;
        if (c == '\n') {
            out.append(joined, '\n');
            joined = 0;
            comment = false;
        }
    }
    return out;
}

// Opens each mtllib relative to the OBJ's folder. tinyobjloader's own file reader splits its
// search path on ':', which breaks on folders whose name contains one. It splits an mtllib line
// at spaces into several names, tried in turn: a line whose whole text names a file (a name
// with a space) is read as that file when tinyobjloader asks for its first word. Each file's
// statements as written are kept (scanMtl) for what material_t cannot tell.
class MtlReader : public tinyobj::MaterialReader {
public:
    MtlReader(fs::path folder, const std::vector<std::string>& wholeLines,
              std::map<std::string, MtlMaterialStatements>& statements)
        : folder_(std::move(folder)), wholeLines_(wholeLines), statements_(statements) {}

    bool operator()(const std::string& name, std::vector<tinyobj::material_t>* materials,
                    std::map<std::string, int>* materialMap, std::string* warn,
                    std::string* err) override {
        fs::path file = resolve(name);
        for (const std::string& line : wholeLines_) {
            if (line == name || line.rfind(name, 0) != 0 || !isBlankByte(line[name.size()])) continue;
            std::error_code ec;
            if (fs::is_regular_file(resolve(line), ec)) file = resolve(line);
        }
        FileContents mtl = readRegularFile(file, kMaxMaterialFileBytes);
        if (!mtl.ok()) {
            if (warn) *warn += "material library '" + file.string() + "': " + mtl.problem + "\n";
            return false;
        }
        const std::string text = objText(std::string_view(reinterpret_cast<const char*>(mtl.bytes.data()), mtl.bytes.size()));
        for (auto& [material, found] : scanMtl(text)) statements_[material] = std::move(found);
        std::istringstream in{text};
        tinyobj::LoadMtl(materialMap, materials, &in, warn, err);
        return true;
    }

private:
    static bool isBlankByte(char c) { return c == ' ' || c == '\t'; }
    fs::path resolve(const std::string& name) const {
        return fs::path(name).is_absolute() ? fs::path(name) : folder_ / name;
    }

    fs::path folder_;
    const std::vector<std::string>& wholeLines_;
    std::map<std::string, MtlMaterialStatements>& statements_;
};

// An output vertex: the OBJ corner, and for a corner without a normal the surface it is smoothed
// over (see smoothingSurface).
struct VertexKey {
    int v, vn, vt;
    uint64_t surface = 0;
    bool operator==(const VertexKey&) const = default;
};

struct VertexKeyHash {
    size_t operator()(const VertexKey& k) const {
        uint64_t h = uint64_t(uint32_t(k.v)) * 0x9E3779B97F4A7C15ull;
        h ^= uint64_t(uint32_t(k.vn)) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
        h ^= uint64_t(uint32_t(k.vt)) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
        h ^= k.surface * 0xD6E8FEB86659FD93ull + (h << 6) + (h >> 2);
        return size_t(h);
    }
};

// One output mesh: the faces of one shape that use one material.
struct MeshBuilder {
    Mesh mesh;
    std::unordered_map<VertexKey, uint32_t, VertexKeyHash> remap;
    std::vector<VertexKey> smoothOver;  // per output vertex: OBJ position and surface, normals summed over it
    std::vector<bool> hadNormal;  // whether the file gave that vertex a normal
    std::vector<glm::u16vec4> colors;  // per output vertex, when the file has vertex colours
};

class ObjLoader {
public:
    ObjLoader(const fs::path& path, const LoadLimits& limits) : path_(path), limits_(limits) {}

    Scene load() {
        std::vector<uint8_t> bytes = readRegularFileOrThrow(path_, kMaxSceneFileBytes);
        const std::string text =
            joinContinuedLines(objText(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size())));
        bytes = {};
        ObjPrescan prescan(path_, text);
        prescan.run();
        smoothingGroups_ = prescan.hasSmoothingStatements();
        parse(prescan.vertexWeightStatements() > 0 ? prescan.withoutVertexWeights() : text, prescan);
        if (prescan.vertexWeightStatements() > 0)
            warn("its " + std::to_string(prescan.vertexWeightStatements()) +
                 " vertex-weight statements (vw, tinyobjloader's skinning extension) are ignored: "
                 "Voltex does not skin OBJ meshes");
        reportVertexColors(prescan);
        convertMaterials();
        buildMeshes();
        if (scene_.materials.empty()) scene_.materials.push_back(Material{});
        reportLinesAndPoints();
        reportFreeForm(prescan);
        checkLoadedScene(path_, scene_, limits_);
        scene_.name = path_.stem().string();
        fitCameraToBounds(scene_);
        return std::move(scene_);
    }

private:
    SceneError error(const std::string& reason) const { return sceneError(path_, reason); }

    void warn(const std::string& message) const {
        std::cerr << "warning: " << path_.string() << ": " << message << "\n";
    }

    void parse(const std::string& text, const ObjPrescan& prescan) {
        std::istringstream stream(text);
        MtlReader mtl(path_.parent_path(), prescan.materialLibraries(), mtlStatements_);
        std::string warnings, err;
        // With colours on some "v" lines, tinyobjloader keeps them only when asked to give the
        // others white (its fallback), else it drops them all.
        bool ok = tinyobj::LoadObj(&attrib_, &shapes_, &materials_, &warnings, &err, &stream, &mtl,
                                   /*triangulate=*/false,
                                   /*default_vcols_fallback=*/prescan.coloredVertices() > 0);
        if (!ok) {
            std::string reason = err.substr(0, err.find('\n'));
            throw error(reason.empty() ? "tinyobjloader could not parse the file" : reason);
        }
        // Index warnings are already errors from the pre-scan; pass the rest (e.g. a missing
        // material library) on, one line each.
        std::istringstream lines(warnings);
        for (std::string line; std::getline(lines, line);) {
            if (line.find_first_not_of(" \t\r.") != std::string::npos) warn(line);
        }
    }

    void reportVertexColors(const ObjPrescan& prescan) const {
        const size_t colored = prescan.coloredVertices(), all = prescan.vertices();
        if (colored == 0 || colored == all) return;
        warn(std::to_string(colored) + " of its " + std::to_string(all) +
             " vertices have colours (v x y z r g b); the other " + std::to_string(all - colored) +
             " are drawn white");
    }

    // Free-form curves and surfaces: the faces of the file are drawn, these are not.
    void reportFreeForm(const ObjPrescan& prescan) const {
        if (prescan.freeFormStatements() == 0) return;
        std::string kinds;
        for (const std::string& k : prescan.freeFormKinds()) kinds += (kinds.empty() ? "" : ", ") + k;
        const std::string what = "free-form geometry (" + std::to_string(prescan.freeFormStatements()) +
                                 " statements: " + messageLine(kinds) + ")";
        if (scene_.triangleCount() == 0)
            throw error("contains no triangles: its " + what + " is not drawn (Voltex draws faces only)");
        warn(what + " is not drawn: Voltex draws faces only");
    }

    // Line ('l') and point ('p') elements have no surface to draw or shadow: a warning, or the
    // reason a file has nothing to draw.
    void reportLinesAndPoints() const {
        size_t lines = 0, points = 0;
        for (const tinyobj::shape_t& shape : shapes_) {
            lines += shape.lines.num_line_vertices.size();
            points += shape.points.indices.size();
        }
        if (lines + points == 0) return;
        auto count = [](size_t n, const char* what) {
            return std::to_string(n) + " " + what + (n == 1 ? "" : "s");
        };
        const std::string which = lines && points ? count(lines, "line") + " and " + count(points, "point")
                                  : lines       ? count(lines, "line")
                                                : count(points, "point");
        const char* verb = lines + points == 1 ? "is" : "are";
        if (scene_.triangleCount() == 0)
            throw error("contains no triangles: its " + which + " " + verb + " not drawn (Voltex draws faces only)");
        warn(which + " " + verb + " not drawn: Voltex draws faces only");
    }

    void convertMaterials() {
        for (tinyobj::material_t m : materials_) {
            const MtlMaterialStatements& written = mtlStatements_[m.name];
            auto has = [&](const char* keyword) { return written.keywords.count(keyword) != 0; };
            const std::string user = "material '" + m.name + "'";
            useWrittenTextureStatements(m, written, user);
            Material out;
            out.name = m.name;
            // d (or Tr = 1 - d, which tinyobjloader folds into dissolve) is the alpha.
            out.baseColorFactor = glm::vec4(float(m.diffuse[0]), float(m.diffuse[1]),
                                            float(m.diffuse[2]), float(m.dissolve));
            out.baseColorFactor = glm::clamp(out.baseColorFactor, glm::vec4(0.0f), glm::vec4(1.0f));
            if (!std::isfinite(out.baseColorFactor.x + out.baseColorFactor.y +
                               out.baseColorFactor.z + out.baseColorFactor.w)) {
                out.baseColorFactor = glm::vec4(1.0f);
            }
            // Pm and Pr (the PBR extension of MTL) are glTF's metallic and roughness factors;
            // without Pr the Blinn-Phong exponent gives the roughness, the usual
            // alpha = sqrt(2 / (Ns + 2)).
            out.metallic = has("Pm") ? unitFactor(float(m.metallic), "Pm", user) : 0.0f;
            float ns = std::isfinite(m.shininess) ? std::max(float(m.shininess), 0.0f) : 0.0f;
            out.roughness = has("Pr") ? unitFactor(float(m.roughness), "Pr", user)
                                      : std::clamp(std::sqrt(2.0f / (ns + 2.0f)), 0.05f, 1.0f);
            if (!m.alpha_texname.empty()) {
                // map_d: a cut-out (leaves, fences), tested at 0.5; with d < 1 too, blended.
                out.baseColorTexture.texture = diffuseWithAlpha(m.diffuse_texname, m.alpha_texname);
                if (out.baseColorTexture.valid()) out.alphaMode = AlphaMode::Mask;
            } else if (!m.diffuse_texname.empty()) {
                out.baseColorTexture.texture = loadTexture(m.diffuse_texname, ColorSpace::Srgb, "untextured");
            }
            // d 0 (or Tr 1) would hide the surface entirely; exporters disagree on what Tr means
            // (some write Tr 1 for opaque), so a fully transparent material is drawn opaque.
            if (out.baseColorFactor.a <= 0.0f) {
                warn(user + " has d 0 (or Tr 1), fully transparent; it is drawn opaque (exporters "
                     "disagree on Tr)");
                out.baseColorFactor.a = 1.0f;
            }
            if (out.baseColorFactor.a < 1.0f) out.alphaMode = AlphaMode::Blend;
            out.alphaCutoff = 0.5f;
            // norm is a tangent-space normal map; bump / map_Bump is a height map in the MTL
            // specification, but exporters write normal maps there too (see bumpTexture).
            if (!m.normal_texname.empty()) {
                out.normalTexture.texture =
                    loadTexture(m.normal_texname, ColorSpace::Linear, "without its normal map");
                out.normalScale = bumpMultiplier(m.normal_texopt, user);
            } else if (!m.bump_texname.empty()) {
                out.normalTexture.texture = bumpTexture(m.bump_texname, bumpMultiplier(m.bump_texopt, user),
                                                        out.normalScale);
            }
            applyTextureOptions(out.baseColorTexture, m.diffuse_texname.empty() ? m.alpha_texopt : m.diffuse_texopt,
                                user + "'s map_Kd");
            applyTextureOptions(out.normalTexture, m.normal_texname.empty() ? m.bump_texopt : m.normal_texopt,
                                user + "'s bump map");
            // Ke / map_Ke: emission. A map_Ke under Ke 0 0 0 (or no Ke) would be black, which is
            // never what the file means: the map is drawn as it is (factor 1).
            glm::vec3 ke(float(m.emission[0]), float(m.emission[1]), float(m.emission[2]));
            out.emissiveFactor = std::isfinite(ke.x + ke.y + ke.z) ? glm::max(ke, glm::vec3(0.0f)) : glm::vec3(0.0f);
            if (!m.emissive_texname.empty()) {
                out.emissiveTexture.texture =
                    loadTexture(m.emissive_texname, ColorSpace::Srgb, "without its emission map");
                if (out.emissiveTexture.valid() && out.emissiveFactor == glm::vec3(0.0f))
                    out.emissiveFactor = glm::vec3(1.0f);
            }
            applyTextureOptions(out.emissiveTexture, m.emissive_texopt, user + "'s map_Ke");
            warnIgnoredMaps(m, user);
            if (std::string scalars = ignoredMtlScalars(m, written); !scalars.empty())
                warn(messageLine(user + " has " + scalars + ", which Voltex does not draw"));
            if (std::string options = unappliedTextureOptions(written, !m.diffuse_texname.empty()); !options.empty())
                warn(messageLine(user + " has texture options Voltex does not apply: " + options));
            if (!m.unknown_parameter.empty()) {
                std::string keys;
                for (const auto& [key, value] : m.unknown_parameter) keys += (keys.empty() ? "" : ", ") + key;
                warn(messageLine(user + " has statements Voltex does not know, which it ignores: " + keys));
            }
            scene_.materials.push_back(out);
        }
    }

    // A factor in [0, 1], as glTF has them: beyond it clamped, not finite 0 (warned).
    float unitFactor(float value, const char* statement, const std::string& user) const {
        if (!std::isfinite(value)) {
            warn(user + " has a " + statement + " that is not a finite number; using 0");
            return 0.0f;
        }
        if (value < 0.0f || value > 1.0f) {
            warn(user + " has " + statement + " " + std::to_string(value) + ", outside [0, 1]; it is clamped");
            return std::clamp(value, 0.0f, 1.0f);
        }
        return value;
    }

    // Each drawn texture statement's file name and options as written (mtl_statements.h):
    // tinyobjloader takes an option it does not know (-cc), and everything after it or after the
    // file name, as the file name ('-cc on tex.png', 'tex.png -clamp on'), and may take the name
    // as an option's number ('-s 2 2 tex.png'). Where no file has tinyobjloader's name, the
    // name without the options is used, warned.
    void useWrittenTextureStatements(tinyobj::material_t& m, const MtlMaterialStatements& written,
                                     const std::string& user) const {
        for (const auto& [name, option, keyword] :
             {std::tuple{&m.diffuse_texname, &m.diffuse_texopt, "map_Kd"},
              {&m.alpha_texname, &m.alpha_texopt, "map_d"},
              {&m.bump_texname, &m.bump_texopt, "bump"},
              {&m.normal_texname, &m.normal_texopt, "norm"},
              {&m.emissive_texname, &m.emissive_texopt, "map_Ke"}}) {
            const MtlTextureStatement* statement = textureStatement(written, keyword);
            if (!statement) continue;
            applyWrittenOptions(*option, *statement);
            if (statement->file.empty() || statement->file == *name) continue;
            std::error_code ec;
            if (!name->empty() && fs::is_regular_file(texturePath(*name), ec)) continue;
            const std::string read = name->empty() ? "with no file name" : "as '" + *name + "'";
            warn(messageLine(user + "'s " + keyword + " was read by tinyobjloader " + read +
                             " (it reads an option it does not know, and any after the file name, as part "
                             "of the name, and -o, -s, -t as three numbers); reading '" + statement->file + "'"));
            *name = statement->file;
        }
    }

    // A texture statement's -o (origin offset) and -s (scale) become the slot's transform, and
    // -clamp on its wrap mode; -o/-s are taken as the usual uv' = uv * s + o in OBJ's v-up
    // texture space (as Blender's importer reads them), which in Voltex's v-down space (uv.y =
    // 1 - v) is scale (s_u, s_v) and offset (o_u, 1 - s_v - o_v). Other options are reported
    // (unappliedTextureOptions).
    void applyTextureOptions(TextureRef& ref, const tinyobj::texture_option_t& option,
                             const std::string& what) const {
        if (!ref.valid()) return;
        const glm::vec2 scale(float(option.scale[0]), float(option.scale[1]));
        const glm::vec2 origin(float(option.origin_offset[0]), float(option.origin_offset[1]));
        if (!std::isfinite(scale.x + scale.y + origin.x + origin.y)) {
            warn(what + " has a -o or -s that is not finite numbers; it is drawn untransformed");
        } else {
            ref.transform.scale = scale;
            ref.transform.offset = glm::vec2(origin.x, 1.0f - scale.y - origin.y);
        }
        if (option.clamp) ref.sampler.wrapS = ref.sampler.wrapT = TextureWrap::ClampToEdge;
    }

    // The texture statements Voltex does not draw, one warning per material naming them (Ks and
    // Ka colours are not warned about: Blinn-Phong terms with no place in the PBR model).
    void warnIgnoredMaps(const tinyobj::material_t& m, const std::string& user) const {
        std::string ignored;
        for (const auto& [name, statement] :
             {std::pair{&m.ambient_texname, "map_Ka"}, {&m.specular_texname, "map_Ks"},
              {&m.specular_highlight_texname, "map_Ns"}, {&m.displacement_texname, "disp"},
              {&m.reflection_texname, "refl"}, {&m.roughness_texname, "map_Pr"},
              {&m.metallic_texname, "map_Pm"}, {&m.sheen_texname, "map_Ps"}}) {
            if (!name->empty()) ignored += (ignored.empty() ? "" : ", ") + std::string(statement);
        }
        if (m.normal_texname.size() && m.bump_texname.size()) ignored += (ignored.empty() ? "" : ", ") + std::string("bump (norm is used)");
        if (!ignored.empty()) warn(user + " has " + ignored + ", which Voltex ignores");
    }

    // -bm on a bump or normal map: finite, else 1.
    float bumpMultiplier(const tinyobj::texture_option_t& option, const std::string& user) const {
        const float bm = float(option.bump_multiplier);
        if (std::isfinite(bm)) return bm;
        warn(user + " has a -bm that is not a finite number; using 1");
        return 1.0f;
    }

    fs::path texturePath(std::string name) const {
        std::replace(name.begin(), name.end(), '\\', '/');  // files exported on Windows
        return fs::path(name).is_absolute() ? fs::path(name) : path_.parent_path() / name;
    }

    std::function<SceneError(const std::string&)> overBudget(const fs::path& file) const {
        return [this, file](const std::string& why) { return error("texture '" + file.string() + "' " + why); };
    }

    // The image `name` decoded to RGBA8 (`channels` gets the file's channel count), or nothing
    // (warned: "its material is drawn WITHOUT") when it cannot be read or decoded.
    std::optional<Image8> decodeFile(const std::string& name, const std::string& without, uint32_t* channels) {
        const fs::path file = texturePath(name);
        FileContents image = readRegularFile(file, kMaxImageFileBytes);
        if (!image.ok()) {
            warn("texture '" + file.string() + "': " + image.problem + "; its material is drawn " + without);
            return std::nullopt;
        }
        try {
            return decodeTexture(image.bytes.data(), image.bytes.size(), textureBytes_, limits_,
                                 overBudget(file), channels);
        } catch (const SceneError&) {
            throw;  // over the scene's texture budget
        } catch (const std::runtime_error& e) {
            warn("texture '" + name + "': " + e.what() + "; its material is drawn " + without);
            return std::nullopt;
        }
    }

    int32_t addImage(Image8 image, ColorSpace colorSpace, const std::string& name) {
        Texture tex;
        tex.width = image.width;
        tex.height = image.height;
        tex.rgba = std::move(image.pixels);
        tex.colorSpace = colorSpace;
        return addDerivedTexture(scene_, textureBytes_, std::move(tex), limits_, overBudget(texturePath(name)));
    }

    // A texture file as it is, decoded once per colour space.
    int32_t loadTexture(const std::string& name, ColorSpace colorSpace, const std::string& without) {
        const std::string key = std::string(colorSpace == ColorSpace::Srgb ? "srgb:" : "linear:") +
                                texturePath(name).string();
        auto known = textureOfFile_.find(key);
        if (known != textureOfFile_.end()) return known->second;
        int32_t result = -1;
        if (std::optional<Image8> image = decodeFile(name, without, nullptr))
            result = addImage(std::move(*image), colorSpace, name);
        textureOfFile_[key] = result;
        return result;
    }

    // map_Kd's rgb with map_d's alpha in one sRGB texture (alpha is linear in either case). The
    // alpha comes from map_d's decoded alpha when it is not all opaque, else
    // from its grey (red) channel, resampled (nearest) to map_Kd's size; without a map_Kd the rgb is white (Kd
    // still tints it through the factor).
    int32_t diffuseWithAlpha(const std::string& diffuse, const std::string& alpha) {
        const std::string key = "rgb+a:" + (diffuse.empty() ? std::string() : texturePath(diffuse).string()) +
                                "|" + texturePath(alpha).string();
        auto known = textureOfFile_.find(key);
        if (known != textureOfFile_.end()) return known->second;
        std::optional<Image8> a = decodeFile(alpha, "without its alpha map (opaque)", nullptr);
        std::optional<Image8> rgb;
        if (!diffuse.empty()) rgb = decodeFile(diffuse, "untextured", nullptr);
        int32_t result = -1;
        if (!a) {
            if (rgb) result = addImage(std::move(*rgb), ColorSpace::Srgb, diffuse);
        } else {
            if (!rgb) {
                rgb = Image8{a->width, a->height, 4, std::vector<uint8_t>(size_t(a->width) * a->height * 4, 255)};
            }
            // Decoded alpha that is not all opaque gives the alpha: an alpha channel, or a PNG's
            // tRNS chunk (which a grey or RGB file's channel count does not show); otherwise
            // (grey, RGB, or alpha 255 throughout) its grey level, the red channel.
            bool hasAlpha = false;
            for (size_t i = 3; i < a->pixels.size() && !hasAlpha; i += 4) hasAlpha = a->pixels[i] != 255;
            const size_t channel = hasAlpha ? 3 : 0;
            for (uint32_t y = 0; y < rgb->height; ++y) {
                const uint32_t ay = uint32_t(uint64_t(y) * a->height / rgb->height);
                for (uint32_t x = 0; x < rgb->width; ++x) {
                    const uint32_t ax = uint32_t(uint64_t(x) * a->width / rgb->width);
                    rgb->pixels[(size_t(y) * rgb->width + x) * 4 + 3] =
                        a->pixels[(size_t(ay) * a->width + ax) * 4 + channel];
                }
            }
            result = addImage(std::move(*rgb), ColorSpace::Srgb, alpha);
        }
        textureOfFile_[key] = result;
        return result;
    }

    // A bump / map_Bump texture as a tangent-space normal map. Exporters write both kinds
    // there: an image that looks like a normal map (mostly blue; looksLikeNormalMap, image_io.h)
    // is used as one, `-bm` becoming its normal scale; anything else is a height map, which
    // heightToNormalMap converts here, on the CPU, into a normal map (-bm scaling the heights).
    int32_t bumpTexture(const std::string& name, float multiplier, float& normalScale) {
        const std::string key = "bump:" + texturePath(name).string() + "|" + std::to_string(multiplier);
        auto known = textureOfFile_.find(key);
        if (known != textureOfFile_.end()) {
            normalScale = bumpScale_[key];
            return known->second;
        }
        int32_t result = -1;
        normalScale = 1.0f;
        if (std::optional<Image8> image = decodeFile(name, "without its bump map", nullptr)) {
            if (looksLikeNormalMap(*image)) {
                normalScale = multiplier;
            } else {
                *image = heightToNormalMap(*image, multiplier);
            }
            result = addImage(std::move(*image), ColorSpace::Linear, name);
        }
        textureOfFile_[key] = result;
        bumpScale_[key] = normalScale;
        return result;
    }

    uint32_t materialIndex(int objMaterial) {
        if (objMaterial >= 0 && size_t(objMaterial) < materials_.size()) {
            return uint32_t(objMaterial);  // converted one to one
        }
        if (defaultMaterial_ < 0) {
            defaultMaterial_ = int(scene_.materials.size());
            scene_.materials.push_back(Material{});
        }
        return uint32_t(defaultMaterial_);
    }

    void checkIndex(int index, size_t count, const char* what, const std::string& shape) const {
        if (index < 0 || size_t(index) >= count) {
            throw error("shape '" + shape + "' uses " + what + " " + std::to_string(index + 1) +
                        ", but the file defines " + std::to_string(count));
        }
    }

    uint32_t addVertex(MeshBuilder& b, const tinyobj::index_t& idx, uint64_t surface, const std::string& shape) {
        const size_t positions = attrib_.vertices.size() / 3;
        const size_t normals = attrib_.normals.size() / 3;
        const size_t uvs = attrib_.texcoords.size() / 2;
        checkIndex(idx.vertex_index, positions, "vertex", shape);
        if (idx.normal_index != -1) checkIndex(idx.normal_index, normals, "normal", shape);
        if (idx.texcoord_index != -1) checkIndex(idx.texcoord_index, uvs, "texcoord", shape);

        // A corner with its own normal is the same vertex on every surface.
        if (idx.normal_index >= 0) surface = 0;
        VertexKey key{idx.vertex_index, idx.normal_index, idx.texcoord_index, surface};
        auto [it, inserted] = b.remap.try_emplace(key, uint32_t(b.mesh.vertices.size()));
        if (!inserted) return it->second;

        Vertex v{glm::vec3(0.0f), glm::vec3(0.0f), glm::vec2(0.0f)};
        const float* p = &attrib_.vertices[size_t(idx.vertex_index) * 3];
        v.position = glm::vec3(p[0], p[1], p[2]);
        if (idx.normal_index >= 0) {
            const float* n = &attrib_.normals[size_t(idx.normal_index) * 3];
            v.normal = glm::vec3(n[0], n[1], n[2]);
        }
        if (idx.texcoord_index >= 0) {
            const float* t = &attrib_.texcoords[size_t(idx.texcoord_index) * 2];
            v.uv = glm::vec2(t[0], 1.0f - t[1]);  // OBJ's v runs up, our images start at the top
        }
        b.mesh.vertices.push_back(v);
        if (hasVertexColors()) {
            // "v x y z r g b": taken as linear, like Kd; clamped to [0, 1] (the pre-scan has
            // checked that every number is finite).
            const float* c = &attrib_.colors[size_t(idx.vertex_index) * 3];
            glm::u16vec4 q(65535);
            for (int k = 0; k < 3; ++k) q[k] = uint16_t(std::lround(std::clamp(c[k], 0.0f, 1.0f) * 65535.0f));
            b.colors.push_back(q);
        }
        b.smoothOver.push_back(VertexKey{idx.vertex_index, -1, -1, surface});
        b.hadNormal.push_back(idx.normal_index >= 0);
        return it->second;
    }

    // Colours for every vertex or none: parse() asks tinyobjloader for white where a "v" line
    // has none.
    bool hasVertexColors() const { return !attrib_.colors.empty() && attrib_.colors.size() == attrib_.vertices.size(); }

    // The surface a face's corners without normals are smoothed over: its smoothing group ("s
    // 1"), or the face alone (flat) in group 0 ("s off", and faces before any "s"). A file
    // with no "s" statement at all is one smooth surface: the OBJ specification makes that
    // flat too, but such files (scans, simple exporters: glmark2's bunny) mean smooth, and were
    // drawn so.
    uint64_t smoothingSurface(const tinyobj::shape_t& shape, size_t face, uint64_t faceSerial) const {
        if (!smoothingGroups_) return 0;
        const unsigned group = face < shape.mesh.smoothing_group_ids.size() ? shape.mesh.smoothing_group_ids[face] : 0;
        return group != 0 ? uint64_t(group) : (uint64_t(1) << 32) + faceSerial;
    }

    // Normals for the vertices the file gave none, accumulated per OBJ position and smoothing
    // surface, so that vertices split only by their texture coordinate still shade as one
    // surface, and a flat face (a surface of its own) gets its face normal.
    static void fillMissingNormals(MeshBuilder& b) {
        const std::vector<bool>& hadNormal = b.hadNormal;
        if (std::all_of(hadNormal.begin(), hadNormal.end(), [](bool had) { return had; })) return;
        std::unordered_map<VertexKey, glm::vec3, VertexKeyHash> sum;
        const Mesh& m = b.mesh;
        for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
            uint32_t i0 = m.indices[t], i1 = m.indices[t + 1], i2 = m.indices[t + 2];
            glm::vec3 n = glm::cross(m.vertices[i1].position - m.vertices[i0].position,
                                     m.vertices[i2].position - m.vertices[i0].position);
            for (uint32_t i : {i0, i1, i2}) {
                if (!hadNormal[i]) sum[b.smoothOver[i]] += n;
            }
        }
        for (size_t i = 0; i < b.mesh.vertices.size(); ++i) {
            if (hadNormal[i]) continue;
            glm::vec3 n = sum[b.smoothOver[i]];
            float len = glm::length(n);
            b.mesh.vertices[i].normal =
                len > 0.0f && std::isfinite(len) ? n / len : glm::vec3(0.0f, 0.0f, 1.0f);
        }
    }

    void buildMeshes() {
        for (size_t s = 0; s < shapes_.size(); ++s) {
            const tinyobj::shape_t& shape = shapes_[s];
            const std::string shapeName =
                shape.name.empty() ? "shape " + std::to_string(s) : shape.name;
            std::vector<MeshBuilder> builders;
            std::map<uint32_t, size_t> builderOfMaterial;
            size_t offset = 0;
            std::vector<uint32_t> polygon;  // output vertices of the face, reused
            std::vector<glm::vec3> corners;
            const auto& faces = shape.mesh.num_face_vertices;
            for (size_t f = 0; f < faces.size(); ++f) {
                const size_t count = faces[f];
                if (offset + count > shape.mesh.indices.size()) {
                    throw error("shape '" + shapeName + "' has inconsistent face data");
                }
                int objMaterial =
                    f < shape.mesh.material_ids.size() ? shape.mesh.material_ids[f] : -1;
                uint32_t material = materialIndex(objMaterial);
                auto [it, inserted] = builderOfMaterial.try_emplace(material, builders.size());
                if (inserted) {
                    builders.emplace_back();
                    builders.back().mesh.material = material;
                }
                MeshBuilder& b = builders[it->second];
                polygon.clear();
                corners.clear();
                const uint64_t surface = smoothingSurface(shape, f, faceSerial_++);
                for (size_t k = 0; k < count; ++k) {
                    polygon.push_back(addVertex(b, shape.mesh.indices[offset + k], surface, shapeName));
                    corners.push_back(b.mesh.vertices[polygon.back()].position);
                }
                for (uint32_t corner : triangulatePolygon(corners)) {
                    b.mesh.indices.push_back(polygon[corner]);
                }
                offset += count;
            }
            for (size_t i = 0; i < builders.size(); ++i) {
                MeshBuilder& b = builders[i];
                if (b.mesh.indices.empty()) continue;
                b.mesh.name = shapeName;
                if (builders.size() > 1 && b.mesh.material < materials_.size()) {
                    b.mesh.name += "/" + materials_[b.mesh.material].name;
                }
                fillMissingNormals(b);
                validateMesh(path_, b.mesh);
                if (!b.colors.empty()) {
                    b.mesh.attributes.resize(b.mesh.vertices.size());
                    for (size_t v = 0; v < b.colors.size(); ++v) b.mesh.attributes[v].color = b.colors[v];
                    b.mesh.hasColors = true;
                }
                if (const TextureRef& normal = scene_.materials[b.mesh.material].normalTexture; normal.valid())
                    generateTangents(b.mesh, normal.texCoord, normal.transform);  // -o/-s apply
                scene_.instances.push_back(
                    Instance{uint32_t(scene_.meshes.size()), glm::mat4(1.0f)});
                scene_.meshes.push_back(std::move(b.mesh));
            }
        }
    }

    fs::path path_;
    tinyobj::attrib_t attrib_;
    std::vector<tinyobj::shape_t> shapes_;
    std::vector<tinyobj::material_t> materials_;
    Scene scene_;
    std::map<std::string, int32_t> textureOfFile_;  // by kind and file(s)
    std::map<std::string, float> bumpScale_;        // bump textures used as normal maps: -bm
    int defaultMaterial_ = -1;
    bool smoothingGroups_ = false;  // the file has "s" statements
    uint64_t faceSerial_ = 0;       // faces so far over all shapes: a flat face's own surface
    std::map<std::string, MtlMaterialStatements> mtlStatements_;  // by material name
    LoadLimits limits_;
    uint64_t textureBytes_ = 0;  // decoded, over the textures so far
};

}  // namespace

Scene loadObj(const std::filesystem::path& path, const LoadLimits& limits) {
    return ObjLoader(path, limits).load();
}

}  // namespace voltex
