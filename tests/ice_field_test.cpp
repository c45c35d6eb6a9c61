// Drifting ice (docs/model.md §2.4): the channel is tracked in the frame that moves with the ice,
// and every load comes from the hull's motion relative to the ice. Galilean invariance, the
// stationary manoeuvre, host drift, save/restore, the free ship pushed by the ice, bad tables.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <fmt/format.h>

#include "ihi/ihi.hpp"
#include "support.hpp"

namespace fs = std::filesystem;
using namespace ihi;

namespace {

void expect_close(const run_result& a, const run_result& b, double rel, const char* what) {
    const double scale = std::abs(a.total.X.mean) + 1.0;  // N: the loads' own size
    EXPECT_NEAR(a.total.X.mean, b.total.X.mean, rel * std::abs(a.total.X.mean)) << what;
    EXPECT_NEAR(a.total.Y.mean, b.total.Y.mean, rel * std::max(std::abs(a.total.Y.mean), 1e-3 * scale)) << what;
    EXPECT_NEAR(a.total.N.mean, b.total.N.mean, rel * std::max(std::abs(a.total.N.mean), 1e-3 * scale)) << what;
}

using test::message_of;
using test::write_temp;

}  // namespace

// A ship at V in still ice and a ship held still in ice drifting at -V are the same motion
// relative to the ice: the hull's pose in the ice frame is V t in both (0 - (-V t)), its velocity
// over the ice (V, 0, 0). Measured: the means agree to the last bit; asserted to 1e-9.
TEST(IceDrift, StationaryShipInDriftingIceEqualsAShipUnderWayInStillIce) {
    const scenario moving = test::straight_scenario(0.3, 24.0, 12.0);
    scenario held = moving;
    held.manoeuvre = make_stationary();
    held.model.ice_drift = {{0.0}, {-0.3}, {0.0}};
    const run_result a = run_scenario(moving), b = run_scenario(held);
    ASSERT_LT(a.total.X.mean, -50.0);  // breaking ice: a real load to compare
    expect_close(a, b, 1e-9, "straight");
    EXPECT_NEAR(a.channel_width_mean, b.channel_width_mean, 1e-9 * a.channel_width_mean);
}

// The turn: a ship on a 10 m circle at 0.3 m/s in still ice, against a ship that yaws in place at
// the same rate (pose table x = y = 0, psi = omega t) in ice whose drift is minus the circling
// ship's earth velocity, V (cos psi, sin psi), tabulated every step. The ice carries no rotation,
// so the yaw stays the ship's; in the ice frame the held ship's position is -D(t) = the circle's
// p(t) - p(0) (the table's trapezoid offsets differ from the arc by ~(omega dt)^2 R / 12 = 1e-8 m).
TEST(IceDrift, YawingInPlaceInTurningDriftEqualsATurnInStillIce) {
    const double V = 0.3, R = 10.0, T = 50.0, dt = 0.01, omega = V / R;
    scenario turn = test::straight_scenario(V, T, 25.0);
    turn.manoeuvre = make_constant_radius(V, R, 0.0, turn_direction::starboard);
    scenario held = turn;
    held.manoeuvre = make_pose_table({0.0, T}, {pose{0.0, 0.0, 0.0}, pose{0.0, 0.0, omega * T}});
    ice_drift_def d;
    for (int i = 0; i * dt <= T + 1e-9; ++i) {
        const double t = i * dt, psi = omega * t;
        d.t.push_back(t), d.vx.push_back(-V * std::cos(psi)), d.vy.push_back(-V * std::sin(psi));
    }
    held.model.ice_drift = d;
    const run_result a = run_scenario(turn), b = run_scenario(held);
    ASSERT_GT(std::abs(a.total.Y.mean), 10.0);  // a real sway load in the turn
    std::printf("R = 10 m turn: X %.6g / %.6g N, Y %.6g / %.6g N, N %.6g / %.6g N m (still ice / drifting ice)\n",
                a.total.X.mean, b.total.X.mean, a.total.Y.mean, b.total.Y.mean, a.total.N.mean, b.total.N.mean);
    expect_close(a, b, 0.01, "R = 10 m turn");
}

// A drift of zero is still ice: the same loads to the last bit.
TEST(IceDrift, ZeroDriftIsStillIce) {
    const scenario still = test::straight_scenario(0.3, 16.0, 8.0);
    scenario zero = still;
    zero.model.ice_drift = {{0.0, 5.0}, {0.0, 0.0}, {0.0, 0.0}};
    const run_result a = run_scenario(still), b = run_scenario(zero);
    EXPECT_EQ(a.total.X.mean, b.total.X.mean);
    EXPECT_EQ(a.total.Y.mean, b.total.Y.mean);
    EXPECT_EQ(a.total.N.mean, b.total.N.mean);
}

// The channel moves with the ice: the held ship's channel (earth frame) is the moving ship's
// channel moved by the ice's offset, -V t along x.
TEST(IceDrift, TheChannelMovesWithTheIce) {
    const scenario s = test::straight_scenario(0.3, 10.0, 5.0);
    const auto m = make_model(s.model);
    model_def dd = s.model;
    dd.ice_drift = {{0.0}, {-0.3}, {0.0}};
    const auto md = make_model(dd);
    simulation moving(m, s.manoeuvre), held(md, make_stationary());
    for (int k = 0; k < 800; ++k) moving.step(), held.step();
    const vec2 off = held.ice_drift_offset();
    EXPECT_NEAR(off.x, -0.3 * 8.0, 1e-12);
    EXPECT_EQ(off.y, 0.0);
    EXPECT_EQ(held.ice_drift().x, -0.3);
    EXPECT_NEAR(held.channel_area(), moving.channel_area(), 1e-9 * moving.channel_area());
    const auto a = moving.channel(), b = held.channel();
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        ASSERT_EQ(a[i].outer.size(), b[i].outer.size());
        for (std::size_t j = 0; j < a[i].outer.size(); ++j) {
            EXPECT_NEAR(b[i].outer[j].x, a[i].outer[j].x + off.x, 1e-9);
            EXPECT_NEAR(b[i].outer[j].y, a[i].outer[j].y, 1e-9);
        }
    }
    // channel_near takes earth coordinates: around the held ship's bow.
    EXPECT_FALSE(held.channel_near(0.0, 0.0, 0.5).empty());
}

// A host sets the drift between steps: the ice keeps its place and moves on at the new velocity;
// the state carries it (save/restore and the byte buffer continue bit for bit).
TEST(IceDrift, HostDriftIsContinuousAndSavedWithTheState) {
    const scenario s = test::straight_scenario(0.3, 10.0, 5.0);
    const auto m = make_model(s.model);
    simulation sim(m, make_stationary());
    EXPECT_EQ(sim.ice_drift().x, 0.0);
    sim.set_ice_drift(-0.3, 0.0);
    for (int k = 0; k < 300; ++k) sim.step();
    EXPECT_NEAR(sim.ice_drift_offset().x, -0.9, 1e-12);
    sim.set_ice_drift(-0.2, 0.05);
    const simulation_state saved = sim.save_state();
    const std::vector<std::uint8_t> bytes = saved.serialize();
    for (int k = 0; k < 100; ++k) sim.step();
    EXPECT_NEAR(sim.ice_drift_offset().x, -0.9 - 0.2, 1e-12);
    EXPECT_NEAR(sim.ice_drift_offset().y, 0.05, 1e-12);
    const force_breakdown f = sim.forces();
    const vec2 off = sim.ice_drift_offset();
    sim.restore_state(sim.deserialize_state(bytes.data(), bytes.size()));
    EXPECT_NEAR(sim.ice_drift_offset().x, -0.9, 1e-12);  // back at the saved step
    for (int k = 0; k < 100; ++k) sim.step();
    EXPECT_EQ(sim.forces().total.X, f.total.X);
    EXPECT_EQ(sim.forces().total.Y, f.total.Y);
    EXPECT_EQ(sim.ice_drift_offset().x, off.x);
    EXPECT_EQ(sim.ice_drift_offset().y, off.y);
    EXPECT_THROW(sim.set_ice_drift(std::nan(""), 0.0), error);
    EXPECT_THROW(sim.set_ice_drift(30.0, 0.0), error);
}

// A free ship without propulsion, at rest, in ice drifting onto its bow: the ice pushes it astern
// (the work-limited coupling judges the ice power with the velocity over the ice), and it never
// moves faster than the ice.
TEST(IceDrift, AnUnpoweredShipDriftsWithTheIce) {
    scenario s = load_scenario(test::source_path("validation/free/terry_fox_self_propelled_40mm.toml"),
                               {{"manoeuvre.speed", "0"}, {"manoeuvre.rpm", "0"}, {"manoeuvre.duration", "30"}});
    s.model.ice_drift = {{0.0}, {-0.3}, {0.0}};
    s.output.steady_from = 20.0;
    const run_record r = run_scenario_recorded(s);
    const double u_end = r.series.back().state.velocity.u;
    EXPECT_LT(r.result.total.X.mean, -1.0);  // the ice pushes astern
    EXPECT_LT(u_end, -0.01);                 // and the ship moves with it
    // ... and not faster than the ice (over a step the coupling lets it overshoot by rounding only):
    // carried at nearly the ice's speed, the water's drag balanced by the ice at a small relative speed.
    EXPECT_GT(u_end, -0.3 - 1e-6);
}

