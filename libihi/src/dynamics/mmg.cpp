// Open-water forces and equations of motion of a free manoeuvre (docs/model.md §7.2; Yasukawa &
// Yoshimura 2015, "Introduction of MMG standard method for ship maneuvering predictions",
// J Mar Sci Technol 20:37-52, eqs. 1-3 (motion), 8-10 (hull), 11-16 (propeller), 17-27 (rudder)).
//
// Low-speed form (docs/scenarios.md "Free manoeuvres"): every MMG term is written dimensionally,
// (1/2) rho L d U^2 X'(v', r') with v' = v/U and r' = rL/U becomes a polynomial in (u, v, rL)
// divided by a power of U. Terms of total degree <= 2 carry no 1/U; the degree-3 and degree-4
// terms carry 1/U and 1/U^2 but are bounded by |v| or v^2 where they contain v at least twice
// (v^3/U, v^2 rL/U, v^4/U^2 -> 0 as U -> 0). The four terms with r at least twice (Y'vrr, Y'rrr,
// N'vrr, N'rrr) would be discontinuous or unbounded at U = 0 (pure rotation): they use
// max(U, floor_speed). Above floor_speed the forces are exactly the MMG standard; at any speed
// they are continuous, through u = 0 and at rest. The resistance's direction (MMG: always
// against a forward u) is blended linearly over |u| < floor_speed. The propeller thrust rho n^2 D^4 K_T(J) is
// written rho (k0 n|n| D^4 + k1 |n| D^3 u_P + k2 D^2 u_P|u_P|), which is the MMG form for
// n >= 0, u_P >= 0 and continuous at n = 0 (no J); the rudder inflow's slipstream term uses
// u_P^2 sqrt(1 + 8 K_T / (pi J^2))^2 = u_P^2 + 8 T / (pi rho D^2), continuous at bollard pull.
#include "ihi/dynamics.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "ihi/error.hpp"
#include "ihi/units.hpp"

