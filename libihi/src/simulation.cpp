// The step pipeline (docs/architecture.md §4): the constructor, then step() with its stages in
// order, each a function named after it (stages 4-9 are in sim/: contacts.cpp, force_stages.cpp,
// channel_update.cpp; the free-mode integrator in sim/integrator.cpp), then the public API of
// ihi::simulation. The state and its scratch: sim/simulation_impl.hpp.
#include "sim/simulation_impl.hpp"

namespace ihi {

simulation::impl::impl(std::shared_ptr<const model> model_, std::shared_ptr<const motion> motion_,
                       motion_sample initial)
    : m(std::move(model_)),
      mo(std::move(motion_)),
      mc(&m->constants()),
      modules(mc->modules),
      ice_now(m->ice()),
      channel(initial_rings(*m, relative_to_ice(*m, initial)), m->options().channel_tile * m->def().hull.length,
              m->options().channel_simplify * m->options().contact_tolerance * m->mean_segment_length(),
              m->options().contact_tolerance * m->mean_segment_length(),
              // Tile grid centred on the start, so a straight track runs along tile middles.
              vec2{initial.pose.x - 0.5 * m->options().channel_tile * m->def().hull.length,
                   initial.pose.y - 0.5 * m->options().channel_tile * m->def().hull.length},
              m->options().channel_union == channel_boolean::fast_double),
      state(initial),
      pending(initial) {
    loads.resize(m->segments().size());
    if (!mc->region_ice.empty()) modules.regions = &mc->region_ice;
    place_in_ice();
    place_waterline();
    channel.absorb(wl_earth, mc->convex);
    wl_at_update = wl_earth;
    edges.update(channel.tiles(), channel.tile_size(), nullptr, channel.tile_origin());
    if (!m->def().open_water)
        warn(warning::bottom_slope_floor,
             int(modules.bottom_ahead.slope_floored) + int(modules.bottom_astern.slope_floored));
}

// The step pipeline (docs/architecture.md §4). Any failure poisons the simulation and names
// the step, its time and the stage (stage()).
void simulation::impl::step() {
    if (poisoned) throw error(errc::illegal_state, "the simulation failed earlier and refuses further steps");
    const std::int64_t next = k + 1;
    events.clear();
    k = next;  // advance() reads `next` only; a failure from here on names this step
    motion_sample s;
    stage("advance", [&] { s = advance(next); });      // 1. advance / integrate
    stage("check inputs", [&] { check_inputs(s); });   // 2. check inputs
    stage("place hull", [&] { place_hull(s); });       // 3. place hull
    if (m->def().open_water) return;                   //    no ice: no loads, no channel
    stage("find contacts", [&] { find_contacts(); });  // 4. find contacts (against the channel of the last update)
    stage("breaking", [&] { breaking(); });            // 5. breaking
    stage("clearing", [&] { clearing(); });            // 6. clearing
    stage("buoyancy", [&] { buoyancy(); });            // 7. buoyancy
    stage("sum", [&] { sum(); });                      // 8. sum
    const std::int64_t fallbacks = channel.exact_fallbacks();
    stage("update channel", [&] { update_channel(); });  // 9. update channel
    detail::tally_warning(warning::exact_union_fallback, channel.exact_fallbacks() - fallbacks);
    stage("check outputs", [&] { check_outputs(); });  // 10. check outputs
}

// Stage 1, advance / integrate: the state at the end of the step. Prescribed: the motion
// sampled; host-driven: the state set (or dead-reckoned); free: integrated over the step
// under the ice loads of the step's start.
motion_sample simulation::impl::advance(std::int64_t next) {
    const double t = static_cast<double>(next) * m->dt();
    return free_mode ? integrate(t) : (mo ? mo->sample(t) : host_state());
}

// Stage 2, check inputs: a finite pose and velocities.
void simulation::impl::check_inputs(const motion_sample& s) {
    const double v[] = {s.pose.x, s.pose.y, s.pose.psi, s.velocity.u, s.velocity.v, s.velocity.r};
    for (double x : v)
        if (!std::isfinite(x)) fail("check inputs", "non-finite pose or velocity");
}

// Stage 3, place hull: the new state (free mode: its open-water forces and the one-segment
// check), the waterline in the earth frame, and whether the hull has moved the update
// distance since the last channel update (then this step ends with one).
void simulation::impl::place_hull(const motion_sample& s) {
    state = s;
    place_in_ice();
    if (free_mode) {
        hyd = m->dynamics()->forces(state.velocity, act.rudder, act.propeller_rate);
        check_jump();
    }
    place_waterline();
    if (m->def().open_water) return;
    if (cusp_cycle()) {
        ctx.update_due = ctx.collect_outside = false;  // the channel grows by broken cusps only
        return;
    }
    ctx.update_due = update_is_due();
    ctx.collect_outside = ctx.update_due && mc->convex && m->options().channel_absorb == absorb_region::outside_box;
}

// Stage 10, check outputs: finite loads.
void simulation::impl::check_outputs() {
    if (!finite(f.total) || !finite(f.breaking) || !finite(f.clearing) || !finite(f.buoyancy))
        fail("check outputs", "non-finite ice load");
    // Invariants: one result per contact segment from every module, finite per segment.
    IHI_ASSERT(ctx.breaking.segments.size() == ctx.contacts.segments.size());
    IHI_ASSERT(ctx.clearing.segments.size() == ctx.contacts.segments.size());
    IHI_ASSERT(ctx.buoyancy.segments.size() == ctx.contacts.segments.size());
    for ([[maybe_unused]] const segment_load& l : loads)
        IHI_ASSERT(finite(l.breaking) && finite(l.clearing) && finite(l.buoyancy));
}

// Counts n raises of w, in this simulation and in the process-wide tally (warning_tally.hpp).
void simulation::impl::warn(warning w, std::int64_t n) noexcept {
    if (n <= 0) return;
    warned.count[static_cast<int>(w)] += n;
    detail::tally_warning(w, n);
}

void simulation::impl::place_waterline() {
    const ring& body = m->waterline();
    wl_earth.resize(body.size());
    for (std::size_t i = 0; i < body.size(); ++i) wl_earth[i] = vec::to_earth(geo, body[i]);
}

// A motion sample at t = 0 with its velocity relative to the model's ice (the ice edge is
// placed at the hull's leading end for the motion relative to the ice).
motion_sample simulation::impl::relative_to_ice(const model& m, motion_sample s) {
    if (m.constants().drift.still()) return s;
    const vec2 vb = vec::rotation(s.pose.psi).to_body(m.constants().drift.velocity(0.0));
    s.velocity.u -= vb.x;
    s.velocity.v -= vb.y;
    return s;
}

bool simulation::impl::still_ice() const { return !drift_host && mc->drift.still(); }

// The hull in the ice frame at this step's time (geo, rel, drift_off, drift_vel).
void simulation::impl::place_in_ice() {
    if (still_ice()) {
        geo = state.pose;
        rel = state.velocity;
        drift_off = drift_vel = {0.0, 0.0};
        return;
    }
    const double t = time_now();
    if (drift_host) {
        drift_vel = drift_v;
        drift_off = {drift_d0.x + drift_v.x * (t - drift_t0), drift_d0.y + drift_v.y * (t - drift_t0)};
    } else {
        drift_vel = mc->drift.velocity(t);
        drift_off = mc->drift.offset(t);
    }
    geo = {state.pose.x - drift_off.x, state.pose.y - drift_off.y, state.pose.psi};
    const vec2 vb = vec::rotation(state.pose.psi).to_body(drift_vel);
    rel = {state.velocity.u - vb.x, state.velocity.v - vb.y, state.velocity.r};
}

[[noreturn]] void simulation::impl::fail(const char* stage, const std::string& what) {
    fail(errc::simulation_error, stage, what);
}

// Poisons the simulation and throws `what` as the failure of `stage` in this step:
// "step K (t = T s): STAGE: what", with the step, time, stage and problem as fields.
[[noreturn]] void simulation::impl::fail(errc code, const char* stage, const std::string& what) {
    poisoned = true;
    error_site at;
    at.step = k;
    at.time = static_cast<double>(k) * m->dt();
    at.stage = stage;
    at.problem = what;
    throw error(code, fmt::format("step {} (t = {:g} s): {}: {}", k, at.time, stage, what), at);
}

// A free ship must not move more than one segment length in a step (ice would be skipped).
void simulation::impl::check_jump() {
    if (m->def().open_water) return;
    const double v = hull_speed_bound(rel);  // over the ice
    if (v * m->dt() > m->mean_segment_length())
        fail("kinematics", fmt::format("the hull moves {:.3g} m per step, more than one segment ({:.3g} m); reduce "
                                       "simulation.dt below {:.3g} s",
                                       v * m->dt(), m->mean_segment_length(), m->mean_segment_length() / v));
}

// Mode 2: the state the host set for this step or, on further steps without a new one (a
// host stepping n > 1 per call), the last state advanced over dt at its body velocities.
motion_sample simulation::impl::host_state() {
    if (pending_set) {
        pending_set = false;
        return pending;
    }
    motion_sample s = state;
    s.pose = advance_pose(state.pose, state.velocity, m->dt());
    return s;
}

// Mode 2: checks a state the host sets against the current one. Refused (errc::invalid_input,
// the simulation stays usable): non-finite values, |psi| > max_host_heading, and a move of any
// waterline vertex by more than one mean segment length in one step, or velocities that
// would (the rule the scenario reader applies to dt; ice would be skipped otherwise). psi is
// unwrapped to the branch nearest the current heading, so hosts may wrap it into (-pi, pi].
motion_sample simulation::impl::accept_host_state(motion_sample s) const {
    const double v[] = {s.pose.x, s.pose.y, s.pose.psi, s.velocity.u, s.velocity.v, s.velocity.r};
    for (double x : v)
        if (!std::isfinite(x)) throw error(errc::invalid_input, "non-finite pose or velocity");
    if (std::abs(s.pose.psi) > max_host_heading)
        throw error(
            errc::invalid_input,
            fmt::format(
                "psi = {:g} rad is out of range (allowed: |psi| <= {:g} rad; wrap it into (-pi, pi], ihi unwraps it)",
                s.pose.psi, max_host_heading));
    s.pose.psi = state.pose.psi + std::remainder(s.pose.psi - state.pose.psi, 2.0 * units::pi);
    if (m->def().open_water) return s;
    const double seg = m->mean_segment_length();
    const vec::rotation r0(state.pose.psi), r1(s.pose.psi);
    double moved = 0.0;
    for (const vec2& b : m->waterline()) {
        const vec2 to = r1.place(s.pose.x, s.pose.y, b), from = r0.place(state.pose.x, state.pose.y, b);
        moved = std::max(moved, std::hypot(to.x - from.x, to.y - from.y));
    }
    if (moved > seg)
        throw error(errc::invalid_input, fmt::format("the hull would move {:.4g} m in one step (from x = {:g}, y = "
                                                     "{:g}, psi = {:g} to x = {:g}, y = {:g}, psi = {:g}), "
                                                     "more than one segment ({:.4g} m; allowed: at most one segment "
                                                     "per step of dt = {:g} s): set the state every "
                                                     "step, or create a new simulation to place the ship elsewhere",
                                                     moved, state.pose.x, state.pose.y, state.pose.psi, s.pose.x,
                                                     s.pose.y, s.pose.psi, seg, m->dt()));
    const double per_step = hull_speed_bound(s.velocity) * m->dt();
    if (per_step > seg)
        throw error(
            errc::invalid_input,
            fmt::format("the velocities (u = {:g}, v = {:g} m/s, r = {:g} rad/s) move the hull {:.4g} m per step, more "
                        "than one segment "
                        "({:.4g} m; allowed: at most one segment per step): use a model with dt below {:.3g} s",
                        s.velocity.u, s.velocity.v, s.velocity.r, per_step, seg, seg / hull_speed_bound(s.velocity)));
    return s;
}

// Upper bound of the speed of any hull point [m/s].
double simulation::impl::hull_speed_bound(const twist& nu) const {
    const double half_len = 0.5 * (m->x_fore() - m->x_aft());
    return std::hypot(std::abs(nu.u) + std::abs(nu.r) * 0.5 * m->max_beam(),
                      std::abs(nu.v) + std::abs(nu.r) * half_len);
}

bool simulation::impl::cusp_cycle() const { return m->options().breaking_process == breaking_process_kind::cusp_cycle; }

double simulation::impl::time_now() const { return static_cast<double>(k) * m->dt(); }

// Pieces outside by less than this (< the contact tolerance) are neither contact nor absorbed:
// re-entering its own channel, the hull's sub-micrometre overlaps with the scalloped walls
// would otherwise add wall vertices lap after lap. -1: any depth.
double simulation::impl::absorb_tol() const {
    return m->options().absorb_tolerance > 0.0 ? m->options().absorb_tolerance * mc->tol : -1.0;
}

// Penetrations are measured (and recorded) up to one segment length, plus the update
// excess where the floor acts.
double simulation::impl::penetration_cap() const { return m->mean_segment_length() + mc->update_excess; }

simulation::simulation(std::shared_ptr<const model> m, std::shared_ptr<const motion> mo) {
    if (!m) throw error(errc::invalid_input, "simulation: null model");
    if (!mo) throw error(errc::invalid_input, "simulation: null motion");
    const motion_sample s0 = mo->sample(0.0);
    impl_ = std::make_unique<impl>(std::move(m), std::move(mo), s0);
}

simulation::simulation(std::shared_ptr<const model> m, motion_sample initial) {
    if (!m) throw error(errc::invalid_input, "simulation: null model");
    impl_ = std::make_unique<impl>(std::move(m), nullptr, initial);
}

simulation::simulation(std::shared_ptr<const model> m, motion_sample initial, actuator_state actuators,
                       std::shared_ptr<const control_law> law) {
    if (!m) throw error(errc::invalid_input, "simulation: null model");
    if (!m->dynamics()) throw error(errc::invalid_input, "simulation: a free manoeuvre needs ship dynamics ([ship] dynamics = FILE)");
    impl_ = std::make_unique<impl>(std::move(m), nullptr, initial);
    impl_->free_mode = true;
    impl_->law = std::move(law);
    impl_->act = actuators;
    impl_->hyd = impl_->m->dynamics()->forces(initial.velocity, actuators.rudder, actuators.propeller_rate);
}

simulation::~simulation() = default;
simulation::simulation(simulation&&) noexcept = default;
simulation& simulation::operator=(simulation&&) noexcept = default;

void simulation::step() { impl_->step(); }
void simulation::set_ship_state(const motion_sample& s) {
    if (impl_->mo) throw error(errc::illegal_state, "this simulation follows a prescribed motion (no host state)");
    if (impl_->free_mode) throw error(errc::illegal_state, "this simulation is a free manoeuvre (set the controls instead)");
    impl_->pending = impl_->accept_host_state(s);
    impl_->pending_set = true;
}
void simulation::set_ice(const ice_def& ice) {
    if (impl_->m->def().open_water) throw error(errc::illegal_state, "the model is open water (no ice to change)");
    validate_ice(ice, "ice", impl_->m->def().hull.scale);
    impl_->ice_now = complete_ice(ice, impl_->m->def().hull.scale);
    impl_->modules.ice = forces::make_ice_constants(impl_->ice_now);
}
const ice_def& simulation::ice() const noexcept { return impl_->ice_now; }
void simulation::set_ice_drift(double vx, double vy) {
    if (impl_->m->def().open_water) throw error(errc::illegal_state, "the model is open water (no ice to drift)");
    if (!std::isfinite(vx) || !std::isfinite(vy) || std::hypot(vx, vy) > 20.0)
        throw error(errc::invalid_input, fmt::format("set_ice_drift: ({:g}, {:g}) m/s (allowed: finite, speed <= 20 m/s)", vx, vy));
    impl_->drift_d0 = impl_->drift_off;  // continuous: the ice is where it is now, and moves on at v
    impl_->drift_t0 = impl_->time_now();
    impl_->drift_v = {vx, vy};
    impl_->drift_host = true;
}
vec2 simulation::ice_drift() const noexcept { return impl_->drift_vel; }
vec2 simulation::ice_drift_offset() const noexcept { return impl_->drift_off; }
void simulation::set_controls(const controls& c) {
    if (!impl_->free_mode) throw error(errc::illegal_state, "not a free manoeuvre (only a free manoeuvre has controls)");
    if (impl_->law) throw error(errc::illegal_state, "this simulation follows a control law (no host controls)");
    if (!std::isfinite(c.rudder) || !std::isfinite(c.propeller_rate)) throw error(errc::invalid_input, "non-finite order");
    impl_->act.order = c;
}
const actuator_state& simulation::actuators() const noexcept { return impl_->act; }
const hydro_breakdown& simulation::hydro() const noexcept { return impl_->hyd; }
double simulation::applied_ice_fraction() const noexcept { return impl_->ice_applied; }
bool simulation::is_free() const noexcept { return impl_->free_mode; }
std::int64_t simulation::step_index() const noexcept { return impl_->k; }
double simulation::time() const noexcept { return static_cast<double>(impl_->k) * impl_->m->dt(); }
const motion_sample& simulation::state() const noexcept { return impl_->state; }
const force_breakdown& simulation::forces() const noexcept { return impl_->f; }
const std::vector<segment_load>& simulation::segment_loads() const noexcept { return impl_->loads; }
const contact_summary& simulation::contact() const noexcept { return impl_->contact; }
const contact_ice& simulation::contact_ice_met() const noexcept { return impl_->ice_met; }
ice_def simulation::ice_at(double x, double y) const {
    if (!std::isfinite(x) || !std::isfinite(y))
        throw error(errc::invalid_input, fmt::format("ice_at: ({:g}, {:g}) is not a finite point", x, y));
    return impl_->ice_in_frame({x - impl_->drift_off.x, y - impl_->drift_off.y});
}
const std::vector<breaking_event>& simulation::breaking_events() const noexcept { return impl_->events; }
namespace {
// Polygons of the ice frame moved by the ice's offset into the earth frame.
std::vector<polygon_with_holes> shifted(std::vector<polygon_with_holes> polys, const vec2& by) {
    if (by.x == 0.0 && by.y == 0.0) return polys;
    auto move = [&](ring& r) {
        for (vec2& p : r) p = {p.x + by.x, p.y + by.y};
    };
    for (polygon_with_holes& p : polys) {
        move(p.outer);
        for (ring& h : p.holes) move(h);
    }
    return polys;
}
}  // namespace

std::vector<polygon_with_holes> simulation::channel() const { return shifted(impl_->channel.view(), impl_->drift_off); }
std::vector<polygon_with_holes> simulation::channel_near(double x, double y, double radius) const {
    if (!std::isfinite(x) || !std::isfinite(y) || !(radius >= 0.0) || !std::isfinite(radius))
        throw error(errc::invalid_input, fmt::format("channel_near: x = {:g}, y = {:g}, radius = {:g} (allowed: finite, radius >= 0 m)", x, y, radius));
    std::vector<polygon_with_holes> out;
    const auto& tiles = impl_->channel.tiles();
    const double xi = x - impl_->drift_off.x, yi = y - impl_->drift_off.y;  // in the ice frame
    for (geometry::tile_key k : impl_->channel.tiles_over(xi - radius, xi + radius, yi - radius, yi + radius)) {
        const auto it = tiles.find(k);
        if (it != tiles.end()) out.insert(out.end(), it->second.begin(), it->second.end());
    }
    return shifted(std::move(out), impl_->drift_off);
}
double simulation::channel_area() const { return impl_->channel.area(); }
std::int64_t simulation::channel_updates() const noexcept { return impl_->updates; }
const model& simulation::get_model() const noexcept { return *impl_->m; }
std::size_t simulation::channel_vertex_count() const noexcept { return impl_->channel.vertex_count(); }
warning_counts simulation::warnings() const noexcept {
    warning_counts w = impl_->warned;
    w.count[static_cast<int>(warning::exact_union_fallback)] = impl_->channel.exact_fallbacks();
    return w;
}

}  // namespace ihi