TEST(IceDrift, BadDriftTablesNameTheFileAndLine) {
    const std::string ok = write_temp("ihi_drift_ok.csv", "t_s,speed_mps,direction_deg\n0,0.1,180\n60,0.1,90\n");
    const ice_drift_def d = load_ice_drift_table(ok);
    ASSERT_EQ(d.t.size(), 2u);
    EXPECT_NEAR(d.vx[0], -0.1, 1e-15);  // towards 180 deg: -x
    EXPECT_NEAR(d.vy[1], 0.1, 1e-15);   // towards 90 deg: +y
    const std::string back = write_temp("ihi_drift_back.csv", "t_s,vx_mps,vy_mps\n0,0,0\n5,0.1,0\n4,0.1,0\n");
    EXPECT_NE(message_of([&] { load_ice_drift_table(back); }).find(back + ":4:"), std::string::npos)
        << message_of([&] { load_ice_drift_table(back); });
    EXPECT_NE(message_of([&] { load_ice_drift_table(back); }).find("strictly increasing"), std::string::npos);
    const std::string head = write_temp("ihi_drift_head.csv", "t,vx,vy\n0,0,0\n");
    EXPECT_NE(message_of([&] { load_ice_drift_table(head); }).find("allowed: t_s,vx_mps,vy_mps | t_s,speed_mps,direction_deg"),
              std::string::npos);
    const std::string fast = write_temp("ihi_drift_fast.csv", "t_s,vx_mps,vy_mps\n0,25,0\n");
    EXPECT_NE(message_of([&] { load_ice_drift_table(fast); }).find("speed <= 20 m/s"), std::string::npos);
    // In a scenario: one of the two keys, and no drift in open water.
    const std::string base = test::source_path("validation/ice_field/stationary_drift_v030.toml");
    EXPECT_NE(message_of([&] { load_scenario(base, {{"ice_field.drift_table", "\"x.csv\""}}); }).find("given with drift_table"),
              std::string::npos);
    EXPECT_NE(message_of([&] { load_scenario(base, {{"ice_field.drift_velocity_mps", "[1.0]"}}); }).find("expected [vx, vy]"),
              std::string::npos);
    EXPECT_NE(message_of([&] {
                  load_scenario(base, {{"ice_field.drift_velocty_mps", "[1.0, 0.0]"}});
              })
                  .find("unknown key (allowed: channel_file, channel_track_m, channel_width_m, drift_table, "
                        "drift_velocity_mps, grid, ice_edge_m, old_channel, open_water, random, region)"),
              std::string::npos);
    model_def m = test::straight_scenario().model;
    m.ice_drift = {{0.0, 1.0}, {0.0}, {0.0, 0.0}};
    EXPECT_NE(message_of([&] { make_model(m); }).find("ice_field.drift: 2 times, 1 x"), std::string::npos);
}

// The scenario files of validation/ice_field: the held ship equals straight_v030 (the file
// reader's path to the same invariance), and in the turned drift the ice comes from port, so the
// sway load pushes to starboard and exceeds the surge load.
TEST(IceDrift, ScenarioFilesOfTheValidationFolder) {
    const run_result held = run_scenario(load_scenario(test::source_path("validation/ice_field/stationary_drift_v030.toml")));
    const run_result moving = run_scenario(load_scenario(test::source_path("validation/terry_fox/straight_v030.toml")));
    expect_close(moving, held, 1e-9, "stationary_drift_v030 vs straight_v030");
    const run_result turned = run_scenario(load_scenario(test::source_path("validation/ice_field/station_keeping_drift_turn.toml")));
    EXPECT_GT(turned.total.Y.mean, 0.0);
    EXPECT_GT(turned.total.Y.mean, 5.0 * std::abs(turned.total.X.mean));
    // The escort case: past the icebreaker's channel, the straight-ahead resistance again.
    const run_result escort = run_scenario(load_scenario(test::source_path("validation/ice_field/escort_channel.toml")));
    EXPECT_NEAR(escort.total.X.mean, moving.total.X.mean, 0.02 * std::abs(moving.total.X.mean));
}

// Existing channels (docs/model.md §2.5): open water from t = 0.
TEST(ExistingChannel, FollowingAPreviousRunsChannelBreaksNothingUntilItsEnd) {
    const scenario first = test::straight_scenario(0.3, 24.0, 12.0);
    const fs::path dir = test::test_dir() / "ihi_first_ship";
    const run_result a = run_scenario_to_directory(first, dir.string());
    scenario second = first;
    second.duration = 30.0;  // and on, 1.8 m into intact ice beyond the old channel
    second.model.initial_channel.existing = load_channel_file((dir / "channel.json").string());
    const run_record b = run_scenario_recorded(second);
    // The first ship's channel ends where its waterline was last absorbed, less than one update
    // distance (0.5 segment, 0.03 m, 0.1 s) behind its final position: up to then, nothing.
    std::size_t zero = 0, after = 0;
    for (const run_sample& r : b.series) {
        if (r.t <= 24.0 - 0.2) {
            EXPECT_EQ(r.forces.total.X, 0.0) << "t = " << r.t;
            EXPECT_EQ(r.forces.total.Y, 0.0) << "t = " << r.t;
            ++zero;
        } else if (r.forces.breaking.X != 0.0) {
            // Past the old channel's end the bow meets intact ice and breaks at once at the
            // steady straight-ahead load of the first run (the bow's edge is the same).
            EXPECT_NEAR(r.forces.breaking.X, a.breaking.X.mean, 1e-6 * std::abs(a.breaking.X.mean)) << "t = " << r.t;
            ++after;
        }
    }
    EXPECT_GT(zero, 2300u);
    EXPECT_GT(after, 0u);
}

// A channel saved at any step (save_channel_file): ship A runs to step 1500 (t = 15 s) and saves
// its channel; ship B starts where A started, on A's track, with that channel as its existing
// channel. What is equal: B's hull is inside A's channel until it reaches the waterline A last
// absorbed (at most one update distance, 0.5 segment = 0.03 m, behind A's pose at step 1500), so B
// has exactly zero loads up to 0.2 s before t = 15 s; from there it breaks A's edge, and once it has
// met intact ice its breaking load is A's straight-ahead breaking load at once (the bow meets the
// same edge as A did; within 1e-6). The file carries the time and step, and reads back to A's
// channel() point for point.
TEST(ExistingChannel, AChannelSavedAtAnyStepIsFollowedWithoutLoadsAndReadBack) {
    const scenario s = test::straight_scenario(0.3, 24.0, 12.0);
    const auto m = make_model(s.model);
    simulation a(m, s.manoeuvre);
    for (int k = 0; k < 1500; ++k) a.step();
    const std::string path = (test::test_dir() / "ihi_saved_channel_k1500.json").string();
    save_channel_file(a, path);
    // No temporary file is left beside it (PATH.incomplete-PID-N).
    for (const auto& e : fs::directory_iterator(test::test_dir()))
        EXPECT_EQ(e.path().filename().string().rfind("ihi_saved_channel_k1500.json.incomplete", 0), std::string::npos);
    std::ifstream in(path);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("\"step\": 1500"), std::string::npos);
    EXPECT_NE(text.find("\"t_s\": 15"), std::string::npos);
    double t_s = 0.0;
    long long step = 0;
    const std::vector<ring> rings = load_channel_file(path, t_s, step);
    EXPECT_EQ(step, 1500);
    EXPECT_EQ(t_s, a.time());
    const auto ch = a.channel();
    ASSERT_EQ(rings.size(), ch.size());
    for (std::size_t i = 0; i < ch.size(); ++i) {
        ASSERT_EQ(rings[i].size(), ch[i].outer.size());
        for (std::size_t j = 0; j < rings[i].size(); ++j) {
            EXPECT_EQ(rings[i][j].x, ch[i].outer[j].x);  // JSON numbers read back to the same doubles
            EXPECT_EQ(rings[i][j].y, ch[i].outer[j].y);
        }
    }
    // Ship A's steady breaking load straight ahead (from t = 12 s).
    double a_break = 0.0;
    std::size_t na = 0;
    simulation ref(m, s.manoeuvre);
    for (int k = 0; k < 1500; ++k) {
        ref.step();
        if (ref.time() >= 12.0) a_break += ref.forces().breaking.X, ++na;
    }
    a_break /= static_cast<double>(na);
    scenario second = s;
    second.model.initial_channel.existing = rings;
    const run_record b = run_scenario_recorded(second);
    std::size_t zero = 0, after = 0;
    for (const run_sample& r : b.series) {
        if (r.t <= 15.0 - 0.2) {
            EXPECT_EQ(r.forces.total.X, 0.0) << "t = " << r.t;
            EXPECT_EQ(r.forces.total.N, 0.0) << "t = " << r.t;
            ++zero;
        } else if (r.t > 16.0 && r.t < 20.0) {
            EXPECT_NEAR(r.forces.breaking.X, a_break, 1e-6 * std::abs(a_break)) << "t = " << r.t;
            ++after;
        }
    }
    EXPECT_GT(zero, 1400u);
    EXPECT_GT(after, 300u);
    // An unwritable path: an io_error naming it, and nothing left behind.
    const std::string bad = (test::test_dir() / "no_such_dir" / "c.json").string();
    EXPECT_NE(message_of([&] { save_channel_file(a, bad); }).find(bad), std::string::npos);
}

