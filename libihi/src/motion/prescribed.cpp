// Prescribed manoeuvres (docs/model.md §7.1): pure functions of time, analytic where possible.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "ihi/error.hpp"
#include "ihi/motion.hpp"
#include "ihi/units.hpp"
#include "vec.hpp"

namespace ihi {
namespace {

constexpr double two_pi = 2.0 * units::pi;

// "manoeuvre.KEY: problem", or for a table's row "manoeuvre.KEY: row N: problem"; the key, the
// row and the problem are also the error's fields.
[[noreturn]] void bad(const std::string& key, const std::string& problem, long row = 0) {
    error_site at;
    at.key = "manoeuvre." + key;
    at.row = row;
    at.problem = problem;
    throw error(errc::invalid_input, at.key + ": " + (row > 0 ? fmt::format("row {}: ", row) : std::string()) + problem,
                at);
}

void check_positive(const char* key, double v, double hi) {
    if (!std::isfinite(v) || v <= 0.0 || v > hi) bad(key, fmt::format("{:g} is out of range (allowed: (0, {:g}])", v, hi));
}

// a (+) b: b expressed in the frame of pose a.
pose compose(const pose& a, const pose& b) {
    const vec2 at = vec::to_earth(a, {b.x, b.y});
    return {at.x, at.y, a.psi + b.psi};
}

pose inverse(const pose& p) {
    const vec2 at = vec::rotation(p.psi).to_body({-p.x, -p.y});
    return {at.x, at.y, -p.psi};
}

motion_sample in_frame(const pose& frame, motion_sample local) {
    local.pose = compose(frame, local.pose);  // body velocities are frame independent
    return local;
}

// Earth-frame pose rate from body velocities.
pose pose_rate(const pose& q, const twist& nu) {
    const vec2 rate = vec::rotation(q.psi).to_earth({nu.u, nu.v});
    return {rate.x, rate.y, nu.r};
}

// One RK4 step of the pose for a twist that varies linearly from nu0 (at 0) to nu1 (at h).
pose rk4(const pose& q, const twist& nu0, const twist& nu1, double h) {
    auto mid = [&](double w) { return twist{nu0.u + w * (nu1.u - nu0.u), nu0.v + w * (nu1.v - nu0.v), nu0.r + w * (nu1.r - nu0.r)}; };
    auto add = [](const pose& a, const pose& d, double f) { return pose{a.x + f * d.x, a.y + f * d.y, a.psi + f * d.psi}; };
    const pose k1 = pose_rate(q, nu0);
    const pose k2 = pose_rate(add(q, k1, h / 2), mid(0.5));
    const pose k3 = pose_rate(add(q, k2, h / 2), mid(0.5));
    const pose k4 = pose_rate(add(q, k3, h), nu1);
    return {q.x + h / 6 * (k1.x + 2 * k2.x + 2 * k3.x + k4.x), q.y + h / 6 * (k1.y + 2 * k2.y + 2 * k3.y + k4.y),
            q.psi + h / 6 * (k1.psi + 2 * k2.psi + 2 * k3.psi + k4.psi)};
}

}  // namespace

pose advance_pose(const pose& q0, const twist& nu, double tau) {
    // Constant twist: exact closed form (a circular arc, or a line when r = 0).
    const double rt = nu.r * tau;
    double bx, by;
    if (std::abs(rt) < 1e-12) {
        bx = nu.u * tau;
        by = nu.v * tau;
    } else {
        bx = (nu.u * std::sin(rt) + nu.v * (std::cos(rt) - 1.0)) / nu.r;
        by = (nu.u * (1.0 - std::cos(rt)) + nu.v * std::sin(rt)) / nu.r;
    }
    return compose(q0, {bx, by, rt});
}

namespace {

// Pose after integrating a linearly varying twist (nu0 at 0 -> nu1 at span) from q0 to time tau,
// in fixed sub-steps of span/64 (deterministic; exact in the limit, 4th order).
pose integrate_linear(const pose& q0, const twist& nu0, const twist& nu1, double span, double tau) {
    if (nu0.u == nu1.u && nu0.v == nu1.v && nu0.r == nu1.r) return advance_pose(q0, nu0, tau);
    constexpr int n = 64;
    const double h = span / n;
    auto at = [&](double t) {
        const double w = span > 0 ? t / span : 0.0;
        return twist{nu0.u + w * (nu1.u - nu0.u), nu0.v + w * (nu1.v - nu0.v), nu0.r + w * (nu1.r - nu0.r)};
    };
    pose q = q0;
    double t = 0.0;
    while (t + h <= tau * (1 + 1e-15) && t + h <= span * (1 + 1e-15)) {
        q = rk4(q, at(t), at(t + h), h);
        t += h;
    }
    if (tau - t > 0) q = rk4(q, at(t), at(tau), tau - t);
    return q;
}

class straight_line final : public motion {
public:
    straight_line(double u, pose start, const char* name) : u_(u), start_(start), name_(name) {}
    motion_sample sample(double t) const override {
        motion_sample s;
        s.pose = {u_ * t, 0.0, 0.0};
        s.velocity = {u_, 0.0, 0.0};
        return in_frame(start_, s);
    }
    std::string type() const override { return name_; }
    double nominal_speed() const override { return std::abs(u_); }
    std::vector<std::pair<std::string, double>> parameters() const override { return {{"speed_mps", std::abs(u_)}}; }

private:
    double u_;
    pose start_;
    const char* name_;
};

class constant_radius final : public motion {
public:
    constant_radius(double V, double R, double drift, turn_direction d, pose start)
        : V_(V), R_(R), drift_(drift), sign_(d == turn_direction::starboard ? 1.0 : -1.0), start_(start) {}
    motion_sample sample(double t) const override {
        const double chi = V_ * t / R_;
        motion_sample s;
        s.pose = {R_ * std::sin(chi), sign_ * R_ * (1.0 - std::cos(chi)), sign_ * (chi + drift_)};
        s.velocity = {V_ * std::cos(drift_), -sign_ * V_ * std::sin(drift_), sign_ * V_ / R_};
        return in_frame(start_, s);
    }
    std::string type() const override { return "constant_radius"; }
    double nominal_speed() const override { return V_; }
    std::vector<std::pair<std::string, double>> parameters() const override {
        return {{"speed_mps", V_}, {"radius_m", R_}, {"drift_rad", drift_}, {"turn_sign", sign_}, {"yaw_rate_radps", sign_ * V_ / R_}};
    }

private:
    double V_, R_, drift_, sign_;
    pose start_;
};

class pmm final : public motion {
public:
    pmm(double U, double A, double T, bool yaw, pose start) : U_(U), A_(A), w_(two_pi / T), yaw_(yaw), start_(start) {}
    motion_sample sample(double t) const override {
        const double ydot = A_ * w_ * std::cos(w_ * t);
        motion_sample s;
        s.pose.x = U_ * t;
        s.pose.y = A_ * std::sin(w_ * t);
        if (!yaw_) {
            s.velocity = {U_, ydot, 0.0};
        } else {
            const double a = ydot / U_;
            s.pose.psi = std::atan(a);
            const double adot = -A_ * w_ * w_ * std::sin(w_ * t) / U_;
            s.velocity = {std::hypot(U_, ydot), 0.0, adot / (1.0 + a * a)};
        }
        return in_frame(start_, s);
    }
    std::string type() const override { return yaw_ ? "pure_yaw" : "pure_sway"; }
    double nominal_speed() const override { return U_; }
    std::vector<std::pair<std::string, double>> parameters() const override {
        return {{"speed_mps", U_}, {"amplitude_m", A_}, {"period_s", two_pi / w_}};
    }

private:
    double U_, A_, w_;
    bool yaw_;
    pose start_;
};

// Straight leg at speed V (negative = astern) with cosine speed ramps of T_r at both ends.
class ramped_straight final : public motion {
public:
    ramped_straight(double V, double D, double Tr) : V_(V), D_(D), Tr_(Tr) {}
    motion_sample sample(double t) const override {
        t = std::clamp(t, 0.0, D_);
        const double k = units::pi / Tr_;
        double w, x;
        if (t < Tr_) {
            w = 0.5 * (1.0 - std::cos(k * t));
            x = 0.5 * (t - std::sin(k * t) / k);
        } else if (t <= D_ - Tr_) {
            w = 1.0;
            x = 0.5 * Tr_ + (t - Tr_);
        } else {
            const double r = D_ - t;
            w = 0.5 * (1.0 - std::cos(k * r));
            x = (D_ - Tr_) - 0.5 * (r - std::sin(k * r) / k);
        }
        motion_sample s;
        s.pose = {V_ * x, 0.0, 0.0};
        s.velocity = {V_ * w, 0.0, 0.0};
        return s;
    }
    std::string type() const override { return "ramped_straight"; }
    double nominal_speed() const override { return std::abs(V_); }

private:
    double V_, D_, Tr_;
};

// Turn in place by dpsi over T: r = dpsi/T (1 - cos(2 pi t / T)).
class turn_in_place final : public motion {
public:
    turn_in_place(double dpsi, double T) : dpsi_(dpsi), T_(T) {}
    motion_sample sample(double t) const override {
        t = std::clamp(t, 0.0, T_);
        const double k = two_pi / T_;
        motion_sample s;
        s.pose.psi = dpsi_ / T_ * (t - std::sin(k * t) / k);
        s.velocity.r = dpsi_ / T_ * (1.0 - std::cos(k * t));
        return s;
    }
    std::string type() const override { return "turn_in_place"; }
    double nominal_speed() const override { return 0.0; }

private:
    double dpsi_, T_;
};

// Linear blend of body velocities from a to b over T, pose integrated from the origin.
class twist_blend final : public motion {
public:
    twist_blend(twist a, twist b, double T) : a_(a), b_(b), T_(T) {}
    motion_sample sample(double t) const override {
        t = std::clamp(t, 0.0, T_);
        const double w = t / T_;
        motion_sample s;
        s.pose = integrate_linear({}, a_, b_, T_, t);
        s.velocity = {a_.u + w * (b_.u - a_.u), a_.v + w * (b_.v - a_.v), a_.r + w * (b_.r - a_.r)};
        return s;
    }
    std::string type() const override { return "transition"; }
    double nominal_speed() const override { return std::max(std::hypot(a_.u, a_.v), std::hypot(b_.u, b_.v)); }

private:
    twist a_, b_;
    double T_;
};

class sequence final : public motion {
public:
    sequence(std::vector<motion_leg> in, pose start, std::string name) : name_(std::move(name)) {
        if (in.empty()) bad("legs", "at least one leg is required");
        pose end = start;
        double t0 = 0.0;
        twist last_velocity{};
        for (std::size_t i = 0; i < in.size(); ++i) {
            const motion_leg& l = in[i];
            if (!l.leg) bad("legs", "null leg");
            if (!std::isfinite(l.duration) || l.duration <= 0.0) bad(fmt::format("leg[{}].duration", i + 1), "must be > 0 s");
            if (!std::isfinite(l.transition) || l.transition < 0.0) bad(fmt::format("leg[{}].transition", i + 1), "must be >= 0 s");
            if (l.transition > 0.0 && i > 0) {
                add(std::make_shared<twist_blend>(last_velocity, l.leg->sample(0.0).velocity, l.transition), l.transition, end, t0);
            }
            add(l.leg, l.duration, end, t0);
            last_velocity = l.leg->sample(l.duration).velocity;
        }
    }
    motion_sample sample(double t) const override {
        // The last leg whose start is <= t (the last leg continues past its duration).
        std::size_t i = static_cast<std::size_t>(std::upper_bound(starts_.begin(), starts_.end(), t) - starts_.begin());
        i = i == 0 ? 0 : i - 1;
        return in_frame(frames_[i], legs_[i]->sample(t - starts_[i]));
    }
    std::string type() const override { return name_; }
    double nominal_speed() const override {
        double v = 0.0;
        for (const auto& l : legs_) v = std::max(v, l->nominal_speed());
        return v;
    }

private:
    void add(std::shared_ptr<const motion> m, double duration, pose& end, double& t0) {
        // Frame such that the leg's own start pose lands on the previous end pose.
        const pose frame = compose(end, inverse(m->sample(0.0).pose));
        legs_.push_back(m);
        frames_.push_back(frame);
        starts_.push_back(t0);
        end = compose(frame, m->sample(duration).pose);
        t0 += duration;
    }
    std::vector<std::shared_ptr<const motion>> legs_;
    std::vector<pose> frames_;
    std::vector<double> starts_;
    std::string name_;
};

// Natural cubic spline y(t) (second derivative zero at both ends).
struct spline {
    std::vector<double> t, y, m;  // m: second derivatives at the nodes
    spline(std::vector<double> tt, std::vector<double> yy) : t(std::move(tt)), y(std::move(yy)), m(t.size(), 0.0) {
        const std::size_t n = t.size();
        if (n < 3) return;
        std::vector<double> c(n, 0.0), d(n, 0.0);
        for (std::size_t i = 1; i + 1 < n; ++i) {
            const double h0 = t[i] - t[i - 1], h1 = t[i + 1] - t[i];
            const double a = h0 / 6, b = (h0 + h1) / 3, cc = h1 / 6;
            const double r = (y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0;
            const double den = b - a * c[i - 1];
            c[i] = cc / den;
            d[i] = (r - a * d[i - 1]) / den;
        }
        for (std::size_t i = n - 2; i >= 1; --i) {
            m[i] = d[i] - c[i] * m[i + 1];
            if (i == 1) break;
        }
    }
    // Value and derivative at s (clamped to the table).
    std::pair<double, double> eval(double s) const {
        if (s <= t.front()) return {y.front(), 0.0};
        if (s >= t.back()) return {y.back(), 0.0};
        std::size_t i = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), s) - t.begin()) - 1;
        const double h = t[i + 1] - t[i];
        const double A = (t[i + 1] - s) / h, B = (s - t[i]) / h;
        const double v = A * y[i] + B * y[i + 1] + ((A * A * A - A) * m[i] + (B * B * B - B) * m[i + 1]) * h * h / 6;
        const double dv = (y[i + 1] - y[i]) / h + (-(3 * A * A - 1) * m[i] + (3 * B * B - 1) * m[i + 1]) * h / 6;
        return {v, dv};
    }
};

