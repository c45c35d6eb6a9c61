#include <gtest/gtest.h>

#include <cmath>

#include "forces/modules.hpp"
#include "ihi/units.hpp"

using namespace ihi;
using namespace ihi::forces;

namespace {
ice_constants model_ice() { return make_ice_constants(ice_def{}); }
}  // namespace

TEST(Clearing, SlidingEnergyHandNumber) {
    // Crushing mode (no turning): only sliding/submergence.
    // psi = 45 deg, v_n = 0.3, v_tau = 0 (local speed 0.3 m/s). D = 0.25 l_c (1 - 0.4669*0.3).
    // C_m,z = C_m,x = pi rho_w D (1/2) / (4 rho_i h); f = 0.5 rho_i h V^2 [(1+Cmz) s^2 + (1+Cmx)(1-c)^2];
    // normal force per length = f / (sin psi + mu' cos psi).
    const auto ice = model_ice();
    model_options o;
    o.breaking_length_speed_coeff = -0.4669;  // the Terry Fox model-scale C_v (-0.1 s/m x sqrt 21.8, rounded)
    const double psi = units::pi / 4, vn = 0.3;
    const double D = 0.25 * ice.lc * (1 - 0.4669 * vn);
    const double cm = units::pi * 1000.0 * D * 0.5 / (4 * 900.0 * 0.04);
    const double s = std::sin(psi), c = std::cos(psi);
    const double f = 0.5 * 900.0 * 0.04 * vn * vn * ((1 + cm) * s * s + (1 + cm) * (1 - c) * (1 - c));
    const double n = clearing_line_load(ice, o, {psi, vn, 0.0}, failure_mode::crushing, 0.3);
    EXPECT_NEAR(n, f / (s + 0.01 * c), 1e-12);
    EXPECT_GT(n, 0.0);
}

TEST(Clearing, TurningDragAddsInBendingMode) {
    // Moment-consistent drag: f_turn = rho_w C_d v_n^2 D sin^2 psi tan psi / 8.
    const auto ice = model_ice();
    model_options o;
    o.breaking_length_speed_coeff = -0.4669;  // the Terry Fox model-scale C_v (-0.1 s/m x sqrt 21.8, rounded)
    const double psi = units::deg_to_rad(40.0), vn = 0.4;
    const forces::point_kinematics k{psi, vn, 0.0};
    const double D = breaking_length(ice, o, vn);
    const double s = std::sin(psi), c = std::cos(psi);
    const double f_turn = 1000.0 * 1.0 * vn * vn * D * s * s * std::tan(psi) / 8.0;
    const double diff = clearing_line_load(ice, o, k, failure_mode::bending, vn) -
                        clearing_line_load(ice, o, k, failure_mode::crushing, vn);
    EXPECT_NEAR(diff, f_turn / (s + 0.01 * c), 1e-12);
    // The literal thesis constant differs but is of the same order.
    o.turning_drag = turning_drag_kind::literal_0_1675;
    const double lit = clearing_line_load(ice, o, k, failure_mode::bending, vn) -
                       clearing_line_load(ice, o, k, failure_mode::crushing, vn);
    EXPECT_GT(lit, 0.2 * diff);
    EXPECT_LT(lit, 5.0 * diff);
}

TEST(Clearing, ZeroWithoutMotionIntoTheIce) {
    const auto ice = model_ice();
    model_options o;
    o.breaking_length_speed_coeff = -0.4669;  // the Terry Fox model-scale C_v (-0.1 s/m x sqrt 21.8, rounded)
    EXPECT_EQ(clearing_line_load(ice, o, {0.7, 0.0, 0.2}, failure_mode::bending, 0.2), 0.0);
    EXPECT_EQ(clearing_line_load(ice, o, {0.7, 0.2, 0.0}, failure_mode::none, 0.2), 0.0);
}

