#pragma once
/// @file model.hpp  model_def (what the user chooses) -> model (validated, immutable, shareable).
///
/// Every place where docs/model.md offers a choice or a guess is a named option here, with the
/// default stated; docs/options.md lists them with their provenance.
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ihi/dynamics.hpp"
#include "ihi/geometry.hpp"
#include "ihi/hull.hpp"
#include "ihi/ice.hpp"

namespace ihi {

/// Flexural breaking load per unit contact length (docs/model.md §3.3, §3.9).
enum class breaking_formula {
    croasdale_line_load,  ///< default: F2, Croasdale 2-D beam line load V_b (mean-load variant)
    kashtelyan_cusp,      ///< F1: cusp load C_f (theta/pi)^2 sigma_f h^2 over the cusp base, x duty factor
};
/// How the ice edge fails (docs/model.md §3.10).
enum class breaking_process_kind {
    /// The channel grows by the swept waterline; every contact carries the mean failure line load
    /// of §3.9 continuously (the IHI mean-load reading).
    mean_line_load,
    /// The channel edge is the real ice edge: each contact crushes (sigma_c x overlap area) until
    /// its normal force reaches the wedge's bending or shear failure load; the broken cusp joins
    /// the channel and feeds clearing and buoyancy (Su et al. 2010 type; §3.10).
    cusp_cycle,
};
/// Opening angle theta of the ice wedge at a cusp-cycle contact (docs/model.md §3.10).
enum class cusp_angle_rule_kind {
    local_edge,  ///< the share of the circle of radius R around the contact that is intact ice
    fixed,       ///< options.cusp_angle everywhere
};

/// Speed factor on breaking (docs/model.md §3.9, Lindqvist 1989).
enum class speed_factor {
    none,       ///< default: quasi-static failure loads
    lindqvist,  ///< breaking x (1 + 1.4 v_n / sqrt(g h)); buoyancy x (1 + 9.4 V / sqrt(g L))
};
/// Drag on the turning cusp (docs/model.md §4.1, eq 3-47).
enum class turning_drag_kind {
    moment_consistent,  ///< default: N_d from the drag moment about the hinge [D]
    literal_0_1675,     ///< thesis constant 0.1675 with G = 1/(cos psi - mu sin psi) [G]
};
/// How the double counting between turning buoyancy and the buoyancy panels is avoided (§4.1).
enum class double_counting_rule {
    drop_turning_buoyancy,  ///< default: turning keeps drag only; buoyancy strips start at the WL
    delay_coverage,         ///< turning keeps its hydrostatic moment M_b; strips start at D sin(psi)
};
/// Coverage of the bottom by submerged broken ice (docs/model.md §5.3, [G]).
enum class coverage_rule {
    flux_ratio,  ///< default: each bottom half covered by (broken-ice area flux) / (bottom area flux)
    full,        ///< each bottom half fully covered whenever its side breaks any ice
};
/// Velocity used for the sliding/submergence kinetic energy (docs/model.md §4.2).
enum class clearing_velocity_kind {
    local_speed,   ///< default: the hull point's speed over the ice |v_P| (= V straight ahead, eq 3-51)
    local_normal,  ///< the segment's normal velocity into the ice v_n (docs/model.md §4.2 [G])
    ship_speed,    ///< the ship's speed over ground at the centre of mass
};

/// What the channel absorbs at an update (the exact union's cost is proportional to the
/// channel vertices in the tiles it touches).
enum class absorb_region {
    /// default: the waterline clipped to the box (plus one segment length) around the waterline
    /// pieces that lie outside the channel; nothing when the waterline is inside the channel
    /// (re-entering its own channel). Needs a convex waterline, else the whole waterline.
    outside_box,
    whole_waterline,  ///< the reference: channel <- channel U waterline
};

/// Boolean operation of the channel update.
enum class channel_boolean {
    /// default: a double-precision union (Boost.Geometry) per tile, accepted only when its result
    /// is a valid polygon set, else the exact CGAL union; the result is rounded the same way.
    fast_double,
    exact,  ///< the reference: CGAL's exact union (Epeck) for every update
};

/// How a free manoeuvre applies the ice loads of a step (a ship breaking ice may stall).
enum class ice_coupling {
    /// default: the ice loads are reactions and may stop the ship but never push it: if, over a
    /// step, they would make the ship move against them (ice power X u + Y v + N r > 0 at the
    /// step's end), they are scaled down so that the power is zero at the end.
    work_limited,
    /// the loads of the step's start applied in full over the step (plain explicit coupling: a
    /// ship that cannot fail the ice creeps at a speed proportional to dt instead of stopping).
    explicit_full,
};

/// Model options: module switches, formula choices, calibration constants, numerics.
struct model_options {
    // --- module switches (a disabled module contributes exactly zero)
    bool breaking = true;
    bool clearing = true;
    bool buoyancy = true;

