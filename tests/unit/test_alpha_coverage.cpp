// The Embree reference's alpha-tested shadows (issue 11): the CPU texture sampling that must
// match the GPU's level-0 lookups, and rays through and against the built-in fence scenes.
#include <gtest/gtest.h>

#include "reference/alpha_coverage.h"
#include "reference/embree_reference.h"
#include "scene/scene.h"

namespace voltex::reference {
namespace {

// A 4 x 2 texture whose alpha is 10 * (x + 4y) + 5.
Texture ramp() {
    Texture t;
    t.width = 4;
    t.height = 2;
    t.rgba.resize(4 * 2 * 4);
    for (uint32_t y = 0; y < 2; ++y)
        for (uint32_t x = 0; x < 4; ++x) t.rgba[(y * 4 + x) * 4 + 3] = uint8_t(10 * (x + 4 * y) + 5);
    return t;
}

float texel(uint32_t x, uint32_t y) { return float(10 * (x + 4 * y) + 5) / 255.0f; }

TEST(AlphaCoverage, NearestPicksTheTexelUnderTheCoordinate) {
    const Texture t = ramp();
    SamplerDesc s;
    s.magFilter = TextureFilter::Nearest;
    EXPECT_FLOAT_EQ(sampleAlphaLevel0(t, s, {0.01f, 0.01f}), texel(0, 0));
    EXPECT_FLOAT_EQ(sampleAlphaLevel0(t, s, {0.99f, 0.99f}), texel(3, 1));
    EXPECT_FLOAT_EQ(sampleAlphaLevel0(t, s, {0.30f, 0.70f}), texel(1, 1));
    // Repeat (default) wraps; clamp holds the edge; mirrored repeat reflects.
    EXPECT_FLOAT_EQ(sampleAlphaLevel0(t, s, {1.30f, 0.2f}), texel(1, 0));
    EXPECT_FLOAT_EQ(sampleAlphaLevel0(t, s, {-0.1f, 0.2f}), texel(3, 0));
    s.wrapS = TextureWrap::ClampToEdge;
    EXPECT_FLOAT_EQ(sampleAlphaLevel0(t, s, {1.30f, 0.2f}), texel(3, 0));
    EXPECT_FLOAT_EQ(sampleAlphaLevel0(t, s, {-0.1f, 0.2f}), texel(0, 0));
    s.wrapS = TextureWrap::MirroredRepeat;
    EXPECT_FLOAT_EQ(sampleAlphaLevel0(t, s, {1.30f, 0.2f}), texel(2, 0));  // texel 5 of 8 mirrors to 2
    EXPECT_FLOAT_EQ(sampleAlphaLevel0(t, s, {-0.1f, 0.2f}), texel(0, 0));
}

TEST(AlphaCoverage, BilinearWeightsTheFourNearestTexelCentres) {
    const Texture t = ramp();
    SamplerDesc s;  // linear, repeat
    s.wrapT = TextureWrap::ClampToEdge;
    // At a texel centre: that texel.
    EXPECT_NEAR(sampleAlphaLevel0(t, s, {1.5f / 4, 0.5f / 2}), texel(1, 0), 1e-6f);
    // Halfway between centres of (1,0) and (2,0).
    EXPECT_NEAR(sampleAlphaLevel0(t, s, {2.0f / 4, 0.5f / 2}), 0.5f * (texel(1, 0) + texel(2, 0)), 1e-6f);
    // A quarter of the way in both axes between (1,0), (2,0), (1,1), (2,1).
    const float expect = 0.75f * 0.75f * texel(1, 0) + 0.25f * 0.75f * texel(2, 0) + 0.75f * 0.25f * texel(1, 1) +
                         0.25f * 0.25f * texel(2, 1);
    EXPECT_NEAR(sampleAlphaLevel0(t, s, {1.75f / 4, 0.75f / 2}), expect, 1e-6f);
    // Repeat in u blends the last column with the first.
    EXPECT_NEAR(sampleAlphaLevel0(t, s, {0.0f, 0.5f / 2}), 0.5f * (texel(3, 0) + texel(0, 0)), 1e-6f);
    // The magnification filter decides at level 0, whatever the minification filter says.
    s.minFilter = TextureFilter::Nearest;
    EXPECT_NEAR(sampleAlphaLevel0(t, s, {2.0f / 4, 0.5f / 2}), 0.5f * (texel(1, 0) + texel(2, 0)), 1e-6f);
}

// Rays straight down the fence's normal (toward -z) from z = +1, at height y, across x.
bool blocked(const EmbreeScene& e, float x, float y) { return e.occluded({x, y, 1.0}, {0.0, 0.0, -1.0}, 2.0); }

TEST(AlphaCoverage, FenceSlatsBlockAndGapsAndHolesPass) {
    const Scene s = makeBuiltinScene("fence");
    const EmbreeScene e(s);
    EXPECT_EQ(e.alphaTestedTriangleCount(), 2u + 6u * 2u);  // the card and six leaves
    // The card spans x in [-2, 2], y in [0.1, 1.3]; one texture period is 1 m = 128 texels
    // (KHR_texture_transform scale 4), slats are texels 0-24 of each 43, rails v in
    // [18, 30) and [98, 110) texels. v = 0 is the card's bottom (uv (0,0) at its origin).
    const float texel = 1.0f / 128.0f;
    const float yMid = 0.1f + 1.2f * 64.0f / 128.0f;  // the knot holes' row, between the rails
    const float ySlat = 0.1f + 1.2f * 45.0f / 128.0f; // in a slat, clear of holes and rails
    const float yRail = 0.1f + 1.2f * 24.0f / 128.0f;
    for (int period = 0; period < 4; ++period) {
        const float x0 = -2.0f + float(period);
        EXPECT_TRUE(blocked(e, x0 + 5.0f * texel, ySlat)) << period;    // slat
        EXPECT_FALSE(blocked(e, x0 + 33.0f * texel, ySlat)) << period;  // gap
        EXPECT_FALSE(blocked(e, x0 + 12.5f * texel, yMid)) << period;   // knot hole
        EXPECT_TRUE(blocked(e, x0 + 33.0f * texel, yRail)) << period;   // rail across the gap
    }
    EXPECT_FALSE(blocked(e, 0.0f, 0.05f));  // under the card
    // The same geometry forced opaque blocks everywhere on the card.
    const EmbreeScene opaque(makeBuiltinScene("fence_opaque"));
    EXPECT_EQ(opaque.alphaTestedTriangleCount(), 0u);
    EXPECT_TRUE(blocked(opaque, -2.0f + 33.0f * texel, ySlat));
    EXPECT_TRUE(blocked(opaque, -2.0f + 12.5f * texel, yMid));
}

TEST(AlphaCoverage, BlendCastsThresholdedCoverage) {
    // Slats 0.7, gaps 0.3, holes 0.45: only alpha >= 0.5 stops a ray.
    const EmbreeScene e(makeBuiltinScene("fence_blend"));
    const float texel = 1.0f / 128.0f;
    const float ySlat = 0.1f + 1.2f * 45.0f / 128.0f, yMid = 0.1f + 1.2f * 64.0f / 128.0f;
    EXPECT_TRUE(blocked(e, -2.0f + 5.0f * texel, ySlat));
    EXPECT_FALSE(blocked(e, -2.0f + 33.0f * texel, ySlat));
    EXPECT_FALSE(blocked(e, -2.0f + 12.5f * texel, yMid));
}

TEST(AlphaCoverage, LeafUsesTexCoord1AndVertexAlpha) {
    Scene s = makeBuiltinScene("fence");
    const Mesh* leaf = nullptr;
    for (const Mesh& m : s.meshes)
        if (m.name == "leaf card") leaf = &m;
    ASSERT_NE(leaf, nullptr);
    std::vector<int32_t> index;
    AlphaCoverage c = makeAlphaCoverage(s, index);
    ASSERT_GE(index[leaf->material], 0);
    for (size_t t = 0; t < leaf->indices.size(); t += 3) addAlphaTriangle(c, uint32_t(index[leaf->material]), *leaf, t);
    ASSERT_EQ(c.triangles.size(), 2u);
    // quad(): triangle 0 has uv0 corners (0,0) (1,0) (1,1), triangle 1 (0,0) (1,1) (0,1);
    // uv1 = (1 - u, v); vertex alpha 1 - 0.9 * u (uv0's u), times the factor's 0.9; cutoff 0.4.
    // The blade at v: centre 0.5 + 0.1 v, half-width 0.42 sin(pi v) (0.6 + 0.4 v) in uv1.
    // Triangle 1 at (a, b) = (0.4, 0.1): uv0 = (0.4, 0.5), uv1 = (0.6, 0.5) in the blade;
    // alpha 0.9 * (1 - 0.36) = 0.576.
    EXPECT_NEAR(c.alpha(1, 0.4f, 0.1f), 0.9f * (1.0f - 0.9f * 0.4f), 1e-3f);
    EXPECT_TRUE(c.blocks(1, 0.4f, 0.1f));
    // Triangle 0 at (0.2, 0.5): uv0 = (0.7, 0.5), uv1 = (0.3, 0.5) in the blade, but the vertex
    // alpha cuts it: 0.9 * (1 - 0.63) = 0.333 < 0.4.
    EXPECT_FALSE(c.blocks(0, 0.2f, 0.5f));
    // The notch (v in (0.7, 0.8), uv1.x right of the centre): triangle 1 at (0.3, 0.45),
    // uv0 = (0.3, 0.75), uv1 = (0.7, 0.75); vertex alpha would block (0.657).
    EXPECT_FALSE(c.blocks(1, 0.3f, 0.45f));
    // Its mirror image left of the centre blocks: (0.55, 0.2), uv0 = (0.55, 0.75), uv1 =
    // (0.45, 0.75), alpha 0.9 * (1 - 0.495) = 0.4545. Read through TEXCOORD_0 instead, the
    // leaf would have its notch on the other side and these two would swap.
    EXPECT_TRUE(c.blocks(1, 0.55f, 0.2f));
}

}  // namespace
}  // namespace voltex::reference
