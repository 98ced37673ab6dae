// The independent CPU reference for the ray-traced shadow mask.
//
// The renderer casts one shadow ray per G-buffer pixel toward the directional light. This
// module recomputes that visibility on the CPU with Embree from the renderer's dump (world
// positions and normals per pixel) and compares it with the GPU's shadow.png. It shares no
// code with the GPU path on purpose: the geometry comes straight from the voltex::Scene, the
// ray offset is chosen here (see traceReference), and the comparison ignores pixels near
// shadow edges and silhouettes, where a one-pixel difference in rasterisation is not a bug.
// The soft-shadow reference (soft_reference.h, soft_compare.h) builds on the same scene and
// dump readers: the bounded and batched occlusion queries, the "lights" array of info.json
// and the per-light visibility_<i>.png are here for it.
//
// Embree and JSON stay out of this header: the RTC handles are forward-declared.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "scene/image_io.h"
#include "scene/ground.h"
#include "scene/scene.h"

struct RTCDeviceTy;
struct RTCSceneTy;

namespace voltex::reference {

struct AlphaCoverage;  // alpha_coverage.h

// Embree's view of a voltex::Scene: every instance flattened to world-space triangles.
//
// Vertices are transformed on the CPU in double precision and then stored as float offsets
// from a rebased origin (the centre of the world bounds, kept in double). A scene placed
// 20 km from the world origin therefore keeps the float resolution of a scene at the
// origin: the error of a stored vertex is about radius * 2^-24, not |position| * 2^-24.
class EmbreeScene {
public:
    // Throws std::runtime_error with one sentence if Embree fails or a mesh index is out of
    // range. Builds with RTC_SCENE_FLAG_ROBUST and RTC_BUILD_QUALITY_HIGH.
    //
    // Triangles of alpha-tested materials (Material::alphaTested(): MASK, and BLEND by
    // coverage thresholded at 0.5) go into a second geometry whose occlusion filter function
    // samples the material's base colour alpha at the hit (alpha_coverage.h) and rejects the
    // hit where it is below Material::shadowAlphaCutoff(): a ray passes through the holes of
    // a leaf card or fence. Everything else is one plain (filter-free) geometry.
    explicit EmbreeScene(const voltex::Scene& scene);
    ~EmbreeScene();
    EmbreeScene(EmbreeScene&& other) noexcept;
    EmbreeScene& operator=(EmbreeScene&& other) noexcept;
    EmbreeScene(const EmbreeScene&) = delete;
    EmbreeScene& operator=(const EmbreeScene&) = delete;

    // True if the ray origin + t * dir, 0 <= t <= tmax, hits any triangle; t counts in units
    // of |dir|. World space. Thread-safe (Embree queries on a committed scene are).
    bool occluded(const glm::dvec3& origin, const glm::dvec3& dir,
                  double tmax = std::numeric_limits<double>::infinity()) const;
    // How many of the rays origin + t * dirs[k], 0 <= t <= tmax[k], hit a triangle. One
    // pixel's samples toward an area light share an origin and nearly a direction, so they go
    // to Embree as one coherent stream, which it traces as packets (measured 1.5x faster than
    // ray by ray on a 180k-triangle scene). Throws std::invalid_argument if dirs and tmax
    // differ in length. Thread-safe.
    size_t countOccluded(const glm::dvec3& origin, std::span<const glm::dvec3> dirs,
                         std::span<const double> tmax) const;

    glm::dvec3 boundsMin() const { return boundsMin_; }
    glm::dvec3 boundsMax() const { return boundsMax_; }
    glm::dvec3 rebasedOrigin() const { return base_; }  // centre of the world bounds
    double radius() const;                              // half the bounds' diagonal, >= 0
    size_t triangleCount() const { return triangleCount_; }
    // Of which on alpha-tested materials (the filtered geometry).
    size_t alphaTestedTriangleCount() const;

private:
    RTCDeviceTy* device_ = nullptr;
    RTCSceneTy* scene_ = nullptr;
    std::unique_ptr<std::string> lastError_;  // written by Embree's error callback
    glm::dvec3 boundsMin_{0.0};
    glm::dvec3 boundsMax_{0.0};
    glm::dvec3 base_{0.0};
    size_t triangleCount_ = 0;
    std::unique_ptr<AlphaCoverage> alpha_;  // the filter's data (null: no alpha-tested triangles)

