// The ice's drift (ice_drift.hpp; docs/model.md §2.4).
#include "ice_drift.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "ihi/error.hpp"

namespace ihi {

void validate_ice_drift(const ice_drift_def& d, const std::string& what) {
    if (d.vx.size() != d.t.size() || d.vy.size() != d.t.size())
        throw error(errc::invalid_input, fmt::format("{}: {} times, {} x and {} y velocities (allowed: as many of each)", what,
                                                     d.t.size(), d.vx.size(), d.vy.size()));
    for (std::size_t i = 0; i < d.t.size(); ++i) {
        error_site at;
        at.key = what;
        at.row = static_cast<long>(i + 1);
        auto bad = [&](const std::string& problem) {
            at.problem = problem;
            throw error(errc::invalid_input, fmt::format("{}: sample {}: {}", what, i + 1, problem), at);
        };
        if (!std::isfinite(d.t[i]) || d.t[i] < 0.0) bad(fmt::format("time {:g} s (allowed: finite, >= 0 s)", d.t[i]));
        if (i > 0 && !(d.t[i] > d.t[i - 1]))
            bad(fmt::format("time {:g} s is not after the previous sample's {:g} s (allowed: strictly increasing)", d.t[i], d.t[i - 1]));
        if (!std::isfinite(d.vx[i]) || !std::isfinite(d.vy[i]) || std::hypot(d.vx[i], d.vy[i]) > 20.0)
            bad(fmt::format("velocity ({:g}, {:g}) m/s (allowed: finite, speed <= 20 m/s)", d.vx[i], d.vy[i]));
    }
}

namespace detail {

drift_law::drift_law(const ice_drift_def& d) : t_(d.t) {
    for (std::size_t i = 0; i < d.t.size(); ++i) v_.push_back({d.vx[i], d.vy[i]});
    if (t_.empty()) return;
    // Before the first sample the ice moves at the first velocity: offset t0 v0 at t0.
    at_.push_back({t_[0] * v_[0].x, t_[0] * v_[0].y});
    for (std::size_t i = 1; i < t_.size(); ++i) {
        const double h = t_[i] - t_[i - 1];  // trapezoid: exact for the linear velocity between samples
        at_.push_back({at_[i - 1].x + 0.5 * h * (v_[i - 1].x + v_[i].x), at_[i - 1].y + 0.5 * h * (v_[i - 1].y + v_[i].y)});
    }
}

vec2 drift_law::velocity(double t) const noexcept {
    if (t_.empty()) return {0.0, 0.0};
    if (t <= t_.front()) return v_.front();
    if (t >= t_.back()) return v_.back();
    const std::size_t i = static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin());  // t_[i-1] < t < t_[i]
    const double w = (t - t_[i - 1]) / (t_[i] - t_[i - 1]);
    return {v_[i - 1].x + w * (v_[i].x - v_[i - 1].x), v_[i - 1].y + w * (v_[i].y - v_[i - 1].y)};
}

vec2 drift_law::offset(double t) const noexcept {
    if (t_.empty()) return {0.0, 0.0};
    if (t <= t_.front()) return {t * v_.front().x, t * v_.front().y};
    if (t >= t_.back()) return {at_.back().x + (t - t_.back()) * v_.back().x, at_.back().y + (t - t_.back()) * v_.back().y};
    const std::size_t i = static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin());
    const double s = t - t_[i - 1];
    const vec2 v = velocity(t);  // linear: the mean over [t_{i-1}, t] is the mid value
    return {at_[i - 1].x + 0.5 * s * (v_[i - 1].x + v.x), at_[i - 1].y + 0.5 * s * (v_[i - 1].y + v.y)};
}

}  // namespace detail
}  // namespace ihi
