#pragma once
// The cusp cycle (docs/model.md §3.10): crushing at the real ice edge until the wedge fails, the
// broken pieces' clearing and buoyancy. Plain functions of the contact set; the geometry (the
// share of intact ice around a contact, the union of a cusp with the channel) comes from the
// caller, so a test drives them without CGAL.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "ihi/random.hpp"

#include "forces/modules.hpp"

namespace ihi::forces {

/// One contact of the cusp cycle: a run of connected contact pieces (a connected stretch of
/// waterline in intact ice, cut into parts of at most cusp_zone_length x R).
struct cusp_contact {
    std::vector<std::size_t> pieces;  ///< indices into contact_set::pieces, in waterline order
    double length = 0.0;              ///< [m]
    vec2 at;                          ///< length-weighted middle, body axes [m]
    vec2 normal;                      ///< length-weighted outward normal (unit), body axes
    point_kinematics k{};             ///< length-weighted psi, v_n, v_tau
    double max_depth = 0.0;           ///< deepest penetration [m]
    /// The ice the contact breaks (that at its middle, `at`: ice_of(ctx, ice)); set by the
    /// caller, which knows the regions (0: the context's ice).
    std::uint32_t ice = 0;
};

/// The contacts of a contact set: pieces joined across segment ends (and across the stem, where
/// the last segment meets the first), each zone cut into ceil(length / (zone_length x R)) equal
/// parts by the pieces' middles; R is the breaking length at the zone's mean normal speed, with
/// the ice of the piece at the zone's half length (contact_piece::ice, else the context's).
/// `segs`: the waterline segments (contact_set::segments index them). The contacts' ice index
/// is left 0 (the caller sets it).
std::vector<cusp_contact> cusp_contacts(const contact_set& cs, const std::vector<hull_segment>& segs,
                                        const module_context& ctx);

/// The failure load of a contact, as a normal force on the hull face [N], and its mode.
struct cusp_strength {
    double fn = 0.0;  ///< normal force at failure (infinite if neither mode can fail)
    failure_mode mode = failure_mode::none;
    double theta = 0.0;  ///< wedge opening angle [rad]
    double R = 0.0;      ///< breaking length [m]
};

/// Bending: C_f (theta/pi)^2 sigma_f h^2 k_ip / (cos psi - mu' sin psi); shear: tau_s h b_c /
/// (sin psi + mu' cos psi) with the cusp base b_c = 2 R sin(min(theta, pi)/2); the lower
/// governs (ties: bending). Both x breaking_factor.
cusp_strength cusp_failure_load(const ice_constants& ice, const model_options& o, const point_kinematics& k,
                                double theta) noexcept;

/// A contact that failed this step.
struct cusp_failure {
    std::size_t contact = 0;  ///< index into the contacts
    cusp_strength strength;
    double force = 0.0;  ///< normal force at failure [N]
};

/// Breaking by the cusp cycle: each contact, with its own ice (cusp_contact::ice), has the
/// crushing force sigma_c x overlap area (per piece,
/// resolved with friction as in §3.1) x breaking_factor; a contact whose force reaches its failure
/// load fails (its force capped at that load), as does one crushed deeper than R (mode crushing).
/// `ice_share(at_body, R)`: the fraction of the circle of radius R around a body point that is
/// intact ice (for cusp_angle_from = local_edge). Failures are appended to `failed`.
/// `depth(at_body, before)` (optional, with `segs`): the penetration into today's ice of the hull
/// point now at body point `at_body`, now (before = false) or at its position one step ago
/// (before = true); without it, each penetration one step ago is taken as today's less v_n dt,
/// and the crushing area is Simpson's rule on each piece whatever cusp_area_spacing.
force_module_result breaking_cusp(const contact_set& cs, const std::vector<cusp_contact>& contacts,
                                  const module_context& ctx,
                                  const std::function<double(const vec2&, double)>& ice_share,
                                  std::vector<cusp_failure>& failed, const std::vector<hull_segment>* segs = nullptr,
                                  const std::function<double(const vec2&, bool)>& depth = {});

/// A broken piece loading the hull: born at a failed contact, at a fixed body point.
struct broken_piece {
    double born = 0.0;          ///< [s]
    double clear_until = 0.0;   ///< clearing acts until [s]
    double press_until = 0.0;   ///< buoyancy acts until [s]
    vec2 at;                    ///< body axes [m]
    vec2 normal, tangent;       ///< of the contact, body axes
    double psi = 0.0;           ///< frame angle of the face [rad]
    double area = 0.0;          ///< area of intact ice the cusp broke [m^2]
    double R = 0.0;             ///< its breaking length [m]
    double advance = 0.0;       ///< hull advance over which clearing acts [m]
    failure_mode mode = failure_mode::none;
    std::uint8_t pad[3] = {};
    /// The ice it broke, cleared and buoyed with: ice_of(ctx, ice) (0: the simulation's ice,
    /// i > 0: ice region i - 1). Saved states of format 4 had zero padding here: ice 0.
    std::uint32_t ice = 0;
};

/// The piece born at a failure (`area` the ice it broke) at time t, moving at v_n into the ice;
/// it keeps the contact's ice.
broken_piece make_broken_piece(const module_context& ctx, const cusp_contact& c, const cusp_failure& f, double area,
                               double t);

/// Clearing by the live pieces at time t: each, while t < clear_until and the hull moves into
/// it, the clearing line load of §4 for its own size, mode and ice times area / advance.
generalized_force clearing_pieces(const std::vector<broken_piece>& pieces, double t, const twist& nu, double ship_speed,
                                  const module_context& ctx);

/// Buoyancy by the live pieces at time t (each pressing its own area on the face with its own
/// ice while t < press_until), the covered bottom (friction of the context's ice) with the broken-area flux of the
/// pieces per side, and the optional Lindqvist speed factor.
generalized_force buoyancy_pieces(const std::vector<broken_piece>& pieces, double t, const twist& nu, double ship_speed,
                                  const module_context& ctx);

/// A standard normal draw, deterministic in (seed, n) (counter-based: splitmix64 + Box-Muller).
using random::standard_normal;  // ihi/random.hpp: the one seeded generator

}  // namespace ihi::forces
