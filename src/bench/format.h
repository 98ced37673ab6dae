// How voltex_bench writes numbers, for people (tables) and for machines (JSON), shared by the
// per-pass report (bench/report.h) and the soft-shadow one (bench/soft_report.h) so that both
// read alike.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "bench/report.h"

namespace voltex::bench {

// Tables.
std::string fmt(const char* format, double v);  // snprintf of one number
// Three significant digits or so, whatever the magnitude (lavapipe's 800 ms and an H100's
// 0.05 ms in the same column).
std::string ms(double v);
std::string count(double v);   // 1.2k, 3.40M, 1.10G
std::string bytes(uint64_t b);  // in the unit that keeps three significant digits
std::string res(uint32_t w, uint32_t h);  // "1280x720"

// Columns padded to their widest cell: the first `textColumns` left-aligned, numbers right.
class Table {
public:
    Table(std::vector<std::string> header, size_t textColumns) : rows_{std::move(header)}, text_(textColumns) {}
    void add(std::vector<std::string> row) { rows_.push_back(std::move(row)); }
    bool empty() const { return rows_.size() <= 1; }
    void print(std::ostream& out) const;

private:
    std::vector<std::vector<std::string>> rows_;
    size_t text_;
};

// The lines both reports open with: the tool, device, driver, date, command, frame counts,
// whether validation skewed the timings and the host's load. R is BenchReport or SoftReport.
template <typename R>
void printRunHeader(std::ostream& out, const char* title, const R& r) {
    out << title << ": " << r.device << " [" << r.driver << "], " << r.date << "\n";
    out << "command: " << r.command << "\n";
    out << r.warmup << " warm-up + " << r.frames << " measured frames per configuration; GPU timestamps, ms as median/p95"
        << (r.validation ? "; validation ON (timings are not representative)" : "") << "\n";
    if (r.loadBefore >= 0)
        out << "host load average (1 min): " << fmt("%.2f", r.loadBefore) << " before, " << fmt("%.2f", r.loadAfter)
            << " after\n";
}

// JSON.
std::string quoted(const std::string& text);  // a JSON string literal
std::string num(double v);                    // "null" where not finite
std::string stat(const Stat& s);              // {median_ms, p95_ms, min_ms, max_ms, samples}
// Writes `text` to `path`, creating its directory; throws UserError when it cannot.
void writeTextFile(const std::string& path, const std::string& text);

}  // namespace voltex::bench