TEST(ExistingChannel, AShipInAChannelWiderThanItsBeamBreaksNothingAndBreaksAgainBeyondIt) {
    scenario s = test::straight_scenario(0.3, 60.0, 12.0);
    const double B = make_model(s.model)->max_beam(), L = s.model.hull.length;
    s.model.initial_channel.existing = channel_along_track({{-10.0, 0.0}, {8.0, 0.0}}, 1.5 * B);
    const run_record r = run_scenario_recorded(s);
    const run_result still = run_scenario(test::straight_scenario(0.3, 60.0, 20.0));
    // The stem (1.9 m ahead of the centre of mass) leaves the channel's rounded end
    // (8 m + 0.75 B) at x = 6.7 m, t = 22.4 s: nothing before, the straight-ahead load one
    // waterline length later.
    double late = 0.0;
    std::size_t n = 0;
    for (const run_sample& q : r.series) {
        if (q.state.pose.x + 1.9 < 8.0) {
            EXPECT_EQ(q.forces.total.X, 0.0) << "t = " << q.t;
        }
        if (q.state.pose.x - L > 8.0 + B) late += q.forces.total.X, ++n;
    }
    ASSERT_GT(n, 100u);
    EXPECT_NEAR(late / static_cast<double>(n), still.total.X.mean, 0.02 * std::abs(still.total.X.mean));
    EXPECT_THROW(channel_along_track({}, 1.0), error);
    EXPECT_THROW(channel_along_track({{0.0, 0.0}}, 0.0), error);
}

TEST(ExistingChannel, BadChannelFilesAreRefusedWithTheReason) {
    const std::string notjson = write_temp("ihi_ch_bad.json", "{ nope");
    EXPECT_NE(message_of([&] { load_channel_file(notjson); }).find("not a channel.json of ihi"), std::string::npos);
    const std::string other = write_temp("ihi_ch_other.json", "{\"a\": 1}");
    EXPECT_NE(message_of([&] { load_channel_file(other); }).find("expected an object with \"frame\""), std::string::npos);
    const std::string holes = write_temp(
        "ihi_ch_holes.json",
        "{\"frame\": \"earth\", \"channel\": [{\"outer\": [[0,0],[4,0],[4,4],[0,4]], \"holes\": [[[1,1],[1,2],[2,2],[2,1]]]}]}");
    EXPECT_NE(message_of([&] { load_channel_file(holes); }).find("1 island(s) of intact ice"), std::string::npos);
    model_def m = test::straight_scenario().model;
    m.initial_channel.existing = {{{0.0, 0.0}, {1.0, 1.0}, {1.0, 0.0}, {0.0, 1.0}}};  // a bow tie
    EXPECT_NE(message_of([&] { make_model(m); }).find("ice_field.channel: polygon 1 of 1"), std::string::npos);
    m.initial_channel.existing = channel_along_track({{0.0, 0.0}, {5000.0, 0.0}}, 1000.0);  // km for m
    EXPECT_NE(message_of([&] { make_model(m); }).find("allowed: up to 100000"), std::string::npos);
}

// An open-water region (a lead across the track, [[ice_field.open_water]]): no ice loads while the
// waterline is inside it, and beyond its far edge the bow breaks into level ice again, with the
// straight-ahead resistance one waterline length later (within 2 %).
TEST(OpenWaterRegion, ALeadAcrossTheTrackHasNoLoadsAndTheIceBeyondItBreaksAsBefore) {
    const std::string lead = write_temp("ihi_lead.toml", R"(name = "lead"
[ship]
hull = ")" + test::source_path("hulls/terry_fox_model.toml") + R"("
[ice]
thickness = 0.040
flexural_strength = 31.5e3
[ice_field]
[[ice_field.open_water]]
polygon_m = [[6.0, -20.0], [10.0, -20.0], [10.0, 20.0], [6.0, 20.0]]
[manoeuvre]
type = "straight"
speed = 0.3
duration = 60.0
[simulation]
dt = 0.01
[output]
steady_from = 50.0
)");
    const scenario s = load_scenario(lead);
    ASSERT_EQ(s.model.initial_channel.existing.size(), 1u);
    const run_record r = run_scenario_recorded(s);
    const run_result still = run_scenario(test::straight_scenario(0.3, 60.0, 20.0));
    const double L = s.model.hull.length;
    double late = 0.0;
    std::size_t inside = 0, n = 0;
    for (const run_sample& q : r.series) {
        const double stem = q.state.pose.x + 1.9, stern = q.state.pose.x - 1.85;
        if (stern > 6.0 + 0.05 && stem < 10.0 - 0.05) {  // the whole hull in the lead
            EXPECT_EQ(q.forces.total.X, 0.0) << "t = " << q.t;
            ++inside;
        }
        if (stern > 10.0 + L) late += q.forces.total.X, ++n;
    }
    EXPECT_GT(inside, 10u);
    ASSERT_GT(n, 100u);
    EXPECT_NEAR(late / static_cast<double>(n), still.total.X.mean, 0.02 * std::abs(still.total.X.mean));
    EXPECT_NE(message_of([&] { load_scenario(lead, {{"ice_field.open_water", "[{polygon_m = [[0.0, 0.0], [1.0, 1.0]]}]"}}); })
                  .find("three points or more"),
              std::string::npos);
}

// Ice regions (docs/model.md §2.6). A region covering the whole track with the ice of [ice] is
// that ice: the same loads to the last bit (the pieces use constants computed from equal ice).
TEST(IceRegion, ARegionWithTheSameIceEverywhereIsUniformIceBitForBit) {
    const scenario uniform = test::straight_scenario(0.3, 16.0, 8.0);
    scenario field = uniform;
    field.model.ice_regions = {{ring{{-100.0, -100.0}, {100.0, -100.0}, {100.0, 100.0}, {-100.0, 100.0}}, uniform.model.ice}};
    const run_result a = run_scenario(uniform), b = run_scenario(field);
    EXPECT_EQ(a.total.X.mean, b.total.X.mean);
    EXPECT_EQ(a.breaking.X.mean, b.breaking.X.mean);
    EXPECT_EQ(a.buoyancy.X.mean, b.buoyancy.X.mean);
}

// A ship crossing from 20 mm into 40 mm ice at x = 10 m: before the stem reaches the boundary its
// breaking load is the 20 mm straight-ahead value, and once the stern is half a waterline length
// past it (every contact of the bow and shoulders in the thick ice) the 40 mm value (asserted
// within 2 %; measured equal to 6 digits). The buoyancy too: its strips take each piece's ice and
// the bottom friction the ice of the pieces that cover the bottom (before the fix the bottom kept
// the 20 mm p_b in the 40 mm region: -12.23 N against -12.50 N with it).
TEST(IceRegion, AShipCrossingIntoThickerIceTakesItsLoadsWithinAWaterlineLength) {
    scenario thin = test::straight_scenario(0.3, 70.0, 20.0);
    thin.model.ice.thickness = 0.020;
    scenario thick = thin;
    thick.model.ice.thickness = 0.040;
    scenario step = thin;
    ice_def i40 = thin.model.ice;
    i40.thickness = 0.040;
    step.model.ice_regions = {{ring{{10.0, -50.0}, {200.0, -50.0}, {200.0, 50.0}, {10.0, 50.0}}, i40}};
    const run_record r = run_scenario_recorded(step);
    const run_result a = run_scenario(thin), b = run_scenario(thick);
    const double L = step.model.hull.length;
    double before = 0.0, after = 0.0, buoy_before = 0.0, buoy_after = 0.0;
    std::size_t nb = 0, na = 0;
    for (const run_sample& q : r.series) {
        const double stem = q.state.pose.x + 1.9, stern = q.state.pose.x - 1.85;
        if (q.t >= 20.0 && stem < 10.0) before += q.forces.breaking.X, buoy_before += q.forces.buoyancy.X, ++nb;
        if (stern > 10.0 + 0.5 * L) after += q.forces.breaking.X, buoy_after += q.forces.buoyancy.X, ++na;
    }
    ASSERT_GT(nb, 100u);
    ASSERT_GT(na, 100u);
    std::printf("breaking X: 20 mm %.6g / step before %.6g N; 40 mm %.6g / step after %.6g N\n", a.breaking.X.mean,
                before / static_cast<double>(nb), b.breaking.X.mean, after / static_cast<double>(na));
    EXPECT_NEAR(before / static_cast<double>(nb), a.breaking.X.mean, 0.02 * std::abs(a.breaking.X.mean));
    EXPECT_NEAR(after / static_cast<double>(na), b.breaking.X.mean, 0.02 * std::abs(b.breaking.X.mean));
    std::printf("buoyancy X: 20 mm %.6g / step before %.6g N; 40 mm %.6g / step after %.6g N\n", a.buoyancy.X.mean,
                buoy_before / static_cast<double>(nb), b.buoyancy.X.mean, buoy_after / static_cast<double>(na));
    EXPECT_NEAR(buoy_before / static_cast<double>(nb), a.buoyancy.X.mean, 0.005 * std::abs(a.buoyancy.X.mean));
    EXPECT_NEAR(buoy_after / static_cast<double>(na), b.buoyancy.X.mean, 0.005 * std::abs(b.buoyancy.X.mean));
}

TEST(IceRegion, OverlappingRegionsAreRefused) {
    model_def m = test::straight_scenario().model;
    const ring a{{0.0, 0.0}, {10.0, 0.0}, {10.0, 10.0}, {0.0, 10.0}}, b{{5.0, 5.0}, {15.0, 5.0}, {15.0, 15.0}, {5.0, 15.0}},
        c{{10.0, 0.0}, {20.0, 0.0}, {20.0, 10.0}, {10.0, 10.0}};
    m.ice_regions = {{a, m.ice}, {b, m.ice}};
    EXPECT_NE(message_of([&] { make_model(m); }).find("ice_field.region[2] overlaps ice_field.region[1]"), std::string::npos);
    m.ice_regions = {{a, m.ice}, {c, m.ice}};  // sharing an edge: adjacent, not overlapping
    EXPECT_NO_THROW(make_model(m));
    m.options.breaking_process = breaking_process_kind::cusp_cycle;  // regions work with the cusp cycle too
    EXPECT_NO_THROW(make_model(m));
}

