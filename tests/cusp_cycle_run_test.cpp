// Whole runs with breaking_process = cusp_cycle (docs/model.md §3.10): the process, its
// invariants and its convergence.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <utility>

#include "ihi/ihi.hpp"
#include "support.hpp"

using namespace ihi;

namespace {

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

scenario cusp_straight(double v = 0.3, double duration = 40.0, double steady_from = 20.0) {
    scenario s = test::straight_scenario(v, duration, steady_from);
    s.model.options.breaking_process = breaking_process_kind::cusp_cycle;
    return s;
}

struct event_tally {
    long count = 0;
    double radius = 0.0, angle = 0.0;
    double y_min = 1e9, y_max = -1e9;  // body y of the events
};

// Steps a run through, collecting the events after `from` [s].
event_tally run_events(const scenario& s, double from, simulation* out = nullptr) {
    simulation sim(make_model(s.model), s.manoeuvre);
    event_tally e;
    const long n = std::lround(s.duration / s.model.dt);
    for (long k = 0; k < n; ++k) {
        sim.step();
        if (sim.time() < from) continue;
        for (const breaking_event& b : sim.breaking_events()) {
            ++e.count;
            e.radius += b.radius;
            e.angle += b.angle;
            e.y_min = std::min(e.y_min, b.at_body.y);
            e.y_max = std::max(e.y_max, b.at_body.y);
            // Sliding contacts go without load (mode sliding, force 0); crushed deeper than R: the
            // load then (>= 0); failures carry their strength.
            if (b.mode == failure_mode::sliding) EXPECT_EQ(b.force, 0.0);
            else if (b.mode == failure_mode::crushing) EXPECT_GE(b.force, 0.0);
            else EXPECT_GT(b.force, 0.0);
            EXPECT_NE(b.mode, failure_mode::none);
        }
    }
    if (out) *out = std::move(sim);
    return e;
}

}  // namespace

TEST(CuspCycleRun, StraightAheadBreaksCuspsAndCutsAChannelWiderThanTheBeam) {
    const scenario s = cusp_straight();
    const run_result r = run_scenario(s);
    const double B = make_model(s.model)->max_beam();
    // The channel edge is the real ice edge: wider than the hull, and scalloped.
    EXPECT_GT(r.channel_width_mean, 1.02 * B);
    EXPECT_GT(r.channel_width_max - r.channel_width_min, 0.01 * B);
    // The loads cycle (the mean-line-load process gives std ~ 1e-12 N here).
    EXPECT_GT(r.breaking.X.std, 0.2 * std::abs(r.breaking.X.mean));
    EXPECT_LT(r.breaking.X.mean, 0.0);
    EXPECT_LT(r.clearing.X.mean, 0.0);
    EXPECT_LT(r.buoyancy.X.mean, 0.0);
    // Straight ahead the loads are symmetric: Y and N vanish in the mean against X.
    EXPECT_LT(std::abs(r.total.Y.mean), 1e-3 * std::abs(r.total.X.mean));
    const event_tally e = run_events(s, s.output.steady_from);
    ASSERT_GT(e.count, 100);
    const double R = e.radius / e.count;
    const double lc = characteristic_length(make_model(s.model)->ice());
    // Mean cusp: R = C_l l_c (1 + C_v v_n) with 0 < v_n <= 0.3 m/s, C_v = -0.467 s/m: [0.86, 1] C_l l_c.
    EXPECT_GT(R, 0.25 * lc * (1.0 - 0.467 * 0.3) * 0.999);
    EXPECT_LT(R, 0.25 * lc * 1.001);
    // Port and starboard break alike.
    EXPECT_NEAR(e.y_min, -e.y_max, 0.05 * B);
}

