#pragma once
// The simulation's private implementation (docs/architecture.md §4): the state, the per-step
// scratch and the stages of the step pipeline. The stages are defined by topic: the pipeline and
// the public API in simulation.cpp, contacts in sim/contacts.cpp, the force modules in
// sim/force_stages.cpp, the channel in sim/channel_update.cpp, the free-mode integrator in
// sim/integrator.cpp, save/restore in sim/simulation_state.cpp. Internal: included by those only.
#include "ihi/simulation.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <new>
#include <type_traits>
#include "fault.hpp"
#include "forces/cusp.hpp"
#include "forces/modules.hpp"
#include "geometry/channel.hpp"
#include "geometry/contact.hpp"
#include "ihi/error.hpp"
#include "ihi/units.hpp"
#include "ihi/version.hpp"
#include "internal_assert.hpp"
#include "model_constants.hpp"
#include "vec.hpp"
#include "warning_tally.hpp"

namespace ihi {

namespace sim_detail {

inline bool finite(const generalized_force& f) {
    return std::isfinite(f.X) && std::isfinite(f.Y) && std::isfinite(f.N);
}

// Byte stream of a saved state: trivially copyable values in native byte order (the format is
// this build's; the header says which build).
struct byte_writer {
    std::vector<std::uint8_t> out;
    template <class T>
    void put(const T& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
        out.insert(out.end(), p, p + sizeof(T));
    }
    template <class T>
    void add(const T& v) {
        put(v);
    }
    void put_ring(const ring& r) {
        put<std::uint64_t>(r.size());
        for (const vec2& v : r) put(v);
    }
};

struct byte_reader {
    const std::uint8_t* p;
    std::size_t left;
    template <class T>
    T get() {
        static_assert(std::is_trivially_copyable_v<T>);
        if (left < sizeof(T)) throw error(errc::invalid_input, "saved state: the bytes are truncated");
        T v;
        std::memcpy(&v, p, sizeof(T));
        p += sizeof(T);
        left -= sizeof(T);
        return v;
    }
    std::size_t count(std::size_t item_size) {
        const auto n = get<std::uint64_t>();
        if (item_size > 0 && n > left / item_size)
            throw error(errc::invalid_input, "saved state: the bytes are corrupt (a count exceeds them)");
        return static_cast<std::size_t>(n);
    }
    ring get_ring() {
        ring r(count(sizeof(vec2)));
        for (vec2& v : r) v = get<vec2>();
        return r;
    }
};

// Structs written whole: doubles only (no padding), checked here so a new member cannot slip in
// unwritten padding.
static_assert(sizeof(vec2) == 2 * sizeof(double) && sizeof(motion_sample) == 6 * sizeof(double));
static_assert(sizeof(force_breakdown) == 12 * sizeof(double) && sizeof(actuator_state) == 4 * sizeof(double));
static_assert(sizeof(hydro_breakdown) == 15 * sizeof(double));
static_assert(sizeof(forces::broken_piece) == 14 * sizeof(double));
static_assert(sizeof(contact_summary) == 4 * sizeof(int) + sizeof(double) + 16 * sizeof(int));
static_assert(sizeof(warning_counts) == warning_kinds * sizeof(std::int64_t));

constexpr std::uint32_t state_magic = 0x53494849u;  // "IHIS"
// 2: with the warning counts; 3: with the cusp cycle's events and pieces; 4: with the host's ice
// drift; 5: each broken piece names its ice (broken_piece::ice, zero padding in format 4, which is
// read as the simulation's ice).
constexpr std::uint32_t state_format = 5;
constexpr std::uint32_t oldest_state_format = 4;

// FNV-1a over bytes: the model fingerprint of a serialised state.
struct fnv1a {
    std::uint64_t h = 14695981039346656037ull;
    template <class T>
    void add(const T& v) {
        const auto* b = reinterpret_cast<const unsigned char*>(&v);
        for (std::size_t i = 0; i < sizeof(T); ++i) h = (h ^ b[i]) * 1099511628211ull;
    }
};

template <class Sink>
void add_ice(Sink& f, const ice_def& ice) {
    for (double v : {ice.thickness, ice.flexural_strength, ice.crushing_strength, ice.shear_strength,
                     ice.elastic_modulus, ice.poisson, ice.density, ice.water_density, ice.friction})
        f.add(v);
    // The condition shares the preset's byte (upper nibble; level ice writes the byte as before),
    // and pre-sawn ice appends its piece sizes.
    f.add(static_cast<std::uint8_t>(static_cast<unsigned>(ice.preset) | (static_cast<unsigned>(ice.condition) << 4)));
    if (ice.condition != ice_condition::level)
        for (double v : {ice.presawn_piece_length, ice.presawn_lane_width, ice.presawn_kerf}) f.add(v);
}

inline std::uint64_t model_fingerprint(const model& m) {
    fnv1a f;
    f.add(m.dt());
    add_ice(f, m.ice());
    f.add(m.def().open_water);
    f.add(m.dynamics() != nullptr);
    for (const hull_segment& sg : m.segments()) {
        f.add(sg.p1);
        f.add(sg.p2);
        f.add(sg.psi1);
        f.add(sg.psi2);
    }
    const model_options& o = m.options();
    f.add(o.channel_tile);
    f.add(o.channel_update_distance);
    f.add(o.channel_update_min_distance);
    f.add(o.contact_tolerance);
    f.add(static_cast<std::uint8_t>(o.breaking_process));
    const ice_drift_def& d = m.def().ice_drift;
    f.add(static_cast<std::uint64_t>(d.t.size()));
    for (std::size_t i = 0; i < d.t.size(); ++i) f.add(d.t[i]), f.add(d.vx[i]), f.add(d.vy[i]);
    // Ice regions (models without them keep their fingerprint).
    if (!m.def().ice_regions.empty()) {
        f.add(static_cast<std::uint64_t>(m.def().ice_regions.size()));
        for (const ice_region_def& r : m.def().ice_regions) {
            f.add(static_cast<std::uint64_t>(r.polygon.size()));
            for (const vec2& p : r.polygon) f.add(p);
            add_ice(f, r.ice);
        }
    }
    // Old channels of brash ice (models without them keep their fingerprint).
    if (!m.def().initial_channel.brash.empty()) {
        f.add(static_cast<std::uint64_t>(m.def().initial_channel.brash.size()));
        for (const ring& r : m.def().initial_channel.brash) {
            f.add(static_cast<std::uint64_t>(r.size()));
            for (const vec2& p : r) f.add(p);
        }
    }
    return f.h;
}

// Host headings beyond this are refused as garbage (1e4 rad, about 1600 turns: far more than any
// run, and sin/cos keep 1e-12 rad resolution there).
inline constexpr double max_host_heading = 1e4;

// Per-step scratch of the pipeline: rebuilt by every step and never part of the simulation
// state (write()/read() leave it out; a copy of a simulation starts with an empty one).
struct step_context {
    bool update_due = false;       // this step ends with a channel update (the hull moved far enough)
    bool collect_outside = false;  // ... on the tiles that hold waterline outside the channel only:
                                   // find_contacts() clips with the absorb tolerance too, so that
                                   // its outside pieces serve the update
    forces::contact_set contacts;  // stage "find contacts"
    forces::force_module_result breaking, clearing, buoyancy;  // the force modules
    std::vector<geometry::contact_piece> clip;                 // one segment's clipping
    std::vector<double> vertex_pen;                // penetration at each waterline vertex (NaN = not yet computed)
    std::vector<geometry::tile_key> tiles;         // the channel update's tiles
    std::vector<forces::cusp_contact> cusps;       // cusp cycle: this step's contacts
    std::vector<forces::cusp_failure> failed;      // ... and those that failed
    ring absorb;                                   // the (inflated) waterline handed to the channel
    std::vector<forces::ice_constants> piece_ice;  // a bilinear grid's ice per contact piece

