#include "bench/embree_tool.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace voltex::bench {

namespace fs = std::filesystem;

namespace {

constexpr char kRayMagic[8] = {'V', 'X', 'R', 'A', 'Y', 'S', '1', '\0'};
constexpr char kResultMagic[8] = {'V', 'X', 'E', 'M', 'B', 'R', '1', '\0'};

template <typename T>
void put(std::ofstream& f, const T& v) {
    f.write(reinterpret_cast<const char*>(&v), sizeof v);
}
template <typename T>
void get(std::ifstream& f, T& v, const fs::path& path) {
    if (!f.read(reinterpret_cast<char*>(&v), sizeof v)) throw std::runtime_error(path.string() + ": truncated");
}
void checkMagic(std::ifstream& f, const char (&magic)[8], const fs::path& path) {
    char m[8];
    if (!f.read(m, 8) || std::memcmp(m, magic, 8) != 0)
        throw std::runtime_error(path.string() + ": not a voltex_bench exchange file");
}

}  // namespace

void writeRayFile(const fs::path& path, const std::vector<gpu::BareRay>& rays) {
    std::ofstream f(path, std::ios::binary);
    f.write(kRayMagic, 8);
    put(f, uint64_t(rays.size()));
    f.write(reinterpret_cast<const char*>(rays.data()), std::streamsize(rays.size() * sizeof(gpu::BareRay)));
    if (!f) throw std::runtime_error(path.string() + ": cannot write");
}

std::vector<gpu::BareRay> readRayFile(const fs::path& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw std::runtime_error(path.string() + ": cannot open");
    checkMagic(f, kRayMagic, path);
    uint64_t count = 0;
    get(f, count, path);
    std::vector<gpu::BareRay> rays(count);
    if (!f.read(reinterpret_cast<char*>(rays.data()), std::streamsize(count * sizeof(gpu::BareRay))))
        throw std::runtime_error(path.string() + ": truncated");
    return rays;
}

void writeResultFile(const fs::path& path, const EmbreeTrace& r) {
    std::ofstream f(path, std::ios::binary);
    f.write(kResultMagic, 8);
    put(f, r.buildMs);
    put(f, r.threads);
    put(f, uint32_t(r.traceMs.size()));
    for (double ms : r.traceMs) put(f, ms);
    put(f, uint64_t(r.occluded.size()));
    f.write(reinterpret_cast<const char*>(r.occluded.data()), std::streamsize(r.occluded.size()));
    if (!f) throw std::runtime_error(path.string() + ": cannot write");
}

EmbreeTrace readResultFile(const fs::path& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw std::runtime_error(path.string() + ": cannot open");
    checkMagic(f, kResultMagic, path);
    EmbreeTrace r;
    uint32_t repeats = 0;
    uint64_t count = 0;
    get(f, r.buildMs, path);
    get(f, r.threads, path);
    get(f, repeats, path);
    r.traceMs.resize(repeats);
    for (double& ms : r.traceMs) get(f, ms, path);
    get(f, count, path);
    r.occluded.resize(count);
    if (!f.read(reinterpret_cast<char*>(r.occluded.data()), std::streamsize(count)))
        throw std::runtime_error(path.string() + ": truncated");
    return r;
}

EmbreeTool::EmbreeTool() {
    std::error_code ec;
    const fs::path self = fs::read_symlink("/proc/self/exe", ec);
    if (ec) {
        note_ = "cannot locate the running binary (" + ec.message() + ")";
        return;
    }
    exe_ = self.parent_path() / "voltex_bench_embree";
    if (access(exe_.c_str(), X_OK) != 0) {
        note_ = exe_.string() + " is missing";
        return;
    }
    std::string last;
    const int status = spawn({"--probe"}, last);
    available_ = status == 0;
    // e.g. "voltex_bench_embree: error while loading shared libraries: libembree3.so.3: ..."
    if (!available_) note_ = last.empty() ? exe_.string() + " does not start (exit " + std::to_string(status) + ")" : last;
}

int EmbreeTool::spawn(const std::vector<std::string>& args, std::string& last) const {
    // The tool's output goes to a file: a failed start prints the loader's reason there.
    char logName[] = "/tmp/voltex_bench_embree.XXXXXX";
    const int log = mkstemp(logName);
    if (log < 0) throw std::runtime_error(std::string("cannot create a temporary file: ") + std::strerror(errno));
    std::vector<std::string> argv{exe_.string()};
    argv.insert(argv.end(), args.begin(), args.end());
    std::vector<char*> raw;
    for (std::string& a : argv) raw.push_back(a.data());
    raw.push_back(nullptr);
    const pid_t pid = fork();
    if (pid == 0) {
        dup2(log, STDOUT_FILENO);
        dup2(log, STDERR_FILENO);
        execv(raw[0], raw.data());
        _exit(127);
    }
    close(log);
    int status = 0;
    const bool waited = pid > 0 && waitpid(pid, &status, 0) == pid;
    std::ifstream in(logName);
    for (std::string line; std::getline(in, line);)
        if (!line.empty()) last = line;
    unlink(logName);
    if (!waited) return -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

std::vector<EmbreeTrace> EmbreeTool::run(const std::string& scene, const fs::path& model,
                                         const std::vector<fs::path>& rayFiles, uint32_t warmup,
                                         uint32_t repeats) const {
    std::vector<std::string> args{"--scene", scene, "--model", model.string(), "--warmup", std::to_string(warmup),
                                  "--repeat", std::to_string(repeats)};
    for (const fs::path& f : rayFiles) args.push_back(f.string());
    std::string last;
    if (spawn(args, last) != 0) throw std::runtime_error(last.empty() ? "voltex_bench_embree failed" : last);
    std::vector<EmbreeTrace> results;
    for (const fs::path& f : rayFiles) results.push_back(readResultFile(fs::path(f.string() + ".result")));
    return results;
}

}  // namespace voltex::bench
