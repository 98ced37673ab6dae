// voltex_bench: per-pass GPU timings, RT rays/s against a bare kernel and Embree, BVH builds
// and memory, over scenes x resolutions x shadow backends. See docs/benchmarks.md.
#include <iostream>

#include "bench/bench.h"

int main(int argc, char** argv) {
    return voltex::bench::benchMain({argv + 1, argv + argc}, std::cout, std::cerr);
}