TEST(Clearing, TurningBuoyancyWorkSmallPieceClosedForm) {
    // If D sin psi <= f (freeboard), r* >= D throughout: M_b/W = rho_w g cos th sin th D^3/3, so
    // int_0^psi M_b dth / D = rho_w g D^2 sin^2 psi / 6.
    const auto ice = model_ice();
    const double f = 0.04 * 0.1;  // freeboard h (1 - rho_i/rho_w)
    const double psi = units::deg_to_rad(30.0);
    const double D = 0.9 * f / std::sin(psi);
    const double expected = 1000.0 * units::g * D * D * std::sin(psi) * std::sin(psi) / 6.0;
    EXPECT_NEAR(turning_buoyancy_resistance(ice, psi, D), expected, 1e-9 * expected + 1e-12);
}

TEST(Clearing, ClearingVelocityChoices) {
    const auto ice = model_ice();
    model_options o;
    o.breaking_length_speed_coeff = -0.4669;  // the Terry Fox model-scale C_v (-0.1 s/m x sqrt 21.8, rounded)
    const forces::point_kinematics k{units::deg_to_rad(50.0), 0.1, 0.2};
    const double local = clearing_line_load(ice, o, k, failure_mode::crushing, 0.3);
    o.clearing_velocity = clearing_velocity_kind::local_normal;
    const double normal = clearing_line_load(ice, o, k, failure_mode::crushing, 0.3);
    o.clearing_velocity = clearing_velocity_kind::ship_speed;
    const double ship = clearing_line_load(ice, o, k, failure_mode::crushing, 0.3);
    // Energy ~ V^2: |v_P|^2 = 0.05, v_n^2 = 0.01, V^2 = 0.09.
    EXPECT_NEAR(local / normal, 5.0, 1e-9);
    EXPECT_NEAR(ship / normal, 9.0, 1e-9);
}

TEST(Clearing, LiteralTurningFloorsTheAngleFactorAndCountsIt) {
    // turning = literal: G = 1 / max(1e-6, cos psi - mu sin psi). With mu = 0.01 the factor is
    // below 1e-6 for tan psi > 100 (psi > 89.427 deg): at psi = 89.9 deg it is
    // cos - 0.01 sin = 0.0017453 - 0.0099998 < 0, floored, counted once per evaluation; at 60 deg
    // (0.4913) it is not. The floored turning term is 0.1675 rho_w C_d V^2 D 1e6 with
    // V^2 = v_n^2 sin^2 psi tan psi / psi (the mean over the rotation), the rest is the crushing
    // mode's sliding term (bending differs from crushing only by turning).
    const auto ice = model_ice();
    model_options o;
    o.turning_drag = turning_drag_kind::literal_0_1675;
    o.breaking_length_speed_coeff = 0.0;
    const double vn = 0.2;
    std::int64_t floors = 0;
    const double psi = units::deg_to_rad(89.9);
    const double bending = clearing_line_load(ice, o, {psi, vn, 0.0}, failure_mode::bending, 0.2, &floors);
    EXPECT_EQ(floors, 1);
    const double crushing = clearing_line_load(ice, o, {psi, vn, 0.0}, failure_mode::crushing, 0.2, &floors);
    EXPECT_EQ(floors, 1);  // no turning in crushing: no floor
    const double s = std::sin(psi), D = breaking_length(ice, o, vn);
    const double v2_mean = vn * vn * s * s * std::tan(psi) / psi;
    EXPECT_NEAR(bending - crushing, 0.1675 * ice.rho_w * o.drag_coefficient * v2_mean * D * 1e6,
                1e-9 * (bending - crushing));
    clearing_line_load(ice, o, {units::deg_to_rad(60.0), vn, 0.0}, failure_mode::bending, 0.2, &floors);
    EXPECT_EQ(floors, 1);
    // The default (moment-consistent) turning has no such factor.
    o.turning_drag = turning_drag_kind::moment_consistent;
    clearing_line_load(ice, o, {psi, vn, 0.0}, failure_mode::bending, 0.2, &floors);
    EXPECT_EQ(floors, 1);
}
