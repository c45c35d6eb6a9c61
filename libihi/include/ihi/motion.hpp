#pragma once
/// @file motion.hpp  Prescribed manoeuvres: pose and body velocities as functions of time.
#include <memory>
#include <string>
#include <utility>
#include <vector>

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
    /// The manoeuvre's parameters as (name with unit, value) pairs, for summaries.
    virtual std::vector<std::pair<std::string, double>> parameters() const { return {}; }
};

/// The pose reached from `start` after `tau` [s] at constant body velocities `velocity` (exact:
/// a circular arc, or a straight line when r = 0). Mode 1 uses it for a velocity table's constant
/// stretches, mode 2 to advance the host's last state over sub-steps (dead reckoning).
pose advance_pose(const pose& start, const twist& velocity, double tau);

/// Straight ahead at constant speed from `start`: x = x0 + V t cos(psi0), y = y0 + V t sin(psi0).
/// speed > 0 [m/s].
std::shared_ptr<const motion> make_straight(double speed, pose start = {});
/// A ship held at `start` (moored, or on DP): zero velocity; with drifting ice the ice moves past.
std::shared_ptr<const motion> make_stationary(pose start = {});

/// Backing (stern first) at constant speed: the ship moves along -x of its body frame.
/// speed > 0 [m/s]; the body velocity is u = -speed.
std::shared_ptr<const motion> make_backing(double speed, pose start = {});

/// Direction of a turn: starboard (yaw rate r > 0) or port (r < 0).
enum class turn_direction { starboard, port };

/// Constant radius with drift (docs/model.md §7.1). Starboard turn from `start`: path angle
/// chi = V t / R, centre of mass at R sin(chi), R (1 - cos chi) in the start frame, heading
/// chi + drift; u = V cos(drift), v = -V sin(drift), r = V / R. Port turns are the mirror image.
/// `drift` > 0 puts the bow inside the turn for either direction [rad]; |drift| < pi/2.
/// speed > 0 tangential [m/s], radius > 0 [m].
std::shared_ptr<const motion> make_constant_radius(double speed, double radius, double drift,
                                                   turn_direction direction, pose start = {});

/// PMM pure sway: x = U t, y = A sin(w t), heading fixed; u = U, v = A w cos(w t), r = 0.
/// speed U > 0 [m/s], amplitude A >= 0 [m], period > 0 [s].
std::shared_ptr<const motion> make_pure_sway(double speed, double amplitude, double period, pose start = {});

/// PMM pure yaw: x = U t, y = A sin(w t), heading along the path (zero drift):
/// psi = atan(A w cos(w t) / U), u = sqrt(U^2 + (A w cos w t)^2), v = 0, r = dpsi/dt.
/// U is the forward (x) speed; the tangential speed exceeds it by up to sqrt(1 + (A w / U)^2) - 1
/// (0.85 % at the crossings, 0.43 % on average, for the PMM matrix: 0.6 m/s, 2.5 m, 200 s).
std::shared_ptr<const motion> make_pure_yaw(double speed, double amplitude, double period, pose start = {});

/// The 'star' manoeuvre: `legs` times { ahead for leg_duration, astern back along the same line
/// for leg_duration, turn in place by heading_change }. Speed changes and turns use cosine ramps
/// of `ramp` seconds, so pose and velocity are continuous.
struct star_def {
    double speed = 0.3;          ///< [m/s]
    double leg_duration = 20.0;  ///< duration of each ahead or astern leg, ramps included [s]
    double ramp = 2.0;           ///< speed-up / slow-down time [s]
    double heading_change = 0.7853981633974483;  ///< turn between pairs of legs [rad]
    double turn_duration = 10.0; ///< duration of each turn in place [s]
    int legs = 4;                ///< number of ahead/astern pairs
};
std::shared_ptr<const motion> make_star(const star_def& def, pose start = {});

/// Arbitrary motion from a table of poses (earth frame): natural cubic spline through x, y and the
/// unwrapped heading; velocities are the spline's derivatives transformed to body axes. Times
/// strictly increasing; at least 2 rows. Outside the table the end pose is held.
std::shared_ptr<const motion> make_pose_table(std::vector<double> t, std::vector<pose> poses);

/// Arbitrary motion from a table of body velocities: linear interpolation of (u, v, r), pose
/// integrated from `start` (closed form for constant rows, else RK4 with 64 sub-steps per interval).
std::shared_ptr<const motion> make_velocity_table(std::vector<double> t, std::vector<twist> velocities,
                                                  pose start = {});

/// One leg of a composed manoeuvre: the leg's motion (from its own t = 0) for `duration` seconds.
/// If `transition` > 0, a blend of that many seconds is inserted before the leg, taking the body
/// velocities linearly from the previous leg's end to this leg's start.
struct motion_leg {
    std::shared_ptr<const motion> leg;
    double duration = 0.0;    ///< [s]
    double transition = 0.0;  ///< [s]
};

/// Legs in sequence; each starts where the previous one ended (pose continuous by construction;
/// velocity continuous where the legs match or a transition is given). After the last leg the
/// last leg continues.
std::shared_ptr<const motion> make_sequence(std::vector<motion_leg> legs, pose start = {});

/// Loads a motion table (CSV, one header line): `t_s,x_m,y_m,psi_rad` (or `psi_deg`) for poses,
/// or `t_s,u_mps,v_mps,r_radps` (or `r_degps`) for velocities. Errors name the file and line.
std::shared_ptr<const motion> load_motion_table(const std::string& path, pose start = {});

/// Drift angle beta = atan2(-v, u) [rad] (CONVENTIONS.md): positive when the bow points to
/// starboard of the velocity of the centre of mass.
double drift_angle(const twist& velocity) noexcept;

}  // namespace ihi
