// The sweep runner on real runs: a failing case keeps its error in its own outcome, and a case
// of a sweep equals the same case run alone (integration label: runs simulations).
#include <gtest/gtest.h>

#include "ihi/ihi.hpp"
#include "support.hpp"

using namespace ihi;

namespace {

const std::string base = test::source_path("validation/terry_fox/straight_v030.toml");

}  // namespace

TEST(Sweep, OutcomesKeepFailuresInTheirCase) {
    const auto out = run_sweep_outcomes(
        3,
        [](std::size_t i) {
            if (i == 1) return load_scenario(base, {{"ice.thickness", "-1"}});
            return load_scenario(base, {{"manoeuvre.duration", "6"},
                                        {"output.steady_from", "3"},
                                        {"ice.thickness", i == 0 ? "0.03" : "0.05"}});
        },
        2);
    ASSERT_EQ(out.size(), 3u);
    EXPECT_TRUE(out[0].ok());
    EXPECT_FALSE(out[1].ok());
    EXPECT_NE(out[1].error.find("(override ice.thickness = -1)"), std::string::npos);
    EXPECT_TRUE(out[2].ok());
    EXPECT_LT(out[2].result.total.X.mean, out[0].result.total.X.mean);  // thicker ice, more resistance
    // identical to running the case alone
    const run_result alone = run_scenario(
        load_scenario(base, {{"manoeuvre.duration", "6"}, {"output.steady_from", "3"}, {"ice.thickness", "0.05"}}));
    EXPECT_EQ(alone.total.X.mean, out[2].result.total.X.mean);
    // 4 modules x 3 loads x 4 statistics (mean, std, p5, p95) + 5 of the resultant + 7
    EXPECT_EQ(summary_columns(alone).size(), 4u * 3u * 4u + 5u + 7u);
}
