#include "bench/report.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "bench/format.h"
#include "common/json_read.h"
#include "gpu/vk_check.h"

namespace voltex::bench {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------
// Statistics and derived numbers
// ---------------------------------------------------------------------------------------

Stat summarize(std::vector<double> v) {
    Stat s;
    if (v.empty()) return s;
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    s.samples = uint32_t(n);
    s.median = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    s.p95 = v[size_t(std::ceil(0.95 * double(n))) - 1];
    s.min = v.front();
    s.max = v.back();
    return s;
}

const Stat* ConfigResult::pass(const std::string& name) const {
    for (const PassStat& p : passes)
        if (p.name == name) return &p.ms;
    return nullptr;
}

namespace {
double perSecond(uint64_t count, double ms) { return ms > 0 ? double(count) / (ms * 1e-3) : 0.0; }
}  // namespace

double ConfigResult::rtRaysPerSecond() const {
    const Stat* s = pass("rt_shadow");
    return s ? perSecond(rays, s->median) : 0.0;
}
double ConfigResult::bareRaysPerSecond() const { return perSecond(rays, bareMs.median); }
double EmbreeResult::raysPerSecond() const { return perSecond(rays, traceMs.median); }

std::vector<ShadowComparison> compareShadowPaths(const BenchReport& r) {
    std::vector<ShadowComparison> out;
    for (const ConfigResult& pcf : r.configs) {
        if (pcf.backend != "pcf") continue;
        for (const ConfigResult& rt : r.configs) {
            if (!rt.rt || rt.scene != pcf.scene || rt.width != pcf.width || rt.height != pcf.height) continue;
            const Stat *rts = rt.pass("rt_shadow"), *sm = pcf.pass("shadow_map");
            const Stat *lp = pcf.pass("lighting"), *lr = rt.pass("lighting");
            if (!rts || !sm || !lp || !lr) continue;
            ShadowComparison c;
            c.scene = rt.scene;
            c.rtBackend = rt.backend;
            c.width = rt.width;
            c.height = rt.height;
            c.rtShadowMs = rts->median;
            c.shadowMapMs = sm->median;
            c.filterMs = lp->median - lr->median;
            c.rtFrameMs = rt.frame.median;
            c.pcfFrameMs = pcf.frame.median;
            out.push_back(c);
        }
    }
    return out;
}

// ---------------------------------------------------------------------------------------
// Human table
// ---------------------------------------------------------------------------------------

namespace {

// The frame's passes in the order they run; any other a report holds follows them, so that
// the columns add up to the frame (exposure and fxaa were left out until 2026-12-22).
const char* kPassOrder[] = {"history",  "gbuffer",     "shadow_map", "ssgi",    "rt_shadow",
                            "lighting", "transparent", "exposure",   "tonemap", "fxaa"};

}  // namespace

void printReport(const BenchReport& r, std::ostream& out) {
    printRunHeader(out, "voltex_bench", r);
    out << "\n";

    // Which passes ran anywhere: SSGI only appears when it was on.
    std::vector<std::string> passes;
    for (const char* name : kPassOrder)
        for (const ConfigResult& c : r.configs)
            if (c.pass(name)) {
                passes.push_back(name);
                break;
            }
    for (const ConfigResult& c : r.configs)
        for (const PassStat& p : c.passes)
            if (std::find(passes.begin(), passes.end(), p.name) == passes.end()) passes.push_back(p.name);
    std::vector<std::string> header{"scene", "triangles", "resolution", "backend"};
    for (const std::string& p : passes) header.push_back(p);
    header.push_back("frame");
    Table perPass(header, 4);
    for (const ConfigResult& c : r.configs) {
        std::vector<std::string> row{c.scene, count(double(c.triangles)), res(c.width, c.height), c.backend};
        for (const std::string& p : passes) {
            const Stat* s = c.pass(p);
            row.push_back(s ? ms(s->median) + "/" + ms(s->p95) : "-");
        }
        row.push_back(ms(c.frame.median) + "/" + ms(c.frame.p95));
        perPass.add(row);
    }
    out << "Per pass, GPU ms (median/p95)\n";
    perPass.print(out);

    Table rays({"scene", "resolution", "backend", "covered px", "rays", "occluded", "RT pass", "bare dense",
                "bare", "RT rays/s", "bare rays/s", "RT/bare", "mismatch"},
               3);
    for (const ConfigResult& c : r.configs) {
        if (!c.rt) continue;
        const double rt = c.rtRaysPerSecond(), bare = c.bareRaysPerSecond();
        rays.add({c.scene, res(c.width, c.height), c.backend, count(double(c.coveredPixels)), count(double(c.rays)),
                  c.rays ? fmt("%.1f%%", 100.0 * double(c.occluded) / double(c.rays)) : "-",
                  ms(c.pass("rt_shadow") ? c.pass("rt_shadow")->median : 0), ms(c.bareDenseMs.median),
                  ms(c.bareMs.median), count(rt), count(bare), bare > 0 ? fmt("%.2f", rt / bare) : "-",
                  std::to_string(c.bareMismatches)});
    }
    if (!rays.empty()) {
        out << "\nRT shadow rays, GPU ms (medians). Traced rays = covered pixels facing the sun, counted on\n"
               "the CPU from a readback of the pass's own ray setup. bare = the same rays, same TLAS, compacted,\n"
               "nothing else; bare dense = that kernel over every pixel in the pass's order (the pass's lane\n"
               "occupancy); RT/bare = RT rays/s over bare rays/s; mismatch = rays where bare and the pass's mask differ\n";
        rays.print(out);
    }

    Table shadow({"scene", "resolution", "RT backend", "rt_shadow", "shadow_map", "PCF filter", "PCF path",
                  "RT/PCF", "frame RT", "frame PCF"},
                 3);
    for (const ShadowComparison& c : compareShadowPaths(r))
        shadow.add({c.scene, res(c.width, c.height), c.rtBackend, ms(c.rtShadowMs), ms(c.shadowMapMs), ms(c.filterMs),
                    ms(c.pcfPathMs()), c.pcfPathMs() > 0 ? fmt("%.2f", c.rtShadowMs / c.pcfPathMs()) : "-",
                    ms(c.rtFrameMs), ms(c.pcfFrameMs)});
    if (!shadow.empty()) {
        out << "\nRT shadow pass vs the PCF shadow path, GPU ms (medians). PCF path = shadow_map +\n"
               "PCF filter, the filter being lighting(pcf) - lighting(rt): the rest of both frames is equal\n";
        shadow.print(out);
    }

    // Acceleration structures: once per scene (every RT configuration builds the same ones).
    Table accel({"scene", "triangles", "BLASes", "instances", "BLAS build ms", "compact ms", "TLAS build ms",
                 "BLAS", "compacted", "TLAS", "total before -> after"},
                2);
    std::set<std::string> seen;
    for (const ConfigResult& c : r.configs) {
        if (!c.rt || !seen.insert(c.scene).second) continue;
        const AccelResult& a = c.accel;
        accel.add({c.scene, count(double(c.triangles)), std::to_string(a.blasCount), std::to_string(a.instanceCount),
                   ms(a.blasBuildMs), ms(a.blasCompactMs), ms(a.tlasBuildMs), bytes(a.blasBytes),
                   bytes(a.blasCompactedBytes), bytes(a.tlasBytes),
                   bytes(a.blasBytes + a.tlasBytes) + " -> " + bytes(a.blasCompactedBytes + a.tlasBytes)});
    }
    if (!accel.empty()) {
        out << "\nAcceleration structures (GPU timestamps; first RT configuration of each scene)\n";
        accel.print(out);
    }

    Table embree({"scene", "resolution", "rays", "threads", "build ms", "trace ms", "rays/s", "agree w/ GPU"}, 2);
    for (const EmbreeResult& e : r.embree)
        embree.add({e.scene, res(e.width, e.height), count(double(e.rays)), std::to_string(e.threads), ms(e.buildMs),
                    ms(e.traceMs.median), count(e.raysPerSecond()), fmt("%.4f%%", 100.0 * e.agreement)});
    if (!embree.empty()) {
        out << "\nEmbree CPU reference on the same rays (rtcOccluded1 per ray, all hardware threads;\n"
               "wall-clock ms, median)\n";
        embree.print(out);
    }
    if (!r.embreeNote.empty()) out << "\nEmbree comparison skipped: " << r.embreeNote << "\n";
}

// ---------------------------------------------------------------------------------------
// JSON out
// ---------------------------------------------------------------------------------------

void writeJson(const BenchReport& r, const std::string& path) {
    std::ostringstream js;
    js << "{\n  \"schema\": \"voltex_bench/1\",\n";
    js << "  \"device\": " << quoted(r.device) << ",\n  \"driver\": " << quoted(r.driver) << ",\n";
    js << "  \"date\": " << quoted(r.date) << ",\n  \"command\": " << quoted(r.command) << ",\n";
    js << "  \"warmup\": " << r.warmup << ",\n  \"frames\": " << r.frames << ",\n";
    js << "  \"validation\": " << (r.validation ? "true" : "false") << ",\n";
    js << "  \"load_before\": " << num(r.loadBefore) << ",\n  \"load_after\": " << num(r.loadAfter) << ",\n";
    js << "  \"embree_note\": " << quoted(r.embreeNote) << ",\n";
    js << "  \"configs\": [";
    for (size_t i = 0; i < r.configs.size(); ++i) {
        const ConfigResult& c = r.configs[i];
        js << (i ? "," : "") << "\n    {\"scene\": " << quoted(c.scene) << ", \"triangles\": " << c.triangles
           << ", \"instances\": " << c.instances << ", \"width\": " << c.width << ", \"height\": " << c.height
           << ", \"backend\": " << quoted(c.backend) << ", \"setup_ms\": " << num(c.setupMs) << ",\n     \"passes\": {";
        for (size_t p = 0; p < c.passes.size(); ++p)
            js << (p ? "," : "") << "\n       " << quoted(c.passes[p].name) << ": " << stat(c.passes[p].ms);
        js << "},\n     \"frame\": " << stat(c.frame);
        if (c.rt) {
            const AccelResult& a = c.accel;
            js << ",\n     \"rt\": {\"covered_pixels\": " << c.coveredPixels << ", \"rays\": " << c.rays
               << ", \"occluded\": " << c.occluded << ", \"rays_per_s\": " << num(c.rtRaysPerSecond())
               << ",\n       \"bare\": " << stat(c.bareMs) << ", \"bare_rays_per_s\": " << num(c.bareRaysPerSecond())
               << ",\n       \"bare_dense\": " << stat(c.bareDenseMs)
               << ", \"bare_mismatches\": " << c.bareMismatches << ",\n       \"accel\": {\"blas_count\": "
               << a.blasCount << ", \"instances\": " << a.instanceCount << ", \"blas_bytes\": " << a.blasBytes
               << ", \"blas_compacted_bytes\": " << a.blasCompactedBytes << ", \"tlas_bytes\": " << a.tlasBytes
               << ", \"scratch_bytes\": " << a.scratchBytes << ", \"blas_build_ms\": " << num(a.blasBuildMs)
               << ", \"blas_compact_ms\": " << num(a.blasCompactMs) << ", \"tlas_build_ms\": " << num(a.tlasBuildMs)
               << "}}";
        }
        js << "}";
    }
    js << "\n  ],\n  \"embree\": [";
    for (size_t i = 0; i < r.embree.size(); ++i) {
        const EmbreeResult& e = r.embree[i];
        js << (i ? "," : "") << "\n    {\"scene\": " << quoted(e.scene) << ", \"width\": " << e.width
           << ", \"height\": " << e.height << ", \"rays\": " << e.rays << ", \"threads\": " << e.threads
           << ", \"build_ms\": " << num(e.buildMs) << ", \"trace\": " << stat(e.traceMs)
           << ", \"rays_per_s\": " << num(e.raysPerSecond()) << ", \"agreement\": " << num(e.agreement) << "}";
    }
    // Derived, for machines that want the comparison without redoing it; ignored on reading.
    js << "\n  ],\n  \"shadow_comparisons\": [";
    const std::vector<ShadowComparison> cmp = compareShadowPaths(r);
    for (size_t i = 0; i < cmp.size(); ++i) {
        const ShadowComparison& c = cmp[i];
        js << (i ? "," : "") << "\n    {\"scene\": " << quoted(c.scene) << ", \"width\": " << c.width
           << ", \"height\": " << c.height << ", \"rt_backend\": " << quoted(c.rtBackend)
           << ", \"rt_shadow_ms\": " << num(c.rtShadowMs) << ", \"shadow_map_ms\": " << num(c.shadowMapMs)
           << ", \"pcf_filter_ms\": " << num(c.filterMs) << ", \"pcf_path_ms\": " << num(c.pcfPathMs())
           << ", \"rt_frame_ms\": " << num(c.rtFrameMs) << ", \"pcf_frame_ms\": " << num(c.pcfFrameMs) << "}";
    }
    js << "\n  ]\n}\n";

    writeTextFile(path, js.str());
}

// ---------------------------------------------------------------------------------------
// JSON in. Lenient about content (a missing or mistyped field reads as its default, as "null"
// does for the non-finite numbers the writer emits), strict about syntax (common/json_read.h).
// ---------------------------------------------------------------------------------------

namespace {

using Json = nlohmann::ordered_json;

const Json* member(const Json& o, const char* key) {
    if (!o.is_object()) return nullptr;
    const auto it = o.find(key);
    return it == o.end() ? nullptr : &*it;
}
double getNum(const Json& o, const char* key, double fallback = 0.0) {
    const Json* v = member(o, key);
    return v && v->is_number() ? v->get<double>() : fallback;
}
std::string getStr(const Json& o, const char* key) {
    const Json* v = member(o, key);
    return v && v->is_string() ? v->get<std::string>() : std::string();
}
Stat getStat(const Json* o) {
    Stat s;
    if (!o) return s;
    s.median = getNum(*o, "median_ms");
    s.p95 = getNum(*o, "p95_ms");
    s.min = getNum(*o, "min_ms");
    s.max = getNum(*o, "max_ms");
    s.samples = uint32_t(getNum(*o, "samples"));
    return s;
}
// The elements of an array member; none where it is absent or not an array.
const Json& elements(const Json& o, const char* key) {
    static const Json kNone = Json::array();
    const Json* v = member(o, key);
    return v && v->is_array() ? *v : kNone;
}

}  // namespace

BenchReport readJson(const std::string& path) {
    std::ifstream f(path);
    if (!f) throw UserError(path + ": cannot read the JSON report", 2);
    std::stringstream ss;
    ss << f.rdbuf();
    const std::string text = ss.str();
    Json doc;
    try {
        doc = parseJsonDocument(text, path);
    } catch (const std::runtime_error& e) {
        throw UserError(e.what(), 2);  // a bad file, as every other --from-json refusal
    }
    if (getStr(doc, "schema") == "voltex_bench_soft/1")
        throw UserError(path + ": a voltex_bench --soft report, which --from-json does not read (it reads the "
                               "hard-shadow report, schema voltex_bench/1)", 2);
    if (getStr(doc, "schema") != "voltex_bench/1")
        throw UserError(path + ": not a voltex_bench JSON file (schema voltex_bench/1 expected)", 2);
    BenchReport r;
    r.device = getStr(doc, "device");
    r.driver = getStr(doc, "driver");
    r.date = getStr(doc, "date");
    r.command = getStr(doc, "command");
    r.warmup = uint32_t(getNum(doc, "warmup"));
    r.frames = uint32_t(getNum(doc, "frames"));
    const Json* validation = member(doc, "validation");
    r.validation = validation && validation->is_boolean() && validation->get<bool>();
    r.embreeNote = getStr(doc, "embree_note");
    r.loadBefore = getNum(doc, "load_before", -1);
    r.loadAfter = getNum(doc, "load_after", -1);
    for (const Json& j : elements(doc, "configs")) {
        ConfigResult c;
        c.scene = getStr(j, "scene");
        c.triangles = uint64_t(getNum(j, "triangles"));
        c.instances = uint32_t(getNum(j, "instances"));
        c.width = uint32_t(getNum(j, "width"));
        c.height = uint32_t(getNum(j, "height"));
        c.backend = getStr(j, "backend");
        c.setupMs = getNum(j, "setup_ms");
        if (const Json* passes = member(j, "passes"); passes && passes->is_object())
            for (const auto& [name, s] : passes->items()) c.passes.push_back({name, getStat(&s)});
        c.frame = getStat(member(j, "frame"));
        if (const Json* rt = member(j, "rt")) {
            c.rt = true;
            c.coveredPixels = uint64_t(getNum(*rt, "covered_pixels"));
            c.rays = uint64_t(getNum(*rt, "rays"));
            c.occluded = uint64_t(getNum(*rt, "occluded"));
            c.bareMs = getStat(member(*rt, "bare"));
            c.bareDenseMs = getStat(member(*rt, "bare_dense"));
            c.bareMismatches = uint64_t(getNum(*rt, "bare_mismatches"));
            if (const Json* a = member(*rt, "accel")) {
                c.accel.blasCount = uint32_t(getNum(*a, "blas_count"));
                c.accel.instanceCount = uint32_t(getNum(*a, "instances"));
                c.accel.blasBytes = uint64_t(getNum(*a, "blas_bytes"));
                c.accel.blasCompactedBytes = uint64_t(getNum(*a, "blas_compacted_bytes"));
                c.accel.tlasBytes = uint64_t(getNum(*a, "tlas_bytes"));
                c.accel.scratchBytes = uint64_t(getNum(*a, "scratch_bytes"));
                c.accel.blasBuildMs = getNum(*a, "blas_build_ms");
                c.accel.blasCompactMs = getNum(*a, "blas_compact_ms");
                c.accel.tlasBuildMs = getNum(*a, "tlas_build_ms");
            }
        }
        r.configs.push_back(std::move(c));
    }
    for (const Json& j : elements(doc, "embree")) {
        EmbreeResult e;
        e.scene = getStr(j, "scene");
        e.width = uint32_t(getNum(j, "width"));
        e.height = uint32_t(getNum(j, "height"));
        e.rays = uint64_t(getNum(j, "rays"));
        e.threads = uint32_t(getNum(j, "threads"));
        e.buildMs = getNum(j, "build_ms");
        e.traceMs = getStat(member(j, "trace"));
        e.agreement = getNum(j, "agreement");
        r.embree.push_back(std::move(e));
    }
    // Every run measures at least one configuration: a report without one is not a run's.
    if (r.configs.empty()) throw UserError(path + ": the report has no \"configs\" to print", 2);
    return r;
}

// ---------------------------------------------------------------------------------------
// gnuplot
// ---------------------------------------------------------------------------------------

bool gnuplotAvailable() {
    const char* path = std::getenv("PATH");
    std::stringstream ss(path ? path : "");
    for (std::string dir; std::getline(ss, dir, ':');) {
        if (dir.empty()) continue;
        if (access((fs::path(dir) / "gnuplot").c_str(), X_OK) == 0) return true;
    }
    return false;
}

namespace {

// gnuplot strings are single-quoted: double any single quote.
std::string gpString(const std::string& s) {
    std::string out = "'";
    for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
    return out + "'";
}

}  // namespace

void writePlot(const BenchReport& r, const std::string& pngPath) {
    if (!gnuplotAvailable())
        throw UserError("--plot needs gnuplot, which is not on PATH (install gnuplot-nox; scripts/setup does)");
    // The series when the run has it (one geometry, only the triangle count changes); any
    // scene otherwise, so a --scenes default run still draws its points.
    bool haveSeries = false;
    for (const ConfigResult& c : r.configs) haveSeries |= c.scene.rfind("tri", 0) == 0;
    auto include = [&](const ConfigResult& c) { return !haveSeries || c.scene.rfind("tri", 0) == 0; };

    // resolution -> line name -> (triangles -> ms)
    std::map<std::pair<uint32_t, uint32_t>, std::map<std::string, std::map<uint64_t, double>>> panels;
    for (const ConfigResult& c : r.configs) {
        if (!include(c)) continue;
        auto& lines = panels[{c.width, c.height}];
        if (c.rt) {
            if (const Stat* s = c.pass("rt_shadow")) lines[c.backend + " RT pass"][c.triangles] = s->median;
            if (c.bareMs.samples) lines[c.backend + " bare kernel"][c.triangles] = c.bareMs.median;
        }
    }
    for (const ShadowComparison& s : compareShadowPaths(r)) {
        // Both RT backends give a PCF path; the shadow map is the same, so keep the first.
        for (const ConfigResult& c : r.configs)
            if (include(c) && c.backend == "pcf" && c.scene == s.scene && c.width == s.width && c.height == s.height)
                panels[{s.width, s.height}]["pcf path (shadow map + filter)"].emplace(c.triangles, s.pcfPathMs());
    }
    size_t points = 0;
    for (const auto& [resolution, lines] : panels)
        for (const auto& [name, data] : lines) points += data.size();
    if (points == 0) throw UserError("--plot: the run has no RT shadow timings to draw");

    uint64_t lo = ~uint64_t(0), hi = 0;
    for (const auto& [resolution, lines] : panels)
        for (const auto& [name, data] : lines)
            for (const auto& [tris, value] : data) {
                lo = std::min(lo, tris);
                hi = std::max(hi, tris);
            }

    std::ostringstream gp;
    const size_t n = panels.size();
    gp << "set terminal pngcairo size " << 560 * n + 120 << ",560 font 'sans,10'\n";
    gp << "set output " << gpString(pngPath) << "\n";
    gp << "set termoption noenhanced\nset logscale xy\nset grid\nset key below\n";
    gp << "set xrange [" << double(lo) / 2 << ":" << double(hi) * 2 << "]\n";
    gp << "set xtics ('1k' 1e3, '10k' 1e4, '100k' 1e5, '1M' 1e6, '10M' 1e7, '100M' 1e8)\n";
    gp << "set xlabel 'triangles'\nset ylabel 'GPU ms (median)'\n";
    gp << "set multiplot layout 1," << n << " title " << gpString("voltex_bench: " + r.device + ", " + r.date) << "\n";
    // One colour per backend; the bare kernel dashed in its backend's colour.
    auto colour = [](const std::string& name) {
        if (name.rfind("rayquery", 0) == 0) return "#d55e00";
        if (name.rfind("pipeline", 0) == 0) return "#0072b2";
        return "#009e73";
    };
    int block = 0;
    for (const auto& [resolution, lines] : panels) {
        gp << "set title " << gpString(res(resolution.first, resolution.second)) << "\n";
        std::string plot = "plot ";
        int k = 0;
        for (const auto& [name, data] : lines) {
            const std::string id = "$d" + std::to_string(block++);
            gp << id << " << EOD\n";
            for (const auto& [tris, value] : data) gp << tris << " " << num(value) << "\n";
            gp << "EOD\n";
            const bool dashed = name.find("bare") != std::string::npos;
            plot += std::string(k++ ? ", " : "") + id + " using 1:2 with linespoints lw 2 pt 7 lc rgb '" +
                    colour(name) + "'" + (dashed ? " dt 2" : "") + " title " + gpString(name);
        }
        gp << plot << "\n";
    }
    gp << "unset multiplot\n";

    fs::path out(pngPath);
    std::error_code ec;
    if (out.has_parent_path()) fs::create_directories(out.parent_path(), ec);
    const fs::path script = fs::path(pngPath + ".gp");
    {
        std::ofstream f(script);
        f << gp.str();
        if (!f) throw UserError(script.string() + ": cannot write the gnuplot script");
    }
    // fork/exec rather than system(): no shell to quote the path for.
    pid_t pid = fork();
    if (pid == 0) {
        execlp("gnuplot", "gnuplot", script.c_str(), static_cast<char*>(nullptr));
        _exit(127);
    }
    int status = 0;
    if (pid < 0 || waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
        throw UserError("gnuplot failed on " + script.string() + " (exit status " +
                        std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
    fs::remove(script, ec);
}

}  // namespace voltex::bench