void check_times(const std::vector<double>& t, std::size_t n, const char* what) {
    if (t.size() < 2) bad(what, "at least 2 rows are required");
    if (t.size() != n) bad(what, "times and values differ in length");
    for (std::size_t i = 0; i < t.size(); ++i) {
        if (!std::isfinite(t[i])) bad(what, "time is not finite", static_cast<long>(i + 1));
        if (std::abs(t[i]) > 1e9) bad(what, "time out of range (allowed: |t| <= 1e9 s)", static_cast<long>(i + 1));
        if (i > 0 && !(t[i] > t[i - 1]))
            bad(what,
                fmt::format("time {:g} s is not after the previous row's {:g} s (allowed: strictly increasing)", t[i],
                            t[i - 1]),
                static_cast<long>(i + 1));
    }
}

class pose_table final : public motion {
public:
    pose_table(std::vector<double> t, std::vector<pose> q) : t0_(t.front()) {
        std::vector<double> x, y, p;
        double prev = q.front().psi, unwrap = 0.0;
        for (const auto& v : q) {
            // Shortest turn between rows: the unwrapped heading never jumps by more than pi.
            const double raw = v.psi - prev;
            unwrap += std::remainder(raw, two_pi) - raw;
            prev = v.psi;
            x.push_back(v.x);
            y.push_back(v.y);
            p.push_back(v.psi + unwrap);
        }
        for (std::size_t i = 0; i < t.size(); ++i) {
            const double dx = i ? x[i] - x[i - 1] : 0, dy = i ? y[i] - y[i - 1] : 0, dt = i ? t[i] - t[i - 1] : 1;
            speed_ = std::max(speed_, std::hypot(dx, dy) / dt);
        }
        x_ = std::make_unique<spline>(t, x);
        y_ = std::make_unique<spline>(t, y);
        p_ = std::make_unique<spline>(std::move(t), p);
    }
    motion_sample sample(double t) const override {
        const double s = t + t0_;
        const auto [x, xd] = x_->eval(s);
        const auto [y, yd] = y_->eval(s);
        const auto [p, pd] = p_->eval(s);
        motion_sample out;
        out.pose = {x, y, p};
        const double c = std::cos(p), sn = std::sin(p);
        out.velocity = {c * xd + sn * yd, -sn * xd + c * yd, pd};
        return out;
    }
    std::string type() const override { return "pose_table"; }
    double nominal_speed() const override { return speed_; }

private:
    double t0_;
    double speed_ = 0.0;
    std::unique_ptr<spline> x_, y_, p_;
};