    step_context() = default;
    step_context(const step_context&) {}
    step_context& operator=(const step_context&) { return *this; }
};

using geometry::ring_contains;

}  // namespace sim_detail
using namespace sim_detail;  // the implementation files only include this header

struct simulation::impl {
    // --- fixed for the simulation's life: the model, the motion or control law, and what the
    // pipeline derives from the model once (but the modules' ice constants, which follow ice_now)
    std::shared_ptr<const model> m;
    std::shared_ptr<const motion> mo;
    std::shared_ptr<const control_law> law;  // mode 3 with a control law
    bool free_mode = false;
    const detail::model_constants* mc;  // what the pipeline derives from the model (computed once by make_model)
    forces::module_context modules;     // the model's module context, with the ice constants of ice_now

    // --- the simulation state: what write() serialises and read() restores
    actuator_state act;
    hydro_breakdown hyd;
    double ice_applied = 1.0;  // fraction of the ice load applied over the last step (free mode)
    ice_def ice_now;           // the ice of this run: the model's, or the last set_ice()
    // The host's ice drift (set_ice_drift()): from time drift_t0 the ice has moved
    // drift_d0 + drift_v (t - drift_t0); without it, the model's drift law.
    bool drift_host = false;
    double drift_t0 = 0.0;
    vec2 drift_d0{}, drift_v{};
    geometry::channel_tracker channel;
    motion_sample state;
    motion_sample pending;
    bool pending_set = false;  // mode 2: set_ship_state() since the last step
    std::int64_t k = 0;
    std::int64_t updates = 0;
    bool poisoned = false;
    force_breakdown f;
    std::vector<segment_load> loads;
    contact_summary contact;
    struct contact_ice ice_met;                // of the last step (derived from the contact set: not serialised)
    std::vector<breaking_event> events;        // of the last step
    std::vector<forces::broken_piece> pieces;  // cusp cycle: broken pieces still loading the hull
    std::uint64_t n_events = 0;                // cusp cycle: events so far (the scatter's counter)
    ring wl_at_update;                         // waterline at the last channel absorption
    warning_counts warned;                     // but exact_union_fallback, which the channel counts (warnings())