// The cusp cycle in ice regions (docs/model.md §2.6, §3.10): each contact breaks with the ice at
// its middle and its broken piece clears and buoys with that ice.
namespace {

scenario cusp_run(double thickness, double duration, unsigned seed) {
    scenario s = test::straight_scenario(0.3, duration, 15.0);
    s.model.options.breaking_process = breaking_process_kind::cusp_cycle;
    s.model.options.cusp_scatter = 0.29;
    s.model.options.cusp_seed = seed;
    s.model.ice.thickness = thickness;
    return s;
}

// 40 mm ice ahead of x = 11 m (the rest 20 mm).
constexpr double boundary_x = 11.0;
void add_thick_region(scenario& s) {
    ice_def i40 = s.model.ice;
    i40.thickness = 0.040;
    s.model.ice_regions = {{ring{{boundary_x, -50.0}, {300.0, -50.0}, {300.0, 50.0}, {boundary_x, 50.0}}, i40}};
}

double window_mean(const run_record& r, double t0, double t1) {
    double sum = 0.0;
    std::size_t n = 0;
    for (const run_sample& q : r.series)
        if (q.t >= t0 && q.t < t1) sum += q.forces.breaking.X, ++n;
    return n ? sum / static_cast<double>(n) : std::nan("");
}

}  // namespace

// A region over everything with the ice of [ice]: the cusp cycle gives the loads and the events of
// uniform ice to the last bit (the contacts and pieces use constants computed from equal ice).
TEST(IceRegion, CuspCycleInARegionWithTheSameIceIsUniformIceBitForBit) {
    const scenario uniform = cusp_run(0.040, 16.0, 7);
    scenario field = uniform;
    field.model.ice_regions = {
        {ring{{-100.0, -100.0}, {100.0, -100.0}, {100.0, 100.0}, {-100.0, 100.0}}, uniform.model.ice}};
    const auto ma = make_model(uniform.model), mb = make_model(field.model);
    simulation a(ma, uniform.manoeuvre), b(mb, field.manoeuvre);
    std::size_t events = 0;
    for (int k = 0; k < 1600; ++k) {
        a.step(), b.step();
        ASSERT_EQ(a.forces().total.X, b.forces().total.X) << "step " << k + 1;
        ASSERT_EQ(a.forces().breaking.Y, b.forces().breaking.Y) << "step " << k + 1;
        ASSERT_EQ(a.forces().clearing.X, b.forces().clearing.X) << "step " << k + 1;
        ASSERT_EQ(a.forces().buoyancy.X, b.forces().buoyancy.X) << "step " << k + 1;
        ASSERT_EQ(a.breaking_events().size(), b.breaking_events().size()) << "step " << k + 1;
        events += a.breaking_events().size();
    }
    EXPECT_GT(events, 50u);
    EXPECT_EQ(a.channel_area(), b.channel_area());
}

// Crossing from 20 mm into 40 mm ice at x = 11 m with the cusp cycle (scattered R, CoV 0.29).
// Before any contact reaches the boundary the run is the uniform 20 mm run step for step (the
// regions change nothing outside them; the contacts lie on the waterline, behind the stem), so its
// breaking mean before the stem reaches x = 11 m is the 20 mm run's exactly. Once the stern is half
// a waterline length past the boundary every contact breaks 40 mm ice: the breaking mean over that
// window (t = 48 ... 65 s) is the uniform 40 mm run's over the same window, within the scatter of
// such window means between seeds (measured here from the 40 mm runs themselves). Measured over
// seeds 1-6: before, the 20 mm means exactly (-58.5 ... -65.6 N); after, -159.9 N against -163.5 N
// (2.2 %), a window scatter of 8.8 N per seed, so the difference is 0.7 of its standard error
// 8.8 sqrt(2 / 6) = 5.1 N (asserted: within 3 of them, 15.3 N).
TEST(IceRegion, CuspCycleCrossingIntoThickerIceBreaksEachIceAsUniformIce) {
    const auto hull = make_model(cusp_run(0.020, 1.0, 1).model);
    const double L = hull->def().hull.length, stem = hull->x_fore(), stern = -hull->x_aft(), V = 0.3;
    const double t_before = (boundary_x - stem) / V;            // ~30.3 s: the stem at the boundary
    const double t_after = (boundary_x + 0.5 * L + stern) / V;  // ~48 s: the stern half a waterline length past it
    const double t_end = 65.0;
    std::vector<double> after_step, after_thick;
    for (unsigned seed : {1u, 2u, 3u, 4u, 5u, 6u}) {
        scenario step = cusp_run(0.020, t_end, seed);
        add_thick_region(step);
        const run_record r = run_scenario_recorded(step);
        const run_record thin = run_scenario_recorded(cusp_run(0.020, t_before, seed));
        const run_record thick = run_scenario_recorded(cusp_run(0.040, t_end, seed));
        ASSERT_GT(thin.series.size(), 2900u);
        std::size_t same = 0;
        for (std::size_t i = 0; i < thin.series.size() && i < r.series.size(); ++i) {
            if (thin.series[i].state.pose.x + stem >= boundary_x) break;
            ASSERT_EQ(r.series[i].forces.breaking.X, thin.series[i].forces.breaking.X)
                << "seed " << seed << ", t = " << r.series[i].t;
            ASSERT_EQ(r.series[i].forces.total.X, thin.series[i].forces.total.X)
                << "seed " << seed << ", t = " << r.series[i].t;
            ++same;
        }
        EXPECT_GT(same, 3000u);
        EXPECT_EQ(window_mean(r, 15.0, t_before), window_mean(thin, 15.0, t_before));
        after_step.push_back(window_mean(r, t_after, t_end + 1.0));
        after_thick.push_back(window_mean(thick, t_after, t_end + 1.0));
        std::printf(
            "seed %u: breaking X before %.4g N (20 mm %.4g N); after %.4g N (40 mm same window %.4g N, 40 mm 15-65 s "
            "%.4g N)\n",
            seed, window_mean(r, 15.0, t_before), window_mean(thin, 15.0, t_before), after_step.back(),
            after_thick.back(), window_mean(thick, 15.0, t_end + 1.0));
    }
    auto mean = [](const std::vector<double>& v) {
        double m = 0.0;
        for (double x : v) m += x / static_cast<double>(v.size());
        return m;
    };
    auto sd = [&](const std::vector<double>& v) {
        const double m = mean(v);
        double s2 = 0.0;
        for (double x : v) s2 += (x - m) * (x - m) / static_cast<double>(v.size() - 1);
        return std::sqrt(s2);
    };
    const double n = static_cast<double>(after_step.size());
    // Scatter of one seed's window mean (from the uniform 40 mm runs); the difference of the two
    // seed-averaged means has the standard error sigma sqrt(2 / n): asserted within 3 of them.
    const double sigma = sd(after_thick);
    std::printf("after the boundary: step %.4g N, 40 mm %.4g N; window scatter %.3g N (%zu seeds)\n", mean(after_step),
                mean(after_thick), sigma, after_step.size());
    EXPECT_GT(sigma, 0.0);
    EXPECT_NEAR(mean(after_step), mean(after_thick), 3.0 * sigma * std::sqrt(2.0 / n));
    // ... and the 40 mm ice breaks at clearly more than the 20 mm (a real change across the boundary).
    EXPECT_LT(mean(after_step),
              1.5 * window_mean(run_scenario_recorded(cusp_run(0.020, t_end, 1)), t_after, t_end + 1.0));
}

// A state saved with the bow just before the boundary, restored from bytes into a new simulation,
// continues bit for bit across it (the broken pieces keep their ice, broken_piece::ice); a state
// of format 4 (zero padding where format 5 names the pieces' ice) reads as the simulation's ice,
// older formats are refused with the formats this library reads.
TEST(IceRegion, CuspCycleStatesRestoreBitIdenticallyAcrossTheBoundary) {
    scenario s = cusp_run(0.020, 60.0, 3);
    add_thick_region(s);
    const auto m = make_model(s.model);
    simulation a(m, s.manoeuvre);
    while (a.state().pose.x + m->x_fore() < boundary_x - 0.1) a.step();
    const std::vector<std::uint8_t> bytes = a.save_state().serialize();
    simulation b(m, s.manoeuvre);
    b.restore_state(b.deserialize_state(bytes.data(), bytes.size()));
    std::size_t events = 0;
    for (int k = 0; k < 2500; ++k) {  // 7.5 m: the bow and shoulders well into the 40 mm ice
        a.step(), b.step();
        ASSERT_EQ(a.forces().total.X, b.forces().total.X) << "step " << a.step_index();
        ASSERT_EQ(a.forces().total.Y, b.forces().total.Y) << "step " << a.step_index();
        ASSERT_EQ(a.forces().clearing.X, b.forces().clearing.X) << "step " << a.step_index();
        ASSERT_EQ(a.forces().buoyancy.X, b.forces().buoyancy.X) << "step " << a.step_index();
        ASSERT_EQ(a.breaking_events().size(), b.breaking_events().size());
        events += a.breaking_events().size();
        if (k == 1200) {  // a second round trip, with pieces of both ices alive
            const auto mid = a.save_state().serialize();
            b.restore_state(b.deserialize_state(mid.data(), mid.size()));
            ASSERT_EQ(b.save_state().serialize(), mid);
        }
    }
    EXPECT_GT(events, 100u);
    // Format 4: the same bytes but the format number (no piece was in the region at the save).
    std::vector<std::uint8_t> old = bytes;
    const std::uint32_t four = 4, three = 3;
    std::memcpy(old.data() + 4, &four, 4);
    simulation c(m, s.manoeuvre), d(m, s.manoeuvre);
    c.restore_state(c.deserialize_state(old.data(), old.size()));
    d.restore_state(d.deserialize_state(bytes.data(), bytes.size()));
    for (int k = 0; k < 300; ++k) {
        c.step(), d.step();
        ASSERT_EQ(c.forces().total.X, d.forces().total.X) << "step " << c.step_index();
    }
    std::memcpy(old.data() + 4, &three, 4);
    EXPECT_NE(message_of([&] {
                  c.deserialize_state(old.data(), old.size());
              }).find("state format 3 (this library reads formats 4 to 5)"),
              std::string::npos);
}

