#pragma once
/// @file ice.hpp  Level-ice and water properties (docs/model.md §8).
#include <string>
#include <vector>

namespace ihi {

/// Which set of derived ice properties applies (docs/model.md §8).
enum class ice_preset {
    /// chosen from the hull's scale: model_ice for a model-scale hull (hull scale < 1),
    /// sea_ice for a full-scale one (scale 1)
    automatic,
    /// refrigerated tank ice (the Terry Fox tests): E = 2000 sigma_f, sigma_c = 2.5 sigma_f,
    /// tau_s = 1.25 sigma_f, mu = 0.01 (Imron-painted model hull) — ratios of model ice, [G]
    model_ice,
    /// first-year sea ice (Timco & Weeks 2010): E = 5 GPa, sigma_c = 3 MPa, tau_s = 1.25 sigma_f,
    /// mu = 0.1 (painted steel)
    sea_ice,
};
const char* to_string(ice_preset p) noexcept;

/// The state of the sheet (docs/model.md §3.11).
enum class ice_condition {
    level,     ///< intact level ice: the hull breaks it (§3), then clears and submerges the pieces
    /// pre-sawn ice (a tank's pre-sawn sheet, or the broken ice left in an old channel): the sheet
    /// is already cut into pieces, so the hull only pushes, turns, slides and submerges them
    /// (clearing §4 and buoyancy §5 of pieces of the given size; breaking x
    /// model_options::presawn_breaking_fraction, 0 by default)
    pre_sawn,
};
const char* to_string(ice_condition c) noexcept;

/// Level-ice properties. Fields left at their "derived" value (0, or -1 for the friction) are
/// filled by complete_ice() from the preset and the hull's scale s (model / full size):
/// thickness 0.040 m x 21.8 s and flexural strength 31.5 kPa x 21.8 s (the Terry Fox tank ice,
/// Froude-scaled to the hull: exactly 40 mm and 31.5 kPa for the 1:21.8 model), then E, sigma_c,
/// tau_s and mu from the preset (see ice_preset).
struct ice_def {
    double thickness = 0.0;              ///< level-ice thickness h [m]; 0 = derived
    double flexural_strength = 0.0;      ///< sigma_f [Pa]; 0 = derived
    double crushing_strength = 0.0;      ///< sigma_c [Pa]; 0 = from the preset
    double shear_strength = 0.0;         ///< tau_s [Pa]; 0 = from the preset
    double elastic_modulus = 0.0;        ///< E [Pa]; 0 = from the preset
    double poisson = 0.3;                ///< nu [-]
    double density = 900.0;              ///< rho_i [kg/m^3]
    double water_density = 0.0;          ///< rho_w [kg/m^3]; 0 = from the hull's scale (water_density_for_scale)
    double friction = -1.0;              ///< hull-ice friction coefficient mu [-]; -1 = from the preset
    ice_preset preset = ice_preset::automatic;
    /// Level or pre-sawn (docs/model.md §3.11); the three sizes below apply to pre-sawn ice only.
    ice_condition condition = ice_condition::level;
    /// Length of a pre-sawn piece normal to the waterline (the piece size D of the clearing and
    /// buoyancy) [m]; 0 = the level ice's breaking length R of §3.8 at each contact's normal
    /// speed (pieces sawn to the level-ice breaking pattern).
    double presawn_piece_length = 0.0;
    /// Width of a piece along the lanes [m]; 0 = the piece length (square pieces).
    double presawn_lane_width = 0.0;
    /// Width of the saw cuts between the pieces (open water) [m]; 0 = cuts without width.
    double presawn_kerf = 0.0;
};

/// Share of the surface a pre-sawn sheet of pieces D x W [m] with saw cuts k [m] wide covers with
/// ice: D W / ((D + k) (W + k)) (docs/model.md §3.11); 1 for k = 0.
double presawn_ice_fraction(double D, double W, double kerf) noexcept;

/// The scale of the Terry Fox model tests (1:21.8) whose ice gives the default thickness and
/// strength, and the preset `automatic` resolves to for a hull of geometric scale `hull_scale`.
inline constexpr double terry_fox_scale_ratio = 21.8;
ice_preset preset_for_scale(double hull_scale) noexcept;
/// The water a hull of geometric scale `hull_scale` floats in unless told otherwise: fresh tank
/// water 1000 kg/m^3 for a model (scale < 1), sea water 1025 kg/m^3 at full scale.
double water_density_for_scale(double hull_scale) noexcept;

/// Returns `ice` with the derived values filled in and the preset resolved for a hull of
/// geometric scale `hull_scale` (model / full size; the default is the Terry Fox model's). Idempotent.
ice_def complete_ice(ice_def ice, double hull_scale = 1.0 / terry_fox_scale_ratio);

/// Checks every field for finiteness and range; throws ihi::error{errc::invalid_input}.
void validate_ice(const ice_def& ice, const std::string& where = "ice", double hull_scale = 1.0 / terry_fox_scale_ratio);

/// Characteristic length l_c = (E h^3 / (12 (1 - nu^2) rho_w g))^(1/4) [m] (docs/model.md §3.3).
double characteristic_length(const ice_def& ice);

/// Croasdale (1980) 2-D beam vertical edge line load at first flexural failure,
/// V_b = sigma_f h^2 beta / 1.934, beta = 1/(sqrt 2 l_c) [N/m] (docs/model.md §3.3 F2).
double croasdale_line_load(const ice_def& ice);

/// Uniform drift of the ice (earth frame, docs/model.md §2.4): the channel and the intact ice move
/// with it, and every load comes from the hull's motion relative to the ice. Constant (one sample)
/// or a table over time: linear between samples, the first value before the first time and the last
/// after the last. Empty = still ice.
struct ice_drift_def {
    std::vector<double> t;   ///< [s], >= 0 and strictly increasing
    std::vector<double> vx;  ///< earth x component [m/s]
    std::vector<double> vy;  ///< earth y component [m/s]
    bool empty() const noexcept { return t.empty(); }
};

/// Throws ihi::error{invalid_input} naming `what` and the sample if the drift is malformed
/// (sizes, non-finite, times not >= 0 and increasing, speeds above 20 m/s).
void validate_ice_drift(const ice_drift_def& d, const std::string& what = "ice_field.drift");

/// Reads a drift table: CSV with the header `t_s,vx_mps,vy_mps` (earth components) or
/// `t_s,speed_mps,direction_deg` (the direction the ice moves towards, from the earth x axis
/// towards y). Errors name the file and line.
/// `warnings` (may be null) gets doubtful but valid rows, e.g. a direction outside [0, 360) deg.
ice_drift_def load_ice_drift_table(const std::string& path, std::vector<std::string>* warnings = nullptr);

}  // namespace ihi
