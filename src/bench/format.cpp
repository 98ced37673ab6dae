#include "bench/format.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "gpu/vk_check.h"

namespace voltex::bench {

std::string fmt(const char* format, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, format, v);
    return buf;
}

std::string ms(double v) {
    const double a = std::fabs(v);
    if (a >= 100) return fmt("%.0f", v);
    if (a >= 10) return fmt("%.1f", v);
    if (a >= 1) return fmt("%.2f", v);
    return fmt("%.3f", v);
}

std::string count(double v) {
    // Each unit from where the one below would round up to 1000 of it (999,950 is 1.00M, not
    // "1000.0k").
    if (v >= 999.5e6) return fmt("%.2fG", v / 1e9);
    if (v >= 999.95e3) return fmt("%.2fM", v / 1e6);
    if (v >= 999.5) return fmt("%.1fk", v / 1e3);
    return fmt("%.0f", v);
}

// A 3 KiB TLAS and a 600 MiB BLAS in the same column.
std::string bytes(uint64_t b) {
    const double v = double(b);
    if (v >= 1024.0 * 1024.0 * 1024.0) return ms(v / (1024.0 * 1024.0 * 1024.0)) + " GiB";
    if (v >= 1024.0 * 1024.0) return ms(v / (1024.0 * 1024.0)) + " MiB";
    if (v >= 1024.0) return ms(v / 1024.0) + " KiB";
    return std::to_string(b) + " B";
}

std::string res(uint32_t w, uint32_t h) { return std::to_string(w) + "x" + std::to_string(h); }

void Table::print(std::ostream& out) const {
    std::vector<size_t> width(rows_[0].size(), 0);
    for (const auto& r : rows_)
        for (size_t c = 0; c < r.size(); ++c) width[c] = std::max(width[c], r[c].size());
    for (size_t i = 0; i < rows_.size(); ++i) {
        std::string line;
        for (size_t c = 0; c < rows_[i].size(); ++c) {
            const std::string& cell = rows_[i][c];
            const std::string pad(width[c] - cell.size(), ' ');
            line += (c ? "  " : "") + (c < text_ ? cell + pad : pad + cell);
        }
        while (!line.empty() && line.back() == ' ') line.pop_back();
        out << line << "\n";
        if (i == 0) out << std::string(line.size(), '-') << "\n";
    }
}

std::string quoted(const std::string& text) {
    std::string out = "\"";
    for (char c : text) {
        if (c == '"' || c == '\\') {
            out += '\\';
            out += c;
        } else if (static_cast<unsigned char>(c) < 0x20) {
            out += fmt("\\u%04x", double(static_cast<unsigned char>(c)));
        } else {
            out += c;
        }
    }
    return out + "\"";
}

std::string num(double v) {
    if (!std::isfinite(v)) return "null";
    std::ostringstream s;
    s.precision(9);
    s << v;
    return s.str();
}

std::string stat(const Stat& s) {
    return "{\"median_ms\": " + num(s.median) + ", \"p95_ms\": " + num(s.p95) + ", \"min_ms\": " + num(s.min) +
           ", \"max_ms\": " + num(s.max) + ", \"samples\": " + std::to_string(s.samples) + "}";
}

void writeTextFile(const std::string& path, const std::string& text) {
    const std::filesystem::path p(path);
    std::error_code ec;
    if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path(), ec);
    std::ofstream f(p);
    f << text;
    if (!f) throw UserError(path + ": cannot write the JSON report");
}

}  // namespace voltex::bench
