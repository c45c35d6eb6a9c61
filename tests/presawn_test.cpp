// Pre-sawn ice and brash ice in an old channel (docs/model.md §3.11, §2.5): the hull pushes,
// turns, slides and submerges pieces that are cut already; breaking is zero (or the residual
// fraction), clearing and buoyancy are those of the given pieces.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "ihi/ihi.hpp"
#include "support.hpp"

namespace fs = std::filesystem;
using namespace ihi;

namespace {

scenario presawn(scenario s, double piece_length = 0.0) {
    s.model.ice.condition = ice_condition::pre_sawn;
    s.model.ice.presawn_piece_length = piece_length;
    return s;
}

using test::message_of;

}  // namespace

// With the default piece length (the breaking length R(v_n) of §3.8 at each contact) the pre-sawn
// run is the level run without its breaking term: the motion is prescribed, the channel grows by
// the swept waterline in both (the contacts do not depend on the loads), the failure modes are
// still those of the level ice (the pattern is sawn to the breaking pattern), and clearing and
// buoyancy evaluate the same expressions with D = R and an ice share of 1 (no kerf). So breaking
// is exactly zero and clearing and buoyancy equal the level run's bit for bit, every step.
TEST(PreSawn, BreakingIsZeroAndClearingAndBuoyancyAreTheLevelRunsAtTheBreakingLength) {
    const scenario level = test::straight_scenario(0.3, 16.0, 8.0);
    const run_record a = run_scenario_recorded(level), b = run_scenario_recorded(presawn(level));
    ASSERT_EQ(a.series.size(), b.series.size());
    ASSERT_LT(a.result.breaking.X.mean, -1.0);  // the level run does break ice
    std::size_t loaded = 0;
    for (std::size_t i = 0; i < a.series.size(); ++i) {
        const force_breakdown &fa = a.series[i].forces, &fb = b.series[i].forces;
        EXPECT_EQ(fb.breaking.X, 0.0);
        EXPECT_EQ(fb.breaking.Y, 0.0);
        EXPECT_EQ(fb.breaking.N, 0.0);
        EXPECT_EQ(fa.clearing.X, fb.clearing.X) << "t = " << a.series[i].t;
        EXPECT_EQ(fa.clearing.N, fb.clearing.N) << "t = " << a.series[i].t;
        EXPECT_EQ(fa.buoyancy.X, fb.buoyancy.X) << "t = " << a.series[i].t;
        EXPECT_EQ(fa.buoyancy.Y, fb.buoyancy.Y) << "t = " << a.series[i].t;
        loaded += fb.clearing.X < 0.0;
    }
    EXPECT_GT(loaded, 1000u);
    // Spencer's decomposition is then exact: level - pre-sawn = the model's breaking.
    EXPECT_NEAR(a.result.total.X.mean - b.result.total.X.mean, a.result.breaking.X.mean, 1e-9 * std::abs(a.result.breaking.X.mean));
    // The channel still forms: the pushed pieces leave open water behind the hull.
    EXPECT_EQ(a.result.channel_width_mean, b.result.channel_width_mean);
}

// A fixed piece length D equal to R: with C_v = 0 the breaking length is C_l l_c at every speed,
// so D = C_l l_c reproduces the level clearing and buoyancy (to rounding: the same numbers in
// another order of operations). With D = 2 R the buoyancy strips do not depend on D (the default
// drop_turning_buoyancy rule starts them at the waterline): buoyancy is unchanged, while clearing
// grows (turning drag ~ D, added mass ~ D, §4.1-4.3).
TEST(PreSawn, AFixedPieceLengthEqualToTheBreakingLengthGivesTheLevelClearing) {
    scenario level = test::straight_scenario(0.3, 16.0, 8.0);
    level.model.options.breaking_length_speed_coeff = 0.0;
    const double R = 0.25 * characteristic_length(make_model(level.model)->ice());
    const run_result a = run_scenario(level), b = run_scenario(presawn(level, R)), c = run_scenario(presawn(level, 2.0 * R));
    EXPECT_EQ(b.breaking.X.mean, 0.0);
    EXPECT_NEAR(b.clearing.X.mean, a.clearing.X.mean, 1e-12 * std::abs(a.clearing.X.mean));
    EXPECT_NEAR(b.clearing.N.mean, a.clearing.N.mean, 1e-9 * (std::abs(a.clearing.N.mean) + 1.0));
    EXPECT_NEAR(b.buoyancy.X.mean, a.buoyancy.X.mean, 1e-12 * std::abs(a.buoyancy.X.mean));
    EXPECT_EQ(c.buoyancy.X.mean, b.buoyancy.X.mean);
    EXPECT_LT(c.clearing.X.mean, 1.2 * b.clearing.X.mean);  // larger resistance (X < 0)
}

