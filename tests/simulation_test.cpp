// End-to-end runs of the step pipeline: invariants of the IHI model.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <tuple>
#include <type_traits>

#include <nlohmann/json.hpp>

#include "ihi/ihi.hpp"
#include "support.hpp"
#include "warning_listener.hpp"

using namespace ihi;
namespace fs = std::filesystem;

TEST(Simulation, NoIceGivesExactlyZeroLoads) {
    // The ice edge is 100 m ahead and the run covers 12 m: the hull never meets intact ice.
    scenario s = test::straight_scenario(0.3, 40.0, 10.0);
    s.model.initial_channel.edge_gap = 100.0;
    const run_result r = run_scenario(s);
    EXPECT_EQ(r.total.X.mean, 0.0);
    EXPECT_EQ(r.total.Y.mean, 0.0);
    EXPECT_EQ(r.total.N.mean, 0.0);
    EXPECT_EQ(r.total.X.std, 0.0);
}

TEST(Simulation, DisabledModuleContributesExactlyZero) {
    scenario s = test::straight_scenario(0.3, 30.0, 15.0);
    const run_result all = run_scenario(s);
    EXPECT_LT(all.breaking.X.mean, 0.0);
    EXPECT_LT(all.clearing.X.mean, 0.0);
    EXPECT_LT(all.buoyancy.X.mean, 0.0);
    for (int which = 0; which < 3; ++which) {
        scenario t = s;
        t.model.options.breaking = which != 0;
        t.model.options.clearing = which != 1;
        t.model.options.buoyancy = which != 2;
        const run_result r = run_scenario(t);
        const force_stats& off = which == 0 ? r.breaking : which == 1 ? r.clearing : r.buoyancy;
        EXPECT_EQ(off.X.mean, 0.0);
        EXPECT_EQ(off.Y.mean, 0.0);
        EXPECT_EQ(off.N.mean, 0.0);
        EXPECT_EQ(off.X.std, 0.0);
        // The other modules are unchanged (the modules are independent given the contact).
        if (which != 0) {
            EXPECT_EQ(r.breaking.X.mean, all.breaking.X.mean);
        }
        if (which != 1) {
            EXPECT_EQ(r.clearing.X.mean, all.clearing.X.mean);
        }
        if (which != 2) {
            EXPECT_EQ(r.buoyancy.X.mean, all.buoyancy.X.mean);
        }
        EXPECT_NEAR(r.total.X.mean, r.breaking.X.mean + r.clearing.X.mean + r.buoyancy.X.mean, 1e-9);
    }
}

TEST(Simulation, CalibrationFactorsScaleTheirModuleExactlyAndLeaveTheOthers) {
    // clearing_factor and buoyancy_factor multiply the whole module load, per segment and in total
    // (docs/calibration.md §1). Powers of two commute with rounding, so every statistic of the
    // scaled module is the unscaled one times the factor exactly; breaking is untouched (prescribed
    // motion: the contact does not depend on the loads). Both breaking processes.
    for (const auto process : {breaking_process_kind::mean_line_load, breaking_process_kind::cusp_cycle}) {
        scenario s = test::straight_scenario(0.3, 24.0, 12.0);
        s.model.options.breaking_process = process;
        const run_result a = run_scenario(s);
        s.model.options.clearing_factor = 2.0;
        s.model.options.buoyancy_factor = 0.5;
        const run_result b = run_scenario(s);
        EXPECT_LT(a.clearing.X.mean, 0.0);
        EXPECT_LT(a.buoyancy.X.mean, 0.0);
        EXPECT_EQ(b.clearing.X.mean, 2.0 * a.clearing.X.mean);
        EXPECT_EQ(b.clearing.X.std, 2.0 * a.clearing.X.std);
        EXPECT_EQ(b.clearing.N.mean, 2.0 * a.clearing.N.mean);
        EXPECT_EQ(b.buoyancy.X.mean, 0.5 * a.buoyancy.X.mean);
        EXPECT_EQ(b.buoyancy.Y.mean, 0.5 * a.buoyancy.Y.mean);
        EXPECT_EQ(b.breaking.X.mean, a.breaking.X.mean);
        EXPECT_EQ(b.breaking.X.std, a.breaking.X.std);
        EXPECT_NEAR(b.total.X.mean, b.breaking.X.mean + b.clearing.X.mean + b.buoyancy.X.mean, 1e-9 * std::abs(b.total.X.mean));
    }
}

TEST(Simulation, SymmetricHullStraightAheadHasNoSwayOrYaw) {
    const run_result r = run_scenario(test::straight_scenario(0.3, 40.0, 20.0));
    const double X = std::abs(r.total.X.mean);
    const double L = 3.7615;
    EXPECT_GT(X, 1.0);
    EXPECT_LT(std::abs(r.total.Y.mean), 0.01 * X);
    EXPECT_LT(std::abs(r.total.N.mean), 0.01 * X * L);
    // Stronger: symmetric geometry gives Y, N at round-off level.
    EXPECT_LT(std::abs(r.total.Y.mean), 1e-9 * X);
    // The channel is exactly one waterline beam wide.
    EXPECT_NEAR(r.channel_width_mean, 0.8027523, 1e-4);
}

