#include "scene/file_io.h"

#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "scene/mesh_util.h"

namespace voltex {
namespace {

const char* kindOf(mode_t mode) {
    if (S_ISDIR(mode)) return "is a directory, not a file";
    if (S_ISCHR(mode)) return "is a character device, not a regular file";
    if (S_ISBLK(mode)) return "is a block device, not a regular file";
    if (S_ISFIFO(mode)) return "is a FIFO (named pipe), not a regular file";
    if (S_ISSOCK(mode)) return "is a socket, not a regular file";
    return "is not a regular file";
}

// Closes the descriptor on every path out of readRegularFile.
struct Descriptor {
    int fd;
    ~Descriptor() {
        if (fd >= 0) ::close(fd);
    }
};

}  // namespace

std::string describeBytes(uint64_t bytes) {
    if (bytes >= (uint64_t(1) << 30) && bytes % (uint64_t(1) << 30) == 0) {
        return std::to_string(bytes >> 30) + " GiB";
    }
    if (bytes >= (uint64_t(1) << 20) && bytes % (uint64_t(1) << 20) == 0) {
        return std::to_string(bytes >> 20) + " MiB";
    }
    return std::to_string(bytes) + " bytes";
}

FileContents readRegularFile(const std::filesystem::path& path, uint64_t maxBytes) {
    FileContents result;
    if (path.empty()) {
        result.problem = "no file name given";
        return result;
    }
    // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer forever. It
    // has no effect on regular files, which are all that is read below.
    Descriptor file{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
    if (file.fd < 0) {
        result.problem = errno == ENOENT ? "file not found"
                                         : std::string("cannot open file for reading (") +
                                               std::strerror(errno) + ")";
        return result;
    }
    struct stat st{};
    if (::fstat(file.fd, &st) != 0) {
        result.problem = std::string("cannot inspect file (") + std::strerror(errno) + ")";
        return result;
    }
    if (!S_ISREG(st.st_mode)) {
        result.problem = kindOf(st.st_mode);
        return result;
    }
    const uint64_t size = uint64_t(st.st_size);
    if (size > maxBytes) {
        result.problem = "is " + std::to_string(size) + " bytes, above the " +
                         describeBytes(maxBytes) + " limit for this kind of file";
        return result;
    }
    // Read exactly the size fstat reported: a file that grows meanwhile is cut there, one that
    // shrinks ends early, and neither can make this allocate more than the cap.
    result.bytes.resize(size_t(size));
    size_t done = 0;
    while (done < result.bytes.size()) {
        ssize_t n = ::read(file.fd, result.bytes.data() + done, result.bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) {
            result.bytes.clear();
            result.problem = std::string("read error (") + std::strerror(errno) + ")";
            return result;
        }
        if (n == 0) break;
        done += size_t(n);
    }
    result.bytes.resize(done);
    return result;
}

std::vector<uint8_t> readRegularFileOrThrow(const std::filesystem::path& path, uint64_t maxBytes) {
    FileContents file = readRegularFile(path, maxBytes);
    if (!file.ok()) throw sceneError(path.empty() ? "(empty path)" : path, file.problem);
    return std::move(file.bytes);
}

}  // namespace voltex