class velocity_table final : public motion {
public:
    velocity_table(std::vector<double> t, std::vector<twist> nu, pose start) : t_(std::move(t)), nu_(std::move(nu)) {
        nodes_.push_back(start);
        for (std::size_t i = 0; i + 1 < t_.size(); ++i) {
            const double span = t_[i + 1] - t_[i];
            nodes_.push_back(integrate_linear(nodes_.back(), nu_[i], nu_[i + 1], span, span));
        }
        for (const auto& v : nu_) speed_ = std::max(speed_, std::hypot(v.u, v.v));
    }
    motion_sample sample(double t) const override {
        const double s = t + t_.front();
        motion_sample out;
        if (s >= t_.back()) {
            // Hold the last velocity: integrate it as constant from the last node.
            const double extra = s - t_.back();
            out.velocity = nu_.back();
            out.pose = integrate_linear(nodes_.back(), nu_.back(), nu_.back(), std::max(extra, 1e-9), extra);
            return out;
        }
        std::size_t i = static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), s) - t_.begin()) - 1;
        const double span = t_[i + 1] - t_[i], tau = s - t_[i], w = tau / span;
        const twist& a = nu_[i];
        const twist& b = nu_[i + 1];
        out.velocity = {a.u + w * (b.u - a.u), a.v + w * (b.v - a.v), a.r + w * (b.r - a.r)};
        out.pose = integrate_linear(nodes_[i], a, b, span, tau);
        return out;
    }
    std::string type() const override { return "velocity_table"; }
    double nominal_speed() const override { return speed_; }

