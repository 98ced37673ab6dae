// ShadowDenoisePass (issue 10): turns the soft shadow pass's 1-ray-per-light visibility into
// a smooth one, per light (a layer each), in four compute dispatches after NVIDIA NRD's SIGMA:
//   temporal  reproject last frame's accumulation with the motion vectors, reject it where
//             the surface was not there (position/normal) or the light changed, blend; and
//             per 8x8 tile: is there a penumbra, how wide can it be (hit distance, light
//             size). One invocation per pixel for all lights: the G-buffer is read once.
//   along     orientation (structure tensor) and penumbra width (pre-blurred hit distance)
//             per pixel; filters along the shadow's edge, as wide as the noise needs
//   across    filters across the edge, a fraction of the penumbra's width; both spatial
//             stages stop at geometric edges, and tiles far from any penumbra pass through
//             (along writes them to the output, across skips them)
//   edge fit  (RenderSettings::edgeFit, off by default: its cost) where the history is short:
//             the straight edge this frame's and last frame's rays (their known directions)
//             bound, and the light's profile across it at the pixel's centre, in place of the
//             filtered value
// Every stage is one workgroup per 8x8 tile that loops over the lights, but the edge fit: one
// workgroup per tile and light of the work list the temporal stage appends (edge_fit.h),
// dispatched indirectly, since only tiles an edge crosses have anything to fit.
//
// Inputs : raw visibility (RtSoftShadowPass), the G-buffer (position, normal, motion), last
//          frame's position and normal (the pipeline's history), ShadowLightsUniform.
// Outputs: denoised visibility, RG16F array (x), a layer per light, written whole each frame.
// Persistent: the two accumulation arrays and the edge fit's two ray-label arrays (2 bits per
// light: blocked, lit, no ray; the temporal stage writes this frame's), each ping-pong: this
// frame's and the last one's; the edge fit's work list, rebuilt each frame.
#pragma once

#include <functional>

#include "gpu/pipelines.h"
#include "gpu/resources.h"
#include "renderer/gbuffer_pass.h"

namespace voltex {

class ShadowDenoisePass {
public:
    struct Inputs {
        bool edgeFit;  // run the edge-fit stage (RenderSettings::edgeFit)
        const GBuffer* gbuffer;
        const Image* previousSurface;  // History::surface: position, packed normal
        const Image* raw;  // RG16F array, `layers` layers
        const PerFrameUniform* lights;
        uint32_t layers;
        uint32_t edgeFitRowGroups = 0;  // RenderSettings::edgeFitRowGroups (0: edge_fit.h's)
        bool reachShortcut = true;      // RenderSettings::temporalReachShortcut
    };

    explicit ShadowDenoisePass(const GpuContext& ctx);
    // (Re)creates every image for this size and layer count (the old ones retired; the
    // history starts again) and writes fresh descriptor sets.
    void setInputs(const Inputs& inputs);
    // beginStage, if given, is called before each stage with its name ("denoise_temporal",
    // "denoise_along", "denoise_across", "denoise_edge_fit"): the pipeline times the stages
    // apart.
    void record(CommandRecorder& rec, const std::function<void(const char* stage)>& beginStage = {});
    const Image& output() const { return output_; }

private:
    struct Stage {
        VkDescriptorSet sets[2] = {};  // by accumulation parity
    };
    void writeSet(VkDescriptorSet set, const Image& input, const Image& aux, const Image& output,
                  const Image& sideOutput, const Image& labels, const Image& previousLabels) const;
    void bind(CommandRecorder& rec, VkPipeline pipeline, VkDescriptorSet set) const;
    void dispatch(CommandRecorder& rec, VkPipeline pipeline, VkDescriptorSet set) const;  // one workgroup per tile

    const GpuContext& ctx_;
    Inputs in_{};
    UniqueDescriptorSetLayout setLayout_;
    UniquePipelineLayout layout_;
    UniquePipeline temporal_, along_, across_, edgeFit_;
    UniquePipeline temporalFit_;  // temporal_ that also keeps the labels and lists the fit's tiles
    bool reachShortcut_ = true;   // what temporal_ and temporalFit_ were made with
    DescriptorPool pool_;
    Stage temporalSets_, alongSets_, acrossSets_, edgeFitSets_;
    Image accumulation_[2], tileInfo_, alongImage_, output_;
    Image labels_[2];  // the edge fit's ray labels per light: this frame's and last frame's
    Buffer fitList_;   // the edge fit's work list (edge_fit.h), rebuilt each frame
    bool labelsCleared_ = false;  // since setInputs() made them
    uint32_t parity_ = 0;  // accumulation_[parity_] is written this frame
};

}  // namespace voltex
