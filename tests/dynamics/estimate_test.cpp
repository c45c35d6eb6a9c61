// `ihi dynamics estimate` in the library: the formulas by hand, the committed Terry Fox estimate
// reproduced, and the written file read back.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "support.hpp"

namespace ihi {
namespace {

// A 100 m polar icebreaker-like hull (full scale): L 100, B 20, T 7 m, 8400 t.
hull_params icebreaker_100m() {
    hull_params p;
    p.name = "ib100";
    p.length = 100.0;
    p.beam = 20.0;
    p.draught = 7.0;
    p.displacement_mass = 8.4e6;
    p.bow_length = 30.0;
    p.midbody_length = 36.0;
    p.transom_half_beam = 6.0;
    p.entrance_angle = units::deg_to_rad(30.0);
    p.stem_angle = units::deg_to_rad(25.0);
    p.midbody_flare = units::deg_to_rad(10.0);
    p.run_angle = units::deg_to_rad(18.0);
    p.stern_flare = units::deg_to_rad(25.0);
    p.transom_rake = units::deg_to_rad(35.0);
    p.lcg_from_midship = -1.0;
    return p;
}

double rel(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-12); }

TEST(DynamicsEstimate, FormulasByHand) {
    const hull_def h = generate_hull(icebreaker_100m());
    const dynamics_estimate e = estimate_dynamics(h);
    const ship_dynamics_def& d = e.def;
    // Full scale: sea water. C_B = 8.4e6 / (1025 * 100 * 20 * 7) = 0.585366.
    EXPECT_EQ(d.water_density, 1025.0);
    EXPECT_NEAR(e.block_coefficient, 8.4e6 / (1025.0 * 100.0 * 20.0 * 7.0), 1e-12);
    EXPECT_NEAR(e.block_coefficient, 0.585366, 1e-6);
    const double cb = e.block_coefficient;
    // Centre of mass 1 m aft of mid-length.
    EXPECT_NEAR(d.x_G, -1.0, 1e-9);
    // Denny-Mumford: 1.7 * 100 * 7 + (8.4e6 / 1025) / 7 = 1190 + 1170.73 = 2360.73 m^2.
    EXPECT_NEAR(d.hull.wetted_surface, 1190.0 + 8.4e6 / 1025.0 / 7.0, 1e-9);
    // Yoshimura & Masumoto (2012) at L/B = 5, C_B B/L = 0.117073.
    EXPECT_NEAR(d.hull.Yvvv, -0.185 * 5.0 + 0.48, 1e-12);  // -0.445
    EXPECT_NEAR(d.hull.Yvrr, -(0.26 * (1 - cb) * 5.0 + 0.11), 1e-12);
    EXPECT_NEAR(d.hull.Nvvr, 1.55 * cb * 0.2 - 0.76, 1e-12);
    EXPECT_NEAR(d.hull.Nrrr, 0.25 * cb * 0.2 - 0.056, 1e-12);
    // Kijima et al. (1990) N'vrr = 0.5 d C_B / B - 0.05 = 0.5 * 0.35 * 0.585366 - 0.05 = 0.052439.
    EXPECT_NEAR(d.hull.Nvrr, 0.052439, 1e-6);
    // Propellers: D = 0.5625 * 7 = 3.9375 m, twin at +-D; rudders 2 % of L d shared: 7 m^2 each.
    ASSERT_EQ(d.propellers.size(), 2u);
    ASSERT_EQ(d.rudders.size(), 2u);
    EXPECT_NEAR(d.propellers[0].diameter, 3.9375, 1e-12);
    EXPECT_NEAR(d.propellers[1].y, 3.9375, 1e-12);
    EXPECT_NEAR(d.rudders[0].area, 7.0, 1e-12);
    // Fujii with Lambda = 3.9375^2 / 7 = 2.21484: 6.13 * 2.21484 / 4.46484 = 3.04087.
    EXPECT_NEAR(d.rudders[0].f_alpha, 3.04087, 1e-5);
    // Tip speed 60 m/s at full scale: n = 60 / (pi 3.9375) = 4.8504 1/s; 2.32 deg/s rudder rate.
    EXPECT_NEAR(d.propellers[0].max_rate, 60.0 / (units::pi * 3.9375), 1e-12);
    EXPECT_NEAR(units::rad_to_deg(d.rudders[0].rate_limit), 2.32, 1e-12);
    // Every estimated hull coefficient carries its formula.
    for (const char* k : {"hull.Yv", "hull.Yr", "hull.Nv", "hull.Nr", "hull.Yvvv", "hull.Yvvr", "hull.Yvrr",
                          "hull.Yrrr", "hull.Nvvv", "hull.Nvvr", "hull.Nvrr", "hull.Nrrr", "hull.Xvv", "hull.Xvr",
                          "hull.Xvvvv", "rudder.f_alpha", "propeller.max_rpm"})
        EXPECT_FALSE(e.formula(k).empty()) << k;
}

TEST(DynamicsEstimate, ReproducesTheCommittedTerryFoxEstimate) {
    // hulls/terry_fox_model.dynamics.toml was estimated by hand with the same method (a linear
    // hull, 6.6 m^2 rudders at full scale, 1200 rpm, 300 rpm/s): the command gives the same forces.
    const hull_def h = load_hull(test::source_path("hulls/terry_fox_model.toml"));
    dynamics_estimate_options o;
    o.nonlinear = false;
    o.rudder_area = 6.6 / (21.8 * 21.8);
    o.max_rate = 1200.0 / 60.0;
    o.rate_limit = 300.0 / 60.0;
    const dynamics_estimate e = estimate_dynamics(h, o);
    const ship_dynamics est(e.def, h), ref(load_dynamics(test::source_path("hulls/terry_fox_model.dynamics.toml")), h);
    EXPECT_NEAR(est.m_y(), ref.m_y(), 1e-9 * ref.m_y());
    EXPECT_NEAR(est.J_z(), ref.J_z(), 1e-9 * ref.J_z());
    for (const twist nu : {twist{0.3, 0.0, 0.0}, twist{0.25, -0.05, 0.04}, twist{0.1, 0.02, -0.08}})
        for (double delta : {0.0, 0.3, -0.6}) {
            const hydro_breakdown a = est.forces(nu, delta, 10.0), b = ref.forces(nu, delta, 10.0);
            // The committed file rounds the wetted surface (4.114 m^2) and f_alpha (3.54).
            EXPECT_LT(std::abs(a.total.X - b.total.X), 2e-3 * std::abs(b.total.X) + 1e-3)
                << nu.u << " " << nu.v << " " << delta;
            EXPECT_LT(std::abs(a.total.Y - b.total.Y), 2e-3 * std::abs(b.total.Y) + 1e-3);
            EXPECT_LT(std::abs(a.total.N - b.total.N), 2e-3 * std::abs(b.total.N) + 1e-3);
        }
}

TEST(DynamicsEstimate, WrittenFileReadsBackToTheSameForces) {
    const hull_def h = generate_hull(icebreaker_100m());
    dynamics_estimate_options o;
    o.propellers = 1;
    const dynamics_estimate e = estimate_dynamics(h, o);
    EXPECT_EQ(e.def.rudders.size(), 1u);
    const std::string path = (test::test_dir() / "ihi_estimate_test.dynamics.toml").string();
    save_dynamics_estimate(e, path, "test");
    const ship_dynamics a(e.def, h), b(load_dynamics(path), h);
    const hydro_breakdown fa = a.forces({6.0, -0.8, 0.02}, 0.5, 2.0), fb = b.forces({6.0, -0.8, 0.02}, 0.5, 2.0);
    EXPECT_LT(rel(fb.total.X, fa.total.X), 1e-6);
    EXPECT_LT(rel(fb.total.Y, fa.total.Y), 1e-6);
    EXPECT_LT(rel(fb.total.N, fa.total.N), 1e-6);
}

TEST(DynamicsEstimate, RejectsImpossibleInputs) {
    hull_def h = generate_hull(icebreaker_100m());
    dynamics_estimate_options o;
    o.propellers = 3;
    EXPECT_THROW(estimate_dynamics(h, o), error);
    o = {};
    o.propellers = 1;
    o.rudders = 2;
    EXPECT_THROW(estimate_dynamics(h, o), error);
    h.mass = 8000.0;  // C_B 0.0006
    EXPECT_THROW(estimate_dynamics(h), error);
}

TEST(ImoCriteria, NotReachedAndNotApplicableAreNeverAFail) {
    // A 35 deg turn that reached 90 deg (advance 3.1 L) but not 180 deg: advance passes, the
    // tactical diameter is not reached (no value, not a fail). In ice neither applies.
    const std::vector<manoeuvre_index> idx{{"advance_L", 3.1}};
    const auto open = imo_msc137_criteria("turning_circle", 35.0, 0.0, 40.0, idx);
    ASSERT_EQ(open.size(), 2u);
    EXPECT_EQ(open[0].status, imo_status::pass);
    EXPECT_TRUE(open[0].pass);
    EXPECT_EQ(open[1].name, "tactical_diameter_L");
    EXPECT_EQ(open[1].status, imo_status::not_reached);
    EXPECT_FALSE(open[1].pass);
    EXPECT_STREQ(imo_status_name(open[1].status), "not reached");
    const auto fail =
        imo_msc137_criteria("turning_circle", 35.0, 0.0, 40.0, {{"advance_L", 4.6}, {"tactical_diameter_L", 5.0}});
    EXPECT_EQ(fail[0].status, imo_status::fail);
    EXPECT_EQ(fail[1].status, imo_status::pass);  // the limit itself passes (<= 5 L)
    const auto ice = imo_msc137_criteria("turning_circle", 35.0, 0.0, 40.0, idx, false);
    for (const auto& c : ice) EXPECT_EQ(c.status, imo_status::not_applicable) << c.name;
    EXPECT_DOUBLE_EQ(ice[0].value, 3.1);
    EXPECT_STREQ(imo_status_name(imo_status::not_applicable), "not applicable");
}

}  // namespace
}  // namespace ihi
