#pragma once
/// @file dynamics.hpp  Free manoeuvres: 3-DOF rigid body with added mass, MMG open-water hull
/// forces, propellers and rudders (docs/model.md §7.2; Yasukawa & Yoshimura 2015, the "MMG standard
/// method"), plus the control laws of the standard manoeuvres.
///
/// Frames and signs (CONVENTIONS.md): body axes x forward, y to starboard; r > 0 turns the bow to
/// starboard; a rudder angle delta > 0 is starboard rudder (trailing edge to starboard), which
/// turns the ship to starboard. The MMG forms are written at midship (x_G is the centre of mass
/// forward of midship, as in the paper); ihi's body origin is the centre of mass, and the
/// conversion (v_m = v - x_G r, N_G = N_m - x_G Y) happens inside.
#include <cstddef>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "ihi/forces.hpp"
#include "ihi/geometry.hpp"
#include "ihi/hull.hpp"
#include "ihi/motion.hpp"

namespace ihi {

/// Open-water resistance in straight motion.
enum class resistance_model {
    constant_r0,  ///< X = -R0' (1/2) rho L d U^2 s(u) (MMG: R0' measured at the design speed); s(u) = clamp(u / floor, -1, 1)
    ittc57,       ///< X = -(1/2) rho S (1 + k) C_F(Re) U^2 s(u), C_F = 0.075 / (log10 Re - 2)^2, Re >= 1e5
};

/// MMG hull force coefficients, non-dimensional with (1/2) rho L d U^2 (forces) and
/// (1/2) rho L^2 d U^2 (moment), v' = v_m / U, r' = r L / U (Yasukawa & Yoshimura 2015 eq. 8-10).
struct mmg_hull_def {
    resistance_model resistance = resistance_model::constant_r0;
    double R0 = 0.0;                 ///< R0' [-]
    double wetted_surface = 0.0;     ///< S for ittc57 [m^2]
    double form_factor = 0.0;        ///< k for ittc57 [-]
    double kinematic_viscosity = 1.14e-6;  ///< for ittc57 [m^2/s]
    double Xvv = 0, Xvr = 0, Xrr = 0, Xvvvv = 0;
    double Yv = 0, Yr = 0, Yvvv = 0, Yvvr = 0, Yvrr = 0, Yrrr = 0;
    double Nv = 0, Nr = 0, Nvvv = 0, Nvvr = 0, Nvrr = 0, Nrrr = 0;
    /// Estimate Yv, Yr, Nv, Nr with clarke_linear_derivatives() from the hull's L, B, d, C_B
    /// (replacing the values above).
    bool clarke_linear = false;
};

/// Linear hull derivatives of Clarke, Gedling & Hine (1983) (docs/model.md §7.2), converted to the
/// MMG normalisation: each of Y'v, Y'r, N'v, N'r is Clarke's value x L/d (Clarke normalises
/// with (1/2) rho L^2 U, (1/2) rho L^3 U, (1/2) rho L^3 U, (1/2) rho L^4 U), and Y'r gains m'_x
/// because MMG moves the added-mass term m_x u r to the left-hand side (as Kijima et al. 1990's
/// "Y'r - m'x" form does). Only Yv, Yr, Nv, Nr are set.
mmg_hull_def clarke_linear_derivatives(double length, double beam, double draught, double block_coefficient, double m_x_nd);

/// One propeller: K_T(J) = k0 + k1 J + k2 J^2, J = u_P / (n D), u_P = u (1 - w_P),
/// w_P = w_P0 exp(-wake_decay beta_P^2), beta_P = beta - x_P' r'. Thrust T = rho n^2 D^4 K_T and
/// X_P = (1 - t_P) T (per propeller), acting at y (a moment -y X_P).
struct propeller_def {
    double diameter = 0.0;        ///< D [m]
    double x = 0.0;               ///< longitudinal position from midship [m] (x_P)
    double y = 0.0;               ///< transverse position, starboard positive [m]
    double k0 = 0.0, k1 = 0.0, k2 = 0.0;  ///< open-water K_T polynomial [-]
    double wake_fraction = 0.0;   ///< w_P0 in straight motion [-]
    double wake_decay = 4.0;      ///< C in w_P = w_P0 exp(-C beta_P^2) [-]
    double thrust_deduction = 0.0;  ///< t_P [-]
    double max_rate = 0.0;        ///< |n| limit [1/s]
    double rate_limit = 0.0;      ///< |dn/dt| limit [1/s^2]; 0 = instantaneous
};

/// One rudder (MMG standard rudder model). The inflow u_R comes from its propeller's slipstream
/// (`propeller` index) with the ratio eta = D / H.
struct rudder_def {
    double area = 0.0;            ///< A_R [m^2]
    double height = 0.0;          ///< H_R [m] (eta = D_P / H_R)
    double x = 0.0;               ///< x_R from midship [m] (MMG: -0.5 L)
    double y = 0.0;               ///< transverse position [m]
    int propeller = 0;            ///< index of the propeller in front of it; -1 = none
    double f_alpha = 0.0;         ///< normal-force lift gradient [-]
    double epsilon = 1.0;         ///< wake ratio (1 - w_R) / (1 - w_P) [-]
    double kappa = 0.5;           ///< slipstream correction [-]
    double gamma_plus = 0.5;      ///< flow straightening for beta_R > 0 [-]
    double gamma_minus = 0.5;     ///< ... for beta_R < 0 [-]
    double lever = -1.0;          ///< l_R' effective longitudinal position for the inflow angle [-]
    double t_R = 0.0;             ///< steering resistance deduction [-]
    double a_H = 0.0;             ///< rudder force increase factor [-]
    double x_H = 0.0;             ///< x_H' position of the hull's induced force [-] (of L)
    double max_angle = 0.6108652381980153;  ///< |delta| limit [rad] (35 deg)
    double rate_limit = 0.0;      ///< |d delta / dt| limit [rad/s]; 0 = instantaneous
};

/// Low-speed treatment (the MMG forms are singular at U = 0).
struct low_speed_def {
    /// Below this speed [m/s] the four hull terms whose dimensional form carries 1/U (Y'vrr, Y'rrr,
    /// N'vrr, N'rrr) use this speed instead; every other term is written dimensionally and is a
    /// polynomial in (u, v, rL) that is continuous at U = 0. Default (<= 0): 0.01 sqrt(g L), i.e. Fn = 0.01.
    double floor_speed = 0.0;
};

/// The most propellers (and the most rudders) a dynamics definition may have.
constexpr std::size_t max_units = 8;

/// Everything a free manoeuvre needs besides the hull geometry: mass properties from the hull,
/// added masses, hull coefficients, propellers and rudders. Loaded from a dynamics file
/// (hulls/README.md) referenced by `[ship] dynamics = ...`.
struct ship_dynamics_def {
    std::string name;
    std::string provenance;
    double water_density = 1000.0;  ///< rho for the open-water forces [kg/m^3]
    double length = 0.0;          ///< L for the non-dimensional forms [m]; 0 = the hull's length
    double draught = 0.0;         ///< d [m]; 0 = the hull's draught
    double x_G = 0.0;             ///< centre of mass forward of midship [m]
    /// Added masses [kg], [kg m^2]. Negative = estimate: m_x = 0.05 m [G], m_y and J_z by
    /// Clarke, Gedling & Hine (1983) (docs/model.md §7.2).
    double m_x = -1.0, m_y = -1.0, J_z = -1.0;
    mmg_hull_def hull;
    std::vector<propeller_def> propellers;
    std::vector<rudder_def> rudders;
    low_speed_def low_speed;
};

/// Loads a dynamics file (TOML); errors name file, line, column and key.
ship_dynamics_def load_dynamics(const std::string& path);

/// Checks a definition built in code against its hull; throws ihi::error{errc::invalid_input}.
void validate_dynamics(const ship_dynamics_def& d, const hull_def& hull, const std::string& where = "dynamics");

/// Added masses of Clarke, Gedling & Hine (1983) for L, B, T, C_B (docs/model.md §7.2):
/// m_y = -Y_vdot, J_z = -N_rdot (the cross terms are not used by the MMG form).
struct added_mass {
    double m_x = 0.0, m_y = 0.0, J_z = 0.0;
};
added_mass clarke_added_mass(double length, double beam, double draught, double block_coefficient, double rho, double mass);

/// Choices of estimate_dynamics() (hulls/README.md "Estimating a dynamics file"). Zero means
/// "estimate it"; lengths and areas at the hull's scale, SI.
struct dynamics_estimate_options {
    int propellers = 2;               ///< 1 (on the centreline) or 2 (twin screw, at -y and +y)
    int rudders = 0;                  ///< 0 = one behind each propeller; 1 or 2
    double propeller_diameter = 0.0;  ///< D [m]; 0 = 0.5625 d (4.5 m at 8 m draught, hulls/README.md)
    double propeller_offset = 0.0;    ///< |y| of a twin propeller and its rudder [m]; 0 = D
    double rudder_area = 0.0;         ///< A_R of each rudder [m^2]; 0 = 2 % of L d shared by the rudders
    double rudder_height = 0.0;       ///< H_R [m]; 0 = D
    double max_rate = 0.0;            ///< propeller rate limit [1/s]; 0 = tip speed 60 m/s at full scale, Froude-scaled
    double rate_limit = 0.0;          ///< |dn/dt| [1/s^2]; 0 = 0 to max_rate in 20 s at full scale, Froude-scaled
    double water_density = 0.0;       ///< [kg/m^3]; 0 = 1000 (model scale, the hull's scale < 1) or 1025 (full scale)
    double form_factor = 0.3;         ///< k of the ITTC-57 resistance [-]
    /// Hull terms of degree 3 and 4 in (v', r') by the regression of Yoshimura & Masumoto (2012);
    /// false = a linear hull (as hulls/terry_fox_model.dynamics.toml).
    bool nonlinear = true;
};

/// An estimated dynamics definition and, for every estimated value, the formula that gave it
/// (key as in the dynamics file, e.g. "hull.Yvvv" or "rudder.f_alpha").
struct dynamics_estimate {
    ship_dynamics_def def;
    double block_coefficient = 0.0;  ///< C_B = m / (rho L B d) used by the formulas [-]
    std::vector<std::pair<std::string, std::string>> formulas;
    /// The formula noted for `key`, or "" if none.
    std::string formula(const std::string& key) const;
};

/// Estimates the open-water dynamics of `hull` from its L, B, d, mass and lcg (the method of
/// hulls/README.md): Clarke, Gedling & Hine (1983) linear derivatives and added masses,
/// Yoshimura & Masumoto (2012) non-linear terms, ITTC-57 resistance with the Denny-Mumford wetted
/// surface, Wageningen-like K_T, Fujii's rudder lift slope. Throws ihi::error{invalid_input} for
/// options out of range.
dynamics_estimate estimate_dynamics(const hull_def& hull, const dynamics_estimate_options& options = {});

/// Writes an estimate as a dynamics file (the format load_dynamics reads), each value with its
/// formula as a comment; `header` is written as leading comment lines.
void save_dynamics_estimate(const dynamics_estimate& e, const std::string& path, const std::string& header = "");

/// Orders to the actuators (applied to every propeller and every rudder alike).
struct controls {
    double rudder = 0.0;          ///< rudder angle order [rad], starboard positive
    double propeller_rate = 0.0;  ///< propeller revolutions order n [1/s] (rev/s), ahead positive
};

/// Actual actuator state (rate-limited towards the orders).
struct actuator_state {
    controls order;               ///< the current orders
    double rudder = 0.0;          ///< actual rudder angle [rad]
    double propeller_rate = 0.0;  ///< actual revolutions [1/s]
};

/// Open-water forces about the centre of mass, body axes, by component.
struct hydro_breakdown {
    generalized_force hull, propeller, rudder, total;
    double thrust = 0.0;          ///< sum of propeller thrusts T (before t_P) [N]
    double advance_ratio = 0.0;   ///< J of the first propeller [-]
    double rudder_inflow = 0.0;   ///< U_R of the first rudder [m/s]
};

/// The validated dynamics with everything precomputed (masses, floor speed). Immutable.
class ship_dynamics {
public:
    ship_dynamics(ship_dynamics_def def, const hull_def& hull);
    const ship_dynamics_def& def() const noexcept { return def_; }
    double mass() const noexcept { return m_; }
    double yaw_inertia() const noexcept { return iz_; }
    double m_x() const noexcept { return mx_; }
    double m_y() const noexcept { return my_; }
    double J_z() const noexcept { return jz_; }
    double length() const noexcept { return L_; }
    double draught() const noexcept { return d_; }
    double floor_speed() const noexcept { return u_floor_; }

