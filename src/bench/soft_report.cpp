#include "bench/soft_report.h"

#include <algorithm>
#include <sstream>

#include "bench/format.h"

namespace voltex::bench {

const Stat* SoftRow::pass(const std::string& name) const {
    for (const PassStat& p : passes)
        if (p.name == name) return &p.ms;
    return nullptr;
}

std::string SoftRow::lightsLabel() const {
    if (!sun) return std::to_string(lights) + " local";
    return hard() ? "sun hard" : "sun " + fmt("%.2f", sunAngleDegrees) + " deg";
}

std::string SoftRow::label() const {
    return scene + " " + lightsLabel() + (hard() ? "" : ", " + std::to_string(rays) + (rays > 1 ? " rays" : " ray"));
}

double SoftRow::denoisePerLightMs() const {
    const Stat* d = pass("shadow_denoise");
    return d && lights ? d->median / double(lights) : 0.0;
}

namespace {

double median(const Stat* s) { return s ? s->median : 0.0; }

bool sameTarget(const SoftRow& a, const SoftRow& b) {
    return a.width == b.width && a.height == b.height && a.backend == b.backend;
}

}  // namespace

std::vector<SoftFigure> softFigures(const SoftReport& r) {
    std::vector<SoftFigure> out;
    auto figure = [&](const SoftRow& at, std::string name, std::string where, double value, const char* unit,
                      const char* target) {
        out.push_back({std::move(name), std::move(where), at.width, at.height, at.backend, value, unit, target});
    };
    for (const SoftRow& hard : r.rows) {
        if (!hard.hard()) continue;
        const double hardMs = median(hard.pass("rt_shadow"));
        for (const SoftRow& soft : r.rows) {
            if (!soft.sun || soft.hard() || soft.rays != 1 || soft.scene != hard.scene || !sameTarget(soft, hard) ||
                hardMs <= 0)
                continue;
            const std::string where = soft.label() + " / " + hard.label();
            figure(hard, "soft sun 1 ray / hard: rt_soft_shadow / rt_shadow", where,
                   median(soft.pass("rt_soft_shadow")) / hardMs, "x", "<= 1.3x");
            // Not a target, but what the soft sun costs in all against the mask it replaces.
            figure(hard, "soft sun 1 ray / hard: (rt_soft_shadow + shadow_denoise) / rt_shadow", where,
                   soft.shadows.median / hardMs, "x", "-");
        }
    }
    // The worst soft row per resolution x backend: the target holds for every light count.
    std::vector<const SoftRow*> worst;
    for (const SoftRow& row : r.rows) {
        if (row.hard()) continue;
        auto it = std::find_if(worst.begin(), worst.end(), [&](const SoftRow* w) { return sameTarget(*w, row); });
        if (it == worst.end()) worst.push_back(&row);
        else if (row.denoisePerLightMs() > (*it)->denoisePerLightMs()) *it = &row;
    }
    for (const SoftRow* w : worst)
        figure(*w, "shadow_denoise ms per light, worst row", w->label(), w->denoisePerLightMs(), "ms", "<= 0.3 ms");
    for (const SoftRow& row : r.rows)
        if (!row.sun && row.lights == 32)
            figure(row, "32 local lights, shadows in total: rt_soft_shadow + shadow_denoise", row.label(),
                   row.shadows.median, "ms", "<= 4 ms");
    return out;
}

void printSoftReport(const SoftReport& r, std::ostream& out) {
    printRunHeader(out, "voltex_bench --soft", r);
    out << (r.orbitDegrees != 0.0f ? "camera orbiting " + fmt("%g", r.orbitDegrees) + " degrees a frame, warm-up included"
                                   : std::string("still camera"))
        << "\n";
    out << "\nSoft shadows per pass, GPU ms (median/p95). per light = shadow_denoise / lights; history = the\n"
           "G-buffer copy the denoiser reprojects against; shadows = rays + denoise, per frame\n";
    Table t({"scene", "lights", "rays", "resolution", "backend", "rt_shadow", "rt_soft_shadow", "shadow_denoise",
             "per light", "history", "lighting", "shadows", "frame"},
            5);
    auto cell = [](const Stat* s) { return s ? ms(s->median) + "/" + ms(s->p95) : std::string("-"); };
    for (const SoftRow& row : r.rows)
        t.add({row.scene, row.lightsLabel(), std::to_string(row.rays), res(row.width, row.height), row.backend,
               cell(row.pass("rt_shadow")), cell(row.pass("rt_soft_shadow")), cell(row.pass("shadow_denoise")),
               row.pass("shadow_denoise") ? ms(row.denoisePerLightMs()) : "-", cell(row.pass("history")),
               cell(row.pass("lighting")), cell(&row.shadows), cell(&row.frame)});
    t.print(out);

    out << "\nThe denoiser's stages, GPU ms (median/p95): temporal (every light per invocation, and the\n"
           "tiles), along and across (a layer per light; tiles with no penumbra near them pass through),\n"
           "edge fit (tiles whose rays are all lit or all blocked pass through; none with --shadow-rays > 1)\n";
    Table stages({"scene", "lights", "rays", "resolution", "backend", "denoise_temporal", "denoise_along",
                  "denoise_across", "denoise_edge_fit"},
                 5);
    for (const SoftRow& row : r.rows)
        if (row.pass("shadow_denoise"))
            stages.add({row.scene, row.lightsLabel(), std::to_string(row.rays), res(row.width, row.height), row.backend,
                        cell(row.pass("denoise_temporal")), cell(row.pass("denoise_along")),
                        cell(row.pass("denoise_across")), cell(row.pass("denoise_edge_fit"))});
    stages.print(out);

    const std::vector<SoftFigure> figures = softFigures(r);
    if (figures.empty()) return;
    out << "\nIssue 10's figures (medians; the targets are an H100's at 1920x1080)\n";
    Table f({"figure", "resolution", "backend", "rows", "measured", "target"}, 4);
    for (const SoftFigure& g : figures)
        f.add({g.name, res(g.width, g.height), g.backend, g.where,
               g.unit == "x" ? fmt("%.2fx", g.value) : ms(g.value) + " ms", g.target});
    f.print(out);
}

void writeSoftJson(const SoftReport& r, const std::string& path) {
    std::ostringstream js;
    js << "{\n  \"schema\": \"voltex_bench_soft/1\",\n";
    js << "  \"device\": " << quoted(r.device) << ",\n  \"driver\": " << quoted(r.driver) << ",\n";
    js << "  \"date\": " << quoted(r.date) << ",\n  \"command\": " << quoted(r.command) << ",\n";
    js << "  \"warmup\": " << r.warmup << ",\n  \"frames\": " << r.frames << ",\n";
    js << "  \"orbit_degrees\": " << num(r.orbitDegrees) << ",\n";
    js << "  \"validation\": " << (r.validation ? "true" : "false") << ",\n";
    js << "  \"load_before\": " << num(r.loadBefore) << ",\n  \"load_after\": " << num(r.loadAfter) << ",\n";
    js << "  \"configs\": [";
    for (size_t i = 0; i < r.rows.size(); ++i) {
        const SoftRow& c = r.rows[i];
        js << (i ? "," : "") << "\n    {\"scene\": " << quoted(c.scene) << ", \"sun\": " << (c.sun ? "true" : "false")
           << ", \"sun_angle_degrees\": " << num(c.sunAngleDegrees) << ", \"lights\": " << c.lights
           << ", \"rays\": " << c.rays << ", \"width\": " << c.width << ", \"height\": " << c.height
           << ", \"backend\": " << quoted(c.backend) << ", \"setup_ms\": " << num(c.setupMs)
           << ",\n     \"denoise_per_light_ms\": " << num(c.denoisePerLightMs()) << ", \"passes\": {";
        for (size_t p = 0; p < c.passes.size(); ++p)
            js << (p ? "," : "") << "\n       " << quoted(c.passes[p].name) << ": " << stat(c.passes[p].ms);
        js << "},\n     \"shadows\": " << stat(c.shadows) << ",\n     \"frame\": " << stat(c.frame) << "}";
    }
    js << "\n  ],\n  \"figures\": [";
    const std::vector<SoftFigure> figures = softFigures(r);
    for (size_t i = 0; i < figures.size(); ++i) {
        const SoftFigure& g = figures[i];
        js << (i ? "," : "") << "\n    {\"figure\": " << quoted(g.name) << ", \"rows\": " << quoted(g.where)
           << ", \"width\": " << g.width << ", \"height\": " << g.height << ", \"backend\": " << quoted(g.backend)
           << ", \"value\": " << num(g.value) << ", \"unit\": " << quoted(g.unit) << ", \"target\": " << quoted(g.target)
           << "}";
    }
    js << "\n  ]\n}\n";
    writeTextFile(path, js.str());
}

}  // namespace voltex::bench