    // --- breaking (docs/model.md §3)
    breaking_formula breaking_model = breaking_formula::croasdale_line_load;
    double breaking_factor = 1.0;         ///< kappa_b, calibration factor on breaking [-] ([G], 1)
    bool in_plane_correction = true;      ///< apply k_ip of §3.5
    double in_plane_eccentricity = 0.0;   ///< e / h, lever of the in-plane force above mid-plane [-]
    speed_factor breaking_speed_factor = speed_factor::none;
    double cusp_coefficient = 3.32;       ///< C_f of Kashtelyan's cusp load [-] (verify)
    double cusp_angle = 1.5707963267948966;  ///< cusp opening angle theta [rad] (90 deg, [G])
    double cusp_duty_factor = 0.0;        ///< kappa of the cusp variant; 0 = delta_f/(3R) (§3.9)
    double breaking_length_coeff = 0.25;  ///< C_l in R = C_l l_c (1 + C_v v_n) [-] ([G])
    /// C_v [s/m] at the scale of the run. NaN (default) = derived from the hull's scale s by
    /// make_model(): -0.1 s/m at full scale, x sqrt(1/s) at model scale (-0.4669 s/m at 1:21.8).
    double breaking_length_speed_coeff = std::numeric_limits<double>::quiet_NaN();
    double min_breaking_length_factor = 0.1;  ///< floor on (1 + C_v v_n) [-]
    /// Residual breaking in pre-sawn ice (ice_condition::pre_sawn, docs/model.md §3.11): this
    /// fraction of the level-ice breaking load of the same contact; 0 (default) = none, the
    /// component assumption of Spencer (1992) (level - pre-sawn = breaking) [-].
    double presawn_breaking_fraction = 0.0;


    // --- the cusp cycle (breaking_process = cusp_cycle; docs/model.md §3.10)
    breaking_process_kind breaking_process = breaking_process_kind::mean_line_load;
    cusp_angle_rule_kind cusp_angle_rule = cusp_angle_rule_kind::local_edge;
    double cusp_angle_min = 0.4712388980384690;  ///< theta clipped to [min, max] [rad] (0.15 pi)
    double cusp_angle_max = 3.9269908169872414;  ///< (1.25 pi) [rad]
    /// Contact zones (connected waterline stretches in intact ice) are cut into contacts of at
    /// most this many breaking lengths R; each fails on its own [-].
    double cusp_zone_length = 1.6;
    /// Quadrature of a contact's crushing area: composite Simpson on parts of at most this many
    /// breaking lengths at rest (C_l l_c) of each contact piece; 0 = Simpson on the whole piece [-].
    double cusp_area_spacing = 0.125;
    /// Vertices of the full circle that outlines a cusp (its arc is the part in intact ice) [-].
    int cusp_arc_vertices = 16;
    /// Coefficient of variation of the breaking length R per cusp (0 = none): R x (1 + cov z),
    /// z standard normal, clipped to [-2, 2]; deterministic per cusp_seed [-].
    double cusp_scatter = 0.0;
    unsigned cusp_seed = 1;
    /// A contact that has not failed and whose hull point moves within this angle of the ice edge
    /// (v_n < sin(angle) |v|) slides along it: the overlap behind its leading edge is crushed
    /// debris, and the cusp goes at once (mode crushing); 0 = never [rad].
    double cusp_sliding_angle = 0.17453292519943295;  // 10 deg
    /// A broken piece loads the hull (clearing) while the hull advances this many breaking
    /// lengths into it at its normal speed at birth [-].
    double cusp_clearing_advance = 1.0;

    // --- clearing (docs/model.md §4)
    turning_drag_kind turning_drag = turning_drag_kind::moment_consistent;
    double drag_coefficient = 1.0;        ///< C_d of the turning cusp, after Kotras et al. (1983) [-]
    double added_mass_factor = 1.0;       ///< k_am on Blevins plate added mass [-] ([G], 0.5..1)
    /// kappa_c, calibration factor on the whole clearing load (per segment and in total) [-] (1; `ihi calibrate`)
    double clearing_factor = 1.0;
    clearing_velocity_kind clearing_velocity = clearing_velocity_kind::local_speed;
    double_counting_rule double_counting = double_counting_rule::drop_turning_buoyancy;

