#pragma once
/// @file variables.hpp  The one table of the FMU's variables (both variants) and their start values
/// from a scenario. The FMU binary serves exactly the value references of this table; `ihi fmu`
/// writes modelDescription.xml, OspModelDescription.xml and the docs/fmu.md / documentation tables
/// from it (cli/fmu_documents.hpp), so the XML writers are not part of the FMU binary.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "ihi/ice.hpp"
#include "ihi/motion.hpp"

namespace ihi {
struct scenario;
}

namespace ihi::fmu {

/// host: the simulator owns the ship's dynamics (mode 2: pose and velocities in, ice loads out);
/// free: ihi integrates the ship (mode 3: rudder and propeller orders in, motion and loads out).
enum class variant { host, free };
const char* model_identifier(variant v);  ///< "ihi_host" or "ihi_free"
const char* variant_name(variant v);      ///< "host" or "free"

enum class kind { real, integer, boolean, string };
enum class causality { parameter, input, output, local };
enum class variability { constant, fixed, tunable, discrete, continuous };

/// Real variables (index into values::real).
enum real_id : int {
    r_ice_thickness, r_ice_flexural_strength, r_ice_crushing_strength, r_ice_shear_strength, r_ice_elastic_modulus,
    r_ice_poisson, r_ice_density, r_water_density, r_ice_friction,
    r_x, r_y, r_psi, r_u, r_v, r_r,
    r_x0, r_y0, r_psi0, r_u0, r_v0, r_r0,
    r_rudder_order, r_propeller_order, r_rudder, r_propeller_rate,
    r_ice_X_breaking, r_ice_Y_breaking, r_ice_N_breaking,
    r_ice_X_clearing, r_ice_Y_clearing, r_ice_N_clearing,
    r_ice_X_buoyancy, r_ice_Y_buoyancy, r_ice_N_buoyancy,
    r_ice_X, r_ice_Y, r_ice_N,
    r_hydro_X_hull, r_hydro_Y_hull, r_hydro_N_hull,
    r_hydro_X_propeller, r_hydro_Y_propeller, r_hydro_N_propeller,
    r_hydro_X_rudder, r_hydro_Y_rudder, r_hydro_N_rudder,
    r_hydro_X, r_hydro_Y, r_hydro_N,
    r_contact_length, r_channel_width,
    r_ice_drift_vx, r_ice_drift_vy,
    // Not variables: the drift last handed to simulation::set_ice_drift (saved with the values in
    // an FMU state), so that an unchanged input does not touch the simulation.
    r_drift_applied_vx, r_drift_applied_vy,
    n_reals
};
enum integer_id : int { i_contact_segments, i_contact_port, i_contact_starboard, i_steps, n_integers };
enum boolean_id : int { b_in_contact, n_booleans };
enum string_id : int { s_version, s_scenario, n_strings };

/// The value references: reals 0.., integers 1000.., booleans 2000.., strings 3000.. (unique
/// across types, so a wrong-type call is caught too).
constexpr unsigned vr_base(kind k) { return 1000u * static_cast<unsigned>(k); }

struct variable {
    std::string name;         ///< FMI structured name, e.g. "ice_load.total.X"
    kind type;
    int index;                ///< into the values array of its type
    causality causal;
    variability var;
    std::string unit;         ///< a unit of unit_definitions(), or "" (dimensionless / not a Real)
    std::string description;
    unsigned vr() const { return vr_base(type) + static_cast<unsigned>(index); }
};

/// The variables of one variant, in modelDescription order (the order defines the 1-based index
/// used by <ModelStructure>).
const std::vector<variable>& variables(variant v);
/// The variable with this type and value reference in the variant, or nullptr.
const variable* find_variable(variant v, kind type, unsigned vr);

/// All values of one instance.
struct values {
    std::array<double, n_reals> real{};
    std::array<std::int32_t, n_integers> integer{};
    std::array<std::int32_t, n_booleans> boolean{};  ///< fmi2Boolean (0 / 1)
    std::array<std::string, n_strings> string{};
};

/// Start values from a scenario (its ice completed for the hull's scale as make_model() does, the
/// initial state and propeller rate of its manoeuvre), identical in modelDescription.xml and in a
/// new instance. The free variant needs a free
/// manoeuvre with a dynamics file; throws ihi::error{errc::invalid_input} otherwise.
values start_values(const scenario& s, variant v);

/// The unit names and their SI base-unit exponents (kg, m, s, rad).
struct unit_def {
    std::string name;
    int kg, m, s, rad;
};
const std::vector<unit_def>& unit_definitions();

/// Shortest decimal that reads back to the same double ("0.04", "31500", "-1.5e-07").
std::string format_real(double x);

/// The FMI names: "Real", "parameter", "fixed", ...
const char* name_of(kind k);
const char* name_of(causality c);
const char* name_of(variability v);

/// The ice of a model definition with the FMU's ice parameters in it (thickness ... friction; the
/// preset stays the definition's).
ice_def ice_of(const values& v, ice_def base);
/// The FMI variable of an ice_def field as validate_ice() names it ("thickness" -> "ice.thickness",
/// "water_density" -> "water.density"), or "" if there is none.
std::string ice_variable_name(const std::string& field);

/// The ship's pose and body velocities in the six Reals from `first` (r_x or r_x0).
motion_sample get_state(const values& v, real_id first);
void put_state(values& v, real_id first, const motion_sample& m);

/// The rule that maps a communication step onto model steps (documented in docs/fmu.md).
/// Returns the number of model steps the model takes so that its time stays the multiple of dt
/// nearest to the communication point t_end (measured from the start time t0).
std::int64_t model_steps_to(double t0, double t_end, double dt, std::int64_t steps_done);

}  // namespace ihi::fmu
