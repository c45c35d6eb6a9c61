#pragma once
// The ice's drift as a function of time (docs/model.md §2.4): its velocity and the offset it has
// moved since t = 0, both in closed form at any time (never accumulated over steps).
#include <vector>

#include "ihi/geometry.hpp"
#include "ihi/ice.hpp"

namespace ihi::detail {

class drift_law {
public:
    drift_law() = default;
    explicit drift_law(const ice_drift_def& d);  // validated already
    bool still() const noexcept { return t_.empty(); }
    /// Velocity of the ice at time t [m/s], earth frame.
    vec2 velocity(double t) const noexcept;
    /// How far the ice has moved from t = 0 to t [m], earth frame: the integral of velocity().
    vec2 offset(double t) const noexcept;

private:
    std::vector<double> t_;
    std::vector<vec2> v_;
    std::vector<vec2> at_;  // offset at each sample time
};

}  // namespace ihi::detail
