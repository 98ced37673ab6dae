// OBJ and MTL statements the loader once dropped or misread without a word: smoothing groups,
// partial vertex colours, line continuation, free-form geometry, a byte order mark, an mtllib
// name with a space, MTL's PBR scalars and the ones Voltex does not draw, unknown statements,
// texture options, and map_d transparency from a PNG's tRNS chunk.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <string>

#include "scene/image_io.h"
#include "scene/mtl_statements.h"
#include "scene/scene.h"
#include "temp_dir.h"

namespace voltex {
namespace {

namespace fs = std::filesystem;

const std::string kQuad = "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\n";
const std::string kQuadFace = "f 1 2 3 4\n";

// Loads `path`, keeping what it printed on stderr in *warnings.
Scene load(const fs::path& path, std::string* warnings) {
    testing::internal::CaptureStderr();
    try {
        Scene scene = loadSceneFile(path);
        *warnings = testing::internal::GetCapturedStderr();
        return scene;
    } catch (...) {
        *warnings = testing::internal::GetCapturedStderr();
        throw;
    }
}

std::string warning(const fs::path& path, const std::string& message) {
    return "warning: " + path.string() + ": " + message + "\n";
}

// A cube of 8 shared corners and no normals.
std::string cube(const std::string& smoothing) {
    return "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n" + smoothing +
           "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 4 8 7 3\nf 1 5 8 4\nf 2 3 7 6\n";
}

// Every normal of the cube: along an axis (a face normal) or not.
size_t axisAlignedNormals(const Scene& scene) {
    size_t n = 0;
    for (const Mesh& mesh : scene.meshes)
        for (const Vertex& v : mesh.vertices) {
            const glm::vec3 a = glm::abs(v.normal);
            n += std::max({a.x, a.y, a.z}) > 0.999f;
        }
    return n;
}

TEST(ObjStatements, SmoothingGroupZeroIsFlatAndGroupsSmoothApart) {
    TempDir tmp;
    std::string warnings;
    // s off: every face its own normal, 4 corners per face.
    Scene flat = load(tmp.write("flat.obj", cube("s off\n")), &warnings);
    ASSERT_EQ(flat.meshes.size(), 1u);
    EXPECT_EQ(flat.meshes[0].vertices.size(), 24u);
    EXPECT_EQ(axisAlignedNormals(flat), 24u);
    // s 1: one smooth surface; the corners are shared and their normals diagonal.
    Scene smooth = load(tmp.write("smooth.obj", cube("s 1\n")), &warnings);
    EXPECT_EQ(smooth.meshes[0].vertices.size(), 8u);
    EXPECT_EQ(axisAlignedNormals(smooth), 0u);
    for (const Vertex& v : smooth.meshes[0].vertices)
        EXPECT_GT(glm::dot(v.normal, glm::normalize(v.position)), 0.9f);  // outward, off the axes
    // Two groups: the bottom and top faces (group 2) smooth only with each other, and they
    // share no corner, so they come out flat; the four sides (group 1) smooth around.
    const std::string twoGroups =
        "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
        "s 2\nf 1 4 3 2\nf 5 6 7 8\ns 1\nf 1 2 6 5\nf 4 8 7 3\nf 1 5 8 4\nf 2 3 7 6\n";
    Scene groups = load(tmp.write("groups.obj", twoGroups), &warnings);
    EXPECT_EQ(groups.meshes[0].vertices.size(), 16u);  // 8 corners in each group
    EXPECT_EQ(axisAlignedNormals(groups), 8u);          // the caps' corners: +-Z
    // No "s" at all: smooth, as before (a scan or a simple exporter means smooth).
    Scene none = load(tmp.write("none.obj", cube("")), &warnings);
    EXPECT_EQ(none.meshes[0].vertices.size(), 8u);
    EXPECT_EQ(warnings, "");
}

TEST(ObjStatements, VertexColoursOnSomeVerticesAreKeptAndWarned) {
    TempDir tmp;
    std::string warnings;
    const fs::path path = tmp.write("partial.obj", "v -1 -1 0 1 0 0\nv 1 -1 0 1 0 0\nv 1 1 0 1 0 0\nv -1 1 0\n" + kQuadFace);
    Scene scene = load(path, &warnings);
    EXPECT_EQ(warnings, warning(path, "3 of its 4 vertices have colours (v x y z r g b); the other 1 are drawn white"));
    ASSERT_EQ(scene.meshes.size(), 1u);
    const Mesh& mesh = scene.meshes[0];
    ASSERT_TRUE(mesh.hasColors);
    ASSERT_EQ(mesh.attributes.size(), 4u);
    size_t red = 0, white = 0;
    for (const VertexAttributes& a : mesh.attributes) {
        red += a.color == glm::u16vec4(65535, 0, 0, 65535);
        white += a.color == glm::u16vec4(65535);
    }
    EXPECT_EQ(red, 3u);
    EXPECT_EQ(white, 1u);
    // All or none: no warning.
    load(tmp.write("all.obj", "v -1 -1 0 1 0 0\nv 1 -1 0 1 0 0\nv 1 1 0 1 0 0\n f 1 2 3\n"), &warnings);
    EXPECT_EQ(warnings, "");
}

TEST(ObjStatements, ContinuedLinesAreJoinedAndLineNumbersKept) {
    TempDir tmp;
    std::string warnings;
    Scene scene = load(tmp.write("cont.obj", kQuad + "f 1 2 \\\n 3 4\n"), &warnings);
    EXPECT_EQ(warnings, "");
    EXPECT_EQ(scene.triangleCount(), 2u);
    // A CRLF file, and a backslash inside a comment, which continues nothing.
    Scene crlf = load(tmp.write("crlf.obj", "v -1 -1 0\r\nv 1 -1 0\r\nv 1 1 0 # \\\r\nf 1 \\\r\n2 3\r\n"), &warnings);
    EXPECT_EQ(crlf.triangleCount(), 1u);
    // Errors after a join still name the line of the file.
    const fs::path bad = tmp.write("bad.obj", kQuad + "f 1 2 \\\n 3 4\nf 1 2 9\n");
    try {
        load(bad, &warnings);
        ADD_FAILURE() << "accepted";
    } catch (const SceneError& e) {
        EXPECT_NE(std::string(e.what()).find("line 7: face vertex index '9'"), std::string::npos) << e.what();
    }
}

TEST(ObjStatements, FreeFormGeometryIsReported) {
    TempDir tmp;
    std::string warnings;
    const fs::path path =
        tmp.write("curv.obj", kQuad + kQuadFace + "vp 0.5\ncstype bspline\ndeg 3\ncurv 0 1 1 2 3 4\nend\n");
    EXPECT_EQ(load(path, &warnings).triangleCount(), 2u);
    EXPECT_EQ(warnings, warning(path, "free-form geometry (5 statements: vp, cstype, deg, curv, end) is not drawn: "
                                      "Voltex draws faces only"));
    const fs::path only = tmp.write("only.obj", kQuad + "cstype bspline\ndeg 3\ncurv 0 1 1 2 3 4\nend\n");
    try {
        load(only, &warnings);
        ADD_FAILURE() << "accepted";
    } catch (const SceneError& e) {
        EXPECT_EQ(std::string(e.what()),
                  only.string() + ": contains no triangles: its free-form geometry (4 statements: cstype, deg, "
                                  "curv, end) is not drawn (Voltex draws faces only)");
    }
}

TEST(ObjStatements, AByteOrderMarkIsSkippedInObjAndMtl) {
    TempDir tmp;
    std::string warnings;
    tmp.write("red.mtl", "\xEF\xBB\xBFnewmtl red\nKd 1 0 0\n");
    Scene scene = load(tmp.write("bom.obj", "\xEF\xBB\xBFmtllib red.mtl\n" + kQuad + "usemtl red\n" + kQuadFace), &warnings);
    EXPECT_EQ(warnings, "");
    ASSERT_EQ(scene.materials.size(), 1u);
    EXPECT_EQ(scene.materials[0].name, "red");
    EXPECT_EQ(scene.materials[0].baseColorFactor, glm::vec4(1, 0, 0, 1));
    // The first statement a vertex: it was lost, and face index 4 then out of range.
    EXPECT_EQ(load(tmp.write("bom_v.obj", "\xEF\xBB\xBF" + kQuad + kQuadFace), &warnings).triangleCount(), 2u);
}

// tinyobjloader ends a line at a lone "\r" (classic Mac OS) as at "\n" and "\r\n"; Voltex's own
// scans of OBJ and MTL text read what objText() makes of it, so they see the same lines (the
// hostile corpus's obj_cr_line_ends_* files: a vw statement and a bad face index after them).
TEST(ObjStatements, EveryLineEndIsANewlineToTheScans) {
    EXPECT_EQ(objText("\xEF\xBB\xBFv 0 0 0\rv 1 0 0\r\nv 0 1 0\n\r\rf 1 2 3\r"), "v 0 0 0\nv 1 0 0\nv 0 1 0\n\n\nf 1 2 3\n");
    const auto materials = scanMtl(objText("newmtl a\rmap_Kd -bm 2 a.png\rnewmtl b\r"));
    ASSERT_EQ(materials.size(), 2u);
    EXPECT_EQ(textureStatement(materials.at("a"), "map_Kd")->file, "a.png");
}

TEST(ObjStatements, AMaterialLibraryNameWithASpaceIsOneFile) {
    TempDir tmp;
    std::string warnings;
    tmp.write("my red.mtl", "newmtl red\nKd 1 0 0\n");
    Scene scene = load(tmp.write("space.obj", "mtllib my red.mtl\n" + kQuad + "usemtl red\n" + kQuadFace), &warnings);
    EXPECT_EQ(warnings, "");
    ASSERT_EQ(scene.materials.size(), 1u);
    EXPECT_EQ(scene.materials[0].baseColorFactor, glm::vec4(1, 0, 0, 1));
    // Two libraries on one line still work.
    tmp.write("a.mtl", "newmtl a\nKd 0 1 0\n");
    tmp.write("b.mtl", "newmtl b\nKd 0 0 1\n");
    Scene two = load(tmp.write("two.obj", "mtllib a.mtl b.mtl\n" + kQuad + "usemtl a\nf 1 2 3\n"), &warnings);
    ASSERT_GE(two.materials.size(), 1u);
    EXPECT_EQ(two.materials[0].baseColorFactor, glm::vec4(0, 1, 0, 1));
}

TEST(ObjStatements, PrAndPmAreTheRoughnessAndMetallicFactors) {
    TempDir tmp;
    std::string warnings;
    tmp.write("pbr.mtl",
              "newmtl metal\nKd 0.8 0.2 0.2\nNs 10\nPr 0.05\nPm 1.0\n"
              "newmtl phong\nKd 1 1 1\nNs 10\n"
              "newmtl zero\nPr 0\nPm 0\n"
              "newmtl over\nPr 2\nPm -1\n");
    Scene scene = load(tmp.write("pbr.obj", "mtllib pbr.mtl\n" + kQuad +
                                                "usemtl metal\nf 1 2 3\nusemtl phong\nf 1 3 4\n"
                                                "usemtl zero\nf 1 2 4\nusemtl over\nf 2 3 4\n"),
                       &warnings);
    ASSERT_EQ(scene.materials.size(), 4u);
    EXPECT_FLOAT_EQ(scene.materials[0].roughness, 0.05f);  // Pr wins over Ns
    EXPECT_FLOAT_EQ(scene.materials[0].metallic, 1.0f);
    EXPECT_NEAR(scene.materials[1].roughness, std::sqrt(2.0f / 12.0f), 1e-6f);
    EXPECT_FLOAT_EQ(scene.materials[1].metallic, 0.0f);
    EXPECT_FLOAT_EQ(scene.materials[2].roughness, 0.0f);  // Pr 0 is written, not absent
    EXPECT_FLOAT_EQ(scene.materials[3].roughness, 1.0f);
    EXPECT_FLOAT_EQ(scene.materials[3].metallic, 0.0f);
    EXPECT_NE(warnings.find("material 'over' has Pr 2.000000, outside [0, 1]; it is clamped"), std::string::npos)
        << warnings;
    EXPECT_NE(warnings.find("material 'over' has Pm -1.000000, outside [0, 1]; it is clamped"), std::string::npos)
        << warnings;
}

TEST(ObjStatements, IgnoredScalarsAndUnknownStatementsAreWarnedOncePerMaterial) {
    TempDir tmp;
    std::string warnings;
    const fs::path mtl = tmp.write("glass.mtl",
                                   "newmtl glass\nKd 1 1 1\nillum 7\nNi 1.5\nTf 0.9 0.5 0.5\nPc 1\nPcr 0.1\naniso 0.5\n"
                                   "decal d.png\nmap_ao ao.png\n"
                                   "newmtl plain\nKd 1 1 1\nillum 2\nNi 1.45\nTf 1 1 1\n");
    const fs::path obj =
        tmp.write("glass.obj", "mtllib glass.mtl\n" + kQuad + "usemtl glass\nf 1 2 3\nf 1 3 4\nusemtl plain\nf 2 3 4\n");
    load(obj, &warnings);
    EXPECT_EQ(warnings,
              warning(obj, "material 'glass' has illum 7 (refraction with Fresnel), Tf 0.9 0.5 0.5 (transmission "
                           "filter), Ni 1.5 (index of refraction), Pc 1 (clear coat), Pcr 0.1 (clear-coat "
                           "roughness), aniso 0.5 (anisotropy), which Voltex does not draw") +
                  warning(obj, "material 'glass' has statements Voltex does not know, which it ignores: decal, map_ao"));
    // illum modes other than 2 are named.
    tmp.write("unlit.mtl", "newmtl unlit\nKd 1 0 0\nillum 0\n");
    const fs::path unlit = tmp.write("unlit.obj", "mtllib unlit.mtl\n" + kQuad + "usemtl unlit\n" + kQuadFace);
    load(unlit, &warnings);
    EXPECT_EQ(warnings, warning(unlit, "material 'unlit' has illum 0 (a constant colour, unlit), which Voltex does not draw"));
}

TEST(ObjStatements, TextureStatementsAreSplitIntoOptionsAndAFileName) {
    MtlTextureStatement s = parseTextureStatement(" -cc on -mm 0.5 2 -o 0.5 tex with space.png -clamp on");
    EXPECT_EQ(s.file, "tex with space.png");
    ASSERT_EQ(s.options.size(), 4u);
    EXPECT_EQ(s.options[0].name, "-cc");
    EXPECT_EQ(s.options[1].arguments, (std::vector<std::string>{"0.5", "2"}));
    EXPECT_EQ(s.options[2].arguments, (std::vector<std::string>{"0.5"}));
    EXPECT_FALSE(s.options[2].afterFileName);
    EXPECT_TRUE(s.options[3].afterFileName);
    EXPECT_EQ(parseTextureStatement("-s 2 2 1 -x.png").file, "-x.png");  // an unknown "-x" is a name
}

TEST(ObjStatements, TextureOptionsNotAppliedAreWarnedAndTheFileNameRepaired) {
    TempDir tmp;
    Image8 png{2, 2, 3, std::vector<uint8_t>(12, 200)};
    writePng(tmp.path() / "tex.png", png);
    std::string warnings;
    tmp.write("cc.mtl", "newmtl m\nKd 1 1 1\nmap_Kd -cc on -blendu on tex.png\n");
    const fs::path cc = tmp.write("cc.obj", "mtllib cc.mtl\n" + kQuad + "usemtl m\n" + kQuadFace);
    Scene scene = load(cc, &warnings);
    EXPECT_EQ(scene.textures.size(), 1u);  // '-cc on tex.png' was not found
    EXPECT_EQ(scene.materials[0].baseColorTexture.texture, 0);
    EXPECT_EQ(warnings,
              warning(cc, "material 'm''s map_Kd was read by tinyobjloader as '-cc on -blendu on tex.png' (it "
                          "reads an option it does not know, and any after the file name, as part of the name, and -o, "
                          "-s, -t as three numbers); reading 'tex.png'") +
                  warning(cc, "material 'm' has texture options Voltex does not apply: map_Kd -cc on"));

    tmp.write("after.mtl", "newmtl m\nKd 1 1 1\nmap_Kd -s 2 2 tex.png -clamp on\n");
    const fs::path after = tmp.write("after.obj", "mtllib after.mtl\n" + kQuad + "usemtl m\n" + kQuadFace);
    scene = load(after, &warnings);
    EXPECT_EQ(scene.materials[0].baseColorTexture.texture, 0);
    // tinyobjloader read 'tex.png' as -s's third number, and no name.
    EXPECT_EQ(scene.materials[0].baseColorTexture.transform.scale, glm::vec2(2.0f));
    EXPECT_EQ(scene.materials[0].baseColorTexture.sampler.wrapS, TextureWrap::ClampToEdge);
    EXPECT_EQ(warnings, warning(after, "material 'm''s map_Kd was read by tinyobjloader with no file name (it reads an "
                                       "option it does not know, and any after the file name, as part of the name, "
                                       "and -o, -s, -t as three numbers); reading 'tex.png'"));
    // -o and -s with one number: the others are the specification's defaults.
    tmp.write("one.mtl", "newmtl m\nKd 1 1 1\nmap_Kd -o 0.25 -s 3 tex.png\n");
    scene = load(tmp.write("one.obj", "mtllib one.mtl\n" + kQuad + "usemtl m\n" + kQuadFace), &warnings);
    EXPECT_EQ(scene.materials[0].baseColorTexture.transform.scale, glm::vec2(3.0f, 1.0f));
    EXPECT_EQ(scene.materials[0].baseColorTexture.transform.offset, glm::vec2(0.25f, 0.0f));
    EXPECT_EQ(warnings, "");

    tmp.write("many.mtl",
              "newmtl m\nKd 1 1 1\nmap_Kd -mm 0.5 2 -blendu off -t 0.1 0.1 0 -texres 256 -boost 2 -imfchan r tex.png\n"
              "map_d -imfchan g tex.png\nbump -bm 2 -imfchan r tex.png\n");
    const fs::path many = tmp.write("many.obj", "mtllib many.mtl\n" + kQuad + "usemtl m\n" + kQuadFace);
    load(many, &warnings);
    EXPECT_EQ(warnings, warning(many, "material 'm' has texture options Voltex does not apply: map_Kd -mm 0.5 2, "
                                      "-blendu off, -t 0.1 0.1 0, -texres 256, -boost 2, -imfchan r; map_d -imfchan "
                                      "g; bump -imfchan r"));
}

// A grey PNG whose transparency is a tRNS chunk: texels of grey level `transparent` are
// transparent, all others opaque. stb decodes that into alpha; the file has one channel.
void writeGreyPngWithTrns(const fs::path& path, std::vector<uint8_t> grey, uint8_t transparent) {
    writePng(path, Image8{uint32_t(grey.size()), 1, 1, std::move(grey)});
    std::string bytes;
    {
        std::ifstream in(path, std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(in), {});
    }
    auto crc32 = [](const std::string& data) {
        uint32_t crc = 0xFFFFFFFFu;
        for (unsigned char c : data) {
            crc ^= c;
            for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
        }
        return crc ^ 0xFFFFFFFFu;
    };
    auto be32 = [](uint32_t v) { return std::string{char(v >> 24), char(v >> 16), char(v >> 8), char(v)}; };
    const std::string body = std::string("tRNS") + '\0' + char(transparent);  // a 16-bit grey sample
    ASSERT_EQ(bytes.substr(12, 4), "IHDR");
    bytes.insert(8 + 25, be32(2) + body + be32(crc32(body)));  // after the signature and IHDR
    std::ofstream(path, std::ios::binary) << bytes;
}

// map_d trusted the file's channel count: a grey PNG with tRNS was read as grey levels.
TEST(ObjStatements, MapDTakesTransparencyFromAPngTrnsChunk) {
    TempDir tmp;
    writeGreyPngWithTrns(tmp.path() / "trns.png", {255, 128}, 255);
    tmp.write("trns.mtl", "newmtl m\nKd 1 1 1\nmap_d trns.png\n");
    std::string warnings;
    Scene scene = load(tmp.write("trns.obj", "mtllib trns.mtl\n" + kQuad + "usemtl m\n" + kQuadFace), &warnings);
    EXPECT_EQ(warnings, "");
    ASSERT_EQ(scene.textures.size(), 1u);
    const Texture& t = scene.textures[0];
    ASSERT_EQ(t.rgba.size(), 8u);
    EXPECT_EQ(t.rgba[3], 0);    // grey 255 is transparent by tRNS (its grey level says opaque)
    EXPECT_EQ(t.rgba[7], 255);  // grey 128 is opaque (its grey level says half)
    EXPECT_EQ(scene.materials[0].alphaMode, AlphaMode::Mask);
}

}  // namespace
}  // namespace voltex