// An arbitrary initial ice edge ([ice_field] ice_edge_m, docs/model.md §2.2): open water on the side
// of the ship's start. A ship on a heading of 30 deg (so the edge is slanted in the earth frame),
// the edge a straight polyline across its course d = 0.3 m ahead of its stem: the run is the run
// with the straight edge at the stem delayed by d / V = 1 s = 100 steps of 0.01 s. The channel
// absorbs the waterline every step (channel_update_distance = 0), so both runs absorb at the same
// places relative to their edges; what differs is where the tiles cut the channel (the edges lie
// elsewhere in the tile grid), a rounding-level difference: asserted within 1e-5 of the mean
// resistance at every step. Before the stem reaches the edge the loads are exactly zero.
TEST(IceEdge, ASlantedStraightEdgeIsTheStraightEdgeResultDelayedByTheDistanceOverTheSpeed) {
    const double psi0 = units::pi / 6.0, V = 0.3, d = 0.3, dt = 0.01;
    scenario a = test::straight_scenario(V, 20.0, 10.0);
    a.manoeuvre = make_straight(V, pose{0.0, 0.0, psi0});
    a.model.options.channel_update_distance = 0.0;
    a.model.options.channel_update_min_distance = 0.0;
    const double stem = make_model(a.model)->x_fore();
    const vec2 u{std::cos(psi0), std::sin(psi0)}, n{-std::sin(psi0), std::cos(psi0)};
    const vec2 q{(stem + d) * u.x, (stem + d) * u.y};  // on the course, d ahead of the stem
    scenario b = a;
    b.duration = a.duration + d / V;
    b.model.initial_channel.ice_edge = {{q.x - 20.0 * n.x, q.y - 20.0 * n.y}, {q.x + 20.0 * n.x, q.y + 20.0 * n.y}};
    const run_record ra = run_scenario_recorded(a), rb = run_scenario_recorded(b);
    const auto shift = static_cast<std::size_t>(std::lround(d / (V * dt)));
    ASSERT_EQ(shift, 100u);
    ASSERT_EQ(rb.series.size(), ra.series.size() + shift);
    const double scale = std::abs(ra.result.total.X.mean);
    ASSERT_GT(scale, 50.0);
    double worst = 0.0;
    for (std::size_t k = 0; k < shift - 1; ++k) {
        EXPECT_EQ(rb.series[k].forces.total.X, 0.0) << "t = " << rb.series[k].t;  // open water before the edge
        EXPECT_EQ(rb.series[k].forces.total.N, 0.0) << "t = " << rb.series[k].t;
    }
    for (std::size_t k = 0; k < ra.series.size(); ++k) {
        const force_breakdown &fa = ra.series[k].forces, &fb = rb.series[k + shift].forces;
        worst = std::max({worst, std::abs(fa.total.X - fb.total.X), std::abs(fa.total.Y - fb.total.Y),
                          std::abs(fa.total.N - fb.total.N) / make_model(a.model)->def().hull.length});
    }
    std::printf("slanted edge: worst step difference %.3g N against a mean resistance of %.4g N\n", worst, scale);
    EXPECT_LT(worst, 1e-5 * scale);  // measured: 2.6e-4 N of 103 N (2.5e-6)
}

// A notch in the edge (a recess of open water 1.5 beams wide, 3 m deep, along the track): no loads
// while the hull is in it, the straight-ahead breaking once the stem passes its end.
TEST(IceEdge, ANotchedEdgeHasNoLoadsInTheNotch) {
    scenario s = test::straight_scenario(0.3, 20.0, 10.0);
    const auto m = make_model(s.model);
    const double xe = m->x_fore(), w = 1.5 * m->max_beam(), D = 3.0;
    s.model.initial_channel.ice_edge = {{xe, -30.0},       {xe, -0.5 * w}, {xe + D, -0.5 * w},
                                        {xe + D, 0.5 * w}, {xe, 0.5 * w},  {xe, 30.0}};
    const run_record r = run_scenario_recorded(s);
    std::size_t inside = 0, breaking = 0;
    for (const run_sample& q : r.series) {
        const double stem = q.state.pose.x + xe;
        if (stem < xe + D - 0.01) {
            EXPECT_EQ(q.forces.total.X, 0.0) << "t = " << q.t;
            EXPECT_EQ(q.forces.total.Y, 0.0) << "t = " << q.t;
            ++inside;
        } else if (stem > xe + D + 0.05 && q.forces.breaking.X < 0.0) {
            ++breaking;
        }
    }
    EXPECT_GT(inside, 950u);    // 3 m at 0.3 m/s: 10 s
    EXPECT_GT(breaking, 900u);  // and breaking from there on
}

TEST(IceEdge, BadEdgesAreRefusedWithTheReason) {
    scenario s = test::straight_scenario(0.3, 5.0, 2.0);
    auto msg_of_run = [&](const std::vector<vec2>& edge) {
        scenario t = s;
        t.model.initial_channel.ice_edge = edge;
        return message_of([&] { run_scenario(t); });
    };
    // The start (the origin) on the edge.
    EXPECT_NE(msg_of_run({{0.0, -5.0}, {0.0, 5.0}}).find("the ship's start (0, 0) lies on segment 1"),
              std::string::npos);
    // A polyline that crosses itself; one whose first segment, extended, runs into its last.
    EXPECT_NE(msg_of_run({{5.0, -5.0}, {5.0, 5.0}, {7.0, 0.0}, {3.0, 0.0}}).find("segments 1 and 3 cross or touch"),
              std::string::npos);
    EXPECT_NE(msg_of_run({{5.0, 0.0}, {6.0, 0.0}, {6.0, 2.0}, {4.0, 2.0}, {4.0, -3.0}})
                  .find("extended to infinity crosses itself"),
              std::string::npos);
    EXPECT_NE(msg_of_run({{5.0, 0.0}}).find("1 point(s)"), std::string::npos);
    scenario g = s;
    g.model.initial_channel.ice_edge = {{3.0, -5.0}, {3.0, 5.0}};
    g.model.initial_channel.edge_gap = 1.0;
    EXPECT_NE(message_of([&] { make_model(g.model); }).find("given with channel.edge_gap"), std::string::npos);
    // In a scenario: the file and key.
    const std::string base = test::source_path("validation/ice_field/stationary_drift_v030.toml");
    const std::string m = message_of([&] { load_scenario(base, {{"ice_field.ice_edge_m", "[[1.0, 2.0]]"}}); });
    EXPECT_NE(m.find("ice_field.ice_edge_m: 1 point(s) (allowed: [[x, y], ...] in metres, earth frame, two points or more)"),
              std::string::npos)
        << m;
    EXPECT_NE(m.find("stationary_drift_v030.toml"), std::string::npos) << m;
}

// Gridded ice (docs/model.md §2.7). -------------------------------------------------------------

namespace {

// A grid of nx x ny nodes from (x0, y0) at spacing (dx, dy), every node `ice`.
ice_grid_def uniform_grid(const ice_def& ice, double x0, double y0, double dx, double dy, std::size_t nx,
                          std::size_t ny, ice_interpolation in) {
    ice_grid_def g;
    g.x0 = x0, g.y0 = y0, g.dx = dx, g.dy = dy, g.nx = nx, g.ny = ny;
    g.nodes.assign(nx * ny, ice);
    g.interpolation = in;
    return g;
}

// Every step's loads of two recorded runs equal to the last bit.
void expect_same_loads(const run_record& a, const run_record& b) {
    ASSERT_EQ(a.series.size(), b.series.size());
    for (std::size_t i = 0; i < a.series.size(); ++i) {
        const force_breakdown &p = a.series[i].forces, &q = b.series[i].forces;
        ASSERT_EQ(p.breaking.X, q.breaking.X) << "t = " << a.series[i].t;
        ASSERT_EQ(p.total.X, q.total.X) << "t = " << a.series[i].t;
        ASSERT_EQ(p.total.Y, q.total.Y) << "t = " << a.series[i].t;
        ASSERT_EQ(p.total.N, q.total.N) << "t = " << a.series[i].t;
    }
}

}  // namespace

// A grid of the [ice] values everywhere is uniform ice, bit for bit, for either interpolation:
// the nearest node's constants are computed from equal ice, and bilinear's a + t (b - a) is a.
TEST(IceGrid, AGridOfTheIceOfIceEverywhereIsUniformIceBitForBit) {
    const scenario uniform = test::straight_scenario(0.3, 12.0, 6.0);
    const run_record a = run_scenario_recorded(uniform);
    for (ice_interpolation in : {ice_interpolation::bilinear, ice_interpolation::nearest}) {
        scenario field = uniform;
        field.model.ice_grid = uniform_grid(uniform.model.ice, -10.0, -7.0, 0.7, 0.9, 40, 16, in);
        const run_record b = run_scenario_recorded(field);
        ASSERT_LT(a.result.total.X.mean, -50.0);
        expect_same_loads(a, b);
    }
}

