#pragma once
/// @file ice.hpp  Level-ice and water properties (physics.md §8).
#include <string>

namespace ihi {

/// Level-ice properties. Defaults are the Terry Fox model-test ice (physics.md §8): 40 mm,
/// 31.5 kPa. Strengths and modulus left at zero are filled from the flexural strength by
/// `complete_ice()`: crushing 2.5 sigma_f, shear 1.25 sigma_f, E = 2000 sigma_f (all [G]).
struct ice_def {
    double thickness = 0.040;            ///< level-ice thickness h [m]
    double flexural_strength = 31.5e3;   ///< sigma_f [Pa]
    double crushing_strength = 0.0;      ///< sigma_c [Pa]; 0 = 2.5 sigma_f
    double shear_strength = 0.0;         ///< tau_s [Pa]; 0 = 1.25 sigma_f
    double elastic_modulus = 0.0;        ///< E [Pa]; 0 = 2000 sigma_f
    double poisson = 0.3;                ///< nu [-]
    double density = 900.0;              ///< rho_i [kg/m^3]
    double water_density = 1000.0;       ///< rho_w [kg/m^3]
    double friction = 0.01;              ///< hull-ice friction coefficient mu [-] (Imron-painted model)
};

/// Returns `ice` with the derived defaults filled in (see ice_def).
ice_def complete_ice(ice_def ice);

/// Checks every field for finiteness and range; throws ihi::error{errc::invalid_input}.
void validate_ice(const ice_def& ice, const std::string& where = "ice");

/// Characteristic length l_c = (E h^3 / (12 (1 - nu^2) rho_w g))^(1/4) [m] (physics.md §3.3).
double characteristic_length(const ice_def& ice);

/// Croasdale (1980) 2-D beam vertical edge line load at first flexural failure,
/// V_b = sigma_f h^2 beta / 1.934, beta = 1/(sqrt 2 l_c) [N/m] (physics.md §3.3 F2).
double croasdale_line_load(const ice_def& ice);

}  // namespace ihi