    // --- buoyancy (docs/model.md §5)
    coverage_rule coverage = coverage_rule::flux_ratio;
    double bottom_length_fraction = 0.7;  ///< bottom covered from the leading end to this x L [-]
    speed_factor buoyancy_speed_factor = speed_factor::none;
    /// kappa_s, calibration factor on the whole buoyancy load (per segment and in total) [-] (1; `ihi calibrate`)
    double buoyancy_factor = 1.0;

    // --- numerics
    int segments_per_side = 60;           ///< waterline segments per side after resampling
    /// The channel absorbs the waterline once the hull has moved this fraction of the mean
    /// segment length since the last absorption; 0 = every step (the reference implementation).
    double channel_update_distance = 0.5;
    /// ... but never less than this fraction of the waterline length L (with
    /// channel_update_distance > 0), so that fine segments do not make updates more frequent:
    /// the default 0.002 L is below 0.5 segment lengths up to 250 segments per side on any hull
    /// (the waterline perimeter is at least 2 L), so it acts only beyond; 0 = no floor [-].
    double channel_update_min_distance = 0.002;
    /// A waterline piece is in intact ice only if it lies outside the channel by more than this
    /// fraction of the mean segment length (guards against exact-boundary noise) [-].
    double contact_tolerance = 1e-5;
    /// Channel boundary simplification tolerance, fraction of the contact tolerance [-].
    double channel_simplify = 0.1;
    /// Side of the square tiles the channel is stored in, in waterline lengths; 0 = one polygon
    /// set for the whole channel (the reference implementation) [-].
    double channel_tile = 1.0;
    absorb_region channel_absorb = absorb_region::outside_box;
    /// With outside_box: waterline pieces outside the channel by less than this fraction of the
    /// contact tolerance do not trigger an absorption (they are not contact either); 0 = any
    /// depth triggers one [-].
    double absorb_tolerance = 0.5;
    /// With outside_box: an update whose deepest outside piece is shallower than this (in mean
    /// segment lengths) is a re-entry into the hull's own channel grazing the scallops along its
    /// walls; it absorbs the waterline dilated by this distance so that later passes find nothing
    /// to absorb. 0 = off [-].
    double reentry_dilation = 0.003;
    channel_boolean channel_union = channel_boolean::fast_double;

