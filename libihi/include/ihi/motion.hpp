#pragma once
/// @file motion.hpp  Prescribed manoeuvres: pose and body velocities as functions of time.
#include <memory>
#include <string>

#include "ihi/geometry.hpp"

namespace ihi {

/// Pose (earth frame) and body velocities of the centre of mass at one instant.
struct motion_sample {
    ihi::pose pose;
    ihi::twist velocity;
};

/// A prescribed manoeuvre. Implementations are immutable and thread-safe: sample() is a pure
/// function of time, so one motion can drive many simulations.
class motion {
public:
    virtual ~motion() = default;
    /// Pose and velocities at time t >= 0 [s] since the start of the run.
    virtual motion_sample sample(double t) const = 0;
    /// Short name of the manoeuvre type ("straight", "backing", ...).
    virtual std::string type() const = 0;
    /// Representative speed through the ice [m/s] (used for default windows and checks).
    virtual double nominal_speed() const = 0;
};

/// Straight ahead at constant speed from `start`: x = x0 + V t cos(psi0), y = y0 + V t sin(psi0).
/// speed > 0 [m/s].
std::shared_ptr<const motion> make_straight(double speed, pose start = {});

/// Backing (stern first) at constant speed: the ship moves along -x of its body frame.
/// speed > 0 [m/s]; the body velocity is u = -speed.
std::shared_ptr<const motion> make_backing(double speed, pose start = {});

}  // namespace ihi
