// Comparing the renderer's soft-shadow visibility (visibility_<i>.png) with the converged CPU
// reference (soft_reference.h): the issue-10 metrics, and the pictures the docs show.
//
// Unlike the hard mask's comparison, shadow edges are compared here (the penumbra is what is
// measured); only geometric edges are left out: silhouettes and depth or normal
// discontinuities, where the renderer's pixel and the reference's may see different surfaces
// through one-pixel differences in rasterisation, and where a denoiser is expected to stop.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "reference/embree_reference.h"
#include "reference/soft_reference.h"
#include "scene/image_io.h"

namespace voltex::reference {

// Reference classes (docs/soft_shadows.md): umbra below, lit above, penumbra in between
// (inclusive of the bounds, so every compared pixel is in exactly one class).
inline constexpr double kUmbraBelow = 0.02;
inline constexpr double kLitAbove = 0.98;
// A GPU value above this in the umbra is a leak; below kFalseShadowBelow where lit, a false
// shadow.
inline constexpr double kLeakAbove = 0.2;
inline constexpr double kFalseShadowBelow = 0.8;

// Two 4-neighbour pixels lie on different surfaces when their geometric normals differ by
// more than about 25 degrees, or when either one's tangent plane is more than one pixel
// footprint from the other's point. The footprint of a pixel is the distance to its nearest
// non-background 4-neighbour: it follows perspective and zoom without a camera in the dump,
// and a continuous surface, however grazing, stays within its own plane while a step of
// depth does not.
inline constexpr double kEdgeNormalDot = 0.9;
inline constexpr double kEdgePlaneFootprints = 1.0;

// Per pixel, top row first: 1 where the pixel is within edgeRadius (Chebyshev) of a
// background pixel or of either pixel of a discontinuous 4-neighbour pair (see above), else
// 0. Background pixels themselves are 1. Throws std::invalid_argument if the dump's arrays
// do not match its size or edgeRadius < 0.
std::vector<uint8_t> geometricEdges(const DumpData& dump, int edgeRadius = 2);

struct SoftMetrics {
    size_t total = 0;         // width * height
    size_t background = 0;    // reference background pixels
    size_t edgeExcluded = 0;  // non-background pixels on a geometric edge
    size_t compared = 0;
    size_t umbra = 0, penumbra = 0, lit = 0;  // compared pixels by reference class
    size_t leaks = 0;         // umbra pixels the GPU shows above kLeakAbove
    size_t falseShadow = 0;   // lit pixels the GPU shows below kFalseShadowBelow
    double rmse = 0.0;          // over compared pixels; 0 when none
    double penumbraRmse = 0.0;  // over penumbra pixels; 0 when none
    double leakShare() const { return umbra ? double(leaks) / double(umbra) : 0.0; }
    double falseShadowShare() const { return lit ? double(falseShadow) / double(lit) : 0.0; }
};

// The GPU value of a pixel is its first channel / 255. edges is geometricEdges() of the same
// dump. Throws std::invalid_argument if the sizes differ.
SoftMetrics compareSoft(const voltex::Image8& gpuVisibility, const SoftReference& ref,
                        std::span<const uint8_t> edges);

// The reference as an 8-bit grey image in visibility_<i>.png's encoding (255 = fully
// visible); background is 0.
voltex::Image8 makeReferenceImage(const SoftReference& ref);

// The signed error GPU - reference (RGB): red where the GPU is brighter, blue where darker,
// full at an error of 0.5 or more, black where they agree. Edge-excluded pixels show their
// error over dark grey (40), background is mid grey (128). Same size checks as compareSoft.
voltex::Image8 makeErrorImage(const voltex::Image8& gpuVisibility, const SoftReference& ref,
                              std::span<const uint8_t> edges);

// The images left to right, `gap` black pixels apart, top-aligned on a black canvas as tall
// as the tallest (RGB; a grey image is repeated into each channel, alpha is dropped). Throws
// std::invalid_argument if there is no image or one is malformed.
voltex::Image8 sideBySide(std::span<const voltex::Image8> images, uint32_t gap = 4);

}  // namespace voltex::reference
