// Convergence is part of correctness: mean loads must not depend on dt or the segment count.
#include <gtest/gtest.h>

#include <cmath>

#include "ihi/ihi.hpp"
#include "support.hpp"

using namespace ihi;

namespace {
double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }
}  // namespace

TEST(Convergence, HalvingDtChangesMeanXByLessThanTwoPercent) {
    for (double v : {0.1, 0.3, 0.6}) {
        scenario a = test::straight_scenario(v, 25.0 / v * 0.3 + 20.0, 20.0);
        a.duration = 20.0 + 10.0 * 0.3 / v + 10.0;
        a.output.steady_from = 1.6 * 3.76 / v;
        a.duration = a.output.steady_from + 12.0 / std::max(v, 0.3);
        scenario b = a;
        b.model.dt = a.model.dt / 2;
        const run_result ra = run_scenario(a), rb = run_scenario(b);
        EXPECT_LT(rel(rb.total.X.mean, ra.total.X.mean), 0.02) << "v = " << v << ": " << ra.total.X.mean << " vs " << rb.total.X.mean;
        EXPECT_LT(rel(rb.breaking.X.mean, ra.breaking.X.mean), 0.02) << "v = " << v;
    }
}

TEST(Convergence, DoublingSegmentsChangesMeanXByLessThanTwoPercent) {
    scenario a = test::straight_scenario(0.3, 40.0, 20.0);
    scenario b = a;
    b.model.options.segments_per_side = 2 * a.model.options.segments_per_side;
    const run_result ra = run_scenario(a), rb = run_scenario(b);
    EXPECT_LT(rel(rb.total.X.mean, ra.total.X.mean), 0.02) << ra.total.X.mean << " vs " << rb.total.X.mean;
    EXPECT_LT(rel(rb.clearing.X.mean, ra.clearing.X.mean), 0.02);
    EXPECT_LT(rel(rb.buoyancy.X.mean, ra.buoyancy.X.mean), 0.02);
}

TEST(Convergence, ReferenceEveryStepChannelUpdateAgreesWithDefault) {
    // channel_update_distance = 0 is the straightforward exact implementation (absorb after
    // every step); the default absorbs every 0.25 segment of travel.
    scenario a = test::straight_scenario(0.3, 40.0, 20.0);
    scenario b = a;
    b.model.options.channel_update_distance = 0.0;
    const run_result ra = run_scenario(a), rb = run_scenario(b);
    EXPECT_LT(rel(ra.total.X.mean, rb.total.X.mean), 0.01);
    EXPECT_GT(rb.channel_updates, 3 * ra.channel_updates);
}
