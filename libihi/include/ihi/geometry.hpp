#pragma once
/// @file geometry.hpp  Plain value types for planar geometry and rigid-body state.
#include <vector>

namespace ihi {

/// A point or vector in the horizontal plane [m] (or [m/s] for velocities).
struct vec2 {
    double x = 0.0;
    double y = 0.0;
};

/// Pose of the centre of mass in the earth frame: x along the initial heading ("north") [m],
/// y to its starboard ("east") [m], heading psi positive bow-to-starboard [rad].
struct pose {
    double x = 0.0;
    double y = 0.0;
    double psi = 0.0;
};

/// Body-frame velocities at the centre of mass: surge u [m/s], sway v (to starboard) [m/s],
/// yaw rate r (bow to starboard) [rad/s].
struct twist {
    double u = 0.0;
    double v = 0.0;
    double r = 0.0;
};

/// A closed polygon boundary as a vertex list (last vertex not repeated). Outer boundaries are
/// counter-clockwise in (x, y) numbers, holes clockwise (CONVENTIONS.md).
using ring = std::vector<vec2>;

/// One connected region: an outer boundary and its holes.
struct polygon_with_holes {
    ring outer;
    std::vector<ring> holes;
};

}  // namespace ihi
