// viewer_check: what the Xvfb viewer test asserts about the viewer's screenshots.
//   viewer_check visible PNG PANEL_RIGHT   the ImGui panel (opaque WindowBg pixels) is in
//                                          x < PANEL_RIGHT and the scene (many distinct,
//                                          non-uniform pixels) is right of it
//   viewer_check differ A.png B.png PANEL_RIGHT   the scene part of B differs from A's
//   viewer_check same A.png B.png PANEL_RIGHT     the scene part of A is B's (a headless render
//                                                 of the same view): what the panel's draws must
//                                                 not change
//   viewer_check darker PNG X0,Y0,X1,Y1 X0,Y0,X1,Y1   the first box's mean luminance is under
//                                                     half the second's (a shadow and lit floor)
// Exit 0 when it holds, 1 with a line saying why; 2 with one sentence on stderr for bad
// arguments or an image it cannot check (unreadable, fewer than 3 channels).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <stdexcept>
#include <string>

#include "common/cli_parse.h"
#include "common/errors.h"
#include "scene/image_io.h"

namespace {

// ImGui's dark style WindowBg (0.06, 0.06, 0.06), made opaque by the viewer: 15/255.
constexpr int kPanelBg = 15;

int visible(const voltex::Image8& img, uint32_t panelRight) {
    size_t bg = 0, panelPixels = 0;
    for (uint32_t y = 40; y + 40 < img.height; ++y)
        for (uint32_t x = 16; x + 8 < panelRight && x < img.width; ++x, ++panelPixels) {
            const uint8_t* p = &img.pixels[(size_t(y) * img.width + x) * img.channels];
            if (std::abs(p[0] - kPanelBg) <= 2 && std::abs(p[1] - kPanelBg) <= 2 && std::abs(p[2] - kPanelBg) <= 2) ++bg;
        }
    const double bgFraction = panelPixels ? double(bg) / double(panelPixels) : 0.0;
    std::set<uint32_t> colours;
    double sum = 0, sum2 = 0;
    size_t n = 0;
    for (uint32_t y = 0; y < img.height; ++y)
        for (uint32_t x = panelRight + 8; x < img.width; ++x, ++n) {
            const uint8_t* p = &img.pixels[(size_t(y) * img.width + x) * img.channels];
            colours.insert(p[0] << 16 | p[1] << 8 | p[2]);
            const double l = 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
            sum += l;
            sum2 += l * l;
        }
    const double mean = n ? sum / double(n) : 0, stddev = n ? std::sqrt(std::max(0.0, sum2 / double(n) - mean * mean)) : 0;
    printf("panel: %.1f%% of its region is WindowBg; scene: %zu colours, luminance mean %.1f stddev %.1f\n",
           100.0 * bgFraction, colours.size(), mean, stddev);
    if (bgFraction < 0.30) return printf("the panel is not visible\n"), 1;
    if (colours.size() < 64 || stddev < 4.0) return printf("the scene is not visible (uniform)\n"), 1;
    return 0;
}

// The fraction of the scene part's pixels (right of the panel) that differ by more than 8/255.
double changedFraction(const voltex::Image8& a, const voltex::Image8& b, uint32_t panelRight) {
    size_t changed = 0, n = 0;
    for (uint32_t y = 0; y < a.height; ++y)
        for (uint32_t x = panelRight + 8; x < a.width; ++x, ++n) {
            const uint8_t* pa = &a.pixels[(size_t(y) * a.width + x) * a.channels];
            const uint8_t* pb = &b.pixels[(size_t(y) * b.width + x) * b.channels];
            int d = 0;
            for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(pa[c] - pb[c]));
            if (d > 8) ++changed;
        }
    return n ? double(changed) / double(n) : 0.0;
}

int differ(const voltex::Image8& a, const voltex::Image8& b, uint32_t panelRight) {
    if (a.width != b.width || a.height != b.height) return printf("sizes differ\n"), 1;
    const double fraction = changedFraction(a, b, panelRight);
    printf("scene: %.1f%% of pixels changed by more than 8/255\n", 100.0 * fraction);
    if (fraction < 0.02) return printf("the image did not change\n"), 1;
    return 0;
}

