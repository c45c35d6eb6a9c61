#include <gtest/gtest.h>

#include <cmath>

#include "ihi/error.hpp"
#include "ihi/motion.hpp"

using namespace ihi;

TEST(Motion, StraightAheadKinematics) {
    // x = V t cos psi0, y = V t sin psi0; u = V, v = r = 0.
    const auto m = make_straight(0.3, {1.0, 2.0, 0.5});
    const auto s = m->sample(10.0);
    EXPECT_NEAR(s.pose.x, 1.0 + 3.0 * std::cos(0.5), 1e-12);
    EXPECT_NEAR(s.pose.y, 2.0 + 3.0 * std::sin(0.5), 1e-12);
    EXPECT_DOUBLE_EQ(s.pose.psi, 0.5);
    EXPECT_DOUBLE_EQ(s.velocity.u, 0.3);
    EXPECT_DOUBLE_EQ(s.velocity.v, 0.0);
    EXPECT_DOUBLE_EQ(s.velocity.r, 0.0);
    EXPECT_EQ(m->type(), "straight");
}

TEST(Motion, BackingMovesSternFirst) {
    const auto m = make_backing(0.2);
    const auto s = m->sample(5.0);
    EXPECT_NEAR(s.pose.x, -1.0, 1e-12);
    EXPECT_DOUBLE_EQ(s.velocity.u, -0.2);
    EXPECT_DOUBLE_EQ(m->nominal_speed(), 0.2);
}

TEST(Motion, BadSpeedIsRejected) {
    EXPECT_THROW(make_straight(0.0), error);
    EXPECT_THROW(make_straight(std::nan("")), error);
    EXPECT_THROW(make_backing(-1.0), error);
}
