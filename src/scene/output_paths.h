// Where the apps write what a flag names (--out, --dump-dir, --json, --plot, --images, --diff):
// made ready before any work is done, so that a long render or benchmark does not end in
// "cannot write", and a failure names the flag and the reason in one sentence.
#pragma once

#include <filesystem>
#include <string_view>

namespace voltex {

// Creates `dir` and its parents; throws UserError (exit 1) "FLAG: cannot create the directory
// 'DIR' (reason)" when a file is in the way or permission is missing.
void createOutputDirectory(std::string_view flag, const std::filesystem::path& dir);

// Creates the directory `file` will be written in and checks that it can be written there:
// not a directory by that name, and the directory writable. Throws UserError (exit 1).
void prepareOutputFile(std::string_view flag, const std::filesystem::path& file);

}  // namespace voltex