    // --- derived from the state (rebuilt by read())
    geometry::channel_index edges;
    ring wl_earth;  // waterline at the current pose, in the ice frame (= the earth frame in still ice)
    // The ice frame is the earth frame moved with the ice's drift (docs/model.md §2.4): the
    // channel is tracked in it. The hull's pose in it and the hull's body velocity relative to
    // the ice are what every ice stage uses; in still ice they are the pose and velocity.
    pose geo;
    twist rel;
    vec2 drift_off{}, drift_vel{};  // how far the ice has moved since t = 0 [m], its velocity [m/s] (earth)

    // --- per-step scratch, not state
    step_context ctx;

    impl(std::shared_ptr<const model> model_, std::shared_ptr<const motion> motion_, motion_sample initial);

    // Counts n raises of w, in this simulation and in the process-wide tally (warning_tally.hpp).
    void warn(warning w, std::int64_t n) noexcept;

    // Open water behind a straight ice edge across the track at the hull's leading end, plus an
    // optional pre-cut dock (docs/model.md §2.2), in the earth frame.
    static std::vector<ring> initial_rings(const model& m, const motion_sample& s);

    void place_waterline();

    // A motion sample at t = 0 with its velocity relative to the model's ice (the ice edge is
    // placed at the hull's leading end for the motion relative to the ice).
    static motion_sample relative_to_ice(const model& m, motion_sample s);

    bool still_ice() const;

    // The hull in the ice frame at this step's time (geo, rel, drift_off, drift_vel).
    void place_in_ice();

    // The waterline to absorb, scaled about the centre of mass by 1 + s with s a few 1e-9 that
    // cycles with the update count. Consecutive waterlines of a straight run have exactly
    // collinear, overlapping sides; exact Boolean operations on such overlaps fall back from
    // interval filters to exact rational arithmetic (measured: most of the update cost). The
    // scaled polygon contains the waterline and differs from it by < 1e-8 of its size, far
    // below the contact tolerance, so no contact changes.
    const ring& inflated_waterline();

    // The simulation state, explicitly: what serialize() writes and deserialize_state() reads.
    // Everything else is the model's, or derived (waterline in the earth frame, the edge index,
    // the ice constants), or per-step scratch.
    void write(byte_writer& w) const;

    // Reads what write() wrote over this (a copy of the target simulation's impl).
    void read(byte_reader& r);

    [[noreturn]] void fail(const char* stage, const std::string& what);

