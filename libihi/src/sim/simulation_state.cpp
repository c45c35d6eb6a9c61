// Save and restore: the simulation state written and read back (simulation::save_state,
// serialize, deserialize_state, restore_state; docs/architecture.md §4).
#include "sim/simulation_impl.hpp"

namespace ihi {

// The simulation state, explicitly: what serialize() writes and deserialize_state() reads.
// Everything else is the model's, or derived (waterline in the earth frame, the edge index,
// the ice constants), or per-step scratch.
void simulation::impl::write(byte_writer& w) const {
    w.put(state_magic);
    w.put(state_format);
    const std::string version = library_version();
    w.put<std::uint64_t>(version.size());
    for (char c : version) w.put(c);
    w.put(model_fingerprint(*m));
    w.put(static_cast<std::uint8_t>(free_mode ? 3 : mo ? 1 : 2));
    w.put(k);
    w.put(updates);
    w.put(pending_set);
    w.put(poisoned);
    w.put(state);
    w.put(pending);
    w.put(act);
    w.put(hyd);
    w.put(ice_applied);
    w.put(drift_host), w.put(drift_t0), w.put(drift_d0), w.put(drift_v);
    add_ice(w, ice_now);
    w.put(f);
    w.put(contact);
    w.put<std::uint64_t>(loads.size());
    for (const segment_load& l : loads) {
        w.put(l.contact_length), w.put(l.penetration), w.put(l.contact_area), w.put(l.normal_speed);
        w.put(static_cast<std::uint8_t>(l.mode));
        w.put(l.breaking_normal_force), w.put(l.clearing_normal_force), w.put(l.buoyancy_force);
        w.put(l.breaking), w.put(l.clearing), w.put(l.buoyancy);
    }
    w.put_ring(wl_at_update);
    const auto& tiles = channel.tiles();
    w.put<std::uint64_t>(tiles.size());
    for (const auto& [key, polys] : tiles) {
        w.put(key);
        w.put<std::uint64_t>(polys.size());
        for (const polygon_with_holes& p : polys) {
            w.put_ring(p.outer);
            w.put<std::uint64_t>(p.holes.size());
            for (const ring& h : p.holes) w.put_ring(h);
        }
    }
    w.put(channel.fast_unions());
    w.put(channel.exact_fallbacks());
    w.put(n_events);
    w.put<std::uint64_t>(events.size());
    for (const breaking_event& e : events) {
        for (double v :
             {e.time, e.at.x, e.at.y, e.at_body.x, e.at_body.y, e.radius, e.angle, e.force, e.contact_length})
            w.put(v);
        w.put(static_cast<std::uint8_t>(e.mode));
    }
    w.put<std::uint64_t>(pieces.size());
    for (const forces::broken_piece& b : pieces) w.put(b);
    w.put(warned);
}

// Reads what write() wrote over this (a copy of the target simulation's impl).
void simulation::impl::read(byte_reader& r) {
    auto bad = [](const std::string& what) { throw error(errc::invalid_input, "saved state: " + what); };
    if (r.get<std::uint32_t>() != state_magic) bad("not an ihi simulation state");
    if (const auto fmt_v = r.get<std::uint32_t>(); fmt_v < oldest_state_format || fmt_v > state_format)
        bad(fmt::format("state format {} (this library reads formats {} to {})", fmt_v, oldest_state_format,
                        state_format));
    std::string version(r.count(1), '\0');
    for (char& c : version) c = r.get<char>();
    if (version != library_version())
        bad(fmt::format("the state was written by ihi {} (this is ihi {})", version, library_version()));
    if (r.get<std::uint64_t>() != model_fingerprint(*m))
        bad("the state belongs to another model (dt, hull, ice or options differ)");
    const auto mode = r.get<std::uint8_t>();
    if (mode != (free_mode ? 3 : mo ? 1 : 2))
        bad(fmt::format("the state is of mode {}, this simulation of mode {}", int(mode), free_mode ? 3 : mo ? 1 : 2));
    k = r.get<std::int64_t>();
    updates = r.get<std::int64_t>();
    pending_set = r.get<bool>();
    poisoned = r.get<bool>();
    state = r.get<motion_sample>();
    pending = r.get<motion_sample>();
    act = r.get<actuator_state>();
    hyd = r.get<hydro_breakdown>();
    ice_applied = r.get<double>();
    drift_host = r.get<bool>(), drift_t0 = r.get<double>(), drift_d0 = r.get<vec2>(), drift_v = r.get<vec2>();
    for (double* v :
         {&ice_now.thickness, &ice_now.flexural_strength, &ice_now.crushing_strength, &ice_now.shear_strength,
          &ice_now.elastic_modulus, &ice_now.poisson, &ice_now.density, &ice_now.water_density, &ice_now.friction})
        *v = r.get<double>();
    const auto preset_byte = r.get<std::uint8_t>();
    const unsigned preset = preset_byte & 0x0Fu, condition = preset_byte >> 4;
    if (preset > 2) bad("the state is corrupt (ice preset)");
    if (condition > 1) bad("the state is corrupt (ice condition)");
    ice_now.preset = static_cast<ice_preset>(preset);
    ice_now.condition = static_cast<ice_condition>(condition);
    ice_now.presawn_piece_length = ice_now.presawn_lane_width = ice_now.presawn_kerf = 0.0;
    if (ice_now.condition != ice_condition::level)
        for (double* v : {&ice_now.presawn_piece_length, &ice_now.presawn_lane_width, &ice_now.presawn_kerf})
            *v = r.get<double>();
    validate_ice(ice_now, "saved state: ice", m->def().hull.scale);
    modules.ice = forces::make_ice_constants(ice_now);
    f = r.get<force_breakdown>();
    contact = r.get<contact_summary>();
    if (r.count(1) != loads.size()) bad("the state has another number of waterline segments");
    for (segment_load& l : loads) {
        l.contact_length = r.get<double>(), l.penetration = r.get<double>(), l.contact_area = r.get<double>(),
        l.normal_speed = r.get<double>();
        const auto md = r.get<std::uint8_t>();
        if (md > 3) bad("the state is corrupt (failure mode)");
        l.mode = static_cast<failure_mode>(md);
        l.breaking_normal_force = r.get<double>(), l.clearing_normal_force = r.get<double>(),
        l.buoyancy_force = r.get<double>();
        l.breaking = r.get<generalized_force>(), l.clearing = r.get<generalized_force>(),
        l.buoyancy = r.get<generalized_force>();
    }
    wl_at_update = r.get_ring();
    if (wl_at_update.size() != m->waterline().size()) bad("the state has another waterline");
    std::map<geometry::tile_key, std::vector<polygon_with_holes>> tiles;
    const std::size_t n_tiles = r.count(sizeof(geometry::tile_key) + sizeof(std::uint64_t));
    for (std::size_t i = 0; i < n_tiles; ++i) {
        const auto key = r.get<geometry::tile_key>();
        auto& polys = tiles[key];
        polys.resize(r.count(2 * sizeof(std::uint64_t)));
        for (polygon_with_holes& p : polys) {
            p.outer = r.get_ring();
            p.holes.resize(r.count(sizeof(std::uint64_t)));
            for (ring& h : p.holes) h = r.get_ring();
        }
    }
    const auto fast = r.get<std::int64_t>(), exact = r.get<std::int64_t>();
    n_events = r.get<std::uint64_t>();
    events.resize(r.count(9 * sizeof(double) + 1));
    for (breaking_event& e : events) {
        for (double* v :
             {&e.time, &e.at.x, &e.at.y, &e.at_body.x, &e.at_body.y, &e.radius, &e.angle, &e.force, &e.contact_length})
            *v = r.get<double>();
        const auto md = r.get<std::uint8_t>();
        if (md > static_cast<int>(failure_mode::sliding)) bad("the state is corrupt (event mode)");
        e.mode = static_cast<failure_mode>(md);
    }
    pieces.resize(r.count(sizeof(forces::broken_piece)));
    for (forces::broken_piece& b : pieces) {
        b = r.get<forces::broken_piece>();
        if (b.ice > mc->region_ice.size()) bad("the state is corrupt (the ice of a broken piece)");
    }
    warned = r.get<warning_counts>();
    if (r.left != 0) bad("the state is corrupt (trailing bytes)");
    channel.restore(std::move(tiles), fast, exact);
    edges.update(channel.tiles(), channel.tile_size(), nullptr, channel.tile_origin());
    place_in_ice();
    place_waterline();
}

struct simulation_state::data {
    simulation::impl state;
};

simulation_state::simulation_state() = default;
std::int64_t simulation_state::step_index() const noexcept { return d_ ? d_->state.k : 0; }
bool simulation_state::empty() const noexcept { return !d_; }

simulation_state simulation::save_state() const {
    simulation_state s;
    s.d_ = std::make_shared<const simulation_state::data>(simulation_state::data{*impl_});
    return s;
}

std::vector<std::uint8_t> simulation_state::serialize() const {
    if (!d_) throw error(errc::illegal_state, "empty state");
    byte_writer w;
    d_->state.write(w);
    return std::move(w.out);
}

simulation_state simulation::deserialize_state(const std::uint8_t* data, std::size_t size) const {
    if (!data && size > 0) throw error(errc::invalid_input, "saved state: null data");
    auto d = std::make_shared<simulation_state::data>(simulation_state::data{*impl_});
    byte_reader r{data, size};
    d->state.read(r);
    simulation_state s;
    s.d_ = std::move(d);
    return s;
}

void simulation::restore_state(const simulation_state& s) {
    if (!s.d_) throw error(errc::invalid_input, "empty state");
    const impl& src = s.d_->state;
    if (src.m != impl_->m || src.mo != impl_->mo || src.law != impl_->law || src.free_mode != impl_->free_mode)
        throw error(errc::invalid_input, "the state belongs to a simulation of another model or motion");
    impl_ = std::make_unique<impl>(src);
}

}  // namespace ihi
