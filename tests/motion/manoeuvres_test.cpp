// Kinematics of the prescribed manoeuvres against their analytic values (docs/model.md §7.1).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "ihi/error.hpp"
#include "ihi/motion.hpp"
#include "ihi/units.hpp"
#include "support.hpp"

using namespace ihi;

namespace {
// Earth-frame pose rate from a numerical derivative, transformed to body axes.
twist numeric_twist(const motion& m, double t, double h = 1e-5) {
    const pose a = m.sample(t - h).pose, b = m.sample(t + h).pose, q = m.sample(t).pose;
    const double xd = (b.x - a.x) / (2 * h), yd = (b.y - a.y) / (2 * h);
    return {std::cos(q.psi) * xd + std::sin(q.psi) * yd, -std::sin(q.psi) * xd + std::cos(q.psi) * yd, (b.psi - a.psi) / (2 * h)};
}
void expect_consistent(const motion& m, double t, double tol = 1e-7) {
    const twist n = numeric_twist(m, t), v = m.sample(t).velocity;
    EXPECT_NEAR(n.u, v.u, tol) << m.type() << " t=" << t;
    EXPECT_NEAR(n.v, v.v, tol) << m.type() << " t=" << t;
    EXPECT_NEAR(n.r, v.r, tol) << m.type() << " t=" << t;
}
}  // namespace

TEST(Manoeuvres, ConstantRadiusWithDriftAnalytic) {
    // Starboard: u = V cos b, v = -V sin b, r = V/R; drift atan2(-v, u) = b; centre at (0, R).
    const double V = 0.3, R = 10.0, b = units::deg_to_rad(15.0);
    const auto m = make_constant_radius(V, R, b, turn_direction::starboard);
    for (double t : {0.0, 7.3, 50.0, 300.0}) {
        const auto s = m->sample(t);
        EXPECT_NEAR(s.velocity.u, V * std::cos(b), 1e-12);
        EXPECT_NEAR(s.velocity.v, -V * std::sin(b), 1e-12);
        EXPECT_NEAR(s.velocity.r, V / R, 1e-12);
        EXPECT_NEAR(drift_angle(s.velocity), b, 1e-12);
        EXPECT_NEAR(std::hypot(s.pose.x, s.pose.y - R), R, 1e-9);
        EXPECT_NEAR(s.pose.psi, V * t / R + b, 1e-12);
        expect_consistent(*m, t + 1.0);
    }
    // Port: the mirror image.
    const auto p = make_constant_radius(V, R, b, turn_direction::port);
    const auto s = m->sample(20.0), q = p->sample(20.0);
    EXPECT_NEAR(q.pose.x, s.pose.x, 1e-12);
    EXPECT_NEAR(q.pose.y, -s.pose.y, 1e-12);
    EXPECT_NEAR(q.pose.psi, -s.pose.psi, 1e-12);
    EXPECT_NEAR(q.velocity.v, -s.velocity.v, 1e-12);
    EXPECT_NEAR(q.velocity.r, -s.velocity.r, 1e-12);
    expect_consistent(*p, 21.0);
}

TEST(Manoeuvres, PureSwayAnalytic) {
    // x = U t, y = A sin(w t), psi = 0: v = A w cos(w t); max v = 2.5 * 2 pi / 200 = 0.0785 m/s.
    const double U = 0.6, A = 2.5, T = 200.0, w = 2 * units::pi / T;
    const auto m = make_pure_sway(U, A, T);
    for (double t : {0.0, 13.0, 50.0, 77.7}) {
        const auto s = m->sample(t);
        EXPECT_NEAR(s.velocity.u, U, 1e-12);
        EXPECT_NEAR(s.velocity.v, A * w * std::cos(w * t), 1e-12);
        EXPECT_EQ(s.velocity.r, 0.0);
        EXPECT_EQ(s.pose.psi, 0.0);
        EXPECT_NEAR(s.pose.y, A * std::sin(w * t), 1e-12);
        expect_consistent(*m, t + 1.0);
    }
    EXPECT_NEAR(m->sample(0.0).velocity.v, 0.0785398, 1e-6);
    // Apparent drift at the crossing: atan(0.0785 / 0.6) = 7.46 deg.
    EXPECT_NEAR(units::rad_to_deg(-drift_angle(m->sample(0.0).velocity)), 7.457, 1e-3);
}