// The residual breaking option scales the level-ice breaking load of each contact; saw cuts k
// wide leave the ice share D W / ((D + k)(W + k)) of the surface: the clearing line load scales
// by it exactly (it is linear in the broken area), the buoyancy strips too, and the bottom's
// coverage by no more than it (flux_ratio, clamped at 1).
TEST(PreSawn, ResidualBreakingAndSawCutsScaleByHand) {
    scenario level = test::straight_scenario(0.3, 16.0, 8.0);
    level.model.options.breaking_length_speed_coeff = 0.0;
    const double R = 0.25 * characteristic_length(make_model(level.model)->ice());
    const run_result a = run_scenario(level);
    scenario res = presawn(level, R);
    res.model.options.presawn_breaking_fraction = 0.3;
    const run_result r = run_scenario(res);
    EXPECT_NEAR(r.breaking.X.mean, 0.3 * a.breaking.X.mean, 1e-12 * std::abs(a.breaking.X.mean));
    EXPECT_NEAR(r.breaking.Y.mean, 0.3 * a.breaking.Y.mean, 1e-9);
    scenario cut = presawn(level, R);
    cut.model.ice.presawn_lane_width = 2.0 * R;
    cut.model.ice.presawn_kerf = 0.1 * R;
    // Share = R 2R / (1.1 R 2.1 R) = 2 / 2.31.
    const double share = 2.0 / 2.31;
    EXPECT_NEAR(presawn_ice_fraction(R, 2.0 * R, 0.1 * R), share, 1e-15);
    const run_result k = run_scenario(cut);
    EXPECT_NEAR(k.clearing.X.mean, share * a.clearing.X.mean, 1e-12 * std::abs(a.clearing.X.mean));
    EXPECT_LE(k.buoyancy.X.mean, share * a.buoyancy.X.mean * (1.0 - 1e-12) + 0.0);  // X < 0: no more than share x level
    EXPECT_GE(k.buoyancy.X.mean, a.buoyancy.X.mean);
}

TEST(PreSawn, TheCuspCycleAndBadInputAreRefused) {
    scenario s = presawn(test::straight_scenario(0.3, 4.0, 2.0));
    s.model.options.breaking_process = breaking_process_kind::cusp_cycle;
    EXPECT_NE(message_of([&] { make_model(s.model); }).find("\"pre_sawn\" works with breaking_process = \"mean_line_load\" only"), std::string::npos);
    scenario lvl = test::straight_scenario(0.3, 4.0, 2.0);
    lvl.model.ice.presawn_kerf = 0.01;
    EXPECT_NE(message_of([&] { make_model(lvl.model); }).find("presawn_kerf_m: 0.01 m given for level ice"), std::string::npos);
    scenario neg = presawn(test::straight_scenario(0.3, 4.0, 2.0), -1.0);
    EXPECT_NE(message_of([&] { make_model(neg.model); }).find("presawn_piece_length_m: -1 is out of range (allowed: [0, 1000])"), std::string::npos);
}

TEST(PreSawn, ScenarioKeysAndTheirErrors) {
    const fs::path dir = test::test_dir();
    const std::string hull = test::source_path("hulls/terry_fox_model.toml");
    auto write = [&](const std::string& ice) {
        const fs::path p = dir / "s.toml";
        std::ofstream(p) << "[ship]\nhull = \"" << hull << "\"\n[ice]\n" << ice << "\n[simulation]\ndt = 0.01\n";
        return p.string();
    };
    const scenario s = load_scenario(write("condition = \"pre_sawn\"\npresawn_piece_length_m = 0.12\npresawn_kerf_m = 0.005"));
    EXPECT_EQ(s.model.ice.condition, ice_condition::pre_sawn);
    EXPECT_EQ(s.model.ice.presawn_piece_length, 0.12);
    EXPECT_EQ(s.model.ice.presawn_kerf, 0.005);
    const std::string level = message_of([&] { load_scenario(write("presawn_piece_length_m = 0.12")); });
    EXPECT_NE(level.find("s.toml:4"), std::string::npos) << level;
    EXPECT_NE(level.find("presawn_piece_length_m"), std::string::npos) << level;
    EXPECT_NE(level.find("condition = \"pre_sawn\" only"), std::string::npos) << level;
    const std::string bad = message_of([&] { load_scenario(write("condition = \"sawn\"")); });
    EXPECT_NE(bad.find("pre_sawn"), std::string::npos) << bad;
}