    /// Open-water forces at body velocity `nu` (of the centre of mass) with the actuators `a`.
    hydro_breakdown forces(const twist& nu, double rudder, double propeller_rate) const;
    /// Body accelerations (du/dt, dv/dt, dr/dt) of the centre of mass for total external load
    /// `f` (about the centre of mass) at `nu`: the MMG equations of motion at midship (with x_G).
    twist accelerations(const twist& nu, const generalized_force& f) const;
    /// Propeller rate [1/s] at which the straight run at speed `u` [m/s] is in surge equilibrium
    /// with the open-water forces plus an extra resistance `extra_resistance` [N] (>= 0), rudders
    /// amidships (bisection; throws if no rate up to max_rate balances it).
    double self_propulsion_rate(double u, double extra_resistance = 0.0) const;

private:
    ship_dynamics_def def_;
    double m_ = 0, iz_ = 0, mx_ = 0, my_ = 0, jz_ = 0, L_ = 0, d_ = 0, u_floor_ = 0;
};

/// A control law: the actuator orders as a function of time, the current state and the previous
/// orders (which the simulation keeps, so save/restore continue exactly). Immutable and
/// thread-safe.
class control_law {
public:
    virtual ~control_law() = default;
    /// Orders for the step that ends at time t [s], given the state at its start.
    virtual controls command(double t, const motion_sample& state, const controls& previous) const = 0;
    virtual std::string type() const = 0;
    virtual std::vector<std::pair<std::string, double>> parameters() const { return {}; }
};

/// Turning circle: rudder `rudder` [rad] ordered at `t_execute` [s] (0 before), propeller fixed.
std::shared_ptr<const control_law> make_turning_circle(double rudder, double t_execute, double propeller_rate);
/// Zig-zag rudder/heading: at t_execute the rudder goes to +rudder; whenever the heading change
/// from the initial heading reaches +switch_heading the order becomes -rudder, at -switch_heading
/// +rudder again (a 10/10 test: rudder = switch_heading = 10 deg). Angles [rad].
std::shared_ptr<const control_law> make_zigzag(double rudder, double switch_heading, double t_execute, double propeller_rate,
                                               double initial_heading = 0.0);
/// Fixed orders (self-propelled runs).
std::shared_ptr<const control_law> make_fixed_controls(controls c, std::string type = "self_propelled");
/// A table of orders vs time, linear interpolation, held outside. Times strictly increasing.
std::shared_ptr<const control_law> make_control_table(std::vector<double> t, std::vector<controls> rows);
/// Loads a control table CSV: `t_s,rudder_deg,rpm` (or rudder_rad / rps). Errors name file and line.
std::shared_ptr<const control_law> load_control_table(const std::string& path);

}  // namespace ihi