    // Poisons the simulation and throws `what` as the failure of `stage` in this step:
    // "step K (t = T s): STAGE: what", with the step, time, stage and problem as fields.
    [[noreturn]] void fail(errc code, const char* stage, const std::string& what);

    // The error boundary of one stage of step(): runs it after its fault point (fault.hpp). Any
    // exception poisons the simulation and leaves as the stage's failure: an ihi::error with its
    // own code; anything else (CGAL, Boost, std::bad_alloc, any other exception) as
    // errc::geometry_error, or from the first stage (the host's motion or control law) as
    // errc::simulation_error.
    template <class F>
    void stage(const char* name, F&& run) {
        try {
            detail::fault_point(name);
            run();
        } catch (const error& e) {
            if (e.site().step >= 0) {  // already a stage failure (fail())
                poisoned = true;
                throw;
            }
            fail(e.code(), name, e.what());
        } catch (const detail::assertion_failure&) {
            poisoned = true;  // a bug (internal_assert.hpp): passed on as it is
            throw;
        } catch (...) {
            fail(std::strcmp(name, "advance") == 0 ? errc::simulation_error : errc::geometry_error, name,
                 detail::describe_current_exception());
        }
    }

    // A free ship must not move more than one segment length in a step (ice would be skipped).
    void check_jump();

    // Mode 2: the state the host set for this step or, on further steps without a new one (a
    // host stepping n > 1 per call), the last state advanced over dt at its body velocities.
    motion_sample host_state();

    // Mode 2: checks a state the host sets against the current one. Refused (errc::invalid_input,
    // the simulation stays usable): non-finite values, |psi| > max_host_heading, and a move of any
    // waterline vertex by more than one mean segment length in one step, or velocities that
    // would (the rule the scenario reader applies to dt; ice would be skipped otherwise). psi is
    // unwrapped to the branch nearest the current heading, so hosts may wrap it into (-pi, pi].
    motion_sample accept_host_state(motion_sample s) const;

    // Upper bound of the speed of any hull point [m/s].
    double hull_speed_bound(const twist& nu) const;

    // Stage 1, advance / integrate: the state at the end of the step. Prescribed: the motion
    // sampled; host-driven: the state set (or dead-reckoned); free: integrated over the step
    // under the ice loads of the step's start.
    motion_sample advance(std::int64_t next);

    // Stage 2, check inputs: a finite pose and velocities.
    void check_inputs(const motion_sample& s);

    // Stage 3, place hull: the new state (free mode: its open-water forces and the one-segment
    // check), the waterline in the earth frame, and whether the hull has moved the update
    // distance since the last channel update (then this step ends with one).
    void place_hull(const motion_sample& s);

    // Stage 4, find contacts: the contact set. Each segment moving into the ice at an end is
    // clipped against the channel of the last update (geometry::clip_segment()); its pieces
    // deeper than the contact tolerance that move into the ice on average are the contacts,
    // with their kinematics. When the channel update collects the tiles with waterline outside
    // the channel, the clipping also keeps the pieces down to the absorb tolerance, for it.
    void find_contacts();

    // The ice at body point `at` (placed in the ice frame): the index of the region containing
    // it plus one, or 0 (the background ice) outside every region (forces::ice_of()).
    std::uint32_t region_at(const vec2& at) const;

    // The ice the contact pieces meet (contact_ice_met()).
    void summarise_ice();

    // The ice at ice-frame point p (simulation::ice_at()).
    ice_def ice_in_frame(const vec2& p) const;

    bool cusp_cycle() const;
    // Deepest penetration the cusp cycle must see: above the breaking length at rest (C_v < 0
    // only shortens it; with C_v > 0, at a normal speed of 1 m/s), in the ice of the longest
    // characteristic length (the simulation's or a region's).
    double cusp_depth_cap() const;

    // Share of the circle of radius R around body point `at` that is intact ice (16 samples).
    double ice_share(const vec2& at, double R) const;

    // The penetration into today's ice of the hull point now at body point `at`, now or one step
    // ago (its position in the ice frame less its velocity relative to the ice x dt); 0 in the
    // channel.
    double depth_at(const vec2& at, bool before) const;

