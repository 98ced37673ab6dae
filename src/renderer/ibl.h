// Ibl: image-based lighting resources for the lighting pass (set 2, bindings 3-5).
//
// Outputs: irradiance cubemap (diffuse), GGX-prefiltered radiance cubemap (one mip per
//          roughness step), split-sum BRDF LUT; all sampled with sampler().
// With IBL off, 1x1 placeholders are bound so the layout stays the same and the lighting
// pass takes its constant ambient instead.
#pragma once

#include <string>

#include "gpu/pipelines.h"
#include "gpu/resources.h"

namespace voltex {

struct IblOptions {
    bool enabled = false;
    std::string environment;  // EXR path, or empty / "sky" for the procedural sky
};

class Ibl {
public:
    Ibl(const GpuContext& ctx, const IblOptions& options);

    bool enabled() const { return enabled_; }
    VkImageView irradiance() const { return irradiance_.view(); }
    VkImageView prefiltered() const { return prefiltered_.view(); }
    VkImageView brdfLut() const { return brdfLut_.view(); }
    VkSampler sampler() const { return sampler_; }
    double precomputeMs() const { return precomputeMs_; }

private:
    bool enabled_ = false;
    Image irradiance_;
    Image prefiltered_;
    Image brdfLut_;
    UniqueSampler sampler_;
    double precomputeMs_ = 0.0;
};

}  // namespace voltex