TEST(Manoeuvres, PureYawAnalytic) {
    // psi = atan(A w cos(w t)/U), v = 0 (zero drift), u = |path speed|.
    const double U = 0.6, A = 2.5, T = 200.0, w = 2 * units::pi / T;
    const auto m = make_pure_yaw(U, A, T);
    for (double t : {0.0, 13.0, 50.0, 140.0}) {
        const auto s = m->sample(t);
        const double a = A * w * std::cos(w * t) / U;
        EXPECT_NEAR(s.pose.psi, std::atan(a), 1e-12);
        EXPECT_EQ(s.velocity.v, 0.0);
        EXPECT_NEAR(drift_angle(s.velocity), 0.0, 1e-15);
        EXPECT_NEAR(s.velocity.u, U * std::sqrt(1 + a * a), 1e-12);
        EXPECT_NEAR(s.velocity.r, -A * w * w * std::sin(w * t) / U / (1 + a * a), 1e-12);
        expect_consistent(*m, t + 1.0);
    }
    // Tangential speed exceeds U by at most sqrt(1 + (A w/U)^2) - 1 = 0.853 % (at the crossings).
    EXPECT_NEAR(m->sample(0.0).velocity.u / U - 1.0, std::sqrt(1 + std::pow(A * w / U, 2)) - 1.0, 1e-12);
    EXPECT_LT(m->sample(0.0).velocity.u / U - 1.0, 0.0086);
}

TEST(Manoeuvres, ZeroAmplitudePmmIsStraight) {
    const auto s = make_straight(0.6), a = make_pure_sway(0.6, 0.0, 200.0), b = make_pure_yaw(0.6, 0.0, 200.0);
    for (double t : {0.0, 5.5, 100.0}) {
        for (const auto& m : {a, b}) {
            EXPECT_EQ(m->sample(t).pose.x, s->sample(t).pose.x);
            EXPECT_EQ(m->sample(t).pose.y, 0.0);
            EXPECT_EQ(m->sample(t).pose.psi, 0.0);
            EXPECT_EQ(m->sample(t).velocity.u, 0.6);
        }
    }
}

TEST(Manoeuvres, SequenceIsContinuousAndTransitionsBlendVelocity) {
    // Straight approach, then a starboard turn; with a 4 s transition the yaw rate ramps.
    const double V = 0.3, R = 10.0;
    const auto seq = make_sequence({{make_straight(V), 10.0, 0.0}, {make_constant_radius(V, R, 0.0, turn_direction::starboard), 100.0, 4.0}});
    const auto before = seq->sample(10.0 - 1e-9), after = seq->sample(10.0 + 1e-9);
    EXPECT_NEAR(before.pose.x, after.pose.x, 1e-8);
    EXPECT_NEAR(before.velocity.r, after.velocity.r, 1e-8);
    EXPECT_NEAR(seq->sample(12.0).velocity.r, 0.5 * V / R, 1e-12);  // half-way through the blend
    const auto j0 = seq->sample(14.0 - 1e-9), j1 = seq->sample(14.0 + 1e-9);
    EXPECT_NEAR(j0.pose.x, j1.pose.x, 1e-8);
    EXPECT_NEAR(j0.pose.y, j1.pose.y, 1e-8);
    EXPECT_NEAR(j0.pose.psi, j1.pose.psi, 1e-8);
    EXPECT_NEAR(j0.velocity.r, j1.velocity.r, 1e-8);
    expect_consistent(*seq, 11.0, 1e-6);
    expect_consistent(*seq, 30.0, 1e-6);
    // After the blend the path is a circle of radius R about a fixed centre.
    const auto c1 = seq->sample(20.0), c2 = seq->sample(60.0);
    auto centre = [&](const motion_sample& s) { return std::make_pair(s.pose.x - R * std::sin(s.pose.psi), s.pose.y + R * std::cos(s.pose.psi)); };
    EXPECT_NEAR(centre(c1).first, centre(c2).first, 1e-9);
    EXPECT_NEAR(centre(c1).second, centre(c2).second, 1e-9);
}

TEST(Manoeuvres, StarLegsReturnToTheCentreAndTurn) {
    star_def d;
    d.speed = 0.3;
    d.leg_duration = 20.0;
    d.ramp = 2.0;
    d.turn_duration = 10.0;
    d.heading_change = units::deg_to_rad(45.0);
    d.legs = 3;
    const auto m = make_star(d);
    // Out and back: at the end of the first pair the ship is at the start, at rest.
    const auto back = m->sample(40.0);
    EXPECT_NEAR(back.pose.x, 0.0, 1e-12);
    EXPECT_NEAR(back.pose.y, 0.0, 1e-12);
    EXPECT_NEAR(back.velocity.u, 0.0, 1e-12);
    // Leg length: V (D - T_r) = 0.3 * 18 = 5.4 m.
    EXPECT_NEAR(m->sample(20.0).pose.x, 5.4, 1e-12);
    // After the turn the heading has changed by 45 deg.
    EXPECT_NEAR(units::rad_to_deg(m->sample(50.0).pose.psi), 45.0, 1e-9);
    expect_consistent(*m, 1.0, 1e-6);
    expect_consistent(*m, 45.0, 1e-6);
    EXPECT_EQ(m->type(), "star");
}