// The lookup by hand on a 3 x 2 grid of thickness (x0 = 0, dx = 2; y0 = 0, dy = 4):
//   y = 0: 0.02, 0.04, 0.06 m;  y = 4: 0.03, 0.05, 0.07 m.
// Bilinear at (1, 1): x halfway (u = 0.5), y a quarter (v = 0.25):
//   lower 0.03, upper 0.04 -> 0.03 + 0.25 x 0.01 = 0.0325 m.
// Nearest at (1.1, 1): node (2, 0) -> 0.04 m; at (0.9, 2.1): node (0, 4) -> 0.03 m.
// Beyond the outer nodes (x = 4.9 <= 4 + dx / 2): bilinear is the edge's value (0.06 + 0.25 x 0.01);
// past the cells (x = 5.1): the background. A region over x < 1 wins over the grid.
TEST(IceGrid, BilinearNearestOutsideAndRegionsAsByHand) {
    model_def m = test::straight_scenario().model;
    m.ice.thickness = 0.010;
    ice_grid_def g = uniform_grid(m.ice, 0.0, 0.0, 2.0, 4.0, 3, 2, ice_interpolation::bilinear);
    const double h[6] = {0.02, 0.04, 0.06, 0.03, 0.05, 0.07};
    for (int n = 0; n < 6; ++n) g.nodes[static_cast<std::size_t>(n)].thickness = h[n];
    m.ice_grid = g;
    {
        simulation sim(make_model(m));
        EXPECT_NEAR(sim.ice_at(1.0, 1.0).thickness, 0.0325, 1e-15);
        EXPECT_NEAR(sim.ice_at(4.9, 1.0).thickness, 0.0625, 1e-15);
        EXPECT_NEAR(sim.ice_at(-0.9, 4.0).thickness, 0.03, 1e-15);
        EXPECT_EQ(sim.ice_at(5.1, 1.0).thickness, 0.010);
        EXPECT_EQ(sim.ice_at(1.0, -2.1).thickness, 0.010);
        // Derived values follow the node: model ice, E = 2000 sigma_f (unchanged sigma_f here).
        EXPECT_EQ(sim.ice_at(1.0, 1.0).elastic_modulus, sim.ice().elastic_modulus);
    }
    m.ice_grid.interpolation = ice_interpolation::nearest;
    ice_def r = m.ice;
    r.thickness = 0.090;
    m.ice_regions = {{ring{{-10.0, -10.0}, {1.0, -10.0}, {1.0, 10.0}, {-10.0, 10.0}}, r}};
    simulation sim(make_model(m));
    EXPECT_EQ(sim.ice_at(1.1, 1.0).thickness, 0.04);
    EXPECT_EQ(sim.ice_at(0.9, 2.1).thickness, 0.090);  // the region's, not node (0, 4)'s 0.03
    EXPECT_EQ(sim.ice_at(1.1, 2.1).thickness, 0.05);
}

// A nearest grid of two node columns, x = 0 (20 mm) and x = 20 (40 mm), changes ice at x = 10 and
// ends at x = 30: the same ice as a 40 mm region over [10, 30] on 20 mm [ice], so the same loads
// at every step, bit for bit (the node's and the region's constants come from equal ice). A region
// of 20 mm over the grid's thick half takes precedence: then the run is uniform 20 mm ice.
TEST(IceGrid, ANearestGridIsTheRegionOfItsCellsAndRegionsOverrideIt) {
    scenario base = test::straight_scenario(0.3, 40.0, 20.0);
    base.model.ice.thickness = 0.020;
    ice_def i40 = base.model.ice;
    i40.thickness = 0.040;
    scenario grid = base, region = base;
    grid.model.ice_grid = uniform_grid(base.model.ice, 0.0, -25.0, 20.0, 50.0, 2, 2, ice_interpolation::nearest);
    grid.model.ice_grid.nodes[1] = grid.model.ice_grid.nodes[3] = i40;
    region.model.ice_regions = {{ring{{10.0, -50.0}, {30.0, -50.0}, {30.0, 50.0}, {10.0, 50.0}}, i40}};
    const run_record a = run_scenario_recorded(grid), b = run_scenario_recorded(region);
    expect_same_loads(a, b);
    const double x_end = a.series.back().state.pose.x;
    ASSERT_GT(x_end, 11.0);  // the bow went into the thick cells
    scenario both = grid;
    both.model.ice_regions = {{ring{{10.0, -50.0}, {30.0, -50.0}, {30.0, 50.0}, {10.0, 50.0}}, base.model.ice}};
    expect_same_loads(run_scenario_recorded(both), run_scenario_recorded(base));
}

// Bad grid files: a clear error naming the file, the line and the column; the scenario does not
// load, so no run starts and nothing is written.
TEST(IceGrid, BadGridFilesNameFileLineAndColumn) {
    const std::string good = "x_m,y_m,thickness_m\n0,0,0.03\n1,0,0.03\n0,2,0.04\n1,2,0.04\n";
    auto message = [&](const std::string& csv) {
        const std::string p = write_temp("ice_grid_test.csv", csv);
        return message_of([&] { load_ice_grid(p, ice_def{}); });
    };
    EXPECT_EQ(message(good), "(no error)");
    const std::string f = (test::test_dir() / "ice_grid_test.csv").string();
    EXPECT_NE(message("x_m,y_m,thickness_m\n0,0,0.03\n1,0,0.03\n2,0,0.03\n0,2,0.04\n1,2,0.04\n")
                  .find(f + ": columns 1-2 (x_m, y_m): no row for the node (2, 2) of the 3 x 2 grid: a hole"),
              std::string::npos);
    EXPECT_NE(message("x_m,y_m,thickness_m\n0,0,0.03\n1,0,nan\n0,2,0.04\n1,2,0.04\n")
                  .find(f + ":3: column 3 (thickness_m): nan"),
              std::string::npos);
    EXPECT_NE(message("x_m,y_m,thickness_m\n0,0,0.03\n1,0,0\n0,2,0.04\n1,2,0.04\n")
                  .find(f + ":3: column 3 (thickness_m): 0 is out of range (allowed: (0, 5])"),
              std::string::npos);
    EXPECT_NE(message("x_m,y_m,thickness_m\n0,0,0.03\n1,0,0.03\n3,0,0.03\n0,2,0.04\n1,2,0.04\n3,2,0.04\n")
                  .find(f + ":3: column 1 (x_m): 1 breaks the regular spacing"),
              std::string::npos);
    EXPECT_NE(message("x_m,y_m,thickness\n0,0,0.03\n")
                  .find(f + ":1: column 3 'thickness' is not a property (allowed: thickness_m, flexural_strength_pa"),
              std::string::npos);
    EXPECT_NE(
        message(good + "1,2,0.05\n").find(f + ":6: columns 1-2 (x_m, y_m): the node (1, 2) again (first on line 5"),
        std::string::npos);
    EXPECT_NE(message("x_m,y_m,thickness_m\n0,0,0.03\n1,0,0.03,7\n").find(f + ":3: 4 fields"), std::string::npos);
    // Through a scenario: [ice_field.grid] reads the file relative to the scenario.
    const std::string csv = write_temp("ice_grid_ok.csv", good);
    const std::string toml =
        write_temp("ice_grid_scenario.toml",
                   "[ship]\nhull = \"" + test::source_path("hulls/terry_fox_model.toml") +
                       "\"\n[ice_field.grid]\nfile = \"ice_grid_ok.csv\"\ninterpolation = \"nearest\"\n"
                       "[simulation]\ndt = 0.01\n[manoeuvre]\ntype = \"straight\"\nspeed = 0.3\nduration = 20.0\n");
    const scenario s = load_scenario(toml);
    ASSERT_EQ(s.model.ice_grid.nodes.size(), 4u);
    EXPECT_EQ(s.model.ice_grid.interpolation, ice_interpolation::nearest);
    EXPECT_EQ(s.model.ice_grid.nodes[3].thickness, 0.04);
    EXPECT_EQ(s.model.ice_grid.dy, 2.0);
    write_temp("ice_grid_ok.csv", "x_m,y_m,thickness_m\n0,0,0.03\n1,0,0.03\n0,2,-1\n1,2,0.04\n");
    EXPECT_NE(
        message_of([&] { load_scenario(toml); }).find("ice_grid_ok.csv:4: column 3 (thickness_m): -1 is out of range"),
        std::string::npos);
}

// Random fields (docs/model.md §2.7). ------------------------------------------------------------