private:
    std::vector<double> t_;
    std::vector<twist> nu_;
    std::vector<pose> nodes_;
    double speed_ = 0.0;
};

void check_speed(double speed) { check_positive("speed", speed, 20.0); }

}  // namespace

double drift_angle(const twist& nu) noexcept { return std::atan2(-nu.v, nu.u); }

std::shared_ptr<const motion> make_straight(double speed, pose start) {
    check_speed(speed);
    return std::make_shared<straight_line>(speed, start, "straight");
}

std::shared_ptr<const motion> make_stationary(pose start) {
    return std::make_shared<straight_line>(0.0, start, "stationary");
}

std::shared_ptr<const motion> make_backing(double speed, pose start) {
    check_speed(speed);
    return std::make_shared<straight_line>(-speed, start, "backing");
}

std::shared_ptr<const motion> make_constant_radius(double speed, double radius, double drift, turn_direction d, pose start) {
    check_speed(speed);
    check_positive("radius", radius, 1e6);
    if (!std::isfinite(drift) || std::abs(drift) >= units::pi / 2)
        bad("drift_deg", fmt::format("{:g} deg is out of range (allowed: (-90, 90) deg)", units::rad_to_deg(drift)));
    return std::make_shared<constant_radius>(speed, radius, drift, d, start);
}

