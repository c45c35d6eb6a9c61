// Golden regression: the README's headline numbers and a hash of every value of the straight,
// R = 10 m turn and pure-sway time series. A refactoring that moves one bit of a result fails
// here loudly; a change of the physics updates these numbers on purpose (and says why in its
// commit and in validation/README.md).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>

#include <fmt/format.h>

#include "ihi/ihi.hpp"
#include "support.hpp"

using namespace ihi;

namespace {

// FNV-1a 64 over the bytes of every double of the run's time series (run_record::table: the
// columns of timeseries.csv at every step), and of the column names.
std::string series_hash(const run_record& rec) {
    std::uint64_t h = 0xcbf29ce484222325ull;
    auto mix = [&](const void* p, std::size_t n) {
        const auto* b = static_cast<const unsigned char*>(p);
        for (std::size_t i = 0; i < n; ++i) {
            h ^= b[i];
            h *= 0x100000001b3ull;
        }
    };
    for (const auto& c : rec.columns) mix(c.data(), c.size() + 1);
    for (double v : rec.table) {
        if (v == 0.0) v = 0.0;  // -0 and +0 alike
        std::uint64_t bits = 0;
        std::memcpy(&bits, &v, sizeof bits);
        mix(&bits, sizeof bits);
    }
    return fmt::format("{:016x}", h);
}

run_record run_case(const std::string& id) {
    return run_scenario_recorded(load_scenario(test::source_path("validation/terry_fox/" + id + ".toml")));
}

}  // namespace

TEST(Golden, StraightAheadHeadlineNumbersAndSeries) {
    // README "Results": straight ahead at 0.3 m/s, X = -102.9 N (breaking -87.4, clearing -2.9,
    // buoyancy -12.5).
    const run_record r = run_case("straight_v030");
    EXPECT_NEAR(r.result.total.X.mean, -102.9, 0.05);
    EXPECT_NEAR(r.result.breaking.X.mean, -87.4, 0.05);
    EXPECT_NEAR(r.result.clearing.X.mean, -2.9, 0.05);
    EXPECT_NEAR(r.result.buoyancy.X.mean, -12.5, 0.05);
    EXPECT_EQ(series_hash(r), "15fa94e671924bbe") << "straight_v030: a result bit moved";
}

TEST(Golden, TurnR10Series) {
    const run_record r = run_case("turn_r10_v030");
    EXPECT_EQ(series_hash(r), "c2989736593dc021") << "turn_r10_v030: a result bit moved";
}

TEST(Golden, PureSwaySeries) {
    const run_record r = run_case("pure_sway_v060");
    EXPECT_EQ(series_hash(r), "d7fb75a4dff200c4") << "pure_sway_v060: a result bit moved";
}