// The same view renders the same pixels but at the few where the viewer's camera and sun
// (rebuilt from yaw/pitch and azimuth/elevation) round differently: 0.5% is far below the
// cast shadows right of the panel (a few percent of the region) that a broken pass would lose.
int same(const voltex::Image8& a, const voltex::Image8& b, uint32_t panelRight) {
    if (a.width != b.width || a.height != b.height) return printf("sizes differ\n"), 1;
    const double fraction = changedFraction(a, b, panelRight);
    printf("scene: %.2f%% of pixels differ from the reference by more than 8/255\n", 100.0 * fraction);
    if (fraction > 0.005) return printf("the scene is not the reference's\n"), 1;
    return 0;
}

struct Box {
    uint32_t x0, y0, x1, y1;
};

Box parseBox(const char* text) {
    const std::vector<std::string> v = voltex::cli::splitList("box", text);
    if (v.size() != 4) throw voltex::UserError(std::string("not a box X0,Y0,X1,Y1: ") + text, 2);
    uint32_t c[4];
    for (int i = 0; i < 4; ++i) c[i] = voltex::cli::parseUint("box", v[size_t(i)], 0, 1u << 16);
    const Box b{c[0], c[1], c[2], c[3]};
    if (b.x0 >= b.x1 || b.y0 >= b.y1) throw voltex::UserError(std::string("not a box X0,Y0,X1,Y1: ") + text, 2);
    return b;
}

uint32_t parsePanelRight(const char* text) { return voltex::cli::parseUint("PANEL_RIGHT", text, 0, 1u << 16); }

// The checks read 3 channels per pixel: a grey or grey-alpha PNG is refused, not over-read.
voltex::Image8 readRgb(const char* path) {
    voltex::Image8 img = voltex::readPng(path);
    if (img.channels < 3)
        throw voltex::UserError(std::string(path) + ": has " + std::to_string(img.channels) +
                                    " channels; a screenshot has 3 or 4", 2);
    return img;
}

double meanLuminance(const voltex::Image8& img, const Box& b) {
    if (b.x1 > img.width || b.y1 > img.height) throw std::runtime_error("the box is outside the image");
    double sum = 0;
    for (uint32_t y = b.y0; y < b.y1; ++y)
        for (uint32_t x = b.x0; x < b.x1; ++x) {
            const uint8_t* p = &img.pixels[(size_t(y) * img.width + x) * img.channels];
            sum += 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
        }
    return sum / double((b.x1 - b.x0) * (b.y1 - b.y0));
}

int darker(const voltex::Image8& img, const Box& shadow, const Box& lit) {
    const double s = meanLuminance(img, shadow), l = meanLuminance(img, lit);
    printf("shadowed box: luminance %.1f, lit box: %.1f\n", s, l);
    if (!(s < 0.5 * l)) return printf("the shadowed region is not darker than the lit one\n"), 1;
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        const std::string mode = argc > 1 ? argv[1] : "";
        if (mode == "visible" && argc == 4) return visible(readRgb(argv[2]), parsePanelRight(argv[3]));
        if (mode == "differ" && argc == 5) return differ(readRgb(argv[2]), readRgb(argv[3]), parsePanelRight(argv[4]));
        if (mode == "same" && argc == 5) return same(readRgb(argv[2]), readRgb(argv[3]), parsePanelRight(argv[4]));
        if (mode == "darker" && argc == 5) return darker(readRgb(argv[2]), parseBox(argv[3]), parseBox(argv[4]));
    } catch (const voltex::UserError& e) {
        fprintf(stderr, "viewer_check: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {  // an unreadable PNG, a box outside the image
        fprintf(stderr, "viewer_check: %s\n", e.what());
        return 2;
    }
    fprintf(stderr,
            "usage: viewer_check visible PNG PANEL_RIGHT | differ A B PANEL_RIGHT | same A B PANEL_RIGHT |"
            " darker PNG X0,Y0,X1,Y1 X0,Y0,X1,Y1\n");
    return 2;
}
