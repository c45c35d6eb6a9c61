#pragma once
/// @file hull.hpp  Hull definition: waterline nodes with hull angles, main particulars, mass.
#include <optional>
#include <string>
#include <vector>

#include "ihi/geometry.hpp"

namespace ihi {

/// One waterline node in the body frame (origin at the centre of mass, x forward, y starboard).
struct hull_node {
    double x = 0.0;    ///< longitudinal position [m]
    double y = 0.0;    ///< transverse position, starboard positive [m]
    double psi = 0.0;  ///< normal frame ("flare") angle of the hull surface at the waterline,
                       ///< measured from the horizontal; pi/2 is a vertical side [rad]
};

/// Where an imported hull was cut from: the optional `[source]` table of a hull file, written by
/// `ihi hull import` / `import-offsets` so that `ihi hull show` can redraw the source's sections.
struct hull_source {
    std::string kind;                 ///< "mesh" or "offsets"; empty = no source recorded
    std::string file;                 ///< source file, relative to the hull file's folder
    std::string sha256;               ///< SHA-256 of the source file's bytes
    double draught = 0.0;             ///< [m of the source]
    double trim = 0.0;                ///< [rad], > 0 by the stern
    double heel = 0.0;                ///< [rad], > 0 starboard down
    double scale_ratio = 1.0;         ///< lambda applied to the source [-]
    double source_scale_ratio = 1.0;  ///< the source's own scale ratio [-]
    double band_height = 0.0;         ///< half-height of the normal-averaging band [m of the source]
    std::string units = "m";          ///< unit of the source's coordinates ("m", "mm", "cm", "in", "ft")
};

/// A hull as loaded from a hull file (hulls/README.md) or built in code.
struct hull_def {
    std::string name;        ///< short identifier
    std::string provenance;  ///< where the geometry comes from (free text)
    double scale = 1.0;      ///< geometric scale relative to the full-scale ship (1/21.8 for a model) [-]
    double length = 0.0;     ///< waterline length [m]
    double beam = 0.0;       ///< waterline beam [m]
    double draught = 0.0;    ///< draught at the waterline given [m]
    double mass = 0.0;       ///< displacement mass [kg]
    double yaw_inertia = 0.0;  ///< moment of inertia about the vertical axis through the CoM [kg m^2]
    /// Starboard waterline, ordered from the stem (on the centreline) to the stern (on the
    /// centreline), in the body frame. Required.
    std::vector<hull_node> starboard;
    /// Port waterline from the stem to the stern; empty = mirror of the starboard side.
    std::vector<hull_node> port;
    /// The source geometry of an imported hull (kind empty for other hulls).
    hull_source source;
};

/// Loads and validates a hull file (TOML). Throws ihi::error{errc::invalid_input} naming the
/// file, line, column and key for any bad or unknown field.
hull_def load_hull(const std::string& path);

/// Checks a hull definition built in code; throws ihi::error{errc::invalid_input}.
/// `where` prefixes messages (a file name or "hull").
void validate_hull(const hull_def& hull, const std::string& where = "hull");

/// Writes a hull definition as a hull file (the format load_hull reads). With `lcg` != 0 the node
/// x are written in a frame whose origin is `lcg` aft of the centre of mass, with `lcg_m = lcg`.
void save_hull(const hull_def& hull, const std::string& path, const std::string& header_comment = "", double lcg = 0.0);

/// Derived quantities a naval architect checks on a hull, and warnings for implausible ones
/// (`ihi hull check`; ranges and reasons in hulls/README.md "Checking a hull").
struct hull_particulars {
    double water_density = 0.0;                 ///< rho used for C_B [kg/m^3]
    double block_coefficient = 0.0;             ///< C_B = m / (rho L B T) [-]
    double waterplane_area = 0.0;               ///< area inside the waterline [m^2]
    double waterplane_coefficient = 0.0;        ///< C_WP = A_WP / (L B) [-]
    double stem_psi = 0.0;                      ///< normal frame angle psi at the stem node (the file's value) [rad]
    double stem_waterline_angle = 0.0;          ///< alpha between the first two starboard nodes of the file [rad]
    double stem_angle = 0.0;                    ///< phi = atan(tan psi sin alpha) at the stem, from those two [rad]
    double quarter_beam_waterline_angle = 0.0;  ///< alpha of the first node pair reaching y = B/4 [rad]
    double psi_min = 0.0, psi_max = 0.0;        ///< range of psi over all nodes [rad]
    double gyration_radius_rel = 0.0;           ///< sqrt(Iz / m) / L [-]
    int segments_per_side = 0;                  ///< the resampling the segment length is for
    double segment_length = 0.0;                ///< mean waterline segment length at segments_per_side [m]
    std::vector<std::string> warnings;          ///< one sentence each, with the value and the plausible range
};

/// The smallest options.segments_per_side of the converged range (60 vs 120 segments: mean X
/// within 2 %, tests/convergence_test.cpp; 6 per side changed it by -25 %).
constexpr int converged_segments_per_side = 60;

/// Water density assumed for a hull without one: 1000 kg/m^3 for a model (scale < 1, tank water),
/// 1025 kg/m^3 at full scale (sea water).
double default_water_density(const hull_def& hull);

/// Derived quantities of a (validated) hull; `water_density` <= 0 = default_water_density().
hull_particulars hull_check(const hull_def& hull, double water_density = 0.0,
                            int segments_per_side = converged_segments_per_side);

/// Parameters of the parametric icebreaker hull generator (hulls/README.md explains each one).
/// Lengths [m], angles [rad], mass [kg]. All are given at full scale; `scale` shrinks the result.
struct hull_params {
    std::string name = "hull";
    std::string provenance;
    double scale = 1.0;                ///< geometric scale of the generated hull (model / full) [-]
    double length = 0.0;               ///< waterline length, stem to transom [m]
    double beam = 0.0;                 ///< waterline beam [m]
    double draught = 0.0;              ///< draught [m]
    double displacement_mass = 0.0;    ///< displacement mass at full scale [kg]
    double bow_length = 0.0;           ///< stem to start of the parallel midbody [m]
    double midbody_length = 0.0;       ///< length of the parallel midbody [m]
    double transom_half_beam = 0.0;    ///< half-breadth of the transom at the waterline [m]
    double entrance_angle = 0.0;       ///< waterline half-angle at the stem, alpha [rad]
    double stem_angle = 0.0;           ///< stem (buttock) angle from the horizontal, phi [rad]
    double midbody_flare = 0.0;        ///< frame angle from the vertical at the midbody, beta [rad]
    double run_angle = 0.0;            ///< waterline angle at the transom corner [rad]
    double stern_flare = 0.0;          ///< frame angle from the vertical at the transom corner [rad]
    double transom_rake = 0.0;         ///< transom slope from the horizontal [rad]
    double lcg_from_midship = 0.0;     ///< centre of mass forward of mid-length [m]
    double gyration_radius_rel = 0.25; ///< yaw radius of gyration / length [-]
    double density_ratio = 1.0;        ///< water density at scale / at full scale, for the mass [-]
    int nodes_per_side = 161;          ///< waterline nodes per side in the generated file
};

/// Loads hull-generator parameters (TOML, keys with units: `length_m`, `stem_angle_deg`, ...).
hull_params load_hull_params(const std::string& path);

/// A parameter set the generator cannot build: the key (as in the parameter file) and why.
struct hull_params_problem {
    std::string key, problem;
};
/// The first problem of `params` (the consistency rules of hulls/README.md "The parametric hull"), if any.
std::optional<hull_params_problem> check_hull_params(const hull_params& params);

/// Generates a hull from the parametric description (deterministic).
hull_def generate_hull(const hull_params& params);

}  // namespace ihi
