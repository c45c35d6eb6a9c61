// Free-manoeuvre dynamics: MMG forces by hand, the low-speed form's continuity, the
// equations of motion, symmetry, bad dynamics files (the whole runs: free_manoeuvre_test.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <thread>

#include "support.hpp"

namespace ihi {
namespace {

struct kvlcc2 {
    hull_def hull = load_hull(test::source_path("hulls/kvlcc2_l7.toml"));
    ship_dynamics_def def = load_dynamics(test::source_path("hulls/kvlcc2_l7.dynamics.toml"));
    ship_dynamics dyn{def, hull};
};

TEST(Mmg, StraightResistanceByHand) {
    // X_H = -R0' (1/2) rho L d U^2 at v = r = 0: 0.5 * 1000 * 7 * 0.46 * 1.179^2 * 0.022 = 49.2355 N.
    kvlcc2 k;
    const hydro_breakdown h = k.dyn.forces({1.179, 0.0, 0.0}, 0.0, 0.0);
    EXPECT_NEAR(h.hull.X, -0.5 * 1000.0 * 7.0 * 0.46 * 1.179 * 1.179 * 0.022, 1e-9);
    EXPECT_NEAR(h.hull.X, -49.2355, 1e-3);
    EXPECT_EQ(h.hull.Y, 0.0);
    EXPECT_EQ(h.hull.N, 0.0);
    // Astern the resistance reverses (the low-speed form is odd in u).
    EXPECT_NEAR(k.dyn.forces({-1.179, 0.0, 0.0}, 0.0, 0.0).hull.X, -h.hull.X, 1e-9);
}

TEST(Mmg, HullForcesEqualTheNonDimensionalFormAboveTheFloor) {
    // Above the floor speed the dimensional rewrite is exactly (1/2) rho L d U^2 X'(v', r').
    kvlcc2 k;
    const auto& c = k.def.hull;
    const double L = 7.0, d = 0.46, xg = 0.25, U = 1.0, vp = -0.12, rp = 0.35;
    const double vm = vp * U, u = std::sqrt(U * U - vm * vm), r = rp * U / L;
    const hydro_breakdown h = k.dyn.forces({u, vm + xg * r, r}, 0.0, 0.0);  // v of the CoM = v_m + x_G r
    const double q = 0.5 * 1000.0 * L * d * U * U;
    const double X = q * (-c.R0 + c.Xvv * vp * vp + c.Xvr * vp * rp + c.Xrr * rp * rp + c.Xvvvv * std::pow(vp, 4));
    const double Y = q * (c.Yv * vp + c.Yr * rp + c.Yvvv * std::pow(vp, 3) + c.Yvvr * vp * vp * rp + c.Yvrr * vp * rp * rp + c.Yrrr * std::pow(rp, 3));
    const double Nm = q * L * (c.Nv * vp + c.Nr * rp + c.Nvvv * std::pow(vp, 3) + c.Nvvr * vp * vp * rp + c.Nvrr * vp * rp * rp + c.Nrrr * std::pow(rp, 3));
    EXPECT_NEAR(h.hull.X, X, 1e-9 * std::abs(X));
    EXPECT_NEAR(h.hull.Y, Y, 1e-9 * std::abs(Y));
    EXPECT_NEAR(h.hull.N, Nm - xg * Y, 1e-9 * std::abs(Nm));  // moment moved from midship to the CoM
}

TEST(Mmg, PropellerThrustAndSelfPropulsionByHand) {
    // Straight at u: J = u (1 - w_P0) / (n D), T = rho n^2 D^4 K_T(J), X_P = (1 - t_P) T.
    kvlcc2 k;
    const double u = 1.179, n = 11.0, D = 0.216;
    const double J = u * 0.6 / (n * D);
    const double KT = 0.2931 - 0.2753 * J - 0.1385 * J * J;
    const hydro_breakdown h = k.dyn.forces({u, 0.0, 0.0}, 0.0, n);
    EXPECT_NEAR(h.advance_ratio, J, 1e-12);
    EXPECT_NEAR(h.thrust, 1000.0 * n * n * std::pow(D, 4) * KT, 1e-9);
    EXPECT_NEAR(h.propeller.X, 0.78 * h.thrust, 1e-9);
    // Self-propulsion point: (1 - t_P) T = R; the surge balance holds there.
    const double ns = k.dyn.self_propulsion_rate(u);
    EXPECT_NEAR(k.dyn.forces({u, 0.0, 0.0}, 0.0, ns).total.X, 0.0, 1e-6);
    // By hand: R = 49.2355 N -> T = 63.122 N; with a = rho D^4 = 2.1768, b = 0.6 u / D = 3.2750:
    // T = a (k0 n^2 + k1 b n + k2 b^2) -> 0.2931 n^2 - 0.90159 n - 1.48548 - 28.998 = 0 -> n = 11.851.
    EXPECT_NEAR(ns, 11.851, 2e-3);
}

TEST(Mmg, RudderForceByHandInStraightMotion) {
    // Straight, no drift: v_R = 0, alpha_R = delta; u_R from the slipstream formula;
    // F_N = (1/2) rho A_R u_R^2 f_alpha sin(delta); Y_R = -(1 + a_H) F_N cos(delta) (to port for a
    // starboard rudder), N_R about midship = -(x_R + a_H x_H) F_N cos(delta) > 0 (bow to starboard).
    kvlcc2 k;
    const double u = 1.0, n = 10.0, D = 0.216, delta = 0.3;
    const hydro_breakdown h = k.dyn.forces({u, 0.0, 0.0}, delta, n);
    const double uP = u * 0.6, J = uP / (n * D), KT = 0.2931 - 0.2753 * J - 0.1385 * J * J;
    const double eta = D / 0.345;
    const double uR = 1.09 * uP * std::sqrt(eta * std::pow(1.0 + 0.5 * (std::sqrt(1.0 + 8.0 * KT / (M_PI * J * J)) - 1.0), 2) + 1.0 - eta);
    const double FN = 0.5 * 1000.0 * 0.0539 * uR * uR * 2.747 * std::sin(delta);
    EXPECT_NEAR(h.rudder_inflow, uR, 1e-12);
    EXPECT_NEAR(h.rudder.X, -(1.0 - 0.387) * FN * std::sin(delta), 1e-9);
    EXPECT_NEAR(h.rudder.Y, -(1.0 + 0.312) * FN * std::cos(delta), 1e-9);
    const double Nm = -(-3.5 + 0.312 * -0.464 * 7.0) * FN * std::cos(delta);
    EXPECT_NEAR(h.rudder.N, Nm - 0.25 * h.rudder.Y, 1e-9);
    EXPECT_LT(h.rudder.Y, 0.0);
    EXPECT_GT(h.rudder.N, 0.0);
}

TEST(Mmg, LowSpeedFormIsContinuousThroughZeroSpeed) {
    // Every force component changes by O(eps) when u crosses zero, and stays finite at rest even
    // while the ship rotates (the 1/U terms use the floor speed).
    kvlcc2 k;
    for (double n : {0.0, 8.0}) {
        for (double delta : {0.0, 0.4}) {
            for (double v : {0.0, 0.02}) {
                for (double r : {0.0, 0.05}) {
                    const hydro_breakdown a = k.dyn.forces({-1e-7, v, r}, delta, n);
                    const hydro_breakdown b = k.dyn.forces({1e-7, v, r}, delta, n);
                    const hydro_breakdown z = k.dyn.forces({0.0, v, r}, delta, n);
                    for (const auto* p : {&a, &b, &z}) {
                        EXPECT_TRUE(std::isfinite(p->total.X) && std::isfinite(p->total.Y) && std::isfinite(p->total.N));
                    }
                    const double scale = 1.0 + std::abs(z.total.X) + std::abs(z.total.Y) + std::abs(z.total.N);
                    EXPECT_NEAR(a.total.X, b.total.X, 1e-4 * scale) << n << " " << delta << " " << v << " " << r;
                    EXPECT_NEAR(a.total.Y, b.total.Y, 1e-4 * scale) << n << " " << delta << " " << v << " " << r;
                    EXPECT_NEAR(a.total.N, b.total.N, 1e-4 * scale) << n << " " << delta << " " << v << " " << r;
                    EXPECT_NEAR(z.total.X, b.total.X, 1e-4 * scale);
                    EXPECT_NEAR(z.total.N, b.total.N, 1e-4 * scale);
                }
            }
        }
    }
    // At rest with a stopped propeller and no rotation there is no force at all.
    const hydro_breakdown rest = k.dyn.forces({0.0, 0.0, 0.0}, 0.3, 0.0);
    EXPECT_EQ(rest.total.X, 0.0);
    EXPECT_EQ(rest.total.Y, 0.0);
    EXPECT_EQ(rest.total.N, 0.0);
    // Pure rotation at rest is damped (N opposes r) and bounded.
    const hydro_breakdown rot = k.dyn.forces({0.0, 0.0, 0.05}, 0.0, 0.0);
    EXPECT_LT(rot.hull.N, 0.0);
}

TEST(Mmg, HullForcesAreMirrorSymmetric) {
    // (v, r) -> (-v, -r): X even, Y and N odd (a symmetric hull), at any speed including low.
    kvlcc2 k;
    for (double u : {1.0, 0.05, 0.0}) {
        const twist a{u, 0.1, 0.04}, b{u, -0.1, -0.04};
        const hydro_breakdown ha = k.dyn.forces(a, 0.0, 0.0), hb = k.dyn.forces(b, 0.0, 0.0);
        EXPECT_NEAR(ha.hull.X, hb.hull.X, 1e-12);
        EXPECT_NEAR(ha.hull.Y, -hb.hull.Y, 1e-12);
        EXPECT_NEAR(ha.hull.N, -hb.hull.N, 1e-12);
    }
}

TEST(Mmg, AccelerationsSatisfyTheMidshipEquationsOfMotion) {
    // Yasukawa & Yoshimura (2015) eq. 1-3 with x_G: plug the accelerations back in.
    kvlcc2 k;
    const twist nu{0.9, -0.08, 0.03};
    const generalized_force f{-20.0, 15.0, 40.0};  // about the CoM
    const twist a = k.dyn.accelerations(nu, f);
    const double m = k.dyn.mass(), mx = k.dyn.m_x(), my = k.dyn.m_y(), Jz = k.dyn.J_z(), Iz = k.dyn.yaw_inertia(), xg = 0.25;
    const double vm = nu.v - xg * nu.r, dvm = a.v - xg * a.r;
    EXPECT_NEAR((m + mx) * a.u - (m + my) * vm * nu.r - xg * m * nu.r * nu.r, f.X, 1e-9);
    EXPECT_NEAR((m + my) * dvm + (m + mx) * nu.u * nu.r + xg * m * a.r, f.Y, 1e-9);
    EXPECT_NEAR((Iz + xg * xg * m + Jz) * a.r + xg * m * (dvm + nu.u * nu.r), f.N + xg * f.Y, 1e-8);
    // The MMG added masses of the file: m_y = 0.223 * (1/2) rho L^2 d.
    EXPECT_NEAR(my, 0.223 * 0.5 * 1000.0 * 49.0 * 0.46, 1e-9);
}

TEST(Mmg, ClarkeEstimatesByHand) {
    // Clarke et al. (1983), docs/model.md §7.2, for L = 100, B = 15, T = 6, C_B = 0.7:
    // c = -pi 0.0036 = -0.011310; Y'v (Clarke) = c (1 + 0.4 * 0.7 * 2.5) = -0.019227 -> x L/T
    // = -0.32045; N'r (Clarke) = c (0.25 + 0.0975 - 0.084) = -0.0029802 -> -0.049670.
    const mmg_hull_def h = clarke_linear_derivatives(100.0, 15.0, 6.0, 0.7, 0.0);
    EXPECT_NEAR(h.Yv, -0.32045, 1e-4);
    EXPECT_NEAR(h.Nr, -0.049670, 1e-5);
    // Y'v of KVLCC2 from Clarke (L/d 15.2, B/T 2.76, C_B 0.81) is within 30 % of the measured -0.315.
    const mmg_hull_def kv = clarke_linear_derivatives(7.0, 1.27, 0.46, 0.81, 0.022);
    EXPECT_NEAR(kv.Yv, -0.315, 0.3 * 0.315);
    // m_y = -Y'vdot (1/2) rho L^3 with Y'vdot = c [1 + 0.16 C_B B/T - 5.1 (B/L)^2].
    const added_mass am = clarke_added_mass(100.0, 15.0, 6.0, 0.7, 1025.0, 6.0e6);
    const double c = -M_PI * 0.0036;
    EXPECT_NEAR(am.m_y, -c * (1.0 + 0.16 * 0.7 * 2.5 - 5.1 * 0.0225) * 0.5 * 1025.0 * 1e6, 1e-3);
    EXPECT_NEAR(am.m_x, 0.3e6, 1e-9);
}

TEST(Dynamics, BadDynamicsFilesNameFileLineAndKey) {
    std::ifstream src(test::source_path("hulls/kvlcc2_l7.dynamics.toml"));
    const std::string good((std::istreambuf_iterator<char>(src)), std::istreambuf_iterator<char>());
    auto with = [&](const std::string& from, const std::string& to) {
        std::string t = good;
        const auto at = t.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        return t.replace(at, from.size(), to);
    };
    const hull_def hull = load_hull(test::source_path("hulls/kvlcc2_l7.toml"));
    struct bad {
        const char* what;
        std::string text;
        const char* expect;
    };
    const std::vector<bad> cases{
        {"unknown key", with("R0 = 0.022", "R_0 = 0.022"), "hull.R0: missing required key"},
        {"position twice", with("x_nd = -0.690", "x_nd = -0.690\nx_m = -4.8"), "propeller[1].x_nd: position given twice (x_m and x_nd); keep one"},
        {"missing derivative", with("Nr = -0.049\n", ""), "hull.Nr: missing required key"},
        {"estimate and value", with("Yv = -0.315", "Yv = -0.315\nlinear_estimate = \"clarke1983\""), "hull.Yv: given together with linear_estimate"},
        {"propeller index", with("propeller = 1", "propeller = 2"), "rudder[1].propeller: 2 is out of range"},
        {"negative diameter", with("diameter_m = 0.216", "diameter_m = -0.216"), "propeller[1].diameter_m: -0.216 is out of range"},
        {"bad resistance choice", with("resistance = \"constant_r0\"", "resistance = \"holtrop\""), "hull.resistance: 'holtrop' is not a valid choice"},
    };
    const std::string p = (test::test_dir() / "bad_dynamics.toml").string();
    for (const auto& c : cases) {
        std::ofstream(p) << c.text;
        try {
            const ship_dynamics_def d = load_dynamics(p);
            validate_dynamics(d, hull, p);
            ADD_FAILURE() << c.what << ": no error";
        } catch (const error& e) {
            const std::string msg = e.what();
            EXPECT_EQ(msg.rfind(p + ":", 0), 0u) << c.what << ": " << msg;
            EXPECT_NE(msg.find(c.expect), std::string::npos) << c.what << ": " << msg;
        }
    }
    // Semantic checks of a definition built in code name the rule.
    ship_dynamics_def d = load_dynamics(test::source_path("hulls/kvlcc2_l7.dynamics.toml"));
    d.length = 20.0;
    EXPECT_THROW(validate_dynamics(d, hull), error);
    d = load_dynamics(test::source_path("hulls/kvlcc2_l7.dynamics.toml"));
    d.propellers.resize(max_units + 1, d.propellers.front());
    try {
        validate_dynamics(d, hull);
        ADD_FAILURE() << "too many propellers accepted";
    } catch (const error& e) {
        EXPECT_NE(std::string(e.what()).find("at most 8"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace ihi
