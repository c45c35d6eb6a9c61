#include <gtest/gtest.h>

#include <cmath>

#include "forces/modules.hpp"
#include "ihi/units.hpp"

using namespace ihi;
using namespace ihi::forces;

TEST(Buoyancy, VerticalPanelMovingNormalHasNoFriction) {
    // psi = 90 deg, v along n_h: v_t = 0, F = -p_b A n_h.
    const auto ice = make_ice_constants(ice_def{});
    const vec2 F = panel_buoyancy_force(ice, 2.0, units::pi / 2, {0.0, 1.0}, {0.0, 0.5});
    EXPECT_NEAR(F.x, 0.0, 1e-12);
    EXPECT_NEAR(F.y, -ice.pb * 2.0, 1e-12);
}

TEST(Buoyancy, SlopedPanelHandNumber) {
    // psi = 30 deg, n_h = (1, 0), v = (1, 0): v.n = sin psi = 0.5; v_t = v - 0.5 n,
    // n = (0.5, 0, -cos 30); v_t = (0.75, 0, 0.433), |v_t| = 0.866.
    // F_x = -p_b A [sin psi + mu 0.75/0.866] = -p_b A (0.5 + 0.01 * 0.8660).
    const auto ice = make_ice_constants(ice_def{});
    const vec2 F = panel_buoyancy_force(ice, 1.0, units::deg_to_rad(30.0), {1.0, 0.0}, {1.0, 0.0});
    EXPECT_NEAR(F.x, -ice.pb * (0.5 + 0.01 * 0.75 / std::sqrt(0.75)), 1e-12);
    EXPECT_NEAR(F.y, 0.0, 1e-12);
}