TEST(Manoeuvres, PoseTableReproducesACircle) {
    const auto c = make_constant_radius(0.3, 10.0, 0.1, turn_direction::starboard);
    std::vector<double> t;
    std::vector<pose> q;
    for (int i = 0; i <= 400; ++i) {
        t.push_back(0.25 * i);
        q.push_back(c->sample(0.25 * i).pose);
    }
    const auto m = make_pose_table(t, q);
    for (double s : {10.1, 55.55, 80.0}) {
        EXPECT_NEAR(m->sample(s).pose.x, c->sample(s).pose.x, 1e-6);
        EXPECT_NEAR(m->sample(s).velocity.u, c->sample(s).velocity.u, 1e-5);
        EXPECT_NEAR(m->sample(s).velocity.v, c->sample(s).velocity.v, 1e-5);
        EXPECT_NEAR(m->sample(s).velocity.r, c->sample(s).velocity.r, 1e-5);
    }
}

TEST(Manoeuvres, VelocityTableIntegratesExactlyForConstantRows) {
    // Constant (u, v, r) rows: the integrated pose is the circle of the constant-radius manoeuvre.
    const double V = 0.3, R = 10.0, b = 0.1;
    const auto c = make_constant_radius(V, R, b, turn_direction::starboard);
    const twist nu = c->sample(0.0).velocity;
    const auto m = make_velocity_table({0.0, 50.0, 100.0}, {nu, nu, nu}, c->sample(0.0).pose);
    for (double s : {25.0, 50.0, 99.0}) {
        EXPECT_NEAR(m->sample(s).pose.x, c->sample(s).pose.x, 1e-9);
        EXPECT_NEAR(m->sample(s).pose.y, c->sample(s).pose.y, 1e-9);
        EXPECT_NEAR(m->sample(s).pose.psi, c->sample(s).pose.psi, 1e-12);
    }
}

TEST(Manoeuvres, TableFileErrorsNameTheLine) {
    const std::string p = (test::test_dir() / "ihi_table_bad.csv").string();
    auto expect_error = [&](const std::string& content, const std::string& what) {
        std::ofstream(p) << content;
        try {
            load_motion_table(p);
            ADD_FAILURE() << "no error for " << what;
        } catch (const error& e) {
            EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
        }
    };
    expect_error("t,x,y,psi\n0,0,0,0\n", ":1: header 't,x,y,psi'");
    expect_error("t_s,x_m,y_m,psi_rad\n0,0,0,0\n1,1,0,0\n1,2,0,0\n", ":4: t_s = 1 is not after the previous row's 1");
    expect_error("t_s,x_m,y_m,psi_rad\n0,0,0,0\n1,nan,0,0\n", ":3: column 2: not a finite number");
    expect_error("t_s,u_mps,v_mps,r_radps\n0,0.3,0\n", ":2: 3 columns (allowed: 4)");
    expect_error("t_s,u_mps,v_mps,r_radps\n0,0.3,0,abc\n", ":2: column 4: 'abc' is not a number");
    expect_error("t_s,u_mps,v_mps,r_radps\n0,0.3,0,0\n", "fewer than 2 data rows");
    // Regression (libFuzzer, fuzz_table timeout): a heading of 3e40 rad made the unwrapping loop endless.
    expect_error("t_s,x_m,y_m,psi_rad\n0,0,0,0\n1,0.,0,3010222222222222222222222222222222222222.\n2,0.6,0.010,4.2\n",
                 ":3: heading 3.01022e+39 rad out of range (allowed: |psi| <= 1e4 rad)");
    expect_error("t_s,u_mps,v_mps,r_radps\n0,0.3,0,0\n1,1e5,0,0\n", ":3: velocity out of range");
    std::ofstream(p) << "t_s,u_mps,v_mps,r_degps\n0,0.3,0,1.0\n10,0.3,0,1.0\n";
    EXPECT_NEAR(load_motion_table(p)->sample(5.0).velocity.r, units::deg_to_rad(1.0), 1e-15);
}