TEST(Simulation, StraightAheadPerSegmentLoadsAreBendingAtTheBow) {
    auto m = make_model(test::straight_scenario().model);
    simulation sim(m, make_straight(0.3));
    for (int k = 0; k < 1500; ++k) sim.step();
    const auto& c = sim.contact();
    EXPECT_GT(c.n_contact, 10);
    EXPECT_EQ(c.n_bending, c.n_contact);  // the flared bow breaks in bending throughout
    // Only forward of the parallel midbody is in contact.
    for (std::size_t i = 0; i < sim.segment_loads().size(); ++i)
        if (sim.segment_loads()[i].contact_length > 0) {
            EXPECT_GT(m->segments()[i].p1.x + m->segments()[i].p2.x, 0.0);
        }
    EXPECT_LT(sim.forces().total.X, 0.0);
}

TEST(Simulation, BackingBreaksWithTheSternAndResistsAstern) {
    scenario s = test::straight_scenario(0.2, 50.0, 30.0);
    s.manoeuvre = make_backing(0.2);
    const run_result r = run_scenario(s);
    // Moving astern, the ice load points forward (X > 0).
    EXPECT_GT(r.total.X.mean, 1.0);
    EXPECT_GT(r.breaking.X.mean, 0.0);
    EXPECT_LT(std::abs(r.total.Y.mean), 1e-6 * r.total.X.mean);
    auto m = make_model(s.model);
    simulation sim(m, s.manoeuvre);
    for (int k = 0; k < 3000; ++k) sim.step();
    for (std::size_t i = 0; i < sim.segment_loads().size(); ++i)
        if (sim.segment_loads()[i].contact_length > 0) {
            EXPECT_LT(m->segments()[i].p1.x + m->segments()[i].p2.x, 0.0);
        }
}

TEST(Simulation, HostDrivenModeMatchesPrescribedMotion) {
    // Mode 2: the host sets the pose each step; same loads as the prescribed straight run.
    const scenario s = test::straight_scenario();
    auto m = make_model(s.model);
    simulation a(m, s.manoeuvre);
    simulation b(m, s.manoeuvre->sample(0.0));
    for (int k = 1; k <= 800; ++k) {
        a.step();
        b.set_ship_state(s.manoeuvre->sample(k * m->dt()));
        b.step();
        ASSERT_EQ(a.forces().total.X, b.forces().total.X) << k;
    }
}

namespace {
// A prescribed motion that turns non-finite at t = 0.05 s (a broken motion source).
class broken_motion final : public motion {
public:
    motion_sample sample(double t) const override {
        motion_sample s;
        s.pose.x = t < 0.045 ? 0.3 * t : std::nan("");
        s.velocity.u = 0.3;
        return s;
    }
    std::string type() const override { return "broken"; }
    double nominal_speed() const override { return 0.3; }
};
}  // namespace