    void release() noexcept;
};

// One renderer dump (deferred_demo --dump-dir DIR). position and normal are top row first,
// width * height entries. A pixel is background when its position is NaN.
struct DumpData {
    uint32_t width = 0, height = 0;
    std::vector<glm::vec3> position;  // world space, NaN for background
    std::vector<glm::vec3> normal;    // world-space unit geometric normal
    voltex::Image8 shadow;            // 1 channel, 255 lit, 0 occluded
};

// Reads DIR/position.pfm, DIR/normal.pfm and DIR/shadow.png and checks that their sizes
// agree. A multi-channel shadow.png is reduced to its first channel. Throws
// std::runtime_error with one sentence naming the file and the reason.
DumpData readDump(const std::filesystem::path& dir);

// Reads DIR/visibility_<light>.png, the renderer's visibility of light `light` of the dump's
// "lights" array, and checks that it is width x height (the dump's size). A multi-channel PNG
// is reduced to its first channel. Throws std::runtime_error with one sentence naming the file.
voltex::Image8 readVisibility(const std::filesystem::path& dir, size_t light, uint32_t width,
                              uint32_t height);

// One entry of info.json's "lights" array (docs/soft_shadows.md), in the renderer's units.
// Fields a type does not use keep their defaults.
enum class DumpLightType { Directional, Point, Spot };
struct DumpLight {
    DumpLightType type = DumpLightType::Directional;
    glm::dvec3 position{0.0};                // point, spot: world space
    glm::dvec3 direction{0.0, -1.0, 0.0};    // directional, spot: the direction light TRAVELS
    glm::dvec3 color{1.0};
    double intensity = 1.0;
    double range = 0.0;                      // point, spot: 0 = infinite
    double radius = 0.0;                     // point, spot: sphere radius, 0 = hard
    // directional: the full apex angle of the cone, RADIANS (the file gives degrees; absent =
    // the real sun's 0.53 degrees, as the scene's default); 0 = hard.
    double angularDiameter = 0.53 * 3.14159265358979323846 / 180.0;
    double innerConeAngle = 0.0;             // spot, radians
    double outerConeAngle = 3.14159265358979323846 / 4.0;  // spot, radians (the glTF default)
    // "shadowed": false where the dump's backend lit the light unoccluded (PCF and point or
    // spot lights), or the light is dark (colour or intensity 0: no ray traced it): its
    // visibility_<i>.png is all 1 by design, nothing to compare.
    bool shadowed = true;
    // A light of size 0 casts hard shadows: one ray, as traceReference traces the sun.
    bool sized() const {
        return type == DumpLightType::Directional ? angularDiameter > 0.0 : radius > 0.0;
    }
};

// The fields of DIR/info.json that the reference needs; a field absent from the file stays
// empty so a caller can say which one is missing or take an override.
struct DumpInfo {
    std::optional<glm::vec3> lightDirection;  // "light_direction": the direction light TRAVELS
    std::optional<std::string> backend;       // "backend": "rayquery" | "pipeline" | "pcf"
    std::optional<std::string> scene;         // "scene": the scene spec string
    std::optional<double> scale;              // "scale"
    std::optional<glm::dvec3> translate;      // "translate": [x, y, z]
    std::optional<double> time;               // "time": seconds into the animation (animated scenes)
    // "animation": the index of the animation posed (a number; since 2026-12-22), or a name
    // or index as deferred_demo's --animation reads it (a string: older dumps).
    std::optional<std::string> animation;
    std::optional<uint32_t> animationIndex;
    // "lights": light i is the one visibility_<i>.png shows. Required per entry: "type"
    // ("directional" | "point" | "spot"), "direction" (directional, spot), "position" (point,
    // spot); the rest default as DumpLight does.
    std::optional<std::vector<DumpLight>> lights;
    std::optional<uint32_t> shadowRays;       // "shadow_rays": the renderer's rays per light per pixel per frame
    std::optional<std::string> up;            // "up": "y" | "z" (--up z: rotateZUpToYUp first)
    std::optional<bool> ignoreRequired;       // "ignore_required": loaded with --ignore-required
    // "ground": {"center": [x, y, z], "half_size": s}, the plane deferred_demo --ground auto
    // added (world space); absent or null = none. The reference adds it with addGroundPlane.
    std::optional<voltex::GroundPlane> ground;
};

// Parses a JSON text (the whole grammar; only the fields above are kept). Throws
// std::runtime_error("SOURCE: reason") for malformed JSON, a field of the wrong type, a
// missing required light field or a light value out of range (a negative size or range, an
// unknown type, a zero direction, cone angles not 0 <= inner <= outer <= 90 degrees).
DumpInfo parseDumpInfo(const std::string& jsonText, const std::string& source = "info.json");
// Reads DIR/info.json.
DumpInfo readDumpInfo(const std::filesystem::path& dir);
// `scene` posed as the dump's frame was: its animation (by index, else name) at its time; the
// rest pose where the dump names neither. Throws voltex::SceneError for an index or name the
// scene does not have.
voltex::Scene posedForDump(const voltex::Scene& scene, const DumpInfo& info);

// Per-pixel reference visibility, top row first.
inline constexpr uint8_t kRefOccluded = 0;
inline constexpr uint8_t kRefLit = 1;
inline constexpr uint8_t kRefBackground = 255;

struct ReferenceMask {
    uint32_t width = 0, height = 0;
    std::vector<uint8_t> values;  // kRefOccluded, kRefLit or kRefBackground
    uint8_t at(uint32_t x, uint32_t y) const { return values[size_t(y) * width + x]; }
};

// The offset of the shadow-ray origin along the normal for a surface point p, in world
// units (see the .cpp for the reasoning): 1e-4 * sceneRadius + 2e-6 * max(|p.x|,|p.y|,|p.z|).
double shadowRayOffset(const glm::dvec3& p, double sceneRadius);

// For each non-background pixel: occluded if dot(n, -L) <= 0 (a surface facing away from the
// sun is unlit, as in the renderer); otherwise a ray from p + n * shadowRayOffset(p) toward
// -L decides: hit -> kRefOccluded, miss -> kRefLit. A pixel whose position or normal is not
// finite, or whose normal is zero, is kRefBackground. lightDirection is the direction light
// travels; it need not be unit length. Runs on all hardware threads.
ReferenceMask traceReference(const EmbreeScene& scene, const DumpData& dump,
                             glm::vec3 lightDirection, double sceneRadius);

struct Agreement {
    size_t total = 0;         // width * height
    size_t background = 0;    // reference background pixels
    size_t edgeExcluded = 0;  // non-background but near a shadow edge or silhouette
    size_t compared = 0;
    size_t agreeing = 0;
    size_t refLit = 0;        // compared pixels the reference calls lit
    size_t refOccluded = 0;   // compared pixels the reference calls occluded
    size_t lightLeaks = 0;    // compared: GPU lit, reference occluded
    size_t acne = 0;          // compared: GPU occluded, reference lit
    // agreeing / compared; 0 when nothing was compared (a check must not pass vacuously).
    double fraction() const { return compared ? double(agreeing) / double(compared) : 0.0; }
};

// A pixel is compared only if it is not background and every pixel within edgeRadius
// (Chebyshev distance, clipped to the image) is non-background with the same reference
// value. A GPU value >= 128 counts as lit; a multi-channel image is read by its first
// channel. Throws std::invalid_argument if the sizes differ or edgeRadius < 0.
Agreement compareMasks(const voltex::Image8& gpuShadow, const ReferenceMask& ref,
                       int edgeRadius = 2);

// A debugging picture of compareMasks (RGB, same size): green = both lit, dark green = both
// occluded, red = GPU lit / reference occluded (light leak), blue = GPU occluded / reference
// lit (acne), grey = edge-excluded (tinted red or blue where they disagree), black =
// background.
voltex::Image8 makeDiffImage(const voltex::Image8& gpuShadow, const ReferenceMask& ref,
                             int edgeRadius = 2);
void writeDiffImage(const std::filesystem::path& path, const voltex::Image8& gpuShadow,
                    const ReferenceMask& ref, int edgeRadius = 2);

}  // namespace voltex::reference