TEST(CuspCycleRun, MeanLoadsConvergeInDtAndSegmentsStraightAhead) {
    // One run's mean resistance carries a sampling error (batch means: ~5 N of ~ -170 N over a
    // 37.6 s window), and the sequence of cusps changes with dt or the segments: the means are
    // averaged over four seeds of scattered R (cusp_scatter 0.29), the same seeds for each
    // variant (paired). Measured over 20 seeds: dt / 2 -1.0 % +- 0.7 %, 2 x segments -0.9 % +- 0.9 %
    // (validation/README.md); the R = 10 m turn: tests/cusp_convergence_long_test.cpp (label long).
    auto mean_of = [](double dt_factor, int segment_factor) {
        std::array<double, 4> x{}, se{};
        for (unsigned seed : {1u, 2u, 3u, 4u}) {
            scenario s = cusp_straight(0.3, 57.7, 20.1);
            s.model.options.cusp_scatter = 0.29;
            s.model.options.cusp_seed = seed;
            s.model.dt *= dt_factor;
            s.model.options.segments_per_side *= segment_factor;
            const run_result r = run_scenario(s);
            x[seed - 1] = r.total.X.mean;
            se[seed - 1] = r.total.X.mean_se;
        }
        return std::pair{x, se};
    };
    const auto [a, a_se] = mean_of(1.0, 1);
    const auto [b, b_se] = mean_of(0.5, 1);
    const auto [c, c_se] = mean_of(1.0, 2);
    auto mean = [](const std::array<double, 4>& v) { return (v[0] + v[1] + v[2] + v[3]) / 4.0; };
    // Each run's batch-means standard error: a few newtons, a few percent of the mean.
    for (double e : a_se) {
        EXPECT_GT(e, 0.005 * std::abs(mean(a)));
        EXPECT_LT(e, 0.06 * std::abs(mean(a)));
    }
    EXPECT_LT(rel(mean(b), mean(a)), 0.03) << mean(a) << " vs " << mean(b) << " (dt / 2)";
    EXPECT_LT(rel(mean(c), mean(a)), 0.03) << mean(a) << " vs " << mean(c) << " (2 x segments)";
}

TEST(CuspCycleRun, ResistanceRisesWithSpeed) {
    // The matrix cases at 0.1 and 0.6 m/s (their windows of 1.6 to 4.6 waterline lengths): the
    // resistance rises, from clearing (~ V^2: 0.4 N -> 15 N) and from the breaking length shrinking
    // with v_n (C_v < 0: more cusps per metre). Measured: -156.8 N -> -171.6 N.
    scenario slow = load_scenario(test::source_path("validation/terry_fox/straight_v010.toml"));
    scenario fast = load_scenario(test::source_path("validation/terry_fox/straight_v060.toml"));
    slow.model.options.breaking_process = fast.model.options.breaking_process = breaking_process_kind::cusp_cycle;
    const run_result a = run_scenario(slow), b = run_scenario(fast);
    EXPECT_LT(b.total.X.mean, a.total.X.mean * 1.05);  // X < 0: at least 5 % more resistance
    EXPECT_LT(b.clearing.X.mean, 10.0 * a.clearing.X.mean);
}

TEST(CuspCycleRun, RunsAreDeterministicAndStatesRestoreBitIdentically) {
    scenario s = cusp_straight(0.3, 16.0, 8.0);
    s.model.options.cusp_scatter = 0.2;
    s.model.options.cusp_seed = 42;
    const auto m = make_model(s.model);
    simulation a(m, s.manoeuvre), b(m, s.manoeuvre);
    for (int k = 0; k < 800; ++k) a.step(), b.step();
    const auto sa = a.save_state().serialize(), sb = b.save_state().serialize();
    ASSERT_EQ(sa, sb) << test::first_difference(sa, sb);
    // Continue a copy restored from bytes: bit-identical to the original.
    simulation c(m, s.manoeuvre);
    c.restore_state(c.deserialize_state(sa.data(), sa.size()));
    for (int k = 0; k < 600; ++k) {
        a.step(), c.step();
        ASSERT_EQ(a.forces().total.X, c.forces().total.X) << "step " << a.step_index();
        ASSERT_EQ(a.breaking_events().size(), c.breaking_events().size());
    }
    // Another seed gives another run.
    scenario s2 = s;
    s2.model.options.cusp_seed = 43;
    simulation d(make_model(s2.model), s2.manoeuvre);
    for (int k = 0; k < 1400; ++k) d.step();
    EXPECT_NE(d.forces().total.X, a.forces().total.X);
}

