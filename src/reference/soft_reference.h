// The independent CPU reference for soft shadows (issue 10, docs/soft_shadows.md).
//
// For one light of the dump's "lights" array, each pixel's converged visibility is the
// fraction of the light's surface that its surface point sees: the sun's cone of directions,
// or the solid angle of a sphere light's visible cap. The renderer estimates it from one or a
// few rays per frame and a denoiser; this module integrates it with many stratified samples
// on the same parameterisation (uniform in solid angle) and the same rules (a sample below
// the geometric horizon is occluded; a local light outside its range or spot cone gives 0),
// but shares no code with the GPU: geometry, ray offsets and sampling are all its own.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "reference/embree_reference.h"

namespace voltex::reference {

// Converged visibility per pixel, top row first: in [0, 1], NaN for background (a pixel
// traceReference would call kRefBackground).
struct SoftReference {
    uint32_t width = 0, height = 0;
    std::vector<float> visibility;
    bool background(size_t i) const { return std::isnan(visibility[i]); }
};

// The stratification of `samples` (>= 1): rows x cols == samples with rows <= cols and rows
// the largest such divisor, so 512 -> 16 x 32, 4096 -> 64 x 64. A prime count degenerates to
// 1 x N, still stratified along one axis and unbiased.
glm::uvec2 stratifiedGrid(uint32_t samples);

// The direction for the unit square point (u, v) in a cone of directions around the unit
// `axis`, uniform in solid angle: cos(theta) = 1 - u * oneMinusCosMax, phi = 2 pi v. Taking
// 1 - cos(theta_max) (not the angle) keeps the sun's 0.0046 rad half-angle exact in double.
glm::dvec3 sampleCone(const glm::dvec3& axis, double oneMinusCosMax, double u, double v);

// Visibility of `light` from every pixel of the dump, `samples` stratified rays per pixel
// (one jittered sample in each cell of stratifiedGrid(samples); the jitter is a fixed hash of
// the pixel and the sample, so a result is reproducible whatever the thread count).
//
//  * Sun: the cone of half-angle angularDiameter / 2 around -direction; rays are unbounded.
//  * Point / spot: 0 where distance >= range (range > 0) or, for a spot, where the pixel is
//    not strictly inside the outer cone measured at the light's centre. Otherwise the cap of
//    the sphere seen from the point (sin theta_max = radius / distance); each ray ends where
//    it meets the sphere. A point inside the sphere keeps the hemisphere toward the centre
//    (the limit of the cap as the distance falls to the radius), its rays ending where they
//    leave the sphere.
//  * Every sample with dot(n, dir) <= 0 counts as occluded, without a ray.
//  * A light of size 0 takes one ray toward its centre whatever `samples` is: for the sun
//    that is exactly traceReference (0 or 1 per pixel).
// Ray origins are p + n * shadowRayOffset(p, scene.radius()). Runs on all hardware threads.
// Throws std::invalid_argument if the dump's arrays do not match its size, samples is 0,
// or the light is malformed (a zero direction, a negative size or range).
SoftReference traceSoftReference(const EmbreeScene& scene, const DumpData& dump,
                                 const DumpLight& light, uint32_t samples = 512);

}  // namespace voltex::reference
