#include "reference/alpha_coverage.h"

#include <algorithm>
#include <cmath>

namespace voltex::reference {

namespace {

// Vulkan's wrap of an integer texel coordinate (spec: "Wrapping Operation").
int wrapTexel(int i, int size, voltex::TextureWrap wrap) {
    switch (wrap) {
    case voltex::TextureWrap::Repeat: {
        int m = i % size;
        return m < 0 ? m + size : m;
    }
    case voltex::TextureWrap::ClampToEdge:
        return std::clamp(i, 0, size - 1);
    case voltex::TextureWrap::MirroredRepeat: {
        int m = i % (2 * size);
        if (m < 0) m += 2 * size;
        return m < size ? m : 2 * size - 1 - m;
    }
    }
    return 0;
}

float texelAlpha(const voltex::Texture& t, int x, int y) {
    return float(t.rgba[(size_t(y) * t.width + size_t(x)) * 4 + 3]) / 255.0f;
}

}  // namespace

float sampleAlphaLevel0(const voltex::Texture& t, const voltex::SamplerDesc& s, glm::vec2 uv) {
    if (t.width == 0 || t.height == 0) return 1.0f;
    const int w = int(t.width), h = int(t.height);
    if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) return 0.0f;
    const float x = uv.x * float(w), y = uv.y * float(h);
    if (s.magFilter == voltex::TextureFilter::Nearest) {
        const int i = int(std::floor(x)), j = int(std::floor(y));
        return texelAlpha(t, wrapTexel(i, w, s.wrapS), wrapTexel(j, h, s.wrapT));
    }
    const float fx = x - 0.5f, fy = y - 0.5f;
    const float x0 = std::floor(fx), y0 = std::floor(fy);
    const float a = fx - x0, b = fy - y0;
    const int i0 = int(x0), j0 = int(y0);
    const int xa = wrapTexel(i0, w, s.wrapS), xb = wrapTexel(i0 + 1, w, s.wrapS);
    const int ya = wrapTexel(j0, h, s.wrapT), yb = wrapTexel(j0 + 1, h, s.wrapT);
    return (1.0f - a) * (1.0f - b) * texelAlpha(t, xa, ya) + a * (1.0f - b) * texelAlpha(t, xb, ya) +
           (1.0f - a) * b * texelAlpha(t, xa, yb) + a * b * texelAlpha(t, xb, yb);
}

float AlphaCoverage::alpha(uint32_t t, float u, float v) const {
    const AlphaTriangle& tri = triangles[t];
    const AlphaMaterial& m = materials[tri.material];
    const float w = 1.0f - u - v;
    float a = m.factorAlpha * (w * tri.colorAlpha[0] + u * tri.colorAlpha[1] + v * tri.colorAlpha[2]);
    if (m.texture >= 0) {
        const glm::vec2* c = m.texCoord == 1 ? tri.uv1 : tri.uv0;
        const glm::vec2 uv = w * c[0] + u * c[1] + v * c[2];
        const glm::vec3 st = m.transform * glm::vec3(uv, 1.0f);
        a *= sampleAlphaLevel0(textures[size_t(m.texture)], m.sampler, glm::vec2(st));
    }
    return a;
}

AlphaCoverage makeAlphaCoverage(const voltex::Scene& scene, std::vector<int32_t>& materialIndex) {
    AlphaCoverage c;
    materialIndex.assign(scene.materials.size(), -1);
    std::vector<int32_t> textureIndex(scene.textures.size(), -1);
    for (size_t i = 0; i < scene.materials.size(); ++i) {
        const voltex::Material& m = scene.materials[i];
        if (!m.alphaTested()) continue;
        AlphaMaterial a;
        a.factorAlpha = m.baseColorFactor.a;
        a.cutoff = m.shadowAlphaCutoff();
        const voltex::TextureRef& ref = m.baseColorTexture;
        if (ref.valid() && size_t(ref.texture) < scene.textures.size()) {
            int32_t& ti = textureIndex[size_t(ref.texture)];
            if (ti < 0) {
                ti = int32_t(c.textures.size());
                c.textures.push_back(scene.textures[size_t(ref.texture)]);
            }
            a.texture = ti;
            a.texCoord = ref.texCoord;
            a.transform = ref.transform.matrix();
            a.sampler = ref.sampler;
        }
        materialIndex[i] = int32_t(c.materials.size());
        c.materials.push_back(a);
    }
    return c;
}

void addAlphaTriangle(AlphaCoverage& c, uint32_t material, const voltex::Mesh& mesh, size_t firstIndex) {
    AlphaTriangle t;
    t.material = material;
    for (int k = 0; k < 3; ++k) {
        const uint32_t vi = mesh.indices[firstIndex + size_t(k)];
        t.uv0[k] = mesh.vertices[vi].uv;
        const bool attr = vi < mesh.attributes.size();
        t.uv1[k] = attr ? mesh.attributes[vi].uv1 : glm::vec2(0.0f);
        t.colorAlpha[k] = attr && mesh.hasColors ? float(mesh.attributes[vi].color.a) / 65535.0f : 1.0f;
    }
    c.triangles.push_back(t);
}

}  // namespace voltex::reference