TEST(CuspCycleRun, SeedScatterOfTheMeanIsSmallStraightAhead) {
    // With R scattered per cusp (CoV 0.29, the Aalto code's value) the mean resistance over the
    // validation window (20.1 ... 57.7 s at 0.3 m/s) differs between seeds by sampling only: the
    // coefficient of variation of the means over four seeds stays below 5 % (measured: 3 %).
    std::vector<double> x;
    for (unsigned seed : {1u, 2u, 3u, 4u}) {
        scenario s = cusp_straight(0.3, 57.7, 20.1);
        s.model.options.cusp_scatter = 0.29;
        s.model.options.cusp_seed = seed;
        x.push_back(run_scenario(s).total.X.mean);
    }
    double m = 0.0, v = 0.0;
    for (double xi : x) m += xi / x.size();
    for (double xi : x) v += (xi - m) * (xi - m) / (x.size() - 1);
    EXPECT_LT(std::sqrt(v) / std::abs(m), 0.05) << "mean " << m << ", std " << std::sqrt(v);
}

TEST(CuspCycleRun, FroudeScalingHoldsForTheCuspCycle) {
    // As FroudeScaling.ModelAndFullScaleLoadsScaleAsLambdaCubed, with the cusp cycle: every rule of
    // the process is dimensionally consistent (lengths in R or h, times in R / v_n), so forces
    // scale x lambda^3.
    const double lam = 21.8, sl = std::sqrt(lam);
    scenario m = cusp_straight(0.3, 30.0, 15.0);
    scenario f = m;
    f.model.hull = load_hull(test::source_path("hulls/terry_fox_full.toml"));
    f.model.ice.preset = ice_preset::model_ice;
    f.model.ice.water_density = 1000.0;  // the model's tank water (Froude scaling keeps densities)
    f.model.ice.thickness *= lam;
    f.model.ice.flexural_strength *= lam;
    f.model.dt *= sl;
    f.duration *= sl;
    f.output.steady_from *= sl;
    f.manoeuvre = make_straight(0.3 * sl);
    const run_result rm = run_scenario(m), rf = run_scenario(f);
    const double l3 = lam * lam * lam;
    for (auto mod : {&run_result::breaking, &run_result::clearing, &run_result::buoyancy, &run_result::total})
        EXPECT_NEAR((rf.*mod).X.mean / ((rm.*mod).X.mean * l3), 1.0, 0.01);
}

TEST(CuspCycleRun, NoIceNoLoadAndTheMeanLineLoadProcessIsUntouched) {
    scenario s = cusp_straight(0.3, 10.0, 5.0);
    s.model.open_water = true;
    const run_result r = run_scenario(s);
    EXPECT_EQ(r.total.X.mean, 0.0);
    EXPECT_EQ(r.total.Y.mean, 0.0);
    // The default process has no events.
    scenario d = test::straight_scenario(0.3, 20.0, 10.0);
    ASSERT_EQ(d.model.options.breaking_process, breaking_process_kind::mean_line_load);
    EXPECT_EQ(run_events(d, 0.0).count, 0);
}

TEST(CuspCycleRun, PortAndStarboardTurnsMirror) {
    // R = 10 m, 0.3 m/s, drift 5 deg (the matrix case) to starboard and to port, no scatter: the
    // port run is the mirror image (X equal, Y and N opposite). The cusp cycle is chaotic in its
    // sequence of cusps, so the means agree statistically, not bit for bit: within 2 % of the
    // sway and yaw scale |Y| + 0.01 |X|, |N| + 0.01 |X| L (measured: 0.2 %).
    scenario s = load_scenario(test::source_path("validation/terry_fox/drift_r10_v030_p05.toml"));
    s.model.options.breaking_process = breaking_process_kind::cusp_cycle;
    scenario p = load_scenario(test::source_path("validation/terry_fox/drift_r10_v030_p05.toml"), {{"manoeuvre.turn", "\"port\""}});
    p.model.options.breaking_process = breaking_process_kind::cusp_cycle;
    const run_result a = run_scenario(s), b = run_scenario(p);
    const double L = make_model(s.model)->def().hull.length;
    EXPECT_NEAR(b.total.X.mean, a.total.X.mean, 0.02 * std::abs(a.total.X.mean));
    EXPECT_NEAR(b.total.Y.mean, -a.total.Y.mean, 0.02 * (std::abs(a.total.Y.mean) + 0.01 * std::abs(a.total.X.mean)));
    EXPECT_NEAR(b.total.N.mean, -a.total.N.mean, 0.02 * (std::abs(a.total.N.mean) + 0.01 * std::abs(a.total.X.mean) * L));
}
