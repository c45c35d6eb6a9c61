// Stage 1 in free mode: actuators and the RK4 integration of the 3-DOF dynamics over a step.
#include "sim/simulation_impl.hpp"

namespace ihi {

// Moves an actuator towards its order at a limited rate (0 = instantaneous).
double simulation::impl::approach(double from, double to, double rate, double dt) {
    if (rate <= 0.0) return to;
    return from + std::clamp(to - from, -rate * dt, rate * dt);
}

// Stage 1 in free mode: orders, actuators, then RK4 over the step with the ice loads of the
// previous pose frozen and the actuators ramping linearly.
motion_sample simulation::impl::integrate(double t_end) {
    const ship_dynamics& dy = *m->dynamics();
    const ship_dynamics_def& dd = dy.def();
    const double dt = m->dt();
    if (law) act.order = law->command(t_end, state, act.order);
    const double dmax = dd.rudders.empty() ? 0.0 : dd.rudders.front().max_angle;
    const double nmax = dd.propellers.empty() ? 0.0 : dd.propellers.front().max_rate;
    const double d0 = act.rudder, n0 = act.propeller_rate;
    const double d1 = dd.rudders.empty()
                          ? 0.0
                          : approach(d0, std::clamp(act.order.rudder, -dmax, dmax), dd.rudders.front().rate_limit, dt);
    const double n1 = dd.propellers.empty() ? 0.0
                                            : approach(n0, std::clamp(act.order.propeller_rate, -nmax, nmax),
                                                       dd.propellers.front().rate_limit, dt);
    const generalized_force ice_full = f.total;
    struct y6 {
        double x, y, psi, u, v, r;
    };
    auto add = [](const y6& a, const y6& b, double h) {
        return y6{a.x + h * b.x, a.y + h * b.y, a.psi + h * b.psi, a.u + h * b.u, a.v + h * b.v, a.r + h * b.r};
    };
    const y6 q0{state.pose.x, state.pose.y, state.pose.psi, state.velocity.u, state.velocity.v, state.velocity.r};
    // One RK4 step with the ice load scaled by `lambda`.
    auto rk4 = [&](double lambda) {
        const generalized_force ice_load{lambda * ice_full.X, lambda * ice_full.Y, lambda * ice_full.N};
        auto deriv = [&](double tau, const y6& q) {
            const double w = tau / dt;
            const twist nu{q.u, q.v, q.r};
            const hydro_breakdown h = dy.forces(nu, d0 + w * (d1 - d0), n0 + w * (n1 - n0));
            const twist a = dy.accelerations(nu, h.total + ice_load);
            const vec2 rate = vec::rotation(q.psi).to_earth({q.u, q.v});
            return y6{rate.x, rate.y, q.r, a.u, a.v, a.r};
        };
        const y6 k1 = deriv(0.0, q0);
        const y6 k2 = deriv(0.5 * dt, add(q0, k1, 0.5 * dt));
        const y6 k3 = deriv(0.5 * dt, add(q0, k2, 0.5 * dt));
        const y6 k4 = deriv(dt, add(q0, k3, dt));
        auto comb = [&](double a, double b, double c, double d) { return (a + 2.0 * b + 2.0 * c + d) * dt / 6.0; };
        return y6{q0.x + comb(k1.x, k2.x, k3.x, k4.x),           q0.y + comb(k1.y, k2.y, k3.y, k4.y),
                  q0.psi + comb(k1.psi, k2.psi, k3.psi, k4.psi), q0.u + comb(k1.u, k2.u, k3.u, k4.u),
                  q0.v + comb(k1.v, k2.v, k3.v, k4.v),           q0.r + comb(k1.r, k2.r, k3.r, k4.r)};
    };
    // The ice power at the step's end, with the hull's velocity relative to the ice (drifting
    // ice may push a ship: it does work on it only while it moves faster than the hull).
    const bool still = still_ice();
    const vec2 v_ice = still ? vec2{0.0, 0.0} : drift_host ? drift_v : mc->drift.velocity(t_end);
    auto power = [&](const y6& q) {
        if (still) return ice_full.X * q.u + ice_full.Y * q.v + ice_full.N * q.r;
        const vec2 vb = vec::rotation(q.psi).to_body(v_ice);
        return ice_full.X * (q.u - vb.x) + ice_full.Y * (q.v - vb.y) + ice_full.N * q.r;
    };
    y6 q1 = rk4(1.0);
    ice_applied = 1.0;
    const bool loaded = ice_full.X != 0.0 || ice_full.Y != 0.0 || ice_full.N != 0.0;
    if (loaded && m->options().free_ice_coupling == ice_coupling::work_limited && power(q1) > 0.0) {
        // The full load would push the ship back: apply the fraction that leaves it at rest
        // relative to the load (zero ice power at the step's end); the end state is affine in
        // the load to first order, and the second pass makes it exact to RK4 accuracy.
        const y6 qf = rk4(0.0);
        const double p0 = power(qf), p1 = power(q1);
        // P(lambda) = p0 + lambda (p1 - p0) with p1 > 0: the largest lambda with P <= 0, or none
        // (0) if the ship would move along the load even without it.
        ice_applied = p0 <= 0.0 ? std::clamp(p0 / (p0 - p1), 0.0, 1.0) : 0.0;
        q1 = ice_applied == 0.0 ? qf : rk4(ice_applied);
    }
    motion_sample s;
    s.pose = {q1.x, q1.y, q1.psi};
    s.velocity = {q1.u, q1.v, q1.r};
    act.rudder = d1;
    act.propeller_rate = n1;
    return s;
}

}  // namespace ihi