std::shared_ptr<const motion> make_pure_sway(double speed, double amplitude, double period, pose start) {
    check_speed(speed);
    if (!std::isfinite(amplitude) || amplitude < 0.0 || amplitude > 1e4) bad("amplitude", fmt::format("{:g} m is out of range (allowed: [0, 1e4] m)", amplitude));
    check_positive("period", period, 1e6);
    return std::make_shared<pmm>(speed, amplitude, period, false, start);
}

std::shared_ptr<const motion> make_pure_yaw(double speed, double amplitude, double period, pose start) {
    check_speed(speed);
    if (!std::isfinite(amplitude) || amplitude < 0.0 || amplitude > 1e4) bad("amplitude", fmt::format("{:g} m is out of range (allowed: [0, 1e4] m)", amplitude));
    check_positive("period", period, 1e6);
    return std::make_shared<pmm>(speed, amplitude, period, true, start);
}

std::shared_ptr<const motion> make_star(const star_def& d, pose start) {
    check_speed(d.speed);
    check_positive("leg_duration", d.leg_duration, 1e6);
    check_positive("ramp", d.ramp, 1e6);
    check_positive("turn_duration", d.turn_duration, 1e6);
    if (2.0 * d.ramp > d.leg_duration) bad("ramp", fmt::format("{:g} s is more than half a leg ({:g} s)", d.ramp, d.leg_duration));
    if (d.legs < 1 || d.legs > 1000) bad("legs", fmt::format("{} is out of range (allowed: [1, 1000])", d.legs));
    if (!std::isfinite(d.heading_change) || std::abs(d.heading_change) > two_pi) bad("heading_change_deg", "out of range (allowed: [-360, 360] deg)");
    std::vector<motion_leg> legs;
    for (int i = 0; i < d.legs; ++i) {
        legs.push_back({std::make_shared<ramped_straight>(d.speed, d.leg_duration, d.ramp), d.leg_duration, 0.0});
        legs.push_back({std::make_shared<ramped_straight>(-d.speed, d.leg_duration, d.ramp), d.leg_duration, 0.0});
        if (i + 1 < d.legs) legs.push_back({std::make_shared<turn_in_place>(d.heading_change, d.turn_duration), d.turn_duration, 0.0});
    }
    return std::make_shared<sequence>(std::move(legs), start, "star");
}

