// Convergence of the cusp cycle's mean loads in dt and segments in the R = 10 m turn
// (docs/model.md §3.10; validation/README.md, "The cusp cycle"). Label `long` (about 4 minutes on
// two cores): not in the default suite.
//
// The cusp cycle's loads are a random-looking sequence of cusps (breaking X std ~ 100 N at ~2 Hz
// about a mean of ~ -170 N). One 75 s window of the matrix case gives each mean with a standard
// error (batch means) of ~3 N in X and 8 ... 19 N in Y and N, and the sequence of cusps changes
// with dt or the segments, so a single run cannot resolve a few-percent change. Here each mean is
// the mean over `seeds` runs with the breaking length scattered per cusp (cusp_scatter 0.29, the
// Aalto code's value; seeds 1 ... n, the same for every numerical variant, so that the differences
// are paired), and each change is asserted against 3 % together with its standard error.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "ihi/ihi.hpp"
#include "support.hpp"
#include "warning_listener.hpp"

using namespace ihi;

namespace {

constexpr int seeds = 24;

struct variant {
    const char* name;
    double dt_factor;
    int segment_factor;
};
constexpr std::array<variant, 3> variants{{{"reference", 1.0, 1}, {"dt / 2", 0.5, 1}, {"2 x segments", 1.0, 2}}};

// Mean total X, Y, N of `seeds` runs of each variant of one matrix case.
struct case_means {
    std::array<std::array<std::array<double, 3>, seeds>, variants.size()> m{};  // [variant][seed][X, Y, N]
};

case_means run_case(const std::string& file) {
    const scenario base = load_scenario(test::source_path("validation/terry_fox/" + file));
    std::vector<std::pair<std::size_t, int>> jobs;
    for (std::size_t v = 0; v < variants.size(); ++v)
        for (int s = 0; s < seeds; ++s) jobs.emplace_back(v, s);
    case_means out;
    std::atomic<std::size_t> next{0};
    auto worker = [&] {
        for (std::size_t j; (j = next++) < jobs.size();) {
            const auto [v, seed] = jobs[j];
            scenario s = base;
            s.model.options.breaking_process = breaking_process_kind::cusp_cycle;
            s.model.options.cusp_scatter = 0.29;
            s.model.options.cusp_seed = static_cast<unsigned>(seed + 1);
            s.model.dt *= variants[v].dt_factor;
            s.model.options.segments_per_side *= variants[v].segment_factor;
            const run_result r = run_scenario(s);
            out.m[v][static_cast<std::size_t>(seed)] = {r.total.X.mean, r.total.Y.mean, r.total.N.mean};
        }
    };
    std::thread t1(worker), t2(worker);
    t1.join();
    t2.join();
    return out;
}

void check_case(const std::string& file) {
    // 72 runs with thousands of cusp unions each: a tile's double-precision union may need the
    // exact redo now and then (counted, and handled: docs/architecture.md §6).
    test::allow_warning(warning::exact_union_fallback);
    const case_means c = run_case(file);
    const char* load[3] = {"X", "Y", "N"};
    for (int q = 0; q < 3; ++q) {
        // Reference: mean and standard error over the seeds.
        double m0 = 0.0;
        for (const auto& r : c.m[0]) m0 += r[q] / seeds;
        double v0 = 0.0;
        for (const auto& r : c.m[0]) v0 += (r[q] - m0) * (r[q] - m0) / (seeds - 1);
        const double se0 = std::sqrt(v0 / seeds);
        std::printf("%s %s: reference %.1f, standard error %.1f (%.2f %%)\n", file.c_str(), load[q], m0, se0,
                    100.0 * se0 / std::abs(m0));
        for (std::size_t v = 1; v < variants.size(); ++v) {
            // The change and the standard error of the paired differences (same seeds).
            double d = 0.0;
            for (int s = 0; s < seeds; ++s) d += (c.m[v][s][q] - c.m[0][s][q]) / seeds;
            double vd = 0.0;
            for (int s = 0; s < seeds; ++s) {
                const double e = c.m[v][s][q] - c.m[0][s][q] - d;
                vd += e * e / (seeds - 1);
            }
            const double rel = d / std::abs(m0), se = std::sqrt(vd / seeds) / std::abs(m0);
            std::printf("  %-13s %+.2f %% +- %.2f %%\n", variants[v].name, 100.0 * rel, 100.0 * se);
            EXPECT_LT(std::abs(rel), 0.03) << file << " " << load[q] << " " << variants[v].name << ": " << 100.0 * rel
                                           << " % +- " << 100.0 * se << " %";
        }
        // The reference mean itself is known to within 2.5 % (measured 0.4 ... 2.1 %: N at +10 deg
        // drift, the moment of a few side contacts, is the noisiest; below 1 % it needs ~100 seeds).
        EXPECT_LT(se0, 0.025 * std::abs(m0)) << file << " " << load[q];
    }
}

}  // namespace

TEST(CuspCycleConvergence, TurnR10ZeroDriftMeansChangeLessThan3PercentInDtAndSegments) {
    check_case("turn_r10_v030.toml");
}

TEST(CuspCycleConvergence, TurnR10Drift10MeansChangeLessThan3PercentInDtAndSegments) {
    check_case("drift_r10_v030_p10.toml");
}

TEST(CuspCycleConvergence, TurnR10DriftMinus10MeansChangeLessThan3PercentInDtAndSegments) {
    check_case("drift_r10_v030_m10.toml");
}
