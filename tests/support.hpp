#pragma once
// Shared helpers for the tests: paths, small scenarios built in code.
#include <string>

#include "ihi/ihi.hpp"

namespace ihi::test {

inline std::string source_path(const std::string& rel) { return std::string(IHI_SOURCE_DIR) + "/" + rel; }

/// The Terry Fox model in the default ice, straight ahead at `speed`, built in code.
inline scenario straight_scenario(double speed = 0.3, double duration = 40.0, double steady_from = 20.0) {
    scenario s;
    s.name = "test_straight";
    s.model.hull = load_hull(source_path("hulls/terry_fox_model.toml"));
    s.model.dt = 0.01;
    s.manoeuvre = make_straight(speed);
    s.duration = duration;
    s.output.steady_from = steady_from;
    return s;
}

}  // namespace ihi::test
