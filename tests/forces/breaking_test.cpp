#include <gtest/gtest.h>

#include <cmath>

#include "forces/modules.hpp"
#include "ihi/units.hpp"

using namespace ihi;
using namespace ihi::forces;

namespace {
ice_constants model_ice() {
    ice_def ice;  // 40 mm, 31.5 kPa; sigma_c = 78.75 kPa, tau_s = 39.375 kPa, E = 63 MPa
    return make_ice_constants(ice);
}
}  // namespace

TEST(Breaking, SlopedFaceFailsInBendingWithHandNumber) {
    // psi = 30 deg, pure normal motion: mu' = mu = 0.01,
    // n_bend = k_ip V_b / (cos psi - mu sin psi) = 1.0203 * 41.82 / (0.86603 - 0.005) = 49.56 N/m,
    // n_shear = tau_s h / (sin psi + mu cos psi) = 1575 / 0.50866 = 3096 N/m,
    // n_crush = sigma_c h / sin psi = 3150 / 0.5 = 6300 N/m  -> bending governs.
    const auto ice = model_ice();
    model_options o;
    o.breaking_length_speed_coeff = -0.4669;  // the Terry Fox model-scale C_v (-0.1 s/m x sqrt 21.8, rounded)
    const point_kinematics k{units::deg_to_rad(30.0), 0.3, 0.0};
    const breaking_density b = breaking_line_load(ice, o, k);
    EXPECT_EQ(b.mode, failure_mode::bending);
    const double s = 0.5, c = std::sqrt(3.0) / 2.0;
    const double xi = (s + 0.01 * c) / (c - 0.01 * s);
    const double kip = 1.93438 / (1.93438 - xi * ice.h * ice.beta);
    EXPECT_NEAR(b.n, kip * ice.Vb / (c - 0.01 * s), 1e-3);
    EXPECT_NEAR(b.n, 49.6, 0.1);
}

TEST(Breaking, VerticalSideFailsInShear) {
    // psi = 90 deg: cos psi - mu' sin psi < 0, no bending; n_shear = tau_s h / 1 = 1575 N/m
    // (with mu' cos psi = 0) < n_crush = sigma_c h = 3150 N/m.
    const auto ice = model_ice();
    model_options o;
    o.breaking_length_speed_coeff = -0.4669;  // the Terry Fox model-scale C_v (-0.1 s/m x sqrt 21.8, rounded)
    const breaking_density b = breaking_line_load(ice, o, {units::pi / 2.0, 0.2, 0.0});
    EXPECT_EQ(b.mode, failure_mode::shear);
    EXPECT_NEAR(b.n, 39375.0 * 0.04, 1e-6);
}

TEST(Breaking, WeakCrushingStrengthGovernsOnSteepFace) {
    ice_def weak;
    weak.crushing_strength = 10e3;  // sigma_c h / sin(80 deg) = 406 N/m < n_bend ~ 300/... check below
    const auto ice = make_ice_constants(weak);
    model_options o;
    o.breaking_length_speed_coeff = -0.4669;  // the Terry Fox model-scale C_v (-0.1 s/m x sqrt 21.8, rounded)
    const double psi = units::deg_to_rad(85.0);
    const breaking_density b = breaking_line_load(ice, o, {psi, 0.2, 0.0});
    EXPECT_EQ(b.mode, failure_mode::crushing);
    EXPECT_NEAR(b.n, 10e3 * 0.04 / std::sin(psi), 1e-9);
}

TEST(Breaking, NoLoadWhenMovingAwayFromTheIce) {
    const auto ice = model_ice();
    model_options o;
    o.breaking_length_speed_coeff = -0.4669;  // the Terry Fox model-scale C_v (-0.1 s/m x sqrt 21.8, rounded)
    EXPECT_EQ(breaking_line_load(ice, o, {0.5, 0.0, 0.3}).n, 0.0);
    EXPECT_EQ(breaking_line_load(ice, o, {0.5, -0.1, 0.3}).mode, failure_mode::none);
}

TEST(Breaking, FactorAndLindqvistSpeedFactorScaleTheLoad) {
    const auto ice = model_ice();
    model_options o;
    o.breaking_length_speed_coeff = -0.4669;  // the Terry Fox model-scale C_v (-0.1 s/m x sqrt 21.8, rounded)
    const point_kinematics k{units::deg_to_rad(45.0), 0.3, 0.0};
    const double base = breaking_line_load(ice, o, k).n;
    o.breaking_factor = 2.0;
    EXPECT_NEAR(breaking_line_load(ice, o, k).n, 2.0 * base, 1e-12);
    o.breaking_factor = 1.0;
    o.breaking_speed_factor = speed_factor::lindqvist;
    // (1 + 1.4 v_n / sqrt(g h)) = 1 + 1.4 * 0.3 / 0.62631 = 1.6706
    EXPECT_NEAR(breaking_line_load(ice, o, k).n / base, 1.0 + 1.4 * 0.3 / std::sqrt(units::g * 0.04), 1e-12);
}

TEST(Breaking, InPlaneCorrectionSwitch) {
    const auto ice = model_ice();
    model_options o;
    o.breaking_length_speed_coeff = -0.4669;  // the Terry Fox model-scale C_v (-0.1 s/m x sqrt 21.8, rounded)
    const point_kinematics k{units::deg_to_rad(30.0), 0.3, 0.0};
    const double with = breaking_line_load(ice, o, k).n;
    o.in_plane_correction = false;
    const double without = breaking_line_load(ice, o, k).n;
    EXPECT_NEAR(with / without, 1.020, 1.5e-3);
}

TEST(Breaking, KashtelyanCuspVariantHandNumber) {
    // F1 with theta = 90 deg: P_f = 3.32 (1/2)^2 sigma_f h^2 k_ip = 41.83 k_ip N; psi = 30 deg,
    // mu' = 0.01: F_n,f = P_f / 0.86103. R = 0.25 l_c (1 - 0.4669 v_n); b_c = 2 R sin 45.
    // Duty factor given explicitly as 0.1: n = 0.1 F_n,f / b_c.
    const auto ice = model_ice();
    model_options o;
    o.breaking_length_speed_coeff = -0.4669;  // the Terry Fox model-scale C_v (-0.1 s/m x sqrt 21.8, rounded)
    o.breaking_model = breaking_formula::kashtelyan_cusp;
    o.cusp_duty_factor = 0.1;
    const double psi = units::deg_to_rad(30.0), vn = 0.2;
    const breaking_density b = breaking_line_load(ice, o, {psi, vn, 0.0});
    const double s = std::sin(psi), c = std::cos(psi);
    const double xi = (s + 0.01 * c) / (c - 0.01 * s);
    const double kip = 1.93438 / (1.93438 - xi * ice.h * ice.beta);
    const double Pf = 3.32 * 0.25 * 31.5e3 * 0.04 * 0.04 * kip;
    const double R = 0.25 * ice.lc * (1 - 0.4669 * vn);
    EXPECT_EQ(b.mode, failure_mode::bending);
    EXPECT_NEAR(b.n, 0.1 * Pf / (c - 0.01 * s) / (2 * R * std::sin(units::pi / 4)), 1e-6);
    // Automatic duty factor delta_f / (3 R) is small (docs/model.md §3.9: 0.05 - 0.2 typical).
    o.cusp_duty_factor = 0.0;
    const double n_auto = breaking_line_load(ice, o, {psi, vn, 0.0}).n;
    const double kappa = n_auto / (b.n / 0.1);
    EXPECT_GT(kappa, 0.01);
    EXPECT_LT(kappa, 0.5);
}
