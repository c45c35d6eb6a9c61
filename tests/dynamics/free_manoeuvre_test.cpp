// Free manoeuvres as whole runs: the KVLCC2 open-water indices, mirror symmetry, self-propulsion in
// ice, save/restore and host controls, rudder rate, convergence in dt and segments, the ice
// coupling, control tables and threads (integration label: each test runs simulations).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <thread>

#include "support.hpp"

namespace ihi {
namespace {

// --- runs -----------------------------------------------------------------------------------

run_result run_file(const std::string& rel, double dt = 0.0) {
    scenario s = load_scenario(test::source_path(rel));
    if (dt > 0.0) s.model.dt = dt;
    return run_scenario(s);
}

double index_of(const run_result& r, const std::string& name) {
    const double v = index_value(r.indices, name);
    if (std::isnan(v)) ADD_FAILURE() << "no index " << name;
    return v;
}

TEST(FreeManoeuvre, Kvlcc2TurningCircleMeetsImoAndConvergesInDt) {
    // IMO MSC.137(76): advance <= 4.5 L, tactical diameter <= 5 L. The values are the ones
    // reported in README (advance 3.02 L, tactical diameter 3.02 L to starboard).
    const run_result a = run_file("validation/kvlcc2/turning_35_stbd.toml");
    const run_result b = run_file("validation/kvlcc2/turning_35_stbd.toml", 0.025);
    EXPECT_LT(index_of(a, "advance_L"), 4.5);
    EXPECT_LT(index_of(a, "tactical_diameter_L"), 5.0);
    EXPECT_NEAR(index_of(a, "advance_L"), 3.02, 0.03);
    EXPECT_NEAR(index_of(a, "tactical_diameter_L"), 3.02, 0.03);
    for (const char* k : {"advance_m", "tactical_diameter_m", "transfer_m", "steady_diameter_m"})
        EXPECT_NEAR(index_of(a, k), index_of(b, k), 0.005 * index_of(b, k)) << k;
    // A starboard rudder turns the ship to starboard and it slows down in the turn.
    EXPECT_GT(index_of(a, "transfer_m"), 0.0);
    EXPECT_LT(index_of(a, "steady_speed_ratio"), 1.0);
}

// A synthetic turning-circle track: rudder order from t = 1 s, the ship on a circle of radius
// R = 10 m at speed U(t) (yaw rate U / R), sampled every 0.1 s for 100 s.
std::vector<track_point> circle_track(const std::function<double(double)>& speed) {
    std::vector<track_point> tr;
    double psi = 0.0, x = 0.0, y = 0.0;
    for (int i = 0; i <= 1000; ++i) {
        track_point p;
        p.t = 0.1 * i;
        const double U = speed(p.t), r = p.t >= 1.0 ? U / 10.0 : 0.0;
        p.pose = {x, y, psi};
        p.velocity = {U, 0.0, r};
        p.actuators.order.rudder = p.t >= 1.0 ? 0.6 : 0.0;
        tr.push_back(p);
        x += 0.1 * U * std::cos(psi), y += 0.1 * U * std::sin(psi), psi += 0.1 * r;
    }
    return tr;
}

TEST(FreeManoeuvre, AStalledTurnHasNoSteadyDiameter) {
    // Steady: U = 1 m/s all along: steady diameter 2 U / r = 2 R = 20 m (2 L for L = 10 m), speed
    // ratio 1, nothing refused.
    std::string refused = "x";
    auto ok = turning_indices(circle_track([](double) { return 1.0; }), 10.0, &refused);
    EXPECT_NEAR(index_value(ok, "steady_diameter_m"), 20.0, 1e-9);
    EXPECT_NEAR(index_value(ok, "steady_speed_ratio"), 1.0, 1e-12);
    EXPECT_TRUE(refused.empty());
    // Stalled: the ship stops at t = 40 s (U = 1 - t / 40, then 0.0006 m/s, as the ice stopped the
    // reported run): over the last quarter (t >= 75.25 s) the mean speed is 0.06 % of U0 = 1 m/s,
    // below the 5 % limit: no steady diameter, no speed ratio, and the reason says so. The
    // advance and transfer at 90 deg (reached before the stall) remain.
    auto stalled = turning_indices(circle_track([](double t) {
                                       return t < 1.0 ? 1.0 : t < 40.0 ? 1.0 - (t - 1.0) / 39.0 * 0.9994 : 0.0006;
                                   }),
                                   10.0, &refused);
    EXPECT_TRUE(std::isnan(index_value(stalled, "steady_diameter_m")));
    EXPECT_TRUE(std::isnan(index_value(stalled, "steady_speed_ratio")));
    EXPECT_FALSE(std::isnan(index_value(stalled, "advance_m")));
    EXPECT_NE(refused.find("stalled: the speed fell to 0.06 % of the approach speed"), std::string::npos) << refused;
    // 6 % of the approach speed is slow but turning: kept.
    auto slow = turning_indices(circle_track([](double t) {
                                    return t < 1.0 ? 1.0 : t < 40.0 ? 1.0 - (t - 1.0) / 39.0 * 0.94 : 0.06;
                                }),
                                10.0, &refused);
    EXPECT_NEAR(index_value(slow, "steady_diameter_m"), 20.0, 1e-9);
    EXPECT_TRUE(refused.empty());
}

TEST(FreeManoeuvre, AShipStoppedByTheIceReportsNoTurningDiameter) {
    // The Terry Fox 35 deg turn at the default propeller rate (the open-water self-propulsion point
    // at 0.3 m/s) in 80 mm ice: the ice stops the ship (3.8 % of the approach speed over the last
    // quarter). The run warns (summary.json "warnings"/"warning_notes") instead of a diameter.
    const std::string hulls = test::source_path("hulls");
    const std::string path =
        test::write_temp("stall.toml", "[ship]\nhull = \"" + hulls +
                                           "/terry_fox_model.toml\"\n"
                                           "dynamics = \"" +
                                           hulls +
                                           "/terry_fox_model.dynamics.toml\"\n"
                                           "[ice]\nthickness = 0.08\nflexural_strength = 31.5e3\n"
                                           "[simulation]\ndt = 0.01\n"
                                           "[manoeuvre]\ntype = \"turning_circle\"\nspeed = 0.3\nrudder_deg = 35.0\n"
                                           "duration = 60.0\n");
    const run_result r = run_scenario(load_scenario(path));
    EXPECT_TRUE(std::isnan(index_value(r.indices, "steady_diameter_L")));
    std::string stalled;
    for (const auto& [kind, text] : r.run_warnings)
        if (kind == "turning_stalled") stalled = text;
    EXPECT_NE(stalled.find("stalled: the speed fell to"), std::string::npos) << stalled;
}

TEST(FreeManoeuvre, PortAndStarboardTurnsMirrorWhenTheFlowStraighteningIsSymmetric) {
    // With gamma_R+ = gamma_R- the ship is port/starboard symmetric: the indices of the two turns
    // agree (the KVLCC2 file's asymmetric gamma_R makes them differ by ~8 %).
    scenario s = load_scenario(test::source_path("validation/kvlcc2/turning_35_stbd.toml"));
    scenario p = load_scenario(test::source_path("validation/kvlcc2/turning_35_port.toml"));
    for (auto* sc : {&s, &p}) sc->model.dynamics->rudders[0].gamma_minus = sc->model.dynamics->rudders[0].gamma_plus;
    const run_result a = run_scenario(s), b = run_scenario(p);
    for (const char* k : {"advance_m", "tactical_diameter_m", "transfer_m"}) EXPECT_NEAR(index_of(a, k), index_of(b, k), 1e-6 * index_of(a, k)) << k;
}

// IMO MSC.137(76) §5.3.3 limits for the 10/10 zig-zag from the full-scale L/V [s].
double first_overshoot_limit(double LV) { return LV < 10.0 ? 10.0 : (LV >= 30.0 ? 20.0 : 5.0 + 0.5 * LV); }
double second_overshoot_limit(double LV) { return LV < 10.0 ? 25.0 : (LV >= 30.0 ? 40.0 : 17.5 + 0.75 * LV); }

TEST(FreeManoeuvre, Kvlcc2ZigzagMeetsImoCriteria) {
    // IMO MSC.137(76) §5.3: the limits use the ship's L/V: 7 m / 1.179 m/s x sqrt(45.714) = 40.1 s
    // (Froude scaling), so 10/10 first overshoot <= 20 deg, second <= 40 deg; 20/20 first <= 25 deg;
    // initial turning ability: <= 2.5 L travelled by 10 deg heading change with 10 deg rudder.
    const double LV = 7.0 / 1.179 * std::sqrt(45.714);
    EXPECT_NEAR(LV, 40.1, 0.1);
    EXPECT_EQ(first_overshoot_limit(LV), 20.0);
    EXPECT_EQ(second_overshoot_limit(LV), 40.0);
    EXPECT_EQ(first_overshoot_limit(5.9), 10.0);  // (a model-scale L/V would be the wrong input)
    EXPECT_EQ(first_overshoot_limit(20.0), 15.0);
    const run_result z10 = run_file("validation/kvlcc2/zigzag_10_10_stbd.toml");
    const run_result z20 = run_file("validation/kvlcc2/zigzag_20_20_stbd.toml");
    EXPECT_GT(index_of(z10, "first_overshoot_deg"), 0.0);
    EXPECT_LT(index_of(z10, "first_overshoot_deg"), first_overshoot_limit(LV));
    EXPECT_LT(index_of(z10, "second_overshoot_deg"), second_overshoot_limit(LV));
    EXPECT_LT(index_of(z20, "first_overshoot_deg"), 25.0);
    EXPECT_LT(index_of(z10, "initial_turning_distance_L"), 2.5);
    // Distance and time of the initial turn agree with the approach speed (it slows only a little).
    EXPECT_NEAR(index_of(z10, "initial_turning_distance_m") / index_of(z10, "initial_turning_time_s"), 1.179, 0.03);
    // A larger rudder gives a larger overshoot.
    EXPECT_GT(index_of(z20, "first_overshoot_deg"), index_of(z10, "first_overshoot_deg"));
}

TEST(FreeManoeuvre, SelfPropelledInIceBalancesThrustAndIceAndSlowsWithThickness) {
    // Steady self-propelled run: mean(X_ice + X_open_water) ~ 0 over the window (the ship no
    // longer accelerates), and a thicker ice gives a lower speed.
    scenario s = load_scenario(test::source_path("validation/free/terry_fox_self_propelled_40mm.toml"));
    auto m = make_model(s.model);
    simulation sim(m, s.free->initial, s.free->actuators, s.free->law);
    double sum = 0.0, su = 0.0;
    int n = 0;
    while (sim.time() < s.duration - 1e-9) {
        sim.step();
        if (sim.time() >= s.output.steady_from) {
            sum += sim.forces().total.X + sim.hydro().total.X;
            su += sim.state().velocity.u;
            ++n;
        }
    }
    const double resid = sum / n;
    EXPECT_LT(std::abs(resid), 0.02 * std::abs(sim.hydro().propeller.X)) << resid;
    EXPECT_GT(su / n, 0.05);
    scenario thick = s;
    thick.model.ice.thickness = 0.03;
    const run_result thin = run_scenario(thick);
    EXPECT_GT(index_of(thin, "mean_surge_speed_mps"), su / n * 1.5);
}

TEST(FreeManoeuvre, SaveRestoreAndHostControlsAreBitIdentical) {
    scenario s = load_scenario(test::source_path("validation/kvlcc2/zigzag_10_10_stbd.toml"));
    auto m = make_model(s.model);
    simulation a(m, s.free->initial, s.free->actuators, s.free->law);
    for (int i = 0; i < 200; ++i) a.step();
    const simulation_state st = a.save_state();
    for (int i = 0; i < 200; ++i) a.step();
    const motion_sample end = a.state();
    a.restore_state(st);
    for (int i = 0; i < 200; ++i) a.step();
    EXPECT_EQ(std::memcmp(&end, &a.state(), sizeof end), 0);
    // Through bytes into a fresh simulation: the same end state, actuators included.
    {
        const std::vector<std::uint8_t> bytes = st.serialize();
        simulation b(make_model(s.model), s.free->initial, s.free->actuators, s.free->law);
        b.restore_state(b.deserialize_state(bytes.data(), bytes.size()));
        for (int i = 0; i < 200; ++i) b.step();
        EXPECT_EQ(std::memcmp(&end, &b.state(), sizeof end), 0);
        EXPECT_EQ(b.actuators().rudder, a.actuators().rudder);
    }
    // A host giving the same orders through set_controls() reproduces the control law.
    simulation h(m, s.free->initial, s.free->actuators);
    simulation l(m, s.free->initial, s.free->actuators, s.free->law);
    for (int i = 0; i < 600; ++i) {
        h.set_controls(s.free->law->command(static_cast<double>(i + 1) * m->dt(), h.state(), h.actuators().order));
        h.step();
        l.step();
    }
    EXPECT_EQ(std::memcmp(&h.state(), &l.state(), sizeof(motion_sample)), 0);
    EXPECT_THROW(l.set_controls({0.1, 10.0}), error);
    EXPECT_THROW(h.set_ship_state({}), error);
}

TEST(FreeManoeuvre, RudderFollowsItsRateLimit) {
    // 15.68 deg/s: a 35 deg order takes 35 / 15.68 = 2.232 s.
    scenario s = load_scenario(test::source_path("validation/kvlcc2/turning_35_stbd.toml"));
    auto m = make_model(s.model);
    simulation sim(m, s.free->initial, s.free->actuators, s.free->law);
    for (int i = 0; i < 20; ++i) sim.step();  // 1.0 s
    EXPECT_NEAR(sim.actuators().rudder, 15.68 * M_PI / 180.0, 1e-12);
    for (int i = 0; i < 30; ++i) sim.step();  // 2.5 s
    EXPECT_NEAR(sim.actuators().rudder, 35.0 * M_PI / 180.0, 1e-12);
}


TEST(FreeManoeuvre, SelfPropelledSpeedInIceConvergesInDtAndSegments) {
    // Free ship in 30 mm ice at 600 rpm (0.59 m/s): the speed reached moves by < 1 % when dt is
    // halved or the segments doubled (measured 0.23 % and 0.33 %). The speed is the small
    // difference of thrust and ice resistance, so it is far more sensitive than the mean loads
    // (at 40 mm, 0.16 m/s: 1.5 % and 3.6 % for 0.05 % and 0.25 % changes of X).
    scenario s = load_scenario(test::source_path("validation/free/terry_fox_self_propelled_40mm.toml"));
    s.model.ice.thickness = 0.030;
    auto speed = [](const scenario& sc) { return index_of(run_scenario(sc), "mean_surge_speed_mps"); };
    const double base = speed(s);
    scenario fine_dt = s;
    fine_dt.model.dt = 0.005;
    scenario fine_seg = s;
    fine_seg.model.options.segments_per_side = 120;
    EXPECT_NEAR(speed(fine_dt), base, 0.01 * base);
    EXPECT_NEAR(speed(fine_seg), base, 0.01 * base);
    EXPECT_NEAR(base, 0.593, 0.01);
}


TEST(FreeManoeuvre, IceStopsARammingShipButNeverPushesItBack) {
    // Terry Fox-like model at 0.3 m/s into 50 mm ice with the propellers stopped: the ice stops it
    // (at t = 3.86 s) and, with the default work_limited coupling, holds it at rest (u >= -1e-12,
    // position fixed). The plain explicit coupling applies the last full failure load over a
    // whole step, pushes the ship back (u = -0.9 mm/s) and lets it drift astern: the option exists
    // to show that artefact.
    scenario s = load_scenario(test::source_path("validation/free/terry_fox_self_propelled_40mm.toml"));
    s.model.ice.thickness = 0.050;
    s.duration = 12.0;
    s.free->law = make_fixed_controls({0.0, 0.0});
    s.free->actuators = {};
    auto run = [&](ice_coupling c, double& min_u, double& x_8, double& x_12) {
        scenario sc = s;
        sc.model.options.free_ice_coupling = c;
        auto m = make_model(sc.model);
        simulation sim(m, sc.free->initial, sc.free->actuators, sc.free->law);
        min_u = 1e9;
        while (sim.time() < sc.duration - 1e-9) {
            sim.step();
            min_u = std::min(min_u, sim.state().velocity.u);
            if (std::abs(sim.time() - 8.0) < 1e-9) x_8 = sim.state().pose.x;
        }
        x_12 = sim.state().pose.x;
    };
    double mu = 0, x8 = 0, x12 = 0;
    run(ice_coupling::work_limited, mu, x8, x12);
    EXPECT_GE(mu, -1e-12);
    EXPECT_NEAR(x12, x8, 1e-9);
    EXPECT_GT(x12, 0.5);  // it did travel into the ice first
    run(ice_coupling::explicit_full, mu, x8, x12);
    EXPECT_LT(mu, -1e-4);
    EXPECT_LT(x12, x8 - 1e-3);
}

TEST(FreeManoeuvre, StallCreepVanishesWithDt) {
    // 50 mm is beyond the estimated propellers (bollard thrust 108 N < ice failure load): the
    // ship creeps at a speed proportional to dt (5.9, 2.6, 1.2 mm/s at dt 0.01, 0.005, 0.0025):
    // in the limit it stops. Asserted: halving dt at least halves the creep, minus 20 %.
    scenario s = load_scenario(test::source_path("validation/free/terry_fox_self_propelled_40mm.toml"));
    s.model.ice.thickness = 0.050;
    auto speed = [](const scenario& sc) { return index_of(run_scenario(sc), "mean_surge_speed_mps"); };
    const double a = speed(s);
    scenario f = s;
    f.model.dt = 0.005;
    const double b = speed(f);
    EXPECT_LT(a, 0.01);
    EXPECT_LT(b, 0.6 * a);
}


TEST(FreeManoeuvre, ControlTableInterpolatesAndBadTablesNameTheLine) {
    const std::string dir = test::test_dir().string();
    auto write = [&](const std::string& name, const std::string& text) {
        const std::string p = dir + "/" + name;
        FILE* f = std::fopen(p.c_str(), "w");
        std::fputs(text.c_str(), f);
        std::fclose(f);
        return p;
    };
    const auto law = load_control_table(write("ctl_ok.csv", "t_s,rudder_deg,rpm\n0,0,600\n10,20,660\n"));
    const controls c = law->command(5.0, {}, {});
    EXPECT_NEAR(c.rudder, 10.0 * M_PI / 180.0, 1e-15);  // halfway: 10 deg
    EXPECT_NEAR(c.propeller_rate, 630.0 / 60.0, 1e-12);
    EXPECT_NEAR(law->command(50.0, {}, {}).rudder, 20.0 * M_PI / 180.0, 1e-15);  // held after the table
    EXPECT_EQ(law->type(), "controls");
    auto message = [&](const std::string& name, const std::string& text) {
        const std::string p = write(name, text);
        try {
            load_control_table(p);
        } catch (const error& e) {
            return std::string(e.what()).substr(p.size());
        }
        return std::string("no error");
    };
    EXPECT_EQ(message("c1.csv", "t,rudder_deg,rpm\n0,0,1\n1,0,1\n"), ":1: header 't,rudder_deg,rpm' (allowed: t_s,rudder_deg|rudder_rad,rpm|rps)");
    EXPECT_EQ(message("c2.csv", "t_s,rudder_deg,rpm\n0,0,1\n1,x,1\n"), ":3: column 2: 'x' is not a number");
    EXPECT_EQ(message("c3.csv", "t_s,rudder_deg,rpm\n0,0,1\n0,5,1\n"), ":3: t_s = 0 is not after the previous row's 0 (allowed: strictly increasing)");
    EXPECT_EQ(message("c4.csv", "t_s,rudder_deg,rpm\n0,95,1\n1,0,1\n"), ":2: column 2: 95 is out of range (allowed: [-90, 90] deg)");
    EXPECT_EQ(message("c5.csv", "t_s,rudder_deg,rpm\n0,0,1\n"), ":2: fewer than 2 data rows");
    EXPECT_EQ(message("c6.csv", "t_s,rudder_deg,rpm\n0,0\n1,0,1\n"), ":2: 2 columns (allowed: 3)");
}


TEST(FreeManoeuvre, FreeSimulationsInThreadsMatchSerialRuns) {
    // Two free runs sharing one model (and one control law) on two threads give the bytes of the
    // same runs one after the other.
    scenario s = load_scenario(test::source_path("validation/free/terry_fox_turning_35_40mm.toml"));
    auto m = make_model(s.model);
    auto run = [&](motion_sample& out) {
        simulation sim(m, s.free->initial, s.free->actuators, s.free->law);
        for (int i = 0; i < 800; ++i) sim.step();
        out = sim.state();
    };
    motion_sample serial, a, b;
    run(serial);
    std::thread ta([&] { run(a); }), tb([&] { run(b); });
    ta.join();
    tb.join();
    EXPECT_EQ(std::memcmp(&serial, &a, sizeof serial), 0);
    EXPECT_EQ(std::memcmp(&serial, &b, sizeof serial), 0);
}


}  // namespace
}  // namespace ihi
