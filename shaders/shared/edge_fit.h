// The edge fit's work list (issue 10; docs/soft_shadows.md, "The edge fit"). The denoiser's
// temporal stage, which reads every light's rays at every pixel anyway, appends one item per
// 8x8 tile and light that the fit must look at -- some pixel of the tile within the fit's
// frames, and both ray labels within a pixel of the tile -- and the edge-fit stage runs one
// workgroup per item, dispatched indirectly from the header: a few percent of the tiles at
// most, where one workgroup per tile and light held most of the GPU for tiles with nothing to
// fit. Shared by C++ and GLSL.
#ifndef VOLTEX_EDGE_FIT_H
#define VOLTEX_EDGE_FIT_H
#include "interop.h"

// Workgroups per dispatch row: x stays below 65535, the least maxComputeWorkGroupCount[0]
// Vulkan allows; more items take more rows (y). Both shaders take it as specialization
// constant 1 (RenderSettings::edgeFitRowGroups: tests make rows short to reach later rows).
#define VOLTEX_EDGE_FIT_ROW_GROUPS 32768u
// An item: the tile's index (row-major over the viewport's tiles) | the light's layer << 26.
#define VOLTEX_EDGE_FIT_LAYER_SHIFT 26u
#define VOLTEX_EDGE_FIT_TILE_MASK 0x3FFFFFFu
// The fit replaces the filtered value on a history's first frame and fades out over this many.
#define VOLTEX_EDGE_FIT_FRAMES 16.0

VOLTEX_BEGIN_NAMESPACE

// The list's header; the items (one uint each) follow it. The pass resets it to
// (0, 0, 1, 0) before the temporal stage each frame; appending item i raises x to
// min(i + 1, ROW_GROUPS) and y to i / ROW_GROUPS + 1 (atomicMax), so xyz is always the
// VkDispatchIndirectCommand that covers every item.
struct EdgeFitListHeader {
    uvec4 dispatch;  // xyz: the indirect dispatch; w: the item count
};
VOLTEX_ASSERT_SIZE(EdgeFitListHeader, 16);

VOLTEX_END_NAMESPACE
#endif
