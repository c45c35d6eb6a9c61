// Sweeps: scenario overrides, the cases of a grid and of Monte-Carlo samples, sweep files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "ihi/ihi.hpp"
#include "support.hpp"

using namespace ihi;
namespace fs = std::filesystem;

namespace {

const std::string base = test::source_path("validation/terry_fox/straight_v030.toml");

std::string message_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const error& e) {
        EXPECT_EQ(e.code(), errc::invalid_input) << e.what();
        return e.what();
    }
    ADD_FAILURE() << "no error";
    return "";
}

using test::write_temp;

}  // namespace

TEST(Sweep, OverridesReplaceKeysAndAreCheckedLikeTheFile) {
    const scenario s = load_scenario(base, {{"ice.thickness", "0.05"}, {"options.segments_per_side", "30"}, {"manoeuvre.speed", "0.2"}});
    EXPECT_EQ(s.model.ice.thickness, 0.05);
    EXPECT_EQ(s.model.options.segments_per_side, 30);
    EXPECT_EQ(nominal_speed(s), 0.2);
    EXPECT_NE(message_of([] { load_scenario(base, {{"manoeuvre.drift_deg", "5"}}); }).find("unknown key"), std::string::npos);
    EXPECT_EQ(message_of([] { load_scenario(base, {{"ice.thickness", "-1"}}); }),
              base + " (override ice.thickness = -1): ice.thickness: -1 is out of range (allowed: (0, 5])");
    EXPECT_NE(message_of([] { load_scenario(base, {{"ice.thicknes", "0.04"}}); }).find("unknown key"), std::string::npos);
    EXPECT_NE(message_of([] { load_scenario(base, {{"ice.thickness.x", "1"}}); }).find("'ice.thickness' is not a table"), std::string::npos);
    EXPECT_NE(message_of([] { load_scenario(base, {{"ice.thickness", "0.04 x"}}); }).find("not a TOML value"), std::string::npos);
    // an override creates a missing table
    EXPECT_EQ(load_scenario(base, {{"options.breaking", "false"}}).model.options.breaking, false);
}

TEST(Sweep, GridCasesInOrderLastAxisFastest) {
    sweep_def d;
    d.base = base;
    d.grid = {{"ice.thickness", {"0.03", "0.04"}}, {"manoeuvre.turn", {toml_string("port"), toml_string("star\"board")}}};
    const auto cases = expand_sweep(d);
    ASSERT_EQ(cases.size(), 4u);
    EXPECT_EQ(cases[1].name, "case_00001");
    EXPECT_EQ(cases[1].values[0].toml, "0.03");
    EXPECT_EQ(cases[1].values[1].toml, "\"star\\\"board\"");
    EXPECT_EQ(cases[1].values[1].text, "star\"board");
    EXPECT_EQ(cases[2].values[0].text, "0.04");
    EXPECT_EQ(cases[2].values[1].text, "port");
    d.grid.push_back({"ice.thickness", {"0.05"}});
    EXPECT_NE(message_of([&] { expand_sweep(d); }).find("given twice"), std::string::npos);
}

TEST(Sweep, SamplesDependOnlyOnSeedAndIndex) {
    sweep_def d;
    d.base = base;
    d.samples = 2000;
    d.seed = 42;
    d.random = {{"ice.thickness", sweep_distribution::kind::uniform, 0.03, 0.05},
                {"ice.flexural_strength", sweep_distribution::kind::normal, 30e3, 2e3}};
    const auto a = expand_sweep(d);
    d.samples = 10;
    const auto b = expand_sweep(d);
    double sum = 0.0, sum2 = 0.0, lo = 1.0, hi = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        if (i < b.size()) {
            EXPECT_EQ(a[i].values[0].toml, b[i].values[0].toml) << i;
        }
        const double h = std::stod(a[i].values[0].toml), s = std::stod(a[i].values[1].toml);
        EXPECT_EQ(std::stod(a[i].values[0].toml), h);  // the text reads back as the same double
        lo = std::min(lo, h);
        hi = std::max(hi, h);
        sum += s;
        sum2 += s * s;
    }
    // uniform on [0.03, 0.05): 2000 samples come within 0.5 % of the range of either end (the chance
    // that they do not is (1 - 0.005)^2000 = 4.5e-5 per end)
    EXPECT_GE(lo, 0.03);
    EXPECT_LT(hi, 0.05);
    EXPECT_LT(lo, 0.0301);
    EXPECT_GT(hi, 0.0499);
    // normal(30e3, 2e3): the sample mean within 4 standard errors (2e3 / sqrt(2000) = 45 Pa), the std within 5 %
    const double mean = sum / 2000.0, sd = std::sqrt(sum2 / 2000.0 - mean * mean);
    EXPECT_NEAR(mean, 30e3, 4 * 2e3 / std::sqrt(2000.0));
    EXPECT_NEAR(sd, 2e3, 0.05 * 2e3);
    d.seed = 43;
    EXPECT_NE(expand_sweep(d)[0].values[0].toml, b[0].values[0].toml);
}

TEST(Sweep, SweepFileErrorsNameFileLineAndKey) {
    const std::string ok = write_temp("ihi_sweep_ok.toml", "base = \"" + base + "\"\n[grid]\nice.thickness = [0.03, 0.04]\n\"manoeuvre.speed\" = [0.2, 0.3, 0.4]\n");
    const sweep_def d = load_sweep(ok);
    ASSERT_EQ(d.grid.size(), 2u);
    EXPECT_EQ(d.grid[0].key, "ice.thickness");
    EXPECT_EQ(d.grid[1].values[2], "0.4");
    EXPECT_EQ(expand_sweep(d).size(), 6u);
    const std::string mc = write_temp("ihi_sweep_mc.toml", "base = \"" + base + "\"\n[samples]\ncount = 5\nseed = 1\n"
                                                           "\"ice.thickness\" = {uniform = [0.03, 0.05]}\nice.friction = {normal = [0.05, 0.01]}\n");
    EXPECT_EQ(load_sweep(mc).random.size(), 2u);
    const std::string bad = write_temp("ihi_sweep_bad.toml", "base = \"" + base + "\"\n[grid]\nice.thickness = []\n");
    EXPECT_EQ(message_of([&] { load_sweep(bad); }), bad + ":3:17: grid.ice.thickness: expected a non-empty array of values");
    const std::string both = write_temp("ihi_sweep_both.toml", "base = \"" + base + "\"\n[grid]\na.b = [1]\n[samples]\ncount = 2\nseed = 0\n");
    EXPECT_NE(message_of([&] { load_sweep(both); }).find("give exactly one of [grid] and [samples]"), std::string::npos);
    const std::string dist = write_temp("ihi_sweep_dist.toml", "base = \"" + base + "\"\n[samples]\ncount = 2\nseed = 0\nice.thickness = {triangle = [1, 2]}\n");
    EXPECT_NE(message_of([&] { load_sweep(dist); }).find("expected {uniform = [low, high]} or {normal = [mean, std]}"), std::string::npos);
}

