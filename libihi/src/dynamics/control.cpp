// Control laws of the standard free manoeuvres (IMO MSC.137(76) / ITTC 7.5-04-02-01 definitions:
// turning circle with a rudder step, zig-zag with rudder reversal at the heading check angle).
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "ihi/dynamics.hpp"
#include "ihi/error.hpp"
#include "ihi/units.hpp"

namespace ihi {
namespace {

class turning_circle final : public control_law {
public:
    turning_circle(double rudder, double t_exec, double n) : rudder_(rudder), t_(t_exec), n_(n) {}
    controls command(double t, const motion_sample&, const controls&) const override {
        return {t >= t_ ? rudder_ : 0.0, n_};
    }
    std::string type() const override { return "turning_circle"; }
    std::vector<std::pair<std::string, double>> parameters() const override {
        return {{"rudder_deg", units::rad_to_deg(rudder_)}, {"t_execute_s", t_}, {"propeller_rate_rps", n_}};
    }

private:
    double rudder_, t_, n_;
};

class zigzag final : public control_law {
public:
    zigzag(double rudder, double sw, double t_exec, double n, double psi0) : rudder_(rudder), sw_(sw), t_(t_exec), n_(n), psi0_(psi0) {}
    controls command(double t, const motion_sample& s, const controls& prev) const override {
        if (t < t_) return {0.0, n_};
        const double dpsi = s.pose.psi - psi0_;
        const double sgn = rudder_ >= 0.0 ? 1.0 : -1.0;  // first order to starboard (+) or port (-)
        double order = prev.rudder == 0.0 ? rudder_ : prev.rudder;
        // Reverse when the heading change reaches the check angle on the side the rudder turns to.
        if (order * sgn > 0.0 && sgn * dpsi >= sw_) order = -rudder_;
        else if (order * sgn < 0.0 && sgn * dpsi <= -sw_) order = rudder_;
        return {order, n_};
    }
    std::string type() const override { return "zigzag"; }
    std::vector<std::pair<std::string, double>> parameters() const override {
        return {{"rudder_deg", units::rad_to_deg(rudder_)}, {"switch_heading_deg", units::rad_to_deg(sw_)}, {"t_execute_s", t_},
                {"propeller_rate_rps", n_}};
    }

private:
    double rudder_, sw_, t_, n_, psi0_;
};

class fixed final : public control_law {
public:
    fixed(controls c, std::string type) : c_(c), type_(std::move(type)) {}
    controls command(double, const motion_sample&, const controls&) const override { return c_; }
    std::string type() const override { return type_; }
    std::vector<std::pair<std::string, double>> parameters() const override {
        return {{"rudder_deg", units::rad_to_deg(c_.rudder)}, {"propeller_rate_rps", c_.propeller_rate}};
    }

private:
    controls c_;
    std::string type_;
};

class table final : public control_law {
public:
    table(std::vector<double> t, std::vector<controls> rows) : t_(std::move(t)), rows_(std::move(rows)) {}
    controls command(double t, const motion_sample&, const controls&) const override {
        if (t <= t_.front()) return rows_.front();
        if (t >= t_.back()) return rows_.back();
        const auto it = std::upper_bound(t_.begin(), t_.end(), t);
        const std::size_t i = static_cast<std::size_t>(it - t_.begin()) - 1;
        const double w = (t - t_[i]) / (t_[i + 1] - t_[i]);
        return {rows_[i].rudder + w * (rows_[i + 1].rudder - rows_[i].rudder),
                rows_[i].propeller_rate + w * (rows_[i + 1].propeller_rate - rows_[i].propeller_rate)};
    }
    std::string type() const override { return "controls"; }
    std::vector<std::pair<std::string, double>> parameters() const override {
        return {{"rows", static_cast<double>(t_.size())}, {"t_end_s", t_.back()}};
    }

private:
    std::vector<double> t_;
    std::vector<controls> rows_;
};

void check_angle(double a, const char* what) {
    if (!std::isfinite(a) || std::abs(a) > units::pi / 2)
        throw error(errc::invalid_input, fmt::format("manoeuvre.{}: {:g} rad is out of range (allowed: [-90, 90] deg)", what, a));
}
void check_rate(double n) {
    if (!std::isfinite(n)) throw error(errc::invalid_input, "manoeuvre.rpm: not a finite number");
}

}  // namespace

std::shared_ptr<const control_law> make_turning_circle(double rudder, double t_exec, double n) {
    check_angle(rudder, "rudder");
    check_rate(n);
    if (!(t_exec >= 0.0)) throw error(errc::invalid_input, "manoeuvre.t_execute: must be >= 0 s");
    return std::make_shared<turning_circle>(rudder, t_exec, n);
}

std::shared_ptr<const control_law> make_zigzag(double rudder, double sw, double t_exec, double n, double psi0) {
    check_angle(rudder, "rudder");
    check_rate(n);
    if (rudder == 0.0) throw error(errc::invalid_input, "manoeuvre.rudder: a zig-zag needs a non-zero rudder angle");
    if (!(sw > 0.0 && sw < units::pi / 2)) throw error(errc::invalid_input, "manoeuvre.switch_heading: allowed (0, 90) deg");
    if (!(t_exec >= 0.0)) throw error(errc::invalid_input, "manoeuvre.t_execute: must be >= 0 s");
    return std::make_shared<zigzag>(rudder, sw, t_exec, n, psi0);
}

std::shared_ptr<const control_law> make_fixed_controls(controls c, std::string type) {
    check_angle(c.rudder, "rudder");
    check_rate(c.propeller_rate);
    return std::make_shared<fixed>(c, std::move(type));
}

std::shared_ptr<const control_law> make_control_table(std::vector<double> t, std::vector<controls> rows) {
    if (t.size() < 2 || t.size() != rows.size()) throw error(errc::invalid_input, "control table: at least 2 rows of (t, rudder, rate)");
    for (std::size_t i = 0; i < t.size(); ++i) {
        if (!std::isfinite(t[i]) || (i > 0 && !(t[i] > t[i - 1])))
            throw error(errc::invalid_input, fmt::format("control table: row {}: times must be finite and strictly increasing", i + 1));
        check_angle(rows[i].rudder, "rudder");
        check_rate(rows[i].propeller_rate);
    }
    return std::make_shared<table>(std::move(t), std::move(rows));
}

}  // namespace ihi
