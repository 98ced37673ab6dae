// voltex_bench as a library: parse, measure every configuration, report. apps/voltex_bench's
// main() only forwards to benchMain().
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace voltex::bench {

// Returns the exit code (0, 1 runtime error, 2 bad usage, 3 validation messages); every error
// is one line on `err`, progress goes to `err`, the table to `out`.
int benchMain(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace voltex::bench
