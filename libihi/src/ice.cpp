#include <cmath>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "ihi/error.hpp"
#include "ihi/ice.hpp"
#include "ihi/units.hpp"

namespace ihi {

const char* to_string(ice_preset p) noexcept {
    switch (p) {
        case ice_preset::automatic: return "automatic";
        case ice_preset::model_ice: return "model_ice";
        case ice_preset::sea_ice: return "sea_ice";
    }
    return "?";
}

const char* to_string(ice_condition c) noexcept {
    switch (c) {
        case ice_condition::level: return "level";
        case ice_condition::pre_sawn: return "pre_sawn";
    }
    return "?";
}

double presawn_ice_fraction(double D, double W, double kerf) noexcept {
    if (kerf <= 0.0) return 1.0;
    return D * W / ((D + kerf) * (W + kerf));
}

ice_preset preset_for_scale(double hull_scale) noexcept {
    return hull_scale < 0.999 ? ice_preset::model_ice : ice_preset::sea_ice;
}

double water_density_for_scale(double hull_scale) noexcept { return hull_scale < 1.0 ? 1000.0 : 1025.0; }

ice_def complete_ice(ice_def ice, double hull_scale) {
    if (ice.preset == ice_preset::automatic) ice.preset = preset_for_scale(hull_scale);
    if (ice.water_density == 0.0) ice.water_density = water_density_for_scale(hull_scale);
    // The Terry Fox tank ice Froude-scaled to the hull (lengths and strengths x lambda).
    const double to_hull = terry_fox_scale_ratio * hull_scale;
    if (ice.thickness == 0.0) ice.thickness = 0.040 * to_hull;
    if (ice.flexural_strength == 0.0) ice.flexural_strength = 31.5e3 * to_hull;
    if (ice.preset == ice_preset::sea_ice) {
        // First-year sea ice, Timco & Weeks (2010), Cold Reg. Sci. Technol. 60: effective modulus
        // of sea-ice sheets 1.7-5.4 GPa (5 GPa), uniaxial compressive strength at ship strain rates
        // 1-5 MPa (3 MPa), kinetic friction on painted steel 0.05-0.1 (0.1); shear as model ice.
        if (ice.crushing_strength == 0.0) ice.crushing_strength = 3.0e6;
        if (ice.elastic_modulus == 0.0) ice.elastic_modulus = 5.0e9;
        if (ice.friction < 0.0) ice.friction = 0.1;
    } else {
        if (ice.crushing_strength == 0.0) ice.crushing_strength = 2.5 * ice.flexural_strength;
        if (ice.elastic_modulus == 0.0) ice.elastic_modulus = 2000.0 * ice.flexural_strength;
        if (ice.friction < 0.0) ice.friction = 0.01;
    }
    if (ice.shear_strength == 0.0) ice.shear_strength = 1.25 * ice.flexural_strength;
    return ice;
}

namespace {
void check(const std::string& where, const char* key, double v, double lo, double hi, bool lo_open,
           bool hi_open) {
    const bool ok = std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
    if (!ok) {
        error_site at;
        at.key = key;
        at.problem = fmt::format("{:g} is out of range (allowed: {}{:g}, {:g}{})", v, lo_open ? "(" : "[", lo, hi,
                                 hi_open ? ")" : "]");
        throw error(errc::invalid_input, fmt::format("{}: {}: {}", where, key, at.problem), at);
    }
}
}  // namespace

void validate_ice(const ice_def& in, const std::string& where, double hull_scale) {
    if (!(in.friction == -1.0 || (in.friction >= 0.0 && in.friction <= 1.0))) {
        error_site at;
        at.key = "friction";
        at.problem = fmt::format("{:g} is out of range (allowed: [0, 1], or -1 for the preset's)", in.friction);
        throw error(errc::invalid_input, fmt::format("{}: friction: {}", where, at.problem), at);
    }
    const ice_def ice = complete_ice(in, hull_scale);
    check(where, "thickness", ice.thickness, 0.0, 5.0, true, false);
    check(where, "flexural_strength", ice.flexural_strength, 0.0, 2e6, true, false);
    check(where, "crushing_strength", ice.crushing_strength, 0.0, 20e6, true, false);
    check(where, "shear_strength", ice.shear_strength, 0.0, 5e6, true, false);
    check(where, "elastic_modulus", ice.elastic_modulus, 0.0, 20e9, true, false);
    check(where, "poisson", ice.poisson, 0.0, 0.5, false, true);
    check(where, "water_density", ice.water_density, 950.0, 1100.0, false, false);
    check(where, "density", ice.density, 700.0, ice.water_density, false, true);
    check(where, "friction", ice.friction, 0.0, 1.0, false, false);
    // Pre-sawn sizes (docs/model.md §3.11): meaningful with condition = "pre_sawn" only.
    if (ice.condition != ice_condition::level && ice.condition != ice_condition::pre_sawn) {
        error_site at;
        at.key = "condition";
        at.problem = "not a known condition (allowed: \"level\", \"pre_sawn\")";
        throw error(errc::invalid_input, fmt::format("{}: condition: {}", where, at.problem), at);
    }
    check(where, "presawn_piece_length_m", ice.presawn_piece_length, 0.0, 1000.0, false, false);
    check(where, "presawn_lane_width_m", ice.presawn_lane_width, 0.0, 1000.0, false, false);
    check(where, "presawn_kerf_m", ice.presawn_kerf, 0.0, 10.0, false, false);
    if (ice.condition == ice_condition::level) {
        for (const auto& [key, v] : {std::pair<const char*, double>{"presawn_piece_length_m", ice.presawn_piece_length},
                                     {"presawn_lane_width_m", ice.presawn_lane_width},
                                     {"presawn_kerf_m", ice.presawn_kerf}})
            if (v != 0.0) {
                error_site at;
                at.key = key;
                at.problem = fmt::format("{:g} m given for level ice (allowed: with condition = \"pre_sawn\" only)", v);
                throw error(errc::invalid_input, fmt::format("{}: {}: {}", where, key, at.problem), at);
            }
    }
}

double characteristic_length(const ice_def& in) {
    const ice_def ice = complete_ice(in);
    const double h = ice.thickness;
    const double D = ice.elastic_modulus * h * h * h / (12.0 * (1.0 - ice.poisson * ice.poisson));
    return std::pow(D / (ice.water_density * units::g), 0.25);
}

double croasdale_line_load(const ice_def& in) {
    const ice_def ice = complete_ice(in);
    const double beta = 1.0 / (std::sqrt(2.0) * characteristic_length(ice));
    // Maximum of e^-u sin u at u = pi/4 (= 0.322397); 6 x that = 1.934.
    const double m_max = std::exp(-units::pi / 4.0) * std::sin(units::pi / 4.0);
    return ice.flexural_strength * ice.thickness * ice.thickness * beta / (6.0 * m_max);
}

}  // namespace ihi