// Broken ice in an old channel (docs/model.md §2.5, old_channel = "brash"): a second ship on the
// first one's track meets no intact ice while it is in the old channel, only the first ship's
// broken pieces: zero breaking, and (same contacts, pieces of the breaking length R of the same
// ice) the clearing and buoyancy of a ship in pre-sawn ice on that track. Past the old channel's
// end the bow breaks intact ice again at the level straight-ahead load.
TEST(OldChannel, BrashIceGivesClearingAndBuoyancyOnlyUntilTheShipLeavesIt) {
    const scenario first = test::straight_scenario(0.3, 24.0, 12.0);
    const fs::path dir = test::test_dir() / "ihi_brash_first_ship";
    const run_result a = run_scenario_to_directory(first, dir.string());
    scenario second = first;
    second.duration = 30.0;
    second.model.initial_channel.brash = load_channel_file((dir / "channel.json").string());
    const run_record b = run_scenario_recorded(second);
    scenario sawn = presawn(first);
    sawn.duration = 30.0;
    const run_record p = run_scenario_recorded(sawn);
    ASSERT_EQ(b.series.size(), p.series.size());
    std::size_t inside = 0, after = 0;
    for (std::size_t i = 0; i < b.series.size(); ++i) {
        const run_sample& r = b.series[i];
        if (r.t <= 24.0 - 0.2) {
            EXPECT_EQ(r.forces.breaking.X, 0.0) << "t = " << r.t;
            EXPECT_EQ(r.forces.clearing.X, p.series[i].forces.clearing.X) << "t = " << r.t;
            EXPECT_EQ(r.forces.buoyancy.X, p.series[i].forces.buoyancy.X) << "t = " << r.t;
            inside += r.forces.clearing.X < 0.0;
        } else if (r.forces.breaking.X != 0.0) {
            EXPECT_NEAR(r.forces.breaking.X, a.breaking.X.mean, 1e-6 * std::abs(a.breaking.X.mean)) << "t = " << r.t;
            ++after;
        }
    }
    EXPECT_GT(inside, 2000u);
    EXPECT_GT(after, 0u);
}

// The escort case of validation/ice_field/: a 1.5-beam old channel full of brash is wider than the
// hull, so every contact of the bow lies in the brash: the resistance is that of the straight run
// in pre-sawn ice (validation/terry_fox/presawn_straight_v030.toml; within 2 %, the windows
// differ), with no breaking at all.
TEST(OldChannel, TheEscortCaseInBrashHasThePreSawnResistance) {
    const run_result escort = run_scenario(load_scenario(test::source_path("validation/ice_field/escort_brash.toml")));
    const run_result sawn =
        run_scenario(load_scenario(test::source_path("validation/terry_fox/presawn_straight_v030.toml")));
    EXPECT_EQ(escort.breaking.X.mean, 0.0);
    EXPECT_EQ(escort.breaking.N.mean, 0.0);
    EXPECT_NEAR(escort.total.X.mean, sawn.total.X.mean, 0.02 * std::abs(sawn.total.X.mean));
    scenario wrong = load_scenario(test::source_path("validation/ice_field/escort_brash.toml"));
    wrong.model.options.breaking_process = breaking_process_kind::cusp_cycle;
    EXPECT_NE(message_of([&] {
                  make_model(wrong.model);
              }).find("ice_field.old_channel: \"brash\" works with breaking_process"),
              std::string::npos);
}

// Pre-sawn ice in a region (docs/model.md §2.6, §3.11): one region over everything with the
// pre-sawn ice gives the loads of a pre-sawn [ice] bit for bit; a pre-sawn region inherits the
// piece sizes of [ice] and may set its own.
TEST(PreSawn, InARegionAsInTheWholeSheet) {
    const scenario level = test::straight_scenario(0.3, 12.0, 6.0);
    const scenario sawn = presawn(level);
    scenario field = level;
    ice_def ice = sawn.model.ice;
    field.model.ice_regions = {{ring{{-100.0, -100.0}, {100.0, -100.0}, {100.0, 100.0}, {-100.0, 100.0}}, ice}};
    const run_result a = run_scenario(sawn), b = run_scenario(field);
    EXPECT_EQ(b.breaking.X.mean, 0.0);
    EXPECT_EQ(a.clearing.X.mean, b.clearing.X.mean);
    EXPECT_EQ(a.buoyancy.X.mean, b.buoyancy.X.mean);
    EXPECT_EQ(a.total.N.mean, b.total.N.mean);
}

// The ice condition and the piece sizes travel with a saved state: a run restored half-way
// continues bit for bit (the preset's byte carries the condition; level ice writes it as before).
TEST(PreSawn, TheConditionIsSavedWithTheState) {
    scenario s = presawn(test::straight_scenario(0.3, 6.0, 3.0), 0.1);
    s.model.ice.presawn_kerf = 0.002;
    const auto m = make_model(s.model);
    simulation a(m, s.manoeuvre);
    for (int i = 0; i < 300; ++i) a.step();
    const simulation_state st = a.save_state();
    const std::vector<std::uint8_t> bytes = st.serialize();
    simulation b(m, s.manoeuvre);
    b.restore_state(b.deserialize_state(bytes.data(), bytes.size()));
    EXPECT_EQ(b.ice().condition, ice_condition::pre_sawn);
    EXPECT_EQ(b.ice().presawn_piece_length, 0.1);
    EXPECT_EQ(b.ice().presawn_kerf, 0.002);
    for (int i = 0; i < 100; ++i) a.step(), b.step();
    EXPECT_EQ(a.forces().total.X, b.forces().total.X);
    EXPECT_EQ(a.forces().breaking.X, 0.0);
    EXPECT_LT(a.forces().clearing.X + a.forces().buoyancy.X, 0.0);
}