namespace {

ice_random_field_def random_field(double mean, double sd, double l, std::uint64_t seed, double x0, double x1, double y0,
                                  double y1) {
    ice_random_field_def f;
    f.enabled = true;
    f.thickness = {mean, sd, l};
    f.seed = seed;
    f.x_min = x0, f.x_max = x1, f.y_min = y0, f.y_max = y1;
    return f;
}

std::string read_bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace

// The cells of a 240 m x 240 m field of 1 m cells (N = 57 600), thickness mean 40 mm, standard
// deviation 8 mm, correlation length l = 4 m (correlation exp(-r^2 / l^2) of the Gaussian field).
// Sampling error: the sample mean of a field with correlation rho(r) has the variance
// sigma^2 / N^2 sum_ij rho(r_ij) ~ sigma^2 / N x (integral of rho over the plane) / c^2
// = sigma^2 / N_eff with N_eff = A / (pi l^2) = 1146 independent cells: SE(mean) = 0.0295 sigma.
// The sample variance of a Gaussian field has the variance 2 sigma^4 / N_eff2 with
// N_eff2 = A / (integral of rho^2) = A / (pi l^2 / 2) = 2292: SE(std) = sigma / sqrt(2 N_eff2)
// = 0.0148 sigma. Asserted: 4 SE for the mean, 5 SE for the standard deviation (the lognormal's
// tail adds a little to the latter's error). Correlation at lag l along x and along y: the
// lognormal's (exp(s^2 rho_g) - 1) / (exp(s^2) - 1) with rho_g = e^-1 and
// s^2 = ln(1 + 0.2^2): 0.3634; the sample's error is about 1 / sqrt(N_eff) = 0.03, asserted 0.06.
// Independent cells (l = 0): lag-1 correlation 0 within 4 / sqrt(N) = 0.017.
TEST(RandomIceField, CellMeanStdAndCorrelationMatchTheInputsWithinTheSamplingError) {
    const double mu = 0.040, sd = 0.008, l = 4.0;
    const ice_grid_def g =
        make_random_ice_grid(random_field(mu, sd, l, 7, 0.0, 240.0, 0.0, 240.0), ice_def{}, 1.0 / 21.8);
    ASSERT_EQ(g.nx, 240u);
    ASSERT_EQ(g.ny, 240u);
    EXPECT_EQ(g.x0, 0.5);
    EXPECT_EQ(g.interpolation, ice_interpolation::nearest);
    const double N = static_cast<double>(g.nodes.size());
    double m = 0.0;
    for (const ice_def& n : g.nodes) m += n.thickness;
    m /= N;
    double v = 0.0, hmin = 1.0;
    for (const ice_def& n : g.nodes) v += (n.thickness - m) * (n.thickness - m), hmin = std::min(hmin, n.thickness);
    const double s = std::sqrt(v / (N - 1.0));
    const double pi = 3.14159265358979323846, A = 240.0 * 240.0;
    const double se_mean = sd / std::sqrt(A / (pi * l * l)), se_std = sd / std::sqrt(2.0 * A / (pi * l * l / 2.0));
    std::printf("mean %.6g (SE %.3g), std %.6g (SE %.3g), min %.4g m\n", m, se_mean, s, se_std, hmin);
    EXPECT_NEAR(m, mu, 4.0 * se_mean);
    EXPECT_NEAR(s, sd, 5.0 * se_std);
    EXPECT_GT(hmin, 0.0);  // lognormal: positive everywhere
    auto corr = [&](const ice_grid_def& f, std::size_t di, std::size_t dj) {
        double sxy = 0.0, sxx = 0.0, syy = 0.0, ma = 0.0, mb = 0.0, n = 0.0;
        for (std::size_t j = 0; j + dj < f.ny; ++j)
            for (std::size_t i = 0; i + di < f.nx; ++i)
                ma += f.nodes[j * f.nx + i].thickness, mb += f.nodes[(j + dj) * f.nx + i + di].thickness, n += 1.0;
        ma /= n, mb /= n;
        for (std::size_t j = 0; j + dj < f.ny; ++j)
            for (std::size_t i = 0; i + di < f.nx; ++i) {
                const double a = f.nodes[j * f.nx + i].thickness - ma,
                             b = f.nodes[(j + dj) * f.nx + i + di].thickness - mb;
                sxy += a * b, sxx += a * a, syy += b * b;
            }
        return sxy / std::sqrt(sxx * syy);
    };
    const double s2 = std::log1p(0.2 * 0.2), expected = std::expm1(s2 * std::exp(-1.0)) / std::expm1(s2);
    const double cx = corr(g, 4, 0), cy = corr(g, 0, 4);
    std::printf("correlation at lag l: x %.4f, y %.4f (expected %.4f)\n", cx, cy, expected);
    EXPECT_NEAR(cx, expected, 0.06);
    EXPECT_NEAR(cy, expected, 0.06);
    EXPECT_LT(corr(g, 8, 0), 0.05);  // exp(-4) = 0.018 at lag 2 l
    const ice_grid_def w =
        make_random_ice_grid(random_field(mu, sd, 0.0, 7, 0.0, 240.0, 0.0, 240.0), ice_def{}, 1.0 / 21.8);
    EXPECT_NEAR(corr(w, 1, 0), 0.0, 4.0 / std::sqrt(N));
    // A cell's value depends on the seed and its place only: a larger extent from the same corner
    // holds the same cells.
    const ice_grid_def big =
        make_random_ice_grid(random_field(mu, sd, l, 7, 0.0, 300.0, 0.0, 250.0), ice_def{}, 1.0 / 21.8);
    EXPECT_EQ(big.nodes[17 * big.nx + 33].thickness, g.nodes[17 * g.nx + 33].thickness);
    // Bad definitions are refused with the key.
    EXPECT_NE(message_of([&] {
                  make_random_ice_grid(random_field(mu, -1.0, l, 7, 0.0, 10.0, 0.0, 10.0), ice_def{}, 1.0);
              }).find("ice_field.random.thickness.std_dev: -1 (allowed: >= 0)"),
              std::string::npos);
    EXPECT_NE(message_of([&] {
                  make_random_ice_grid(random_field(mu, sd, l, 7, 0.0, 1.5, 0.0, 10.0), ice_def{}, 1.0);
              }).find("at least two cells"),
              std::string::npos);
}

// A random field of standard deviation 0 is its mean everywhere: with the mean of [ice], uniform
// ice bit for bit. Same seed: the same timeseries.csv bytes; another seed: other bytes.
TEST(RandomIceField, StdZeroIsUniformIceAndTheSeedFixesTheBytes) {
    const scenario uniform = test::straight_scenario(0.3, 12.0, 6.0);
    scenario zero = uniform;
    zero.model.ice_random = random_field(0.0, 0.0, 3.0, 5, -10.0, 20.0, -8.0, 8.0);
    expect_same_loads(run_scenario_recorded(uniform), run_scenario_recorded(zero));
    scenario r = uniform;
    r.model.ice_random = random_field(0.0, 0.006, 2.0, 11, -10.0, 20.0, -8.0, 8.0);
    r.model.ice_random.flexural_strength = {0.0, 4000.0, 2.0};
    const fs::path d = test::test_dir();
    run_scenario_to_directory(r, (d / "random_a").string());
    run_scenario_to_directory(r, (d / "random_b").string());
    scenario other = r;
    other.model.ice_random.seed = 12;
    run_scenario_to_directory(other, (d / "random_c").string());
    const std::string a = read_bytes(d / "random_a" / "timeseries.csv"),
                      b = read_bytes(d / "random_b" / "timeseries.csv"),
                      c = read_bytes(d / "random_c" / "timeseries.csv");
    EXPECT_EQ(test::first_difference(a, b), "");
    EXPECT_NE(a, c);
    EXPECT_NE(a.find("bow_ice_thickness_m"), std::string::npos);
}

// The ice the ship is in: with the nearest grid of two cells (20 mm for x < 10, 40 mm on
// [10, 30]), timeseries.csv's bow_ice_thickness_m is 0.02 while the stem (x + x_fore) is before x = 10 and 0.04 after
// it; summary.json's ice_met over a window that crosses the boundary has min 0.02, max 0.04 and a mean between. A
// uniform run has no such column.
TEST(IceGrid, TimeseriesAndSummaryReportTheIceAtTheBowAndTheIceMet) {
    scenario s = test::straight_scenario(0.3, 40.0, 20.0);
    s.model.ice.thickness = 0.020;
    s.model.ice_grid = uniform_grid(s.model.ice, 0.0, -25.0, 20.0, 50.0, 2, 2, ice_interpolation::nearest);
    s.model.ice_grid.nodes[1].thickness = s.model.ice_grid.nodes[3].thickness = 0.040;
    const fs::path dir = test::test_dir() / "grid_bow";
    const run_result r = run_scenario_to_directory(s, dir.string());
    std::ifstream ts(dir / "timeseries.csv");
    std::string line;
    std::getline(ts, line);
    const std::vector<std::string> head = split_csv_fields(line);
    const auto col =
        static_cast<std::size_t>(std::find(head.begin(), head.end(), "bow_ice_thickness_m") - head.begin());
    ASSERT_LT(col, head.size());
    EXPECT_EQ(head[col + 1], "bow_ice_flexural_strength_pa");
    std::size_t thin = 0, thick = 0;
    const double x_fore = make_model(s.model)->x_fore();
    while (std::getline(ts, line)) {
        const std::vector<std::string> f = split_csv_fields(line);
        const double stem = std::stod(f[1]) + x_fore, h = std::stod(f[col]);
        if (stem < 9.99) {
            EXPECT_EQ(h, 0.02) << line;
            ++thin;
        }
        if (stem > 10.01) {
            EXPECT_EQ(h, 0.04) << line;
            ++thick;
        }
    }
    EXPECT_GT(thin, 100u);
    EXPECT_GT(thick, 100u);
    EXPECT_EQ(r.ice_met.thickness_min, 0.02);
    EXPECT_EQ(r.ice_met.thickness_max, 0.04);
    EXPECT_GT(r.ice_met.thickness_mean, 0.02);
    EXPECT_LT(r.ice_met.thickness_mean, 0.04);
    std::ifstream sj(dir / "summary.json");
    const std::string summary((std::istreambuf_iterator<char>(sj)), {});
    EXPECT_NE(summary.find("\"ice_met\""), std::string::npos);
    EXPECT_NE(summary.find("\"interpolation\": \"nearest\""), std::string::npos);
    const fs::path udir = test::test_dir() / "uniform_no_bow";
    run_scenario_to_directory(test::straight_scenario(0.3, 4.0, 2.0), udir.string());
    const std::string u = read_bytes(udir / "timeseries.csv"), us = read_bytes(udir / "summary.json");
    EXPECT_EQ(u.find("bow_ice"), std::string::npos);
    EXPECT_EQ(us.find("ice_met"), std::string::npos);
}

// [ice_field.random] in a scenario: the extent defaults to the prescribed track's box widened by one
// waterline length (here the straight run from x = 0 to 0.3 m/s x 40 s = 12 m at y = 0); a grid
// beside it, or no property, is refused.
TEST(RandomIceField, TheScenarioReaderTakesTheExtentFromTheTrack) {
    const std::string path = test::source_path("validation/ice_field/random_thickness.toml");
    const scenario s = load_scenario(path);
    const double L = s.model.hull.length;
    ASSERT_TRUE(s.model.ice_random.enabled);
    EXPECT_EQ(s.model.ice_random.seed, 2026u);
    EXPECT_NEAR(s.model.ice_random.x_min, -L, 1e-12);
    EXPECT_NEAR(s.model.ice_random.x_max, 12.0 + L, 1e-9);
    EXPECT_NEAR(s.model.ice_random.y_min, -L, 1e-12);
    EXPECT_NEAR(s.model.ice_random.y_max, L, 1e-12);
    EXPECT_EQ(s.model.ice_random.thickness.std_dev, 0.006);
    EXPECT_EQ(s.model.ice_random.thickness.mean, 0.0);  // = [ice]
    EXPECT_NE(message_of([&] { load_scenario(path, {{"ice_field.grid", "{file = \"x.csv\"}"}}); }).find("one of them"), std::string::npos);
    EXPECT_NE(message_of([&] { load_scenario(path, {{"ice_field.random", "{seed = 3}"}}); }).find("ice_field.random.thickness: missing"),
              std::string::npos);
}

// Every ice edge error of a scenario file reads FILE:LINE:COL: KEY: problem (allowed: ...), with the
// same parts as fields: the checks against the ship's start are made by the reader, at the edge's
// line; a straight edge's gap given with the polyline is reported at the gap's line.
TEST(IceEdge, ScenarioErrorsNameTheFileLineAndKey) {
    const std::string hull = test::source_path("hulls/terry_fox_model.toml");
    auto file_with = [&](const std::string& edge, const std::string& extra) {
        return write_temp("ihi_edge_errors.toml",
                          "[ship]\nhull = \"" + hull +
                              "\"\n"                                                  // lines 1-2
                              "[ice]\nthickness = 0.04\n"                             // 3-4
                              "[ice_field]\nice_edge_m = " + edge + "\n"              // 5-6
                              "[manoeuvre]\ntype = \"straight\"\nspeed = 0.3\nduration = 10.0\n"  // 7-10
                              "[simulation]\ndt = 0.01\n" + extra);              // 11-12, 13..
    };
    auto error_of = [&](const std::string& path) -> error {
        try {
            load_scenario(path);
        } catch (const error& e) {
            return e;
        }
        return error(errc::io_error, "(no error)");
    };
    struct expected {
        std::string edge, extra;
        int line, column;
        std::string key, text;
    };
    const std::vector<expected> cases = {
        // The start (the centre of mass at the origin) on the edge.
        {"[[0.0, -5.0], [0.0, 5.0]]", "", 6, 14, "ice_field.ice_edge_m",
         "the ship's start (0, 0) lies on segment 1 (allowed: a start on one side of the edge"},
        {"[[5.0, 0.0], [6.0, 0.0], [6.0, 2.0], [4.0, 2.0], [4.0, -3.0]]", "", 6, 14, "ice_field.ice_edge_m",
         "the edge with its end segments extended to infinity crosses itself (allowed: "},
        {"[[3.0, -5.0], [3.0, 5.0]]", "[channel]\nedge_gap = 1.0\n", 14, 12, "channel.edge_gap",
         "given with ice_field.ice_edge_m (allowed: either the polyline edge"},
        {"[]", "", 6, 14, "ice_field.ice_edge_m", "0 point(s) (allowed: [[x, y], ...] in metres"},
        // The point that is wrong, at its own column.
        {"[[1.0, 2.0], [3.0]]", "", 6, 27, "ice_field.ice_edge_m",
         "point 2 is not [x, y] (two numbers; it has 1 element(s)) (allowed: [[x, y], ...]"},
        {"[[1.0, 2.0, 3.0], [4.0, 5.0]]", "", 6, 15, "ice_field.ice_edge_m", "point 1 is not [x, y] (two numbers; it has 3"},
    };
    for (const expected& c : cases) {
        const std::string path = file_with(c.edge, c.extra);
        const error e = error_of(path);
        EXPECT_EQ(e.code(), errc::invalid_input) << c.edge;
        EXPECT_EQ(e.file(), path) << c.edge;
        EXPECT_EQ(e.line(), c.line) << c.edge << ": " << e.what();
        EXPECT_EQ(e.column(), c.column) << c.edge << ": " << e.what();
        EXPECT_EQ(e.key(), c.key) << e.what();
        const std::string prefix = fmt::format("{}:{}:{}: {}: ", path, c.line, c.column, c.key);
        EXPECT_EQ(std::string(e.what()).rfind(prefix + c.text, 0), 0u) << e.what();
        EXPECT_EQ(e.problem().rfind(c.text, 0), 0u) << e.problem();
    }
}

// Input that runs but is doubtful is listed in scenario::warnings (summary.json "warnings" and
// "warning_notes", stderr): an edge that the ray of the initial heading does not meet (the ship
// then rams the straight side of the open-water box), and a default steady window counted from
// t = 0 when the ice does not start at the stem. Plain level ice from the stem has none, and its
// window and reason are as before.
TEST(IceEdge, AnEdgeBehindTheShipAndAWindowFromTZeroAreWarnings) {
    const std::string base = test::source_path("validation/terry_fox/straight_v030.toml");
    auto kinds = [](const scenario& s) {
        std::vector<std::string> k;
        for (const auto& w : s.warnings) k.push_back(w.first);
        return k;
    };
    using strings = std::vector<std::string>;
    // The scenario sets steady_from: the window has no warning. Behind the ship (x = -3 < 0 on a
    // heading of 0: the ray x >= 0, y = 0 never reaches it).
    const scenario behind = load_scenario(base, {{"ice_field.ice_edge_m", "[[-3.0, -5.0], [-3.0, 5.0]]"}});
    EXPECT_EQ(kinds(behind), strings{"ice_edge_not_ahead"});
    EXPECT_NE(behind.warnings[0].second.find("does not meet the edge"), std::string::npos) << behind.warnings[0].second;
    // Ahead: the ray meets it at x = 3; a slanted edge that ends before the track (y in [1, 5]) does not.
    EXPECT_TRUE(load_scenario(base, {{"ice_field.ice_edge_m", "[[3.0, -5.0], [3.0, 5.0]]"}}).warnings.empty());
    EXPECT_EQ(kinds(load_scenario(base, {{"ice_field.ice_edge_m", "[[3.0, 1.0], [4.0, 5.0]]"}})),
              strings{"ice_edge_not_ahead"});
    // Going astern the ray points the other way: the edge behind the stern is met, one ahead is not.
    const std::string backing = test::source_path("validation/terry_fox/backing_v020.toml");
    EXPECT_TRUE(load_scenario(backing, {{"ice_field.ice_edge_m", "[[-5.0, -5.0], [-5.0, 5.0]]"}}).warnings.empty());
    EXPECT_EQ(kinds(load_scenario(backing, {{"ice_field.ice_edge_m", "[[5.0, -5.0], [5.0, 5.0]]"}})),
              strings{"ice_edge_not_ahead"});
    // Without steady_from: the default window counts 1.5 L / V from t = 0, which the reason and a
    // warning say when the ice does not start at the stem; the window itself is unchanged.
    const std::string hull = test::source_path("hulls/terry_fox_model.toml");
    const std::string no_output = write_temp("ihi_window_default.toml",
                                             "[ship]\nhull = \"" + hull +
                                                 "\"\n[ice]\nthickness = 0.04\n[manoeuvre]\ntype = \"straight\"\n"
                                                 "speed = 0.3\nduration = 30.0\n[simulation]\ndt = 0.01\n");
    const scenario level = load_scenario(no_output);
    EXPECT_TRUE(level.warnings.empty());
    EXPECT_EQ(level.output.steady_reason,
              "default: after the hull has travelled 1.5 waterline lengths into the ice (the entry transient)");
    const double L = level.model.hull.length;
    EXPECT_DOUBLE_EQ(level.output.steady_from, 1.5 * L / 0.3);
    for (const auto& [key, value] :
         std::vector<std::pair<std::string, std::string>>{{"ice_field.ice_edge_m", "[[3.0, -5.0], [3.0, 5.0]]"},
                                                          {"ice_field.open_water", "[{polygon_m = [[3.0, -1.0], [4.0, -1.0], [4.0, 1.0], [3.0, 1.0]]}]"}}) {
        const scenario e = load_scenario(no_output, {{key, value}});
        EXPECT_EQ(kinds(e), strings{"steady_window_from_t0"}) << key;
        EXPECT_EQ(e.output.steady_reason,
                  "default: 1.5 L / V from t = 0; the ice does not start at the stem: set [output] steady_from")
            << key;
        EXPECT_EQ(e.output.steady_from, level.output.steady_from) << key;
        // Given, the window has no warning.
        EXPECT_TRUE(load_scenario(no_output, {{key, value}, {"output.steady_from", "5.0"}}).warnings.empty()) << key;
    }
}