namespace ihi {
namespace {

// Degree-3 term p / U with |p| <= |v|^2 * (something bounded): 0 at U = 0 (its limit).
double over(double p, double U) { return U > 0.0 ? p / U : 0.0; }

}  // namespace

added_mass clarke_added_mass(double L, double B, double T, double cb, double rho, double mass) {
    // docs/model.md §7.2 (Clarke, Gedling & Hine 1983): c = -pi (T/L)^2,
    // Y'_vdot = c [1 + 0.16 C_B B/T - 5.1 (B/L)^2], N'_rdot = c [1/12 + 0.017 C_B B/T - 0.33 B/L],
    // Y_vdot = Y'_vdot (1/2) rho L^3, N_rdot = N'_rdot (1/2) rho L^5; m_x = 0.05 m [G].
    const double c = -units::pi * (T / L) * (T / L);
    const double yvd = c * (1.0 + 0.16 * cb * B / T - 5.1 * (B / L) * (B / L));
    const double nrd = c * (1.0 / 12.0 + 0.017 * cb * B / T - 0.33 * B / L);
    added_mass a;
    a.m_x = 0.05 * mass;
    a.m_y = -yvd * 0.5 * rho * L * L * L;
    a.J_z = -nrd * 0.5 * rho * L * L * L * L * L;
    return a;
}

mmg_hull_def clarke_linear_derivatives(double L, double B, double T, double cb, double mx_nd) {
    const double c = -units::pi * (T / L) * (T / L), k = L / T;
    mmg_hull_def h;
    h.Yv = k * c * (1.0 + 0.40 * cb * B / T);
    h.Yr = k * c * (-0.5 + 2.2 * B / L - 0.080 * B / T) + mx_nd;
    h.Nv = k * c * (0.5 + 2.4 * T / L);
    h.Nr = k * c * (0.25 + 0.039 * B / T - 0.56 * B / L);
    return h;
}

ship_dynamics::ship_dynamics(ship_dynamics_def def, const hull_def& hull) : def_(std::move(def)) {
    validate_dynamics(def_, hull);
    m_ = hull.mass;
    iz_ = hull.yaw_inertia;
    L_ = def_.length > 0.0 ? def_.length : hull.length;
    d_ = def_.draught > 0.0 ? def_.draught : hull.draught;
    const double cb = std::clamp(hull.mass / (def_.water_density * L_ * hull.beam * d_), 0.3, 1.0);
    const added_mass est = clarke_added_mass(L_, hull.beam, d_, cb, def_.water_density, m_);
    mx_ = def_.m_x >= 0.0 ? def_.m_x : est.m_x;
    my_ = def_.m_y >= 0.0 ? def_.m_y : est.m_y;
    jz_ = def_.J_z >= 0.0 ? def_.J_z : est.J_z;
    if (def_.hull.clarke_linear) {
        const mmg_hull_def c = clarke_linear_derivatives(L_, hull.beam, d_, cb, mx_ / (0.5 * def_.water_density * L_ * L_ * d_));
        def_.hull.Yv = c.Yv;
        def_.hull.Yr = c.Yr;
        def_.hull.Nv = c.Nv;
        def_.hull.Nr = c.Nr;
    }
    u_floor_ = def_.low_speed.floor_speed > 0.0 ? def_.low_speed.floor_speed : 0.01 * std::sqrt(units::g * L_);
}

hydro_breakdown ship_dynamics::forces(const twist& nu, double delta, double n) const {
    const ship_dynamics_def& D = def_;
    const mmg_hull_def& h = D.hull;
    const double rho = D.water_density, L = L_, d = d_, xg = D.x_G;
    const double u = nu.u, v = nu.v - xg * nu.r, rl = nu.r * L;  // v at midship
    const double U = std::hypot(u, v);
    const double Uf = std::max(U, u_floor_);
    const double q = 0.5 * rho * L * d;
    hydro_breakdown out;

    // Hull (eq. 8-10), dimensional; N about midship.
    // Resistance: MMG's -R0' q U^2 acts against the surge direction; the sign is blended linearly
    // over |u| < floor_speed so that it is continuous through u = 0 (exactly MMG above the floor).
    const double su = std::clamp(u / u_floor_, -1.0, 1.0);
    double x_r0 = 0.0;
    if (h.resistance == resistance_model::constant_r0) {
        x_r0 = -h.R0 * q * U * U * su;
    } else {
        const double re = std::max(1e5, U * L / h.kinematic_viscosity);
        const double lg = std::log10(re) - 2.0;
        const double cf = 0.075 / (lg * lg);
        x_r0 = -0.5 * rho * h.wetted_surface * (1.0 + h.form_factor) * cf * U * U * su;
    }
    const double v2 = v * v;
    const double XH = x_r0 + q * (h.Xvv * v2 + h.Xvr * v * rl + h.Xrr * rl * rl + h.Xvvvv * over(over(v2 * v2, U), U));
    const double YH = q * (h.Yv * v * U + h.Yr * rl * U + h.Yvvv * over(v2 * v, U) + h.Yvvr * over(v2 * rl, U) +
                           h.Yvrr * v * rl * rl / Uf + h.Yrrr * rl * rl * rl / Uf);
    const double NHm = q * L * (h.Nv * v * U + h.Nr * rl * U + h.Nvvv * over(v2 * v, U) + h.Nvvr * over(v2 * rl, U) +
                                h.Nvrr * v * rl * rl / Uf + h.Nrrr * rl * rl * rl / Uf);
    out.hull = {XH, YH, NHm - xg * YH};

    // Drift angle at midship, measured from the direction of travel ahead or astern, and the
    // non-dimensional yaw rate (floored: used only inside the wake's exponential).
    const double beta = std::atan2(-v, std::abs(u));
    const double r_nd = rl / Uf;

    // Propellers (eq. 11-16).
    // At most max_units propellers (validated): fixed arrays keep a step allocation-free.
    std::array<double, max_units> up{}, thrust{};
    for (std::size_t i = 0; i < D.propellers.size(); ++i) {
        const propeller_def& p = D.propellers[i];
        const double beta_p = beta - (p.x / L) * r_nd;
        const double wp = p.wake_fraction * std::exp(-p.wake_decay * beta_p * beta_p);
        const double uP = u * (1.0 - wp);
        const double Dp = p.diameter;
        const double T = rho * (p.k0 * n * std::abs(n) * Dp * Dp * Dp * Dp + p.k1 * std::abs(n) * Dp * Dp * Dp * uP +
                                p.k2 * Dp * Dp * uP * std::abs(uP));
        up[i] = uP;
        thrust[i] = T;
        out.thrust += T;
        if (i == 0) out.advance_ratio = n != 0.0 ? uP / (n * Dp) : 0.0;
        const double XP = (1.0 - p.thrust_deduction) * T;
        out.propeller += generalized_force{XP, 0.0, -p.y * XP};
    }

    // Rudders (eq. 17-27).
    for (std::size_t j = 0; j < D.rudders.size(); ++j) {
        const rudder_def& rd = D.rudders[j];
        double uR;
        if (rd.propeller >= 0) {
            const propeller_def& p = D.propellers[static_cast<std::size_t>(rd.propeller)];
            const double uP = up[static_cast<std::size_t>(rd.propeller)];
            const double T = thrust[static_cast<std::size_t>(rd.propeller)];
            const double eta = p.diameter / rd.height;
            const double s = std::sqrt(std::max(0.0, uP * uP + 8.0 * T / (units::pi * rho * p.diameter * p.diameter)));
            const double a = std::abs(uP) + rd.kappa * (s - std::abs(uP));
            uR = rd.epsilon * std::sqrt(eta * a * a + (1.0 - eta) * uP * uP);
        } else {
            uR = rd.epsilon * std::abs(u);
        }
        const double uBr = U * beta - rd.lever * rl;  // U beta_R
        const double vR = (uBr > 0.0 ? rd.gamma_plus : rd.gamma_minus) * uBr;
        const double UR2 = uR * uR + vR * vR;
        const double alpha = delta - std::atan2(vR, uR);
        const double FN = 0.5 * rho * rd.area * UR2 * rd.f_alpha * std::sin(alpha);
        const double XR = -(1.0 - rd.t_R) * FN * std::sin(delta);
        const double YR = -(1.0 + rd.a_H) * FN * std::cos(delta);
        const double NRm = -(rd.x + rd.a_H * rd.x_H * L) * FN * std::cos(delta) - rd.y * XR;
        out.rudder += generalized_force{XR, YR, NRm - xg * YR};
        if (j == 0) out.rudder_inflow = std::sqrt(UR2);
    }
    out.total = out.hull + out.propeller + out.rudder;
    return out;
}

twist ship_dynamics::accelerations(const twist& nu, const generalized_force& f) const {
    // Eq. 1-3 at midship: (m+mx) du - (m+my) v_m r - xG m r^2 = X;
    // (m+my) dv_m + (m+mx) u r + xG m dr = Y; (IzG + xG^2 m + Jz) dr + xG m (dv_m + u r) = N_m.
    const double xg = def_.x_G, m = m_;
    const double u = nu.u, r = nu.r, vm = nu.v - xg * r;
    const double Nm = f.N + xg * f.Y;
    const double du = (f.X + (m + my_) * vm * r + xg * m * r * r) / (m + mx_);
    // Sway and yaw are coupled through x_G m: M (dv_m, dr) = b with the symmetric positive definite
    // mass matrix M below. Solved by Cramer's rule on Eigen's 2x2 determinants (exact for 2x2, and M
    // is well conditioned: det M >= (m + m_y)(I_zG + J_z) > 0), which rounds exactly as the
    // explicit formula did before Eigen came in, so free-manoeuvre results are bit-identical.
    Eigen::Matrix2d M;
    M << m + my_, xg * m,
         xg * m, iz_ + xg * xg * m + jz_;
    const Eigen::Vector2d b(f.Y - (m + mx_) * u * r, Nm - xg * m * u * r);
    const double det = M.determinant();
    Eigen::Matrix2d M0 = M, M1 = M;
    M0.col(0) = b;
    M1.col(1) = b;
    const double dvm = M0.determinant() / det;
    const double dr = M1.determinant() / det;
    return {du, dvm + xg * dr, dr};
}

double ship_dynamics::self_propulsion_rate(double u, double extra) const {
    if (def_.propellers.empty()) throw error(errc::invalid_input, "self-propulsion: the ship has no propeller");
    auto surplus = [&](double n) { return forces({u, 0.0, 0.0}, 0.0, n).total.X - extra; };
    double lo = 0.0, hi = def_.propellers.front().max_rate;
    if (surplus(hi) < 0.0)
        throw error(errc::invalid_input, fmt::format("self-propulsion: no propeller rate up to the limit {:g} 1/s balances {:g} m/s "
                                                     "(surplus at the limit {:g} N)", hi, u, surplus(hi)));
    if (surplus(lo) >= 0.0) return 0.0;
    for (int i = 0; i < 200 && hi - lo > 1e-12 * std::max(1.0, hi); ++i) {
        const double mid = 0.5 * (lo + hi);
        (surplus(mid) < 0.0 ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

}  // namespace ihi
