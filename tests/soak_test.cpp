// Soak (label `soak`, not in the default run): 10^6 steps of an R = 10 m turn, many laps through
// its own channel: no error, finite loads, bounded memory. IHI_SOAK_STEPS overrides the count.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "ihi/ihi.hpp"
#include "support.hpp"

using namespace ihi;

namespace {
double rss_mb() {
    std::ifstream in("/proc/self/status");
    std::string key;
    while (in >> key) {
        if (key == "VmRSS:") {
            double kb = 0;
            in >> kb;
            return kb / 1024.0;
        }
        std::getline(in, key);
    }
    return 0.0;
}
}  // namespace

TEST(Soak, MillionStepsOfATurnThroughItsOwnChannel) {
    long steps = 1000000;
    if (const char* e = std::getenv("IHI_SOAK_STEPS")) steps = std::atol(e);
    model_def d = test::straight_scenario().model;
    auto m = make_model(d);
    simulation sim(m, make_constant_radius(0.3, 10.0, 0.0, turn_direction::starboard));
    double rss_after_first_lap = 0.0;
    const long lap = static_cast<long>(2 * units::pi * 10.0 / 0.3 / 0.01);
    double max_abs_N = 0.0, max_abs_N_late = 0.0;
    std::size_t vertices_lap3 = 0;
    // Wall time per tenth of the run: shows whether the step cost stays flat over many laps.
    auto t0 = std::chrono::steady_clock::now();
    const long tenth = std::max(1L, steps / 10);
    for (long k = 1; k <= steps; ++k) {
        sim.step();
        if (k % tenth == 0) {
            const auto t1 = std::chrono::steady_clock::now();
            std::printf("soak: steps %ld..%ld: %.1f us/step, %lld channel updates so far, %zu channel vertices, RSS %.1f MB\n",
                        k - tenth + 1, k, std::chrono::duration<double, std::micro>(t1 - t0).count() / static_cast<double>(tenth),
                        static_cast<long long>(sim.channel_updates()), sim.channel_vertex_count(), rss_mb());
            std::fflush(stdout);
            t0 = t1;
        }
        const auto& f = sim.forces().total;
        ASSERT_TRUE(std::isfinite(f.X) && std::isfinite(f.Y) && std::isfinite(f.N)) << "step " << k;
        if (k > lap) max_abs_N = std::max(max_abs_N, std::abs(f.N));
        if (k > 3 * lap) max_abs_N_late = std::max(max_abs_N_late, std::abs(f.N));
        if (k == 2 * lap) rss_after_first_lap = rss_mb();
        if (k == 3 * lap) vertices_lap3 = sim.channel_vertex_count();
    }
    const double rss_end = rss_mb();
    std::printf("soak: %ld steps (%.1f laps), channel updates %lld, RSS %.1f MB after two laps -> %.1f MB at the end, max |N| after lap 1 %.3g N m\n",
                steps, static_cast<double>(steps) / lap, static_cast<long long>(sim.channel_updates()), rss_after_first_lap, rss_end, max_abs_N);
    if (steps > 2 * lap) {
        EXPECT_LT(rss_end - rss_after_first_lap, 10.0);
    }
    if (steps > 3 * lap) {
        // Re-entry: once the scallops along the walls are filled (reentry_dilation), later laps
        // find (almost) nothing to absorb: the channel stops growing (5 % allowance) and the ice
        // loads stay below 1 % of the first lap's yaw moment (|N| = 228 N m at R = 10 m, 0.3 m/s).
        std::printf("soak: %zu channel vertices after three laps, %zu at the end; max |N| after lap 3 %.3g N m\n", vertices_lap3,
                    sim.channel_vertex_count(), max_abs_N_late);
        EXPECT_LE(sim.channel_vertex_count(), vertices_lap3 + vertices_lap3 / 20);
        EXPECT_LT(max_abs_N_late, 2.28);
    }
    // After the first lap the hull sails in its own channel: loads stay bounded (no blow-up).
    EXPECT_LT(max_abs_N, 1000.0);
}