namespace ihi {

/// One recorded instant of a free manoeuvre (for the standard indices).
struct track_point {
    double t = 0.0;        ///< [s]
    ihi::pose pose;
    ihi::twist velocity;
    actuator_state actuators;
};

/// A named index of a standard manoeuvre, SI units in the name ("advance_m", "advance_L", ...).
using manoeuvre_index = std::pair<std::string, double>;

/// The value of index `name` in `indices`, or NaN if it is not there.
double index_value(const std::vector<manoeuvre_index>& indices, const std::string& name);

/// Turning-circle indices (IMO MSC.137(76), ITTC 7.5-04-02-01), measured from the centre of mass
/// at the first step whose rudder order is non-zero: advance and transfer at 90 deg heading
/// change, tactical diameter at 180 deg (each also in ship lengths `L`), the steady turning
/// diameter 2 U / |r| and the speed ratio U / U0 over the last quarter of the track, and the
/// times to 90 and 180 deg. Indices the track does not reach are left out.
/// A ship that stalled (mean speed over the last quarter below turning_stall_ratio of the approach
/// speed U0, e.g. stopped by the ice) has no steady turn: the steady diameter and speed ratio are
/// left out and `refused` (if given) says why ("stalled: the speed fell to 0.06 % of the approach
/// speed ..."); it is left empty otherwise.
std::vector<manoeuvre_index> turning_indices(const std::vector<track_point>& track, double length,
                                             std::string* refused = nullptr);

/// Below this share of the approach speed over the last quarter of a turning circle the ship
/// counts as stalled and its steady-turn indices are refused (5 %: a turn at 1/20 of the approach
/// speed is no steady turn of that approach).
inline constexpr double turning_stall_ratio = 0.05;

/// The outcome of one IMO criterion.
enum class imo_status {
    pass,            ///< reached, value <= limit
    fail,            ///< reached, value > limit
    not_reached,     ///< the run ended (or the ship stalled) before the index was reached: no value
    not_applicable,  ///< the standards are for deep, unrestricted open water; a run in ice is not judged by them
};
/// "pass", "fail", "not reached", "not applicable".
const char* imo_status_name(imo_status s);

/// One IMO MSC.137(76) §5.3 criterion: the index, its value, the limit and whether it is met.
struct imo_criterion {
    std::string name;  ///< the index it applies to ("advance_L", "first_overshoot_deg", ...)
    double value = 0.0;  ///< NaN if not reached
    double limit = 0.0;
    bool pass = false;  ///< status == imo_status::pass
    imo_status status = imo_status::not_reached;
};

/// The criteria that apply to a standard manoeuvre — a 35 deg turning circle (advance <= 4.5 L,
/// tactical diameter <= 5 L), a 10/10 zig-zag (first and second overshoot, limits from the ship's
/// L/V [s]; initial turning distance <= 2.5 L), a 20/20 zig-zag (first overshoot <= 25 deg) —
/// evaluated on `indices`; empty for any other manoeuvre. Angles in degrees (|rudder|, check).
/// An index missing from `indices` is not_reached; with `open_water` false (a run in ice) every
/// criterion is not_applicable (the value is still given where reached).
std::vector<imo_criterion> imo_msc137_criteria(const std::string& type, double rudder_deg, double check_deg,
                                               double ship_L_over_V, const std::vector<manoeuvre_index>& indices,
                                               bool open_water = true);

/// Zig-zag indices: the first, second and third overshoot angles (heading change beyond the
/// check angle after the first, second and third rudder reversal) [deg], the initial turning
/// time and distance (execute to first reversal; for a 10/10 test the IMO "initial turning
/// ability", limit 2.5 L) and the time of each reversal [s]. `check` is the switch heading angle
/// [rad], `length` the ship length [m].
std::vector<manoeuvre_index> zigzag_indices(const std::vector<track_point>& track, double check, double length);

}  // namespace ihi
