#include "scene/output_paths.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <system_error>

#include "common/errors.h"

namespace voltex {

void createOutputDirectory(std::string_view flag, const std::filesystem::path& dir) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (!ec && !std::filesystem::is_directory(dir, ec)) ec = std::make_error_code(std::errc::not_a_directory);
    if (ec)
        throw UserError(std::string(flag) + ": cannot create the directory '" + dir.string() + "' (" + ec.message() +
                        ")");
}

void prepareOutputFile(std::string_view flag, const std::filesystem::path& file) {
    const std::filesystem::path parent = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
    createOutputDirectory(flag, parent);
    std::error_code ec;
    if (std::filesystem::is_directory(file, ec))
        throw UserError(std::string(flag) + ": '" + file.string() + "' is a directory, not a file name");
    if (access(parent.c_str(), W_OK) != 0)
        throw UserError(std::string(flag) + ": cannot write in '" + parent.string() + "' (" + std::strerror(errno) + ")");
}

}  // namespace voltex
