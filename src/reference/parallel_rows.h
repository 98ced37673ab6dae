// Spreads per-row work of an image over all hardware threads (the reference tracers).
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

namespace voltex::reference {

// Calls rows(y0, y1) for disjoint ranges [y0, y1) covering [0, height), from all hardware
// threads, and returns when every call has. Rows are handed out in small chunks from an atomic
// counter so the threads stay busy however unevenly the geometry is spread over the image.
template <typename RowsFn>
void parallelRows(uint32_t height, const RowsFn& rows) {
    const unsigned threadCount = std::max(1u, std::thread::hardware_concurrency());
    constexpr uint32_t kRowsPerChunk = 8;
    std::atomic<uint32_t> nextRow{0};
    auto worker = [&] {
        for (;;) {
            const uint32_t y0 = nextRow.fetch_add(kRowsPerChunk);
            if (y0 >= height) return;
            rows(y0, std::min(height, y0 + kRowsPerChunk));
        }
    };
    std::vector<std::jthread> threads;
    threads.reserve(threadCount - 1);
    for (unsigned t = 1; t < threadCount; ++t) threads.emplace_back(worker);
    worker();
}  // the jthreads join here, before the caller reads what they wrote

}  // namespace voltex::reference