    // Stages 5-7, the force modules, each on the contact set (src/forces/). The cusp cycle
    // breaks per contact and clears / buoys with the broken pieces (docs/model.md §3.10).
    void breaking();
    void clearing();
    void buoyancy();
    // The calibration factors clearing_factor and buoyancy_factor (docs/calibration.md): the whole
    // module load, per segment and in total. A factor of exactly 1 leaves every bit as it was.
    static void scale_module(forces::force_module_result& r, double k);
    double time_now() const;

    // Stage 9 of the cusp cycle, break ice: each failed contact's cusp (the circle of radius R
    // around it, R scattered per cusp_scatter) joins the channel; what it broke becomes a piece.
    void break_ice();

    // Stage 8, sum: the per-segment records, the contact summary, and the loads per module and
    // in total, X, Y, N about the centre of mass in body axes (docs/model.md §6).
    void sum();

    // Pieces outside by less than this (< the contact tolerance) are neither contact nor absorbed:
    // re-entering its own channel, the hull's sub-micrometre overlaps with the scalloped walls
    // would otherwise add wall vertices lap after lap. -1: any depth.
    double absorb_tol() const;

    // A convex counter-clockwise ring offset outwards by d (mitred corners; d is far smaller
    // than the edges, so the offset ring stays convex and simple).
    ring dilated(const ring& r, double d);

    // Whether this step ends with a channel update (the hull has moved far enough).
    bool update_is_due() const;

    // Stage 9, update channel, once the hull has moved the update distance.
    void update_channel();

    // What the pieces of the waterline outside the channel ask of an outside_box update.
    struct outside_region {
        bool deep = false;       // a piece reached the distance cap: absorb the whole waterline
        double max_depth = 0.0;  // deepest outside piece [m]
    };

    // Penetrations are measured (and recorded) up to one segment length, plus the update
    // excess where the floor acts.
    double penetration_cap() const;

    // With outside_box: the tiles (into ctx.tiles) around the pieces of segment a-b outside the
    // channel. Each piece's box is grown by two segment lengths (plus the update excess), which
    // contains the region between the piece and the channel edge it has pushed past
    // (penetrations stay below update distance plus one step: 1.5 segment lengths without the
    // floor); a piece as deep as `deep_cap` (the distance cap) makes the update absorb the whole
    // waterline instead.
    template <class Piece>
    void note_outside(const vec2& a, const vec2& b, const Piece* pieces, std::size_t count, double deep_cap,
                      outside_region& reg) {
        const double margin = 2.0 * m->mean_segment_length() + mc->update_excess;
        for (std::size_t n = 0; n < count; ++n) {
            const Piece& pc = pieces[n];
            if (pc.dm >= deep_cap || pc.d0 >= deep_cap || pc.d1 >= deep_cap) reg.deep = true;
            reg.max_depth = std::max({reg.max_depth, pc.dm, pc.d0, pc.d1});
            const double xa = a.x + pc.t0 * (b.x - a.x), ya = a.y + pc.t0 * (b.y - a.y);
            const double xb = a.x + pc.t1 * (b.x - a.x), yb = a.y + pc.t1 * (b.y - a.y);
            const auto ks = channel.tiles_over(std::min(xa, xb) - margin, std::max(xa, xb) + margin,
                                               std::min(ya, yb) - margin, std::max(ya, yb) + margin);
            ctx.tiles.insert(ctx.tiles.end(), ks.begin(), ks.end());
        }
    }

    // An outside_box update: channel U waterline == channel U waterline restricted to the tiles
    // that hold a part of the waterline outside the channel. The segments find_contacts()
    // clipped bring their outside pieces in the contact set; the others are clipped here.
    // False if no part of the waterline is outside the channel (nothing absorbed).
    bool absorb_outside();

    // Moves an actuator towards its order at a limited rate (0 = instantaneous).
    static double approach(double from, double to, double rate, double dt);

    // Stage 1 in free mode: orders, actuators, then RK4 over the step with the ice loads of the
    // previous pose frozen and the actuators ramping linearly.
    motion_sample integrate(double t_end);

    // The step pipeline (docs/architecture.md §4). Any failure poisons the simulation and names
    // the step, its time and the stage (stage()).
    void step();

    // Stage 10, check outputs: finite loads.
    void check_outputs();
};

}  // namespace ihi