    // --- free manoeuvres
    ice_coupling free_ice_coupling = ice_coupling::work_limited;
};

/// C_v of the breaking length at full scale [s/m] (docs/model.md §3.8, [G]).
inline constexpr double full_scale_breaking_length_speed_coeff = -0.1;

/// Initial channel (open water and broken ice) at t = 0 (docs/model.md §2.2).
struct initial_channel_def {
    /// Distance from the hull's leading end (stem ahead, transom astern) to the straight ice
    /// edge, along the direction of travel [m]. 0 = touching.
    double edge_gap = 0.0;
    /// Length of a pre-cut dock (a slot one waterline beam wide) into the ice beyond the edge [m].
    double dock_length = 0.0;
    /// Extent of the open water behind the edge, in ship lengths, along and across the track [-].
    double open_water_extent = 2.0;
    /// Channels cut before t = 0 (an icebreaker's, a previous run's), earth frame, simple
    /// polygons: added to the initial channel as open water (docs/model.md §2.5).
    std::vector<ring> existing;
    /// An arbitrary initial ice edge (docs/model.md §2.2): a polyline, earth frame, >= 2 points,
    /// not crossing itself; its ends run on to infinity along their end segments. The side of it
    /// that holds the ship's initial position is open water (out to open_water_extent ship
    /// lengths beyond the polyline and the start), the other ice. Empty: the straight edge at
    /// the hull's leading end (with edge_gap and dock_length, which must be 0 with a polyline).
    std::vector<vec2> ice_edge;
    /// Old channels full of broken ice (scenario `old_channel = "brash"`; docs/model.md §2.5),
    /// earth frame, simple polygons: not open water but a field of loose pieces, the model's ice
    /// as pre-sawn pieces of the breaking length R (ice_condition::pre_sawn): a hull there
    /// clears and submerges them (no breaking, unless model_options::presawn_breaking_fraction).
    std::vector<ring> brash;
};

/// Checks an ice edge polyline (initial_channel_def::ice_edge): >= 2 finite points, no two in a
/// row equal, no segment crossing or touching another but its neighbours at their shared point
/// (nor folding back onto it). Throws ihi::error{errc::invalid_input} naming `what`, the points
/// or segments and the rule.
void validate_ice_edge(const std::vector<vec2>& edge, const std::string& what = "ice_field.ice_edge_m");

/// The open water before an ice edge polyline: the polyline with its end segments extended to a
/// box `margin` [m] around the polyline and `start`, closed along that box on the side that holds
/// `start` (a simple polygon, counter-clockwise). Throws ihi::error{errc::invalid_input} if the
/// polyline is invalid (validate_ice_edge), `start` lies on it (within 1e-6 m), or its extended
/// ends cross it.
ring open_water_before_edge(const std::vector<vec2>& edge, const vec2& start, double margin);

/// An existing channel along a track: the track's segments widened to `width` [m] and joined by
/// discs of that diameter at its vertices (simple polygons for initial_channel_def::existing).
std::vector<ring> channel_along_track(const std::vector<vec2>& track, double width);

/// A region of the ice field with its own ice: a simple polygon (earth frame at t = 0; it moves with
/// drifting ice) and the ice there (zeros derived as for model_def::ice, from its own preset).
struct ice_region_def {
    ring polygon;
    ice_def ice;
};

/// How a property grid gives the ice between its nodes (docs/model.md §2.7).
enum class ice_interpolation {
    /// linear in x and y between the four nodes around the point (continuous; the default of a
    /// gridded file: measured or charted values are samples of a smooth field)
    bilinear,
    /// the value of the nearest node, constant over its cell (the default of a random field: cell
    /// values, as the Aalto level-ice code draws them per cell)
    nearest,
};
const char* to_string(ice_interpolation i) noexcept;

/// Ice properties on a regular rectangular grid in the ice frame (the earth frame at t = 0; the
/// grid drifts with the ice): docs/model.md §2.7. The grid covers the cells of its nodes, half a
/// spacing beyond the outer nodes; bilinear is constant from the outer nodes to the cell border.
/// Outside the grid the ice is model_def::ice, and ice regions take precedence over the grid.
struct ice_grid_def {
    double x0 = 0.0, y0 = 0.0;   ///< the first node [m]
    double dx = 0.0, dy = 0.0;   ///< node spacing along x and y [m], > 0
    std::size_t nx = 0, ny = 0;  ///< nodes along x and y, >= 2 each, nx ny <= 4e6
    /// The ice at each node, x fastest: nodes[j nx + i] is at (x0 + i dx, y0 + j dy). Values
    /// left at "derived" (0, friction -1) are completed from the node's own preset, as for
    /// model_def::ice (make_model() completes them).
    std::vector<ice_def> nodes;
    ice_interpolation interpolation = ice_interpolation::bilinear;
    bool empty() const noexcept { return nodes.empty(); }
};

/// One property of a random field (docs/model.md §2.7): a correlated Gaussian field of standard
/// deviation `std_dev` around `mean`, mapped to a lognormal field of the same mean and standard
/// deviation (so positive everywhere).
struct ice_random_property {
    double mean = 0.0;                ///< [m] or [Pa]; 0 = the value of model_def::ice (completed)
    double std_dev = 0.0;             ///< [m] or [Pa], >= 0; 0 = the mean everywhere
    double correlation_length = 0.0;  ///< l: the correlation is exp(-r^2 / l^2) [m], >= 0 (0: independent cells)
};

/// A seeded random field of thickness and/or flexural strength on square cells (docs/model.md
/// §2.7): drawn once by make_model() into model_def::ice_grid (cell centres are its nodes), the
/// same bytes for the same seed on every platform. Ice frame (the earth frame at t = 0).
struct ice_random_field_def {
    bool enabled = false;
    ice_random_property thickness, flexural_strength;           ///< a property with std_dev 0 and mean 0 is [ice]'s
    double cell_size = 1.0;                                     ///< [m], > 0
    double x_min = 0.0, x_max = 0.0, y_min = 0.0, y_max = 0.0;  ///< extent [m]: whole cells from (x_min, y_min)
    std::uint64_t seed = 1;
    ice_interpolation interpolation = ice_interpolation::nearest;
};

/// The cells of a random field as a grid over `background` (completed for a hull of scale
/// `hull_scale`): the other properties of every node are the background's. Throws
/// ihi::error{invalid_input} naming the field for a bad definition.
ice_grid_def make_random_ice_grid(const ice_random_field_def& field, const ice_def& background, double hull_scale);

struct model_def;
/// Whether the ice is not one uniform sheet: ice regions, an ice grid or a random field
/// (then timeseries.csv reports the ice at the bow and summary.json the ice met).
bool has_local_ice(const model_def& def) noexcept;

/// Everything that defines a model: built once, shared by many simulations.
struct model_def {
    hull_def hull;
    ice_def ice;
    model_options options;
    initial_channel_def initial_channel;
    /// Drift of the ice field (empty: still ice; docs/model.md §2.4).
    ice_drift_def ice_drift;
    /// Regions of other level ice (docs/model.md §2.6): a contact piece inside one breaks, clears
    /// and buoys with the region's ice, elsewhere with `ice`. Ice frame (the earth frame at t = 0).
    std::vector<ice_region_def> ice_regions;
    /// Gridded ice properties (docs/model.md §2.7; empty: none). Regions override the grid.
    ice_grid_def ice_grid;
    /// A random field of thickness / flexural strength: make_model() draws it into ice_grid (which
    /// must then be empty).
    ice_random_field_def ice_random;
    double dt = 0.01;   ///< time step [s]
    /// No ice at all: the ice loads are zero and the channel is never touched (open-water free
    /// manoeuvres, e.g. the KVLCC2 verification).
    bool open_water = false;
    /// Propellers, rudders and open-water hull forces for free manoeuvres (optional).
    std::optional<ship_dynamics_def> dynamics;
};

/// One waterline segment after resampling, body frame.
struct hull_segment {
    vec2 p1, p2;        ///< end points, stem-to-stern order on each side, CCW polygon order [m]
    double psi1, psi2;  ///< normal frame angle at p1 and p2 [rad]
    vec2 tangent;       ///< unit vector p1 -> p2
    vec2 normal;        ///< unit outward horizontal normal (into the ice)
    double length;      ///< [m]
    int side;           ///< +1 starboard, -1 port
};

class model;
namespace detail {
struct model_constants;  // libihi/src/model_constants.hpp
}
/// Validates `def` (throws ihi::error{errc::invalid_input}), completes the derived values (ice
/// preset and properties, scale-dependent options) and builds the model: the only way to get one.
std::shared_ptr<const model> make_model(model_def def);

/// Validated, immutable model, built by make_model() only.
class model {
public:
    const model_def& def() const noexcept { return def_; }
    const ice_def& ice() const noexcept { return def_.ice; }
    const model_options& options() const noexcept { return def_.options; }
    double dt() const noexcept { return def_.dt; }
    /// Waterline segments: starboard stem->stern, then port stern->stem (a CCW polygon).
    const std::vector<hull_segment>& segments() const noexcept { return segments_; }
    /// The resampled waterline polygon (CCW), body frame.
    const ring& waterline() const noexcept { return waterline_; }
    double mean_segment_length() const noexcept { return mean_segment_length_; }
    /// The distance the hull moves between channel updates [m] (docs/model.md §2.2):
    /// max(channel_update_distance x mean segment length, channel_update_min_distance x L),
    /// 0 (every step) when channel_update_distance is 0.
    double channel_update_distance() const noexcept { return channel_update_distance_; }
    double max_beam() const noexcept { return max_beam_; }
    double x_fore() const noexcept { return x_fore_; }  ///< foremost waterline x [m]
    double x_aft() const noexcept { return x_aft_; }    ///< aftmost waterline x [m]
    double stem_psi() const noexcept { return stem_psi_; }    ///< psi at the stem [rad]
    double stern_psi() const noexcept { return stern_psi_; }  ///< psi at the transom centre [rad]
    /// The free-manoeuvre dynamics, or null if the model has none.
    const ship_dynamics* dynamics() const noexcept { return dynamics_.get(); }
    /// What the step pipeline derives from the model, computed once (internal).
    const detail::model_constants& constants() const noexcept { return *constants_; }

    /// Only make_model() can build a model (it validates and completes the definition first):
    /// the key's constructor is private to it.
    class construct_key {
        construct_key() {}  // user-provided: not an aggregate, so `construct_key{}` needs the friend
        friend std::shared_ptr<const model> make_model(model_def def);
    };
    model(model_def def, construct_key);

private:
    model_def def_;
    std::vector<hull_segment> segments_;
    ring waterline_;
    double mean_segment_length_ = 0.0, max_beam_ = 0.0, x_fore_ = 0.0, x_aft_ = 0.0;
    double channel_update_distance_ = 0.0;
    double stem_psi_ = 0.0, stern_psi_ = 0.0;
    std::shared_ptr<const ship_dynamics> dynamics_;
    std::shared_ptr<const detail::model_constants> constants_;
};

/// Validates `def` (throws ihi::error{errc::invalid_input}) and builds the model.
std::shared_ptr<const model> make_model(model_def def);

}  // namespace ihi
