// The G-buffer's material model on the GPU (gbuffer.frag, GpuScene's scene set), one feature
// per test, on scenes built in code so that each expectation follows from the material alone:
// a 2x2-unit quad facing the camera, read back through the lighting pass's debug views
// (albedo, normal) or its HDR output, which are linear and before tonemapping.
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "gpu_test_support.h"
#include "renderer/deferred_pipeline.h"
#include "shaders/shared/frame.h"

namespace voltex {
namespace {

constexpr uint32_t kSize = 64;

// A quad in the z = 0 plane facing +Z, counter-clockwise seen from the camera at +Z. uv (0, 0)
// is its top-left corner (glTF's convention), (1, 1) its bottom-right.
Mesh quad() {
    Mesh m;
    m.name = "quad";
    const glm::vec3 n(0, 0, 1);
    m.vertices = {{{-1, -1, 0}, n, {0, 1}}, {{1, -1, 0}, n, {1, 1}}, {{1, 1, 0}, n, {1, 0}}, {{-1, 1, 0}, n, {0, 0}}};
    m.indices = {0, 1, 2, 0, 2, 3};
    return m;
}

Scene quadScene(const Material& material) {
    Scene s;
    s.name = "material quad";
    s.meshes.push_back(quad());
    s.materials.push_back(material);
    s.instances.push_back({0, glm::mat4(1.0f)});
    s.camera.eye = {0, 0, 2.5f};
    s.camera.target = {0, 0, 0};
    s.camera.yfov = glm::radians(50.0f);
    s.hasCamera = true;
    s.light.direction = {0, 0, -1};  // straight at the quad: N.L = 1
    s.light.angularDiameter = 0.0f;
    s.hasLight = true;
    return s;
}

// An RGBA8 texture from texels given top row first.
Texture texture(uint32_t w, uint32_t h, const std::vector<glm::u8vec4>& texels, ColorSpace cs = ColorSpace::Srgb) {
    Texture t;
    t.width = w;
    t.height = h;
    t.colorSpace = cs;
    for (const glm::u8vec4& c : texels) t.rgba.insert(t.rgba.end(), {c.r, c.g, c.b, c.a});
    return t;
}

SamplerDesc nearest() {
    SamplerDesc s;
    s.magFilter = s.minFilter = s.mipFilter = TextureFilter::Nearest;
    s.mipmaps = false;
    return s;
}

struct Render {
    std::vector<glm::vec4> hdr;
    ImageRgb32f positions;
    glm::vec4 at(int x, int y) const { return hdr[size_t(y) * kSize + size_t(x)]; }
    bool covered(int x, int y) const { return !std::isnan(positions.pixels[size_t(y) * kSize + size_t(x)].x); }
};

Render render(const GpuContext& ctx, const Scene& scene, uint32_t view = VOLTEX_VIEW_FINAL) {
    RenderSettings rs;
    rs.width = rs.height = kSize;
    rs.backend = ShadowBackend::Pcf;
    rs.viewMode = view;
    DeferredPipeline p(ctx, scene, rs);
    p.renderFrame();
    return {p.readHdr(), p.readPositions()};
}

// The pixel whose centre sees quad uv (u, v) (the quad spans +-1 at 2.5 units, 50 degrees).
glm::ivec2 pixelAt(float u, float v) {
    const float half = 2.5f * std::tan(glm::radians(25.0f));
    const float x = (u * 2.0f - 1.0f) / half, y = (v * 2.0f - 1.0f) / half;  // NDC, y down
    return {int((x + 1.0f) * 0.5f * kSize), int((y + 1.0f) * 0.5f * kSize)};
}

void expectColor(const Render& r, float u, float v, glm::vec3 expected, float tol, const char* what) {
    const glm::ivec2 p = pixelAt(u, v);
    const glm::vec3 got(r.at(p.x, p.y));
    EXPECT_NEAR(got.r, expected.r, tol) << what << " at uv " << u << "," << v;
    EXPECT_NEAR(got.g, expected.g, tol) << what << " at uv " << u << "," << v;
    EXPECT_NEAR(got.b, expected.b, tol) << what << " at uv " << u << "," << v;
}

const glm::u8vec4 kRed{255, 0, 0, 255}, kGreen{0, 255, 0, 255}, kBlue{0, 0, 255, 255}, kWhite{255, 255, 255, 255};

TEST(Materials, BaseColourTextureTimesFactorTimesVertexColour) {
    auto ctx = test::makeContext();
    Material m;
    m.baseColorFactor = {0.5f, 1.0f, 1.0f, 1.0f};
    m.baseColorTexture.texture = 0;
    m.baseColorTexture.sampler = nearest();
    Scene s = quadScene(m);
    s.textures.push_back(texture(1, 1, {kWhite}));
    Mesh& q = s.meshes[0];
    q.attributes.resize(4);
    for (VertexAttributes& a : q.attributes) a.color = {65535, 32768, 65535, 65535};  // linear (1, 0.5, 1)
    q.hasColors = true;
    const Render r = render(*ctx, s, VOLTEX_VIEW_ALBEDO);
    expectColor(r, 0.5f, 0.5f, {0.5f, 0.5f, 1.0f}, 0.02f, "factor x COLOR_0");
    EXPECT_VALIDATION_CLEAN(*ctx);
}

TEST(Materials, TextureTransformAndSecondUvSet) {
    auto ctx = test::makeContext();
    // 2x2: red green / blue white (top row first).
    Material m;
    m.baseColorTexture.texture = 0;
    m.baseColorTexture.sampler = nearest();
    Scene s = quadScene(m);
    s.textures.push_back(texture(2, 2, {kRed, kGreen, kBlue, kWhite}));
    {
        const Render r = render(*ctx, s, VOLTEX_VIEW_ALBEDO);
        expectColor(r, 0.25f, 0.25f, {1, 0, 0}, 0.02f, "untransformed top-left");
        expectColor(r, 0.75f, 0.25f, {0, 1, 0}, 0.02f, "untransformed top-right");
        expectColor(r, 0.25f, 0.75f, {0, 0, 1}, 0.02f, "untransformed bottom-left");
    }
    // offset (0.5, 0): every texel moves one to the right (repeat wraps).
    s.materials[0].baseColorTexture.transform.offset = {0.5f, 0.0f};
    {
        const Render r = render(*ctx, s, VOLTEX_VIEW_ALBEDO);
        expectColor(r, 0.25f, 0.25f, {0, 1, 0}, 0.02f, "offset top-left");
        expectColor(r, 0.75f, 0.25f, {1, 0, 0}, 0.02f, "offset top-right");
    }
    // rotation 90 degrees (TextureTransform::matrix: uv' = (v, -u)): the top-left quarter
    // (u, v = 0.25) samples u' = 0.25 (left column), v' = -0.25 wrapped to 0.75 (bottom row):
    // blue; the bottom-left one (0.25, 0.75) samples (0.75, 0.75): white.
    s.materials[0].baseColorTexture.transform = {};
    s.materials[0].baseColorTexture.transform.rotation = glm::half_pi<float>();
    {
        const Render r = render(*ctx, s, VOLTEX_VIEW_ALBEDO);
        expectColor(r, 0.25f, 0.25f, {0, 0, 1}, 0.02f, "rotated top-left");
        expectColor(r, 0.25f, 0.75f, {1, 1, 1}, 0.02f, "rotated bottom-left");
    }
    // TEXCOORD_1: uv0 all zero (would be red everywhere), uv1 the real layout.
    s.materials[0].baseColorTexture.transform = {};
    s.materials[0].baseColorTexture.texCoord = 1;
    Mesh& q = s.meshes[0];
    q.attributes.resize(4);
    for (size_t i = 0; i < 4; ++i) {
        q.attributes[i].uv1 = q.vertices[i].uv;
        q.vertices[i].uv = {0, 0};
    }
    {
        const Render r = render(*ctx, s, VOLTEX_VIEW_ALBEDO);
        expectColor(r, 0.75f, 0.75f, {1, 1, 1}, 0.02f, "TEXCOORD_1 bottom-right");
        expectColor(r, 0.25f, 0.75f, {0, 0, 1}, 0.02f, "TEXCOORD_1 bottom-left");
    }
    EXPECT_VALIDATION_CLEAN(*ctx);
}

TEST(Materials, ClampAndMirrorWrapModes) {
    auto ctx = test::makeContext();
    Material m;
    m.baseColorTexture.texture = 0;
    m.baseColorTexture.sampler = nearest();
    m.baseColorTexture.transform.scale = {2.0f, 1.0f};  // u from 0 to 2 across the quad
    Scene s = quadScene(m);
    s.textures.push_back(texture(2, 1, {kRed, kGreen}));
    const Render repeat = render(*ctx, s, VOLTEX_VIEW_ALBEDO);
    expectColor(repeat, 0.6f, 0.5f, {1, 0, 0}, 0.02f, "repeat: u' = 1.2 wraps to red");
    s.materials[0].baseColorTexture.sampler.wrapS = TextureWrap::ClampToEdge;
    const Render clamp = render(*ctx, s, VOLTEX_VIEW_ALBEDO);
    expectColor(clamp, 0.6f, 0.5f, {0, 1, 0}, 0.02f, "clamp: u' = 1.2 is the edge texel, green");
    expectColor(clamp, 0.9f, 0.5f, {0, 1, 0}, 0.02f, "clamp: u' = 1.8, green");
    s.materials[0].baseColorTexture.sampler.wrapS = TextureWrap::MirroredRepeat;
    const Render mirror = render(*ctx, s, VOLTEX_VIEW_ALBEDO);
    expectColor(mirror, 0.6f, 0.5f, {0, 1, 0}, 0.02f, "mirror: u' = 1.2 reads u = 0.8, green");
    expectColor(mirror, 0.9f, 0.5f, {1, 0, 0}, 0.02f, "mirror: u' = 1.8 reads u = 0.2, red");
    EXPECT_VALIDATION_CLEAN(*ctx);
}

TEST(Materials, MipmapsAverageAMinifiedCheckerboard) {
    auto ctx = test::makeContext();
    // A 256x256 one-texel black/white checkerboard on a quad ~55 pixels wide: ~5 texels per
    // pixel. With the GPU-made mip chain every pixel reads the average, 0.5 in linear space
    // (the sRGB mips are filtered in linear); level 0 alone aliases to black or white.
    std::vector<glm::u8vec4> texels;
    for (uint32_t y = 0; y < 256; ++y)
        for (uint32_t x = 0; x < 256; ++x) texels.push_back((x + y) % 2 ? kWhite : glm::u8vec4{0, 0, 0, 255});
    Material m;
    m.baseColorTexture.texture = 0;
    Scene s = quadScene(m);
    s.textures.push_back(texture(256, 256, texels));
    const Render r = render(*ctx, s, VOLTEX_VIEW_ALBEDO);
    float lo = 1.0f, hi = 0.0f;
    for (float u = 0.2f; u <= 0.8f; u += 0.05f)
        for (float v = 0.2f; v <= 0.8f; v += 0.05f) {
            const glm::ivec2 p = pixelAt(u, v);
            lo = std::min(lo, r.at(p.x, p.y).g);
            hi = std::max(hi, r.at(p.x, p.y).g);
        }
    EXPECT_GT(lo, 0.40f) << "minified texels must be averaged by the mip chain";
    EXPECT_LT(hi, 0.60f);
    // Level 0 only (glTF minFilter LINEAR without mipmaps): the checkerboard aliases.
    s.materials[0].baseColorTexture.sampler.mipmaps = false;
    s.materials[0].baseColorTexture.sampler.minFilter = TextureFilter::Nearest;
    const Render aliased = render(*ctx, s, VOLTEX_VIEW_ALBEDO);
    float alo = 1.0f, ahi = 0.0f;
    for (float u = 0.2f; u <= 0.8f; u += 0.05f)
        for (float v = 0.2f; v <= 0.8f; v += 0.05f) {
            const glm::ivec2 p = pixelAt(u, v);
            alo = std::min(alo, aliased.at(p.x, p.y).g);
            ahi = std::max(ahi, aliased.at(p.x, p.y).g);
        }
    EXPECT_LT(alo, 0.05f);
    EXPECT_GT(ahi, 0.95f);
    EXPECT_VALIDATION_CLEAN(*ctx);
}

TEST(Materials, SingleSidedMaterialsCullTheirBackFaces) {
    auto ctx = test::makeContext();
    Material single;
    single.doubleSided = false;
    Scene s = quadScene(single);
    const glm::ivec2 c = pixelAt(0.5f, 0.5f);
    EXPECT_TRUE(render(*ctx, s).covered(c.x, c.y)) << "a single-sided front face is drawn";
    // Mirrored in x: still the front face (winding reverses with the determinant).
    s.instances[0].transform = glm::scale(glm::mat4(1.0f), glm::vec3(-1, 1, 1));
    EXPECT_TRUE(render(*ctx, s).covered(c.x, c.y)) << "a mirrored front face is drawn";
    // Turned away from the camera: culled unless double-sided.
    s.instances[0].transform = glm::rotate(glm::mat4(1.0f), glm::pi<float>(), glm::vec3(0, 1, 0));
    EXPECT_FALSE(render(*ctx, s).covered(c.x, c.y)) << "a single-sided back face is culled";
    s.materials[0].doubleSided = true;
    const Render both = render(*ctx, s, VOLTEX_VIEW_NORMAL);
    EXPECT_TRUE(both.covered(c.x, c.y)) << "a double-sided back face is drawn";
    // ... with its normal reversed, towards the camera: N * 0.5 + 0.5 = (0.5, 0.5, 1).
    expectColor(both, 0.5f, 0.5f, {0.5f, 0.5f, 1.0f}, 0.02f, "reversed back-face normal");
    EXPECT_VALIDATION_CLEAN(*ctx);
}

TEST(Materials, AlphaMaskCutsTheSurface) {
    auto ctx = test::makeContext();
    Material m;
    m.alphaMode = AlphaMode::Mask;
    m.alphaCutoff = 0.5f;
    m.baseColorTexture.texture = 0;
    m.baseColorTexture.sampler = nearest();
    Scene s = quadScene(m);
    s.textures.push_back(texture(2, 1, {{255, 255, 255, 40}, {255, 255, 255, 200}}));  // left 0.16, right 0.78
    const Render r = render(*ctx, s);
    const glm::ivec2 left = pixelAt(0.25f, 0.5f), right = pixelAt(0.75f, 0.5f);
    EXPECT_FALSE(r.covered(left.x, left.y)) << "alpha below the cutoff is not there";
    EXPECT_TRUE(r.covered(right.x, right.y));
    s.materials[0].alphaCutoff = 0.1f;
    const Render low = render(*ctx, s);
    EXPECT_TRUE(low.covered(left.x, left.y)) << "alpha above a lower cutoff is there";
    EXPECT_VALIDATION_CLEAN(*ctx);
}

TEST(Materials, NormalMapTiltsTheShadingNormalAlongTheTangent) {
    auto ctx = test::makeContext();
    // Tangent-space normal (sin 30, 0, cos 30) in a linear texture: tilted 30 degrees along +T.
    const glm::vec3 tn(0.5f, 0.0f, std::sqrt(0.75f));
    const glm::u8vec4 encoded(glm::round((tn * 0.5f + 0.5f) * 255.0f), 255);
    Material m;
    m.normalTexture.texture = 0;
    Scene s = quadScene(m);
    s.textures.push_back(texture(1, 1, {encoded}, ColorSpace::Linear));
    Mesh& q = s.meshes[0];
    q.attributes.resize(4);
    for (VertexAttributes& a : q.attributes) a.tangent = {0, 1, 0, 1};  // tangent +Y (up)
    q.hasTangents = true;
    const Render r = render(*ctx, s, VOLTEX_VIEW_NORMAL);
    expectColor(r, 0.5f, 0.5f, glm::vec3(0, 0.5f, std::sqrt(0.75f)) * 0.5f + 0.5f, 0.02f, "mapped normal");
    // normalTexture.scale 0: the interpolated normal.
    s.materials[0].normalScale = 0.0f;
    const Render flat = render(*ctx, s, VOLTEX_VIEW_NORMAL);
    expectColor(flat, 0.5f, 0.5f, {0.5f, 0.5f, 1.0f}, 0.02f, "scale 0");
    EXPECT_VALIDATION_CLEAN(*ctx);
}

// Deformed meshes' tangents deform with them (skinning.comp): the normal map's tilt follows the
// skinned tangent (a joint turning the quad 90 degrees about its normal, +X -> +Y) and the
// morphed one (a TANGENT delta (-1, 1, 0) at its default weight 1, +X -> +Y; no pose is
// given, as for a file with morph targets and no animation). With the load-time tangent the
// tilt would stay along +X.
TEST(Materials, SkinnedAndMorphedTangentsTurnTheNormalMap) {
    auto ctx = test::makeContext();
    const glm::vec3 tn(0.5f, 0.0f, std::sqrt(0.75f));  // tilted 30 degrees along +T
    const glm::u8vec4 encoded(glm::round((tn * 0.5f + 0.5f) * 255.0f), 255);
    Material m;
    m.normalTexture.texture = 0;
    auto base = [&] {
        Scene s = quadScene(m);
        s.textures.push_back(texture(1, 1, {encoded}, ColorSpace::Linear));
        Mesh& q = s.meshes[0];
        q.attributes.resize(4);  // tangent +X, w = +1
        q.hasTangents = true;
        return s;
    };
    auto renderPosed = [&](const Scene& s, std::optional<Pose> pose) {
        RenderSettings rs;
        rs.width = rs.height = kSize;
        rs.backend = ShadowBackend::Pcf;
        rs.viewMode = VOLTEX_VIEW_NORMAL;
        DeferredPipeline p(*ctx, s, rs);
        if (pose) p.update({.pose = pose});
        p.renderFrame();
        return Render{p.readHdr(), p.readPositions()};
    };
    const glm::vec3 alongY = glm::vec3(0, 0.5f, std::sqrt(0.75f)) * 0.5f + 0.5f;

    Scene skinned = base();
    skinned.skins.push_back(Skin{{0}, {glm::mat4(1.0f)}});
    skinned.instances[0].skin = 0;
    skinned.meshes[0].deformation.joints.assign(4, glm::u16vec4(0));
    skinned.meshes[0].deformation.weights.assign(4, glm::vec4(1, 0, 0, 0));
    Pose pose;
    pose.jointMatrices = {{glm::rotate(glm::mat4(1.0f), glm::half_pi<float>(), glm::vec3(0, 0, 1))}};
    expectColor(renderPosed(skinned, pose), 0.5f, 0.5f, alongY, 0.02f, "skinned");

    Scene morphed = base();
    MeshDeformation& d = morphed.meshes[0].deformation;
    d.targetPositions = {std::vector<glm::vec3>(4, glm::vec3(0.0f))};
    d.targetNormals = {{}};
    d.targetTangents = {std::vector<glm::vec3>(4, glm::vec3(-1, 1, 0))};
    d.defaultWeights = {1.0f};
    expectColor(renderPosed(morphed, std::nullopt), 0.5f, 0.5f, alongY, 0.02f, "morphed");
    EXPECT_VALIDATION_CLEAN(*ctx);
}

TEST(Materials, EmissionAddsAndOcclusionScalesOnlyIndirectLight) {
    auto ctx = test::makeContext();
    Material m;
    m.baseColorFactor = glm::vec4(0.5f);
    Scene s = quadScene(m);
    const glm::vec3 base(render(*ctx, s).at(kSize / 2, kSize / 2));
    s.materials[0].emissiveFactor = {1.0f, 0.5f, 0.25f};
    s.materials[0].emissiveStrength = 2.0f;
    const glm::vec3 lit(render(*ctx, s).at(kSize / 2, kSize / 2));
    EXPECT_NEAR(lit.r - base.r, 2.0f, 0.02f);
    EXPECT_NEAR(lit.g - base.g, 1.0f, 0.02f);
    EXPECT_NEAR(lit.b - base.b, 0.5f, 0.02f);

    // Occlusion: with the sun off only the ambient remains, and an occlusion of 0.25 at full
    // strength scales it by 0.25; strength 0.5 gives 1 + 0.5 * (0.25 - 1) = 0.625.
    s.materials[0] = m;
    s.light.intensity = 0.0f;
    const glm::vec3 ambient(render(*ctx, s).at(kSize / 2, kSize / 2));
    ASSERT_GT(ambient.g, 0.01f);
    s.textures.push_back(texture(1, 1, {{64, 64, 64, 255}}, ColorSpace::Linear));  // 64/255 = 0.251
    s.materials[0].occlusionTexture.texture = 0;
    const glm::vec3 occluded(render(*ctx, s).at(kSize / 2, kSize / 2));
    EXPECT_NEAR(occluded.g / ambient.g, 64.0f / 255.0f, 0.01f);
    s.materials[0].occlusionStrength = 0.5f;
    const glm::vec3 half(render(*ctx, s).at(kSize / 2, kSize / 2));
    EXPECT_NEAR(half.g / ambient.g, 1.0f + 0.5f * (64.0f / 255.0f - 1.0f), 0.01f);
    EXPECT_VALIDATION_CLEAN(*ctx);
}

TEST(Materials, MetallicRoughnessTextureScalesTheFactors) {
    auto ctx = test::makeContext();
    // A metal under the sun at normal incidence: its colour is the specular F0 = base colour,
    // so the texture's blue (metallic) channel switching metal off changes the image.
    Material m;
    m.baseColorFactor = {1.0f, 0.2f, 0.2f, 1.0f};
    m.metallic = 1.0f;
    m.roughness = 1.0f;
    Scene s = quadScene(m);
    const glm::vec3 metal(render(*ctx, s).at(kSize / 2, kSize / 2));
    s.textures.push_back(texture(1, 1, {{0, 255, 0, 255}}, ColorSpace::Linear));  // roughness x1, metallic x0
    s.materials[0].metallicRoughnessTexture.texture = 0;
    const glm::vec3 dielectric(render(*ctx, s).at(kSize / 2, kSize / 2));
    s.materials[0].metallicRoughnessTexture = {};
    s.materials[0].metallic = 0.0f;
    const glm::vec3 factorDielectric(render(*ctx, s).at(kSize / 2, kSize / 2));
    EXPECT_GT(glm::length(metal - dielectric), 0.05f);
    EXPECT_NEAR(dielectric.r, factorDielectric.r, 1e-3f);
    EXPECT_NEAR(dielectric.g, factorDielectric.g, 1e-3f);
    EXPECT_VALIDATION_CLEAN(*ctx);
}

}  // namespace
}  // namespace voltex
