// Ibl: image-based lighting resources for the lighting pass (set 2, bindings 3-5), computed
// once at load by compute shaders (shaders/shared/ibl.h lists them and their sizes).
//
// Inputs : IblOptions::environment, one of
//            "" or "sky"        the procedural sky of shaders/sky.glsl
//            "constant:R,G,B"   uniform radiance (white-furnace tests)
//            PATH               an equirectangular OpenEXR map, top row = +Y,
//                               u = 0.5 + atan(d.z, d.x) / 2pi (e.g. Debian's blender-data
//                               /usr/share/blender/datafiles/studiolights/world/*.exr)
// Outputs: all RGBA16F cubes / RG16F 2D, sampled with sampler() (trilinear, clamp), left in
//          SHADER_READ_ONLY_OPTIMAL:
//   irradiance   32^2 cube, 1 mip: E(n) / pi, the cosine-weighted mean radiance
//   prefiltered  256^2 cube, 7 mips: GGX-prefiltered radiance, roughness = mip / 6; mip 0 is
//                the environment itself (the lighting pass's background)
//   brdfLut      128^2 RG16F: split-sum (A, B) at u = N.V, v = roughness, texel centres
// The 256^2 environment cube with its full mip chain (the prefilter's source) lives only
// during the precompute. With IBL off, 1x1 placeholders are bound so the layout stays the
// same and the lighting pass takes its constant ambient instead.
//
// A missing, non-EXR or corrupt environment file is a UserError (exit 1) naming the file.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "gpu/pipelines.h"
#include "gpu/resources.h"

namespace voltex {

struct IblOptions {
    bool enabled = false;
    std::string environment;  // see the header comment; empty = "sky"
};

class Ibl {
public:
    Ibl(const GpuContext& ctx, const IblOptions& options);

    bool enabled() const { return enabled_; }
    VkSampler sampler() const { return sampler_; }

    // The results: the lighting pass binds and declares them; tests read them back.
    const Image& irradianceImage() const { return irradiance_; }
    const Image& prefilteredImage() const { return prefiltered_; }
    const Image& brdfLutImage() const { return brdfLut_; }

    // GPU time of the whole precompute (0 when disabled), and per stage in recording order:
    // ibl_environment (incl. its mip chain), ibl_irradiance, ibl_prefilter, ibl_brdf_lut.
    double precomputeMs() const { return precomputeMs_; }
    const std::vector<std::pair<std::string, double>>& precomputeTimings() const { return timings_; }

private:
    void precompute(const GpuContext& ctx, const IblOptions& options);

    bool enabled_ = false;
    Image irradiance_;
    Image prefiltered_;
    Image brdfLut_;
    UniqueSampler sampler_;
    double precomputeMs_ = 0.0;
    std::vector<std::pair<std::string, double>> timings_;
};

}  // namespace voltex