TEST(Simulation, NonFiniteStateIsASimulationErrorAndPoisons) {
    const scenario s = test::straight_scenario();
    auto m = make_model(s.model);
    simulation sim(m, std::make_shared<broken_motion>());
    for (int k = 1; k <= 4; ++k) sim.step();
    try {
        sim.step();
        FAIL() << "no error";
    } catch (const error& e) {
        EXPECT_EQ(e.code(), errc::simulation_error);
        EXPECT_NE(std::string(e.what()).find("step 5"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("check inputs"), std::string::npos) << e.what();
    }
    try {
        sim.step();
        FAIL() << "no error";
    } catch (const error& e) {
        EXPECT_EQ(e.code(), errc::illegal_state);
    }
}

namespace {
void expect_refused(simulation& sim, const motion_sample& s, const std::string& needle) {
    try {
        sim.set_ship_state(s);
        FAIL() << "accepted: " << needle;
    } catch (const error& e) {
        EXPECT_EQ(e.code(), errc::invalid_input);
        EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
}
}  // namespace

TEST(Simulation, HostStateIsCheckedAndRefusedWithoutHarm) {
    // Mode 2: the rule of scenario files (the hull may not move more than one segment per step)
    // applies to host states too; a refused state is not taken and the run goes on.
    const scenario s = test::straight_scenario();
    auto m = make_model(s.model);
    const double seg = m->mean_segment_length();
    simulation sim(m, s.manoeuvre->sample(0.0));
    for (int k = 1; k <= 300; ++k) {
        sim.set_ship_state(s.manoeuvre->sample(k * m->dt()));
        sim.step();
    }
    const motion_sample now = sim.state();
    const std::string before = std::to_string(sim.forces().total.X);
    motion_sample bad = now;
    bad.pose.x += 50.0;  // +50 m in one step
    expect_refused(sim, bad, "more than one segment");
    bad = now;
    bad.pose.x -= 100.0;  // -100 m
    expect_refused(sim, bad, "more than one segment");
    bad = now;
    bad.pose.x += 1.01 * seg;  // just over one segment
    expect_refused(sim, bad, "more than one segment");
    bad = now;
    bad.pose.psi = 1e6;  // garbage heading
    expect_refused(sim, bad, "psi = 1e+06 rad is out of range");
    bad = now;
    bad.velocity.u = 1.01 * seg / m->dt();  // velocities that skip a segment per step
    expect_refused(sim, bad, "use a model with dt below");
    bad = now;
    bad.velocity.r = std::nan("");
    expect_refused(sim, bad, "non-finite");
    // Accepted: just under one segment, and a heading wrapped by 2 pi (unwrapped to the branch of
    // the current heading).
    motion_sample ok = now;
    ok.pose.x += 0.99 * seg;
    EXPECT_NO_THROW(sim.set_ship_state(ok));
    ok.pose.psi = now.pose.psi + 2.0 * units::pi;
    EXPECT_NO_THROW(sim.set_ship_state(ok));
    sim.step();
    EXPECT_NEAR(sim.state().pose.psi, now.pose.psi, 1e-12);
    EXPECT_EQ(sim.step_index(), 301);
}

TEST(Simulation, HostAt50HzAnd100HzGiveTheSameMeanLoads) {
    // A host at 50 Hz on a dt = 0.01 s model sets its state, then steps twice: the second step
    // dead-reckons the state at its velocities. PMM pure sway (velocities change every step) and
    // an R = 10 m turn with drift; means over the steady window within 1 % of the 100 Hz host.
    // Before dead reckoning, the second sub-step reused the pose and read exactly zero.
    const scenario base = test::straight_scenario();
    auto m = make_model(base.model);
    const double dt = m->dt();
    const std::shared_ptr<const motion> motions[] = {make_pure_sway(0.3, 0.2, 20.0),
                                                     make_constant_radius(0.3, 10.0, 10.0 * units::pi / 180.0, turn_direction::starboard)};
    for (const auto& mo : motions) {
        simulation h100(m, mo->sample(0.0)), h50(m, mo->sample(0.0));
        double x100 = 0, y100 = 0, n100 = 0, x50 = 0, y50 = 0, n50 = 0;
        int zero50 = 0, count = 0;
        const int steps = 4000;  // 40 s; mean over 20-40 s
        for (int k = 1; k <= steps; ++k) {
            h100.set_ship_state(mo->sample(k * dt));
            h100.step();
            if (k % 2 == 1) h50.set_ship_state(mo->sample(k * dt));  // 50 Hz: set, step 2
            h50.step();
            if (k > steps / 2) {
                x100 += h100.forces().total.X, y100 += h100.forces().total.Y, n100 += h100.forces().total.N;
                x50 += h50.forces().total.X, y50 += h50.forces().total.Y, n50 += h50.forces().total.N;
                zero50 += h50.forces().breaking.X == 0.0;
                ++count;
            }
        }
        EXPECT_EQ(zero50, 0) << mo->type() << ": sub-steps with no breaking load";
        EXPECT_LT(std::abs(x50 - x100), 0.01 * std::abs(x100)) << mo->type();
        // Y and N are compared on the scale of the yaw moment's and sway force's magnitudes
        // (the pure sway's mean Y and N are near zero).
        const double y_scale = std::max(std::abs(y100), 0.1 * std::abs(x100)), n_scale = std::max(std::abs(n100), 0.1 * std::abs(x100) * m->def().hull.length);
        EXPECT_LT(std::abs(y50 - y100), 0.01 * y_scale) << mo->type();
        EXPECT_LT(std::abs(n50 - n100), 0.01 * n_scale) << mo->type();
        EXPECT_GT(count, 0);
    }
}

TEST(Simulation, HostStepsWithoutNewStateDeadReckon) {
    // Without a new state, a step advances the last one at its body velocities: on a steady turn
    // this is the turn itself (advance_pose is the exact arc), so the poses agree with the
    // prescribed motion to rounding.
    const scenario base = test::straight_scenario();
    auto m = make_model(base.model);
    const auto mo = make_constant_radius(0.3, 10.0, 0.0, turn_direction::starboard);
    simulation h(m, mo->sample(0.0));
    h.set_ship_state(mo->sample(m->dt()));
    for (int k = 1; k <= 500; ++k) h.step();
    const motion_sample want = mo->sample(500 * m->dt());
    EXPECT_NEAR(h.state().pose.x, want.pose.x, 1e-9);
    EXPECT_NEAR(h.state().pose.y, want.pose.y, 1e-9);
    EXPECT_NEAR(h.state().pose.psi, want.pose.psi, 1e-12);
}

namespace {
std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}
}  // namespace

TEST(TestSupport, FirstDifferenceNamesTheByteAndTheLine) {
    // The determinism checks below print where outputs first differ: byte 8 is on line 2 here.
    EXPECT_EQ(test::first_difference(std::string("t,X\n0,1.5\n"), std::string("t,X\n0,1.5\n")), "");
    EXPECT_EQ(test::first_difference(std::string("t,X\n0,1.5\n"), std::string("t,X\n0,1.6\n")),
              "first difference at byte 8 of 10 / 10 (line 2)\n  a: 0,1.5\n  b: 0,1.6");
    EXPECT_EQ(test::first_difference(std::vector<unsigned char>{1, 2, 3}, std::vector<unsigned char>{1, 2}),
              "first difference at byte 2 of 3 / 2");
}

TEST(Simulation, SameScenarioTwiceGivesByteIdenticalOutputs) {
    const scenario s = test::straight_scenario(0.3, 30.0, 15.0);
    const fs::path base = test::test_dir("ihi_determinism");
    run_scenario_to_directory(s, (base / "a").string());
    run_scenario_to_directory(s, (base / "b").string());
    for (const char* f : {"timeseries.csv", "waterline_loads.csv", "channel.json", "channel.svg"}) {
        const std::string a = slurp(base / "a" / f), b = slurp(base / "b" / f);
        EXPECT_FALSE(a.empty()) << f;
        EXPECT_TRUE(a == b) << f << ": " << test::first_difference(a, b);
    }
    // summary.json: identical but for the wall-clock timing block.
    auto ja = nlohmann::json::parse(slurp(base / "a" / "summary.json"));
    auto jb = nlohmann::json::parse(slurp(base / "b" / "summary.json"));
    EXPECT_TRUE(ja.contains("performance"));
    ja.erase("performance");
    jb.erase("performance");
    EXPECT_TRUE(ja.dump() == jb.dump()) << "summary.json: " << test::first_difference(ja.dump(), jb.dump());
    // No temporary directories are left behind.
    int entries = 0;
    for (const auto& e : fs::directory_iterator(base)) {
        (void)e;
        ++entries;
    }
    EXPECT_EQ(entries, 2);
}

TEST(Simulation, SweepOnTwoThreadsEqualsSerialRuns) {
    // 8 simulations (speeds, radii, drifts) on 2 threads: bit-identical to one by one.
    std::vector<scenario> runs;
    for (int i = 0; i < 8; ++i) {
        scenario s = test::straight_scenario(0.2 + 0.05 * i, 12.0, 6.0);
        if (i % 2) s.manoeuvre = make_constant_radius(0.2 + 0.05 * i, 10.0 + i, units::deg_to_rad(2.0 * i), turn_direction::port);
        runs.push_back(s);
    }
    const std::vector<run_result> par = run_sweep(runs, 2);
    ASSERT_EQ(par.size(), runs.size());
    for (std::size_t i = 0; i < runs.size(); ++i) {
        const run_result ser = run_scenario(runs[i]);
        EXPECT_EQ(par[i].total.X.mean, ser.total.X.mean) << i;
        EXPECT_EQ(par[i].total.Y.mean, ser.total.Y.mean) << i;
        EXPECT_EQ(par[i].total.N.mean, ser.total.N.mean) << i;
        EXPECT_EQ(par[i].total.N.p95, ser.total.N.p95) << i;
    }
}

TEST(Simulation, OutputsAreByteIdenticalAcrossThreadCounts) {
    // Two scenarios written serially, then the same two written concurrently from two threads.
    std::vector<scenario> runs{test::straight_scenario(0.3, 15.0, 8.0), test::straight_scenario(0.3, 15.0, 8.0)};
    runs[1].manoeuvre = make_constant_radius(0.3, 10.0, 0.1, turn_direction::port);
    const fs::path base = test::test_dir("ihi_threads");
    for (std::size_t i = 0; i < runs.size(); ++i) run_scenario_to_directory(runs[i], (base / ("serial" + std::to_string(i))).string());
    std::vector<std::thread> pool;
    for (std::size_t i = 0; i < runs.size(); ++i)
        pool.emplace_back([&, i] { run_scenario_to_directory(runs[i], (base / ("thread" + std::to_string(i))).string()); });
    for (auto& t : pool) t.join();
    for (std::size_t i = 0; i < runs.size(); ++i)
        for (const char* f : {"timeseries.csv", "waterline_loads.csv", "channel.json", "channel_width.csv"}) {
            const std::string a = slurp(base / ("serial" + std::to_string(i)) / f), b = slurp(base / ("thread" + std::to_string(i)) / f);
            EXPECT_FALSE(a.empty()) << f;
            EXPECT_TRUE(a == b) << i << " " << f << ": " << test::first_difference(a, b);
        }
}

namespace {
// Every step's loads, pose and channel size as raw bytes.
std::vector<unsigned char> record(simulation& sim, int steps, const std::shared_ptr<const motion>& host = nullptr) {
    std::vector<unsigned char> out;
    auto put = [&](const void* p, std::size_t n) {
        const auto* c = static_cast<const unsigned char*>(p);
        out.insert(out.end(), c, c + n);
    };
    for (int k = 0; k < steps; ++k) {
        if (host) sim.set_ship_state(host->sample(static_cast<double>(sim.step_index() + 1) * sim.get_model().dt()));
        sim.step();
        const force_breakdown& f = sim.forces();
        put(&f, sizeof f);
        put(&sim.state(), sizeof(motion_sample));
        const double a = sim.channel_area();
        put(&a, sizeof a);
        const std::int64_t u = sim.channel_updates();
        put(&u, sizeof u);
    }
    return out;
}
}  // namespace

TEST(Simulation, SaveAndRestoreContinueBitIdentically) {
    // Run 200 steps, save, run 200 more; restore, run 200 -> the same bytes. A turn at 0.6 m/s
    // (a channel update every ~5 steps), prescribed and host-driven, and a restore into a second
    // simulation of the same model and motion.
    scenario s = test::straight_scenario(0.6, 20.0, 5.0);
    s.manoeuvre = make_constant_radius(0.6, 10.0, units::deg_to_rad(10.0), turn_direction::starboard);
    auto m = make_model(s.model);
    for (bool host_driven : {false, true}) {
        simulation sim = host_driven ? simulation(m, s.manoeuvre->sample(0.0)) : simulation(m, s.manoeuvre);
        const auto host = host_driven ? s.manoeuvre : nullptr;
        record(sim, 200, host);
        const simulation_state saved = sim.save_state();
        EXPECT_EQ(saved.step_index(), 200);
        const auto first = record(sim, 200, host);
        sim.restore_state(saved);
        EXPECT_EQ(sim.step_index(), 200);
        const auto again = record(sim, 200, host);
        ASSERT_EQ(first.size(), again.size());
        EXPECT_TRUE(first == again) << "host_driven = " << host_driven << ": " << test::first_difference(first, again);
        // The saved state is not changed by running on: restore it a second time.
        sim.restore_state(saved);
        const auto resumed = record(sim, 200, host);
        EXPECT_TRUE(resumed == first) << test::first_difference(resumed, first);
        if (!host_driven) {
            simulation other(m, s.manoeuvre);
            other.restore_state(saved);
            const auto other_run = record(other, 200);
            EXPECT_TRUE(other_run == first) << test::first_difference(other_run, first);
        }
        // Through bytes, into a fresh simulation of a model built anew from the same definition
        // (as a new process would): the same bytes again, and the same serialisation.
        const std::vector<std::uint8_t> bytes = saved.serialize();
        auto m2 = make_model(s.model);
        simulation fresh = host_driven ? simulation(m2, s.manoeuvre->sample(0.0)) : simulation(m2, s.manoeuvre);
        const simulation_state back = fresh.deserialize_state(bytes.data(), bytes.size());
        EXPECT_EQ(back.step_index(), 200);
        EXPECT_TRUE(back.serialize() == bytes) << test::first_difference(back.serialize(), bytes);
        fresh.restore_state(back);
        const auto fresh_run = record(fresh, 200, host);
        EXPECT_TRUE(fresh_run == first) << "host_driven = " << host_driven << ": " << test::first_difference(fresh_run, first);
    }
    // A state of another model is refused; so is an empty one.
    simulation other_model(make_model(s.model), s.manoeuvre);
    simulation sim(m, s.manoeuvre);
    sim.step();
    EXPECT_THROW(other_model.restore_state(sim.save_state()), error);
    EXPECT_THROW(sim.restore_state(simulation_state{}), error);
}

TEST(Simulation, SerialisedStatesAreCheckedWithClearErrors) {
    scenario s = test::straight_scenario(0.3, 20.0, 5.0);
    auto m = make_model(s.model);
    simulation sim(m, s.manoeuvre);
    for (int k = 0; k < 50; ++k) sim.step();
    const std::vector<std::uint8_t> bytes = sim.save_state().serialize();
    auto refused = [&](const simulation& target, std::vector<std::uint8_t> b, const std::string& needle) {
        try {
            (void)target.deserialize_state(b.data(), b.size());
            ADD_FAILURE() << "accepted: " << needle;
        } catch (const error& e) {
            EXPECT_EQ(e.code(), errc::invalid_input);
            EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
        }
    };
    refused(sim, std::vector<std::uint8_t>(bytes.begin(), bytes.begin() + bytes.size() / 2), "truncated");
    auto trailing = bytes;
    trailing.push_back(0);
    refused(sim, trailing, "trailing bytes");
    auto magic = bytes;
    magic[0] ^= 0xff;
    refused(sim, magic, "not an ihi simulation state");
    scenario other = s;
    other.model.dt = 0.005;
    simulation other_dt(make_model(other.model), s.manoeuvre);
    refused(other_dt, bytes, "another model");
    other = s;
    other.model.ice.thickness = 0.05;
    simulation other_ice(make_model(other.model), s.manoeuvre);
    refused(other_ice, bytes, "another model");
    simulation host(m, s.manoeuvre->sample(0.0));
    refused(host, bytes, "mode 1, this simulation of mode 2");
    EXPECT_THROW((void)simulation_state{}.serialize(), error);
}

TEST(Simulation, SimulationsInSeveralThreadsDoNotInterfere) {
    // Four simulations (two sharing one model) stepped concurrently on four threads give the
    // same bytes as the same four stepped one after the other.
    scenario s = test::straight_scenario(0.6, 20.0, 5.0);
    auto m = make_model(s.model);
    std::vector<std::shared_ptr<const motion>> motions{
        make_constant_radius(0.6, 10.0, 0.0, turn_direction::port), make_straight(0.3), make_pure_sway(0.6, 0.5, 10.0),
        make_constant_radius(0.3, 20.0, units::deg_to_rad(5.0), turn_direction::starboard)};
    auto run_one = [&](std::size_t i) {
        simulation sim(i < 2 ? m : make_model(s.model), motions[i]);
        return record(sim, 400);
    };
    std::vector<std::vector<unsigned char>> serial, parallel(motions.size());
    for (std::size_t i = 0; i < motions.size(); ++i) serial.push_back(run_one(i));
    std::vector<std::thread> threads;
    for (std::size_t i = 0; i < motions.size(); ++i) threads.emplace_back([&, i] { parallel[i] = run_one(i); });
    for (auto& t : threads) t.join();
    for (std::size_t i = 0; i < motions.size(); ++i)
        EXPECT_TRUE(serial[i] == parallel[i]) << i << ": " << test::first_difference(serial[i], parallel[i]);
}

TEST(Simulation, ModelsAreBuiltValidatedOnly) {
    // Only make_model() builds a model (a model built around it would skip validation and the
    // completion of the ice: it once reported a crushing strength of 0).
    static_assert(!std::is_constructible_v<model, model_def>);
    static_assert(!std::is_default_constructible_v<model::construct_key>);
    const auto m = make_model(test::straight_scenario().model);
    EXPECT_GT(m->ice().crushing_strength, 0.0);
    // make_model() checks the options a C++ embedder sets in code as the scenario reader checks
    // file keys: NaN and out-of-range values are refused with the option and its range.
    for (auto [field, value, expected] :
         {std::tuple{&model_options::absorb_tolerance, std::nan(""), "options.absorb_tolerance: nan is out of range (allowed: [0, 1] contact tolerances)"},
          std::tuple{&model_options::absorb_tolerance, 1.5, "options.absorb_tolerance: 1.5 is out of range (allowed: [0, 1] contact tolerances)"},
          std::tuple{&model_options::reentry_dilation, std::nan(""), "options.reentry_dilation: nan is out of range (allowed: [0, 0.1] segment lengths)"},
          std::tuple{&model_options::reentry_dilation, -0.01, "options.reentry_dilation: -0.01 is out of range (allowed: [0, 0.1] segment lengths)"}}) {
        model_def d = test::straight_scenario().model;
        d.options.*field = value;
        try {
            make_model(d);
            ADD_FAILURE() << expected << " was accepted";
        } catch (const error& e) {
            EXPECT_EQ(e.code(), errc::invalid_input);
            EXPECT_EQ(std::string(e.what()), std::string("model: ") + expected);
        }
    }
}

TEST(Simulation, WarningsAreCountedReportedSavedAndRestored) {
    // The penetration cap is one mean segment length. With the channel updated only every 2
    // segment lengths of travel (channel_update_distance = 2), the bow runs up to 2 segment
    // lengths into the ice between updates: pieces deeper than the cap, penetration_capped
    // counted. With the default 0.5 (at most 0.5 segment plus one step of 0.005 m, below the
    // cap) it never is. The counts are part of the state: a restored run continues with them,
    // through bytes too.
    test::expect_warning(warning::penetration_capped);
    scenario s = test::straight_scenario(0.3, 20.0, 5.0);
    auto plain = make_model(s.model);
    s.model.options.channel_update_distance = 2.0;
    auto m = make_model(s.model);
    simulation normal(plain, s.manoeuvre), sparse(m, s.manoeuvre);
    for (int k = 0; k < 800; ++k) {
        normal.step();
        sparse.step();
    }
    EXPECT_EQ(normal.warnings()[warning::penetration_capped], 0);
    const std::int64_t capped = sparse.warnings()[warning::penetration_capped];
    EXPECT_GT(capped, 0);
    for (warning w : {warning::crossings_truncated, warning::turning_angle_floor, warning::bottom_slope_floor}) {
        EXPECT_EQ(normal.warnings()[w], 0) << to_string(w);
        EXPECT_EQ(sparse.warnings()[w], 0) << to_string(w);
    }
    EXPECT_EQ(sparse.warnings().total(), capped + sparse.warnings()[warning::exact_union_fallback]);
    const simulation_state saved = sparse.save_state();
    for (int k = 0; k < 200; ++k) sparse.step();
    const warning_counts later = sparse.warnings();
    EXPECT_GT(later[warning::penetration_capped], capped);
    sparse.restore_state(saved);
    EXPECT_EQ(sparse.warnings()[warning::penetration_capped], capped);
    const std::vector<std::uint8_t> bytes = saved.serialize();
    simulation fresh(make_model(s.model), s.manoeuvre);
    fresh.restore_state(fresh.deserialize_state(bytes.data(), bytes.size()));
    EXPECT_EQ(fresh.warnings()[warning::penetration_capped], capped);
    for (int k = 0; k < 200; ++k) {
        sparse.step();
        fresh.step();
    }
    for (int w = 0; w < warning_kinds; ++w) {
        EXPECT_EQ(sparse.warnings().count[w], later.count[w]) << to_string(static_cast<warning>(w));
        EXPECT_EQ(fresh.warnings().count[w], later.count[w]) << to_string(static_cast<warning>(w));
    }
}

TEST(Simulation, SummaryReportsEveryWarningKind) {
    // summary.json "warnings": every kind by name, with the simulation's count (0 in a plain run).
    const scenario s = test::straight_scenario(0.3, 5.0, 1.0);
    const fs::path dir = test::test_dir() / "ihi_warnings_summary";
    run_scenario_to_directory(s, dir.string());
    const auto j = nlohmann::json::parse(slurp(dir / "summary.json"));
    ASSERT_TRUE(j.contains("warnings"));
    EXPECT_EQ(j["warnings"].size(), static_cast<std::size_t>(warning_kinds));
    for (int w = 0; w < warning_kinds; ++w) {
        const char* name = to_string(static_cast<warning>(w));
        ASSERT_TRUE(j["warnings"].contains(name)) << name;
        EXPECT_EQ(j["warnings"][name].get<std::int64_t>(), 0) << name;
    }
}

TEST(Simulation, ANeedleStemFloorsTheBottomSlopeOnce) {
    // covered_bottom(): the submerged ice reaches the bottom aft of the stem's slope run
    // T / tan(phi), tan(phi) = tan(psi) sin(alpha) at the leading end, floored at 1e-6. A stem
    // whose first waterline stretch runs 0.8 m aft rising only 1e-7 m (alpha = 1.25e-7 rad) with
    // psi = 45 deg has tan(phi) = 1.25e-7: floored, bottom_slope_floor counted once (travel
    // ahead). The stern (alpha = atan(0.25 / 0.2) = 51 deg, psi = 80 deg) is not floored.
    test::expect_warning(warning::bottom_slope_floor);
    model_def d;
    d.dt = 0.01;
    d.hull.name = "needle";
    d.hull.length = 2.0;
    d.hull.beam = 0.5;
    d.hull.draught = 0.1;
    d.hull.mass = 60.0;
    d.hull.yaw_inertia = 15.0;
    const double deg = units::pi / 180.0;
    d.hull.starboard = {{1.0, 0.0, 45 * deg},
                        {0.2, 1e-7, 45 * deg},
                        {0.0, 0.25, 90 * deg},
                        {-0.8, 0.25, 90 * deg},
                        {-1.0, 0.0, 80 * deg}};
    const auto m = make_model(d);
    simulation sim(m, motion_sample{});
    EXPECT_EQ(sim.warnings()[warning::bottom_slope_floor], 1);
    EXPECT_EQ(sim.warnings().total(), 1);
    // The Terry Fox model: not floored.
    simulation plain(make_model(test::straight_scenario().model), motion_sample{});
    EXPECT_EQ(plain.warnings().total(), 0);
}

// The channel update rule (docs/model.md §2.2): the hull moves
// d_u = max(channel_update_distance x mean segment length, channel_update_min_distance x L)
// between updates. The floor keeps fine segment counts from updating more often (the update
// frequency, and with it the cost of a step, would grow as the square of the segment count).
TEST(ChannelUpdate, UpdateDistanceIsHalfASegmentWithAFloorOfTwoThousandthsOfTheLength) {
    model_def d = test::straight_scenario().model;
    d.dt = 0.001;  // fine enough for 4000 segments per side (1 mm)
    const double L = d.hull.length;
    for (int n : {4, 30, 60, 120, 240, 250, 480, 960, 2000, 4000}) {
        d.options.segments_per_side = n;
        const auto m = make_model(d);
        const double half_segment = 0.5 * m->mean_segment_length();
        // The guarantee: never below 0.002 L, whatever the segment count.
        EXPECT_GE(m->channel_update_distance(), 0.002 * L) << n;
        EXPECT_EQ(m->channel_update_distance(), std::max(half_segment, 0.002 * L)) << n;
        // The waterline perimeter is at least 2 L, so up to 250 segments per side half a segment
        // is at least L / 500: the floor is inactive and d_u is the old value bit for bit.
        if (n <= 250) {
            EXPECT_EQ(m->channel_update_distance(), 0.5 * m->mean_segment_length()) << n;
        }
        if (n >= 480) {
            EXPECT_EQ(m->channel_update_distance(), 0.002 * L) << n;
        }
    }
    // Terry Fox model (L = 3.761 m): 0.002 L = 7.52 mm against half a segment of 4.28 mm at 480.
    d.options.segments_per_side = 480;
    EXPECT_NEAR(make_model(d)->channel_update_distance(), 7.523e-3, 1e-6);
    // 0 = every step (the reference), floor or not; floor 0 = half a segment at any count.
    d.options.channel_update_distance = 0.0;
    EXPECT_EQ(make_model(d)->channel_update_distance(), 0.0);
    d.options.channel_update_distance = 0.5;
    d.options.channel_update_min_distance = 0.0;
    const auto m0 = make_model(d);
    EXPECT_EQ(m0->channel_update_distance(), 0.5 * m0->mean_segment_length());
    // Out of range or NaN: refused with the option and its range.
    for (double bad : {-0.001, 0.2, std::nan("")}) {
        d.options.channel_update_min_distance = bad;
        try {
            make_model(d);
            ADD_FAILURE() << bad << " was accepted";
        } catch (const error& e) {
            EXPECT_EQ(e.code(), errc::invalid_input);
            EXPECT_NE(std::string(e.what()).find("options.channel_update_min_distance: "), std::string::npos)
                << e.what();
            EXPECT_NE(std::string(e.what()).find("(allowed: [0, 0.1] waterline lengths)"), std::string::npos)
                << e.what();
        }
    }
}

TEST(ChannelUpdate, HullMovesAtLeastTheFloorBetweenUpdatesAtFineSegments) {
    // R = 10 m turn at 0.3 m/s with 480 segments per side: every waterline vertex moves at most
    // ~3.1 mm per step, so the old rule (half a segment, 4.28 mm) updated every second step;
    // with the floor (7.52 mm) no two updates are closer than 0.002 L of travel of the
    // farthest-moving vertex, i.e. every third step here.
    scenario s = test::straight_scenario();
    s.model.options.segments_per_side = 480;
    const auto m = make_model(s.model);
    const auto turn = make_constant_radius(0.3, 10.0, 0.0, turn_direction::starboard);
    simulation sim{m, turn};
    const double floor_m = 0.002 * s.model.hull.length;
    auto max_move = [&](const pose& a, const pose& b) {
        double moved = 0.0;
        for (const vec2& v : m->waterline()) {
            const double ax = a.x + std::cos(a.psi) * v.x - std::sin(a.psi) * v.y,
                         ay = a.y + std::sin(a.psi) * v.x + std::cos(a.psi) * v.y;
            const double bx = b.x + std::cos(b.psi) * v.x - std::sin(b.psi) * v.y,
                         by = b.y + std::sin(b.psi) * v.x + std::cos(b.psi) * v.y;
            moved = std::max(moved, std::hypot(bx - ax, by - ay));
        }
        return moved;
    };
    pose at_update = turn->sample(0.0).pose;
    std::int64_t updates = 0;
    double least = 1e9;
    for (int k = 0; k < 600; ++k) {
        sim.step();
        if (sim.channel_updates() == updates) continue;
        ASSERT_EQ(sim.channel_updates(), updates + 1) << "at most one update per step";
        updates = sim.channel_updates();
        least = std::min(least, max_move(at_update, sim.state().pose));
        at_update = sim.state().pose;
    }
    EXPECT_GE(least, floor_m * (1.0 - 1e-9));
    EXPECT_EQ(updates, 200);  // one step in three over 600 steps (3 x 3.07 mm >= 7.52 mm > 2 x 3.07 mm)
}

TEST(RunStatistics, PercentilesResultantAndNamedWindows) {
    // Straight ahead at 0.3 m/s: the total surge load is negative, so its 5th percentile is its
    // largest magnitude and p5 <= mean <= p95. The resultant |F| = hypot(X, Y) >= |X| at every step,
    // so its mean >= |mean X|; the mean load points astern (body direction 180 deg, Y ~ 0; the
    // heading is 0, so the earth direction is the same).
    scenario s = test::straight_scenario(0.3, 30.0, 15.0);
    s.output.windows = {{"steady_copy", 15.0, 30.0}, {"early", 0.5, 3.0}, {"late", 15.0, 22.5}, {"later", 22.5, 30.0}};
    const run_result r = run_scenario(s);
    const load_stats& X = r.total.X;
    // (the mean line load has little variance straight ahead: allow rounding)
    EXPECT_LE(X.p5, X.mean + 1e-9 * std::abs(X.mean));
    EXPECT_LE(X.mean, X.p95 + 1e-9 * std::abs(X.mean));
    EXPECT_LE(X.min, X.p5);
    EXPECT_GE(r.resultant.magnitude.mean, std::abs(X.mean) * (1.0 - 1e-12));
    EXPECT_NEAR(std::abs(r.resultant.dir_body_deg), 180.0, 0.5);
    EXPECT_NEAR(std::abs(r.resultant.dir_earth_deg), 180.0, 0.5);
    ASSERT_EQ(r.windows.size(), 4u);
    // A named window equal to the steady window has the steady window's statistics bit for bit.
    const window_stats& copy = r.windows[0];
    EXPECT_EQ(copy.name, "steady_copy");
    EXPECT_EQ(copy.total.X.mean, X.mean);
    EXPECT_EQ(copy.total.X.p5, X.p5);
    EXPECT_EQ(copy.total.Y.p95, r.total.Y.p95);
    EXPECT_EQ(copy.breaking.N.std, r.breaking.N.std);
    EXPECT_EQ(copy.resultant.magnitude.mean, r.resultant.magnitude.mean);
    // Two halves of the window: their step counts add up to the whole's, and the whole's mean is
    // their count-weighted mean (to rounding).
    const window_stats &a = r.windows[2], &b = r.windows[3];
    EXPECT_EQ(a.samples + b.samples, copy.samples + 1);  // t = 22.5 s belongs to both (closed windows)
    const double dt = s.model.dt;
    EXPECT_EQ(copy.samples, static_cast<std::size_t>(std::llround(15.0 / dt)) + 1);  // both ends: 15 s / dt + 1
    const double joint =
        (a.total.X.mean * static_cast<double>(a.samples) + b.total.X.mean * static_cast<double>(b.samples)) /
        static_cast<double>(a.samples + b.samples);
    EXPECT_NEAR(joint, X.mean, 0.02 * std::abs(X.mean));
    // A window before the steady window (the bow entering the ice) exists and differs.
    EXPECT_EQ(r.windows[1].samples, 251u);  // 0.5 s .. 3 s at dt = 0.01 s, both ends
    EXPECT_EQ(r.windows[1].from, 0.5);
}

TEST(RunStatistics, ChannelWidthLeavesOutTheOpenWaterAtTheStart) {
    // The stationary ship in ice drifting onto its bow starts in the open water before the ice
    // edge: there the cross-section spans the open-water box (15 m for a 0.8 m beam), which is no
    // channel. Those samples are left out (and counted); every width written is the cut channel's,
    // within 5 % of the beam B = 0.8028 m (the straight channel is the swept waterline).
    const scenario s = load_scenario(test::source_path("validation/ice_field/stationary_drift_v030.toml"));
    const fs::path dir = test::test_dir("sd");
    run_scenario_to_directory(s, dir.string());
    std::ifstream csv(dir / "channel_width.csv");
    std::string line;
    std::getline(csv, line);
    int rows = 0;
    while (std::getline(csv, line)) {
        const std::size_t c = line.find(',', line.find(',', line.find(',', line.find(',') + 1) + 1) + 1);
        const double w = std::stod(line.substr(c + 1));
        EXPECT_NEAR(w, s.model.hull.beam, 0.05 * s.model.hull.beam) << line;
        ++rows;
    }
    EXPECT_GT(rows, 100);
    const nlohmann::json j = nlohmann::json::parse(std::ifstream(dir / "summary.json"));
    EXPECT_GT(j["channel"]["width_samples_left_out"].get<int>(), 10);
}