std::shared_ptr<const motion> make_pose_table(std::vector<double> t, std::vector<pose> poses) {
    check_times(t, poses.size(), "table");
    for (std::size_t i = 0; i < poses.size(); ++i) {
        if (!std::isfinite(poses[i].x) || !std::isfinite(poses[i].y) || !std::isfinite(poses[i].psi))
            bad("table", "pose is not finite", static_cast<long>(i + 1));
        // Bounds keep the heading unwrapping and the spline well conditioned (fuzzing found a
        // heading of 3e40 rad that made the unwrapping loop endless).
        if (std::abs(poses[i].x) > 1e8 || std::abs(poses[i].y) > 1e8)
            bad("table", "position out of range (allowed: |x|, |y| <= 1e8 m)", static_cast<long>(i + 1));
        if (std::abs(poses[i].psi) > 1e4)
            bad("table", fmt::format("heading {:g} rad out of range (allowed: |psi| <= 1e4 rad)", poses[i].psi),
                static_cast<long>(i + 1));
    }
    return std::make_shared<pose_table>(std::move(t), std::move(poses));
}

std::shared_ptr<const motion> make_velocity_table(std::vector<double> t, std::vector<twist> nu, pose start) {
    check_times(t, nu.size(), "table");
    for (std::size_t i = 0; i < nu.size(); ++i) {
        if (!std::isfinite(nu[i].u) || !std::isfinite(nu[i].v) || !std::isfinite(nu[i].r))
            bad("table", "velocity is not finite", static_cast<long>(i + 1));
        if (std::abs(nu[i].u) > 100.0 || std::abs(nu[i].v) > 100.0 || std::abs(nu[i].r) > 100.0)
            bad("table", "velocity out of range (allowed: |u|, |v| <= 100 m/s, |r| <= 100 rad/s)",
                static_cast<long>(i + 1));
    }
    return std::make_shared<velocity_table>(std::move(t), std::move(nu), start);
}

std::shared_ptr<const motion> make_sequence(std::vector<motion_leg> legs, pose start) {
    return std::make_shared<sequence>(std::move(legs), start, "sequence");
}

}  // namespace ihi
