// Memory of a run is flat in its length (docs/architecture.md §5 "Outputs of ihi run"): the run
// driver streams timeseries.csv and keeps the statistics' inputs in spill files. A counting global
// operator new measures the peak of live heap bytes during whole runs of 2000 and 20000 steps.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <new>

#include "ihi/ihi.hpp"
#include "support.hpp"

namespace {
std::atomic<long long> live{0}, peak{0};
}  // namespace

// Each block carries its size in a 16-byte header (keeps the alignment of operator new).
void* operator new(std::size_t n) {
    void* p = std::malloc(n + 16);
    if (!p) throw std::bad_alloc();
    *static_cast<std::size_t*>(p) = n;
    const long long now = live.fetch_add(static_cast<long long>(n)) + static_cast<long long>(n);
    for (long long pk = peak.load(); now > pk && !peak.compare_exchange_weak(pk, now);) {
    }
    return static_cast<char*>(p) + 16;
}
void operator delete(void* p) noexcept {
    if (!p) return;
    char* base = static_cast<char*>(p) - 16;
    live.fetch_sub(static_cast<long long>(*reinterpret_cast<std::size_t*>(base)));
    std::free(base);
}
void operator delete(void* p, std::size_t) noexcept { operator delete(p); }
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete[](void* p) noexcept { operator delete(p); }
void operator delete[](void* p, std::size_t) noexcept { operator delete(p); }

namespace {

namespace fs = std::filesystem;

// Peak live heap above the level at the start of a run to a directory of `steps` steps.
long long peak_of_run(double duration) {
    ihi::scenario s = ihi::test::straight_scenario(0.3, duration, 1.0);
    // Open water: the simulation's own memory (the channel) does not grow either, so what grows
    // would be the driver's and the writers'.
    s.model.open_water = true;
    s.output.timeseries_every = 10;  // every row still passes the writer; a smaller file
    const fs::path dir = ihi::test::test_dir() / "ihi_memory_run";
    const long long base = live.load();
    peak.store(base);
    ihi::run_scenario_to_directory(s, dir.string());
    const long long p = peak.load() - base;
    fs::remove_all(dir);
    return p;
}

TEST(RunMemory, PeakHeapDoesNotGrowWithSteps) {
    // Both windows are long enough for the Welch segment's cap (4096 samples from 8 x 4096 window
    // samples on), the one buffer that grows with the window up to a bound (12 x 6144 doubles).
    const long long short_run = peak_of_run(400.0);  // 40 000 steps
    const long long long_run = peak_of_run(2000.0);  // 200 000 steps
    // Keeping every step (the former recorder, about 240 B per step) would add 160 000 x 240 B =
    // 38 MB; streamed, the difference is the decimated track's rounding (< 64 kB).
    EXPECT_LT(long_run - short_run, 64 * 1024) << "short " << short_run << " B, long " << long_run << " B";
    EXPECT_GT(short_run, 0);
}

}  // namespace
