// Scenario files (docs/architecture.md §5). Every key is checked; unknown keys are errors.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include <fmt/format.h>

#include "geometry/channel.hpp"
#include "ihi/error.hpp"
#include "ihi/options.hpp"
#include "ihi/scenario.hpp"
#include "ihi/units.hpp"
#include "io/names.hpp"
#include "io/toml_reader.hpp"

namespace fs = std::filesystem;

namespace ihi {
namespace {

template <class E>
void read_choice(io::table_reader& t, const char* key, const io::choice_list<E>& list, E& target) {
    if (auto v = t.optional_choice(key, io::names(list))) target = io::value_of(list, *v);
}

// [options]: every key of the table of options (ihi/options.hpp), with its range.
void read_options(io::table_reader& t, model_options& o) {
    for (const option_info& d : model_option_table()) {
        const io::range r{d.lo, d.hi, d.lo_open, d.hi_open};
        switch (d.kind) {
            case option_kind::flag:
                if (auto b = t.optional_bool(d.key)) d.set(o, *b ? 1.0 : 0.0);
                break;
            case option_kind::number:
                if (auto x = t.optional_number(d.key, r)) d.set(o, *x);
                break;
            case option_kind::angle:
                if (auto a = t.optional_angle(d.key, r)) d.set(o, *a);
                break;
            case option_kind::integer:
                if (auto n = t.optional_integer(d.key, static_cast<long long>(d.lo), static_cast<long long>(d.hi)))
                    d.set(o, static_cast<double>(*n));
                break;
            case option_kind::choice:
                if (auto c = t.optional_choice(d.key, d.choices))
                    d.set(o, static_cast<double>(std::find(d.choices.begin(), d.choices.end(), *c) - d.choices.begin()));
                break;
        }
    }
    t.finish();
}

// Whether the ray p + t d (t >= 0) meets a segment of the polyline.
bool ray_meets_polyline(const vec2& p, const vec2& d, const std::vector<vec2>& e) {
    for (std::size_t i = 0; i + 1 < e.size(); ++i) {
        const vec2 a = e[i], b = e[i + 1];
        const double ex = b.x - a.x, ey = b.y - a.y, wx = a.x - p.x, wy = a.y - p.y;
        const double den = d.x * ey - d.y * ex;  // cross(d, e)
        if (den == 0.0) {
            // Parallel: on the ray's line and ahead of p.
            if (d.x * wy - d.y * wx == 0.0 && (wx * d.x + wy * d.y >= 0.0 || (b.x - p.x) * d.x + (b.y - p.y) * d.y >= 0.0))
                return true;
            continue;
        }
        const double t = (wx * ey - wy * ex) / den, u = (wx * d.y - wy * d.x) / den;
        if (t >= 0.0 && u >= 0.0 && u <= 1.0) return true;
    }
    return false;
}

// polygon_m = [[x, y], ...]: a simple polygon in metres, earth frame (checked by make_model).
// [[x, y], ...] as points; empty if the node is not such an array.
std::vector<vec2> points_of(const toml::node* node) {
    const toml::array* a = node ? node->as_array() : nullptr;
    std::vector<vec2> pts;
    if (!a) return pts;
    for (const toml::node& n : *a) {
        const toml::array* q = n.as_array();
        if (!q || q->size() != 2 || !(*q)[0].is_number() || !(*q)[1].is_number()) return {};
        pts.push_back({(*q)[0].value<double>().value_or(0.0), (*q)[1].value<double>().value_or(0.0)});
    }
    return pts;
}

ring read_polygon_m(io::table_reader& w) {
    const toml::node* poly = w.raw().get("polygon_m");
    const ring region = points_of(poly);
    if (region.size() < 3) {
        const std::string what = "expected [[x, y], ...] in metres (earth frame), three points or more";
        if (poly) w.fail_node(*poly, "polygon_m", what);
        w.fail("polygon_m", "missing: " + what);
    }
    w.optional_array("polygon_m");
    return region;
}

// The condition of the sheet and the pre-sawn pieces (docs/model.md §3.11), in [ice] and in a region.
void read_condition(io::table_reader& t, ice_def& ice) {
    read_choice(t, "condition", io::ice_condition_names(), ice.condition);
    const bool presawn = ice.condition == ice_condition::pre_sawn;
    for (const auto& [key, target] : {std::pair<const char*, double*>{"presawn_piece_length_m", &ice.presawn_piece_length},
                                      {"presawn_lane_width_m", &ice.presawn_lane_width},
                                      {"presawn_kerf_m", &ice.presawn_kerf}}) {
        const toml::node* n = t.raw().get(key);
        if (n && !presawn) t.fail_node(*n, key, "given for level ice (allowed: with condition = \"pre_sawn\" only)");
        if (!presawn) {
            *target = 0.0;
            continue;
        }
        *target = t.number_or(key, {0.0, std::string(key) == "presawn_kerf_m" ? 10.0 : 1000.0}, *target);
    }
}

void read_ice(io::table_reader& t, ice_def& ice, bool& open_water, double hull_scale) {
    if (auto ow = t.optional_bool("open_water"); ow && *ow) {
        open_water = true;
        t.finish();  // no other ice key is meaningful (and any other is reported as unknown)
        return;
    }
    read_choice(t, "preset", io::ice_preset_names(), ice.preset);
    ice.thickness = t.number_or("thickness", {0.0, 5.0, true}, ice.thickness);
    ice.flexural_strength = t.number_or("flexural_strength", {0.0, 2e6, true}, ice.flexural_strength);
    ice.crushing_strength = t.number_or("crushing_strength", {0.0, 20e6, true}, 0.0);
    ice.shear_strength = t.number_or("shear_strength", {0.0, 5e6, true}, 0.0);
    ice.elastic_modulus = t.number_or("elastic_modulus", {0.0, 20e9, true}, 0.0);
    ice.poisson = t.number_or("poisson", {0.0, 0.5, false, true}, ice.poisson);
    ice.water_density = t.number_or("water_density", {950.0, 1100.0}, ice.water_density);
    // Not given: the hull's water (1000 kg/m^3 for a model, sea water 1025 at full scale).
    const double rho_w = ice.water_density > 0.0 ? ice.water_density : water_density_for_scale(hull_scale);
    ice.density = t.number_or("density", {700.0, rho_w, false, true}, ice.density);
    ice.friction = t.number_or("friction", {0.0, 1.0}, ice.friction);
    read_condition(t, ice);
    t.finish();
}

const std::vector<std::string> motion_types{"straight", "backing", "constant_radius", "pure_sway", "pure_yaw", "star", "table", "sequence", "stationary"};
const std::vector<std::string> free_types{"turning_circle", "zigzag", "self_propelled", "controls"};

// A free manoeuvre from the [manoeuvre] table: control law and start.
free_run read_free(io::table_reader& t, const std::string& type, const fs::path& base, const model_def& md, pose start) {
    if (!md.dynamics) t.fail("type", fmt::format("'{}' is a free manoeuvre and needs [ship] dynamics = FILE (hulls/README.md)", type));
    const ship_dynamics dy(*md.dynamics, md.hull);
    auto v = t.optional_number("speed", {0.0, 20.0});
    auto kn = t.optional_number("speed_kn", {0.0, 40.0});
    if (v && kn) t.fail_node(*t.raw().get("speed_kn"), "speed_kn", "speed given twice (speed and speed_kn); keep one");
    const bool needs_speed = type == "turning_circle" || type == "zigzag";
    if (needs_speed && !v && !kn) t.fail("speed", "missing required key: the approach speed (allowed: (0, 20] m/s, or speed_kn)");
    const double U0 = v ? *v : (kn ? units::kn_to_mps(*kn) : 0.0);
    if (needs_speed && !(U0 > 0.0)) t.fail_node(*t.raw().get(v ? "speed" : "speed_kn"), v ? "speed" : "speed_kn", "the approach speed must be > 0");
    // Propeller order: rpm, or the self-propulsion point at the approach speed (open water).
    double n = 0.0;
    if (auto rpm = t.optional_number("rpm", {-1e5, 1e5})) {
        n = *rpm / 60.0;
    } else if (type == "self_propelled") {
        t.fail("rpm", "missing required key (allowed: propeller revolutions per minute at the scale of the run)");
    } else if (type != "controls") {
        if (md.dynamics->propellers.empty()) t.fail("rpm", "the ship has no propeller");
        try {
            n = dy.self_propulsion_rate(U0);
        } catch (const error& e) {
            t.fail("rpm", std::string("not given, and the self-propulsion point cannot be found: ") + e.what());
        }
    }
    free_run fr;
    fr.initial.pose = start;
    fr.initial.velocity = {U0, 0.0, 0.0};
    if (type == "turning_circle") {
        const double d = t.optional_angle("rudder", {-90.0, 90.0}).value_or(units::deg_to_rad(35.0));
        fr.law = make_turning_circle(d, t.number_or("t_execute", {0.0, 1e6}, 0.0), n);
    } else if (type == "zigzag") {
        const auto d = t.optional_angle("rudder", {-90.0, 90.0});
        if (!d) t.fail("rudder_deg", "missing required key (allowed: [-90, 90] deg, + = starboard first)");
        if (*d == 0.0) {
            const toml::node* rn = t.raw().get("rudder_deg") ? t.raw().get("rudder_deg") : t.raw().get("rudder_rad");
            t.fail_node(*rn, "rudder_deg", "0 deg (allowed: non-zero)");
        }
        const double sw = t.optional_angle("switch_heading", {0.0, 90.0, true, true}).value_or(std::abs(*d));
        fr.law = make_zigzag(*d, sw, t.number_or("t_execute", {0.0, 1e6}, 0.0), n, start.psi);
    } else if (type == "self_propelled") {
        const double d = t.optional_angle("rudder", {-90.0, 90.0}).value_or(0.0);
        fr.law = make_fixed_controls({d, n});
    } else {  // controls
        fr.law = load_control_table(io::input_file(t, "file", base.string()));
        n = fr.law->command(0.0, fr.initial, {}).propeller_rate;
    }
    fr.actuators.propeller_rate = n;
    fr.actuators.order = {0.0, n};
    t.finish();
    return fr;
}

// One manoeuvre (or one leg of a sequence) from its table. Checks every key.
std::shared_ptr<const motion> read_motion(io::table_reader& t, const fs::path& base, pose start) {
    const auto type_opt = t.optional_choice("type", motion_types);
    if (!type_opt) t.fail("type", "missing required key (allowed: straight, backing, constant_radius, pure_sway, pure_yaw, star, table, sequence)");
    const std::string type = *type_opt;
    auto speed = [&]() {
        auto v = t.optional_number("speed", {0.0, 20.0, true});
        auto kn = t.optional_number("speed_kn", {0.0, 40.0, true});
        if (v && kn) t.fail_node(*t.raw().get("speed_kn"), "speed_kn", "speed given twice (speed and speed_kn); keep one");
        if (!v && !kn) t.fail("speed", "missing required key (allowed: (0, 20] m/s, or speed_kn)");
        return v ? *v : units::kn_to_mps(*kn);
    };
    // Errors of the motion builders carry the key "manoeuvre.KEY": report them at KEY.
    auto guarded = [&](const char* key, auto make) {
        try {
            return make();
        } catch (const error& e) {
            std::string k = key, msg = e.what();
            const std::string prefix = "manoeuvre.";
            if (e.key().rfind(prefix, 0) == 0) {
                k = e.key().substr(prefix.size());
                msg = (e.row() > 0 ? fmt::format("row {}: ", e.row()) : std::string()) + e.problem();
            }
            if (const toml::node* n = t.raw().get(k)) t.fail_node(*n, k, msg);
            t.fail(k, msg);
        }
    };
    std::shared_ptr<const motion> m;
    if (type == "straight" || type == "backing") {
        const double V = speed();
        m = type == "straight" ? make_straight(V, start) : make_backing(V, start);
    } else if (type == "constant_radius") {
        const double V = speed();
        const double R = t.number("radius", {0.0, 1e6, true});
        const double drift = t.optional_angle("drift", {-89.0, 89.0}).value_or(0.0);
        const std::string dir = t.optional_choice("turn", {"starboard", "port"}).value_or("starboard");
        m = make_constant_radius(V, R, drift, dir == "port" ? turn_direction::port : turn_direction::starboard, start);
    } else if (type == "pure_sway" || type == "pure_yaw") {
        const double V = speed();
        const double A = t.number("amplitude", {0.0, 1e4});
        const double T = t.number("period", {0.0, 1e6, true});
        m = type == "pure_sway" ? make_pure_sway(V, A, T, start) : make_pure_yaw(V, A, T, start);
    } else if (type == "star") {
        star_def d;
        d.speed = speed();
        d.leg_duration = t.number("leg_duration", {0.0, 1e6, true});
        d.ramp = t.number_or("ramp", {0.0, 1e6, true}, d.ramp);
        d.turn_duration = t.number_or("turn_duration", {0.0, 1e6, true}, d.turn_duration);
        d.heading_change = t.optional_angle("heading_change", {-360.0, 360.0}).value_or(d.heading_change);
        d.legs = static_cast<int>(t.optional_integer("legs", 1, 1000).value_or(d.legs));
        m = guarded("ramp", [&] { return make_star(d, start); });
    } else if (type == "table") {
        m = load_motion_table(io::input_file(t, "file", base.string()), start);
    } else if (type == "stationary") {
        m = make_stationary(start);
    } else {  // sequence
        const toml::array* legs = t.optional_array("leg");
        if (!legs || legs->empty()) t.fail("leg", "missing [[manoeuvre.leg]] tables (allowed: one or more legs)");
        std::vector<motion_leg> out;
        t.for_each_table("leg", [&](io::table_reader& leg) {
            motion_leg l;
            l.duration = leg.number("duration", {0.0, 1e7, true});
            l.transition = leg.number_or("transition", {0.0, 1e6}, 0.0);
            l.leg = read_motion(leg, base, pose{});
            out.push_back(l);
        });
        m = guarded("leg", [&] { return make_sequence(std::move(out), start); });
    }
    t.finish();
    return m;
}

}  // namespace

namespace {

// Parses one TOML value written as text ("0.04", "\"port\"", "true") into {v = VALUE}; its source
// names the override, so that an error in it reads `SCENARIO (override KEY = VALUE): KEY: problem`.
toml::table parse_override_value(const std::string& path, const std::string& key, const std::string& value) {
    const std::string origin = fmt::format("{} (override {} = {})", path, key, value);
    toml::table t;
    try {
        t = toml::parse("v = " + value, origin);
    } catch (const toml::parse_error& e) {
        throw error(errc::invalid_input, fmt::format("{}: {}: not a TOML value: {}", origin, key, e.description()));
    }
    if (!t.get("v") || t.size() != 1) throw error(errc::invalid_input, fmt::format("{}: {}: not a single TOML value", origin, key));
    return t;
}

// Sets the dotted `key` of `root` to the TOML value text `value` (creating missing tables).
void apply_override(toml::table& root, const std::string& path, const std::string& key, const std::string& value) {
    toml::table* t = &root;
    std::size_t start = 0;
    for (;;) {
        const std::size_t dot = key.find('.', start);
        const std::string part = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
        if (part.empty())
            throw error(errc::invalid_input, fmt::format("{}: override key '{}': empty part (allowed: dotted names such as ice.thickness)", path, key));
        if (dot == std::string::npos) {
            toml::table parsed = parse_override_value(path, key, value);
            // Moved, not copied: a move keeps the node's source (the override's name).
            parsed.get("v")->visit([&](auto& node) { t->insert_or_assign(part, std::move(node)); });
            return;
        }
        toml::node* n = t->get(part);
        if (!n) n = t->insert_or_assign(part, toml::table{}).first->second.as_table();
        if (!n->is_table())
            throw error(errc::invalid_input, fmt::format("{}: override key '{}': '{}' is not a table in the scenario", path, key,
                                                         key.substr(0, dot)));
        t = n->as_table();
        start = dot + 1;
    }
}

}  // namespace

scenario load_scenario(const std::string& path) { return load_scenario(path, {}); }

namespace {
scenario read_scenario(const std::string& path, const std::vector<std::pair<std::string, std::string>>& overrides);

// The node of a dotted key with 1-based array indices ("ice_field.region[2].polygon_m") in
// `root`, or the deepest node on its way that exists (null if not even the first part does).
const toml::node* node_of(const toml::table& root, const std::string& key) {
    const toml::node* at = &root;
    const toml::node* found = nullptr;
    std::size_t start = 0;
    while (start <= key.size()) {
        const std::size_t dot = key.find('.', start);
        std::string part = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
        long index = 0;
        if (const std::size_t b = part.find('['); b != std::string::npos && part.back() == ']') {
            index = std::strtol(part.c_str() + b + 1, nullptr, 10);
            part = part.substr(0, b);
        }
        const toml::table* t = at->as_table();
        const toml::node* next = t ? t->get(part) : nullptr;
        if (next && index > 0) {
            const toml::array* a = next->as_array();
            next = a && index <= static_cast<long>(a->size()) ? a->get(static_cast<std::size_t>(index - 1)) : nullptr;
        }
        if (!next) return found;
        found = at = next;
        if (dot == std::string::npos) break;
        start = dot + 1;
    }
    return found;
}

// Distance from p to the polygon `r` (0 inside).
double distance_to_ring(const std::vector<vec2>& r, vec2 p) {
    double best = 1e300;
    for (std::size_t i = 0, j = r.size() - 1; i < r.size(); j = i++) {
        const vec2 a = r[j], b = r[i];
        const double ex = b.x - a.x, ey = b.y - a.y, l2 = ex * ex + ey * ey;
        const double t = l2 > 0.0 ? std::clamp(((p.x - a.x) * ex + (p.y - a.y) * ey) / l2, 0.0, 1.0) : 0.0;
        best = std::min(best, std::hypot(a.x + t * ex - p.x, a.y + t * ey - p.y));
    }
    return geometry::ring_contains(r, p) ? 0.0 : best;
}

// A region of ice that the prescribed track never brings the hull near (within one waterline
// length of its centre of mass, at 1024 instants) is almost always a mistake (a polygon in the
// wrong frame or units): a warning, not an error. Drifting ice and free runs are not checked.
void warn_unreached_regions(scenario& s, const toml::table& root) {
    if (!s.manoeuvre || !s.model.ice_drift.empty() || s.model.ice_regions.empty()) return;
    const double reach = s.model.hull.length;
    std::vector<vec2> track;
    for (int i = 0; i <= 1024; ++i) {
        const pose q = s.manoeuvre->sample(s.duration * i / 1024.0).pose;
        track.push_back({q.x, q.y});
    }
    for (std::size_t k = 0; k < s.model.ice_regions.size(); ++k) {
        double nearest = 1e300;
        for (const vec2& p : track) nearest = std::min(nearest, distance_to_ring(s.model.ice_regions[k].polygon, p));
        if (nearest <= reach) continue;
        const std::string key = fmt::format("ice_field.region[{}].polygon_m", k + 1);
        const toml::node* n = node_of(root, key);
        s.warnings.emplace_back(
            "region_not_reached",
            fmt::format(
                "{}{}: {}: the track never comes within {:.3g} m of this region (nearest {:.4g} m, one waterline "
                "length is {:.3g} m): its ice is never met (check the polygon's frame and units: earth frame, metres)",
                s.path, n ? fmt::format(":{}", n->source().begin.line) : std::string(), key, reach, nearest, reach));
    }
}

// A model check's error "model: KEY: problem" (or "model: KEY overlaps ...") reported at KEY's
// own line in the scenario file; an error that names no key of the file at `fallback`.
[[noreturn]] void fail_model_error(const std::string& path, const toml::table& root, const error& e,
                                   const toml::source_region& fallback, const std::string& fallback_key) {
    const std::string what = e.what();
    const std::string prefix = "model: ";
    if (what.compare(0, prefix.size(), prefix) == 0) {
        const std::string rest = what.substr(prefix.size());
        const std::size_t end = rest.find_first_of(": ");
        const std::string key = rest.substr(0, end);
        if (const toml::node* n = key.find('.') != std::string::npos ? node_of(root, key) : nullptr) {
            const std::string problem =
                end == std::string::npos ? rest : rest.substr(rest[end] == ':' ? end + 2 : end + 1);
            io::fail_at(path, n->source(), key, problem);
        }
    }
    io::fail_at(path, fallback, fallback_key, what);
}
}  // namespace

scenario load_scenario(const std::string& path, const std::vector<std::pair<std::string, std::string>>& overrides) {
    io::input_file_log log;  // every file the scenario names (scenario::input_files)
    scenario s = read_scenario(path, overrides);
    s.input_files = std::move(log.files);
    return s;
}

namespace {

scenario read_scenario(const std::string& path, const std::vector<std::pair<std::string, std::string>>& overrides) {
    toml::table root = io::parse_toml_file(path);
    for (const auto& [key, value] : overrides) apply_override(root, path, key, value);
    io::table_reader r(root, path, "");
    scenario s;
    s.path = path;
    s.name = r.optional_string("name").value_or(fs::path(path).stem().string());
    r.optional_string("description");
    const fs::path base = fs::path(path).parent_path();

    // [ship]
    {
        io::table_reader ship = r.table("ship");
        s.model.hull = load_hull(io::input_file(ship, "hull", base.string()));
        if (ship.raw().get("dynamics")) {
            const fs::path dp = io::input_file(ship, "dynamics", base.string());
            s.model.dynamics = load_dynamics(dp.string());
            try {
                validate_dynamics(*s.model.dynamics, s.model.hull, dp.lexically_normal().string());
            } catch (const error& e) {
                ship.fail_node(*ship.raw().get("dynamics"), "dynamics", e.what());
            }
        }
        ship.finish();
    }
    // [ice]
    if (auto ice = r.optional_table("ice")) read_ice(*ice, s.model.ice, s.model.open_water, s.model.hull.scale);
    // [options]
    if (auto opt = r.optional_table("options")) read_options(*opt, s.model.options);
    // [channel]
    if (auto ch = r.optional_table("channel")) {
        s.model.initial_channel.edge_gap = ch->number_or("edge_gap", {0.0, 1e4}, 0.0);
        s.model.initial_channel.dock_length = ch->number_or("dock_length", {0.0, 1e4}, 0.0);
        s.model.initial_channel.open_water_extent = ch->number_or("open_water_extent", {1.0, 100.0}, 2.0);
        ch->finish();
    }
    bool random_extent_from_track = false;  // [ice_field.random] without extent_m: from the track
    // [ice_field]: the ice's drift (docs/model.md §2.4), constant or a table over time.
    std::optional<toml::source_region> edge_where;  // of ice_field.ice_edge_m, checked against the start below
    if (auto f = r.optional_table("ice_field")) {
        // Every key of the table, read once up front (types checked; unknown keys are listed
        // with these as the allowed ones).
        f->optional_array("drift_velocity_mps");
        f->optional_string("drift_table");
        f->optional_string("channel_file");
        f->optional_array("channel_track_m");
        f->optional_number("channel_width_m", {0.0, 1e4, true});
        f->optional_array("ice_edge_m");
        // What an existing channel holds (docs/model.md §2.5): open water (default) or brash ice.
        const std::string old_channel = f->optional_choice("old_channel", {"open_water", "brash"}).value_or("open_water");
        std::vector<ring>& old_rings = old_channel == "brash" ? s.model.initial_channel.brash : s.model.initial_channel.existing;
        // [[ice_field.open_water]] polygon_m = [[x, y], ...]: leads and polynyas (earth frame), open
        // water from t = 0 like an existing channel (docs/model.md §2.5).
        f->for_each_table("open_water", [&](io::table_reader& w) {
            s.model.initial_channel.existing.push_back(read_polygon_m(w));
            w.finish();
        });
        // [[ice_field.region]] polygon_m = [...] and [ice] keys: level ice of its own there
        // (docs/model.md §2.6); keys not given are those of [ice].
        f->for_each_table("region", [&](io::table_reader& w) {
            ice_region_def reg;
            reg.polygon = read_polygon_m(w);
            reg.ice = s.model.ice;
            ice_def& ice = reg.ice;
            read_choice(w, "preset", io::ice_preset_names(), ice.preset);
            ice.thickness = w.number_or("thickness", {0.0, 5.0, true}, ice.thickness);
            ice.flexural_strength = w.number_or("flexural_strength", {0.0, 2e6, true}, ice.flexural_strength);
            ice.crushing_strength = w.number_or("crushing_strength", {0.0, 20e6, true}, ice.crushing_strength);
            ice.shear_strength = w.number_or("shear_strength", {0.0, 5e6, true}, ice.shear_strength);
            ice.elastic_modulus = w.number_or("elastic_modulus", {0.0, 20e9, true}, ice.elastic_modulus);
            ice.poisson = w.number_or("poisson", {0.0, 0.5, false, true}, ice.poisson);
            ice.density = w.number_or(
                "density",
                {700.0, ice.water_density > 0.0 ? ice.water_density : water_density_for_scale(s.model.hull.scale),
                 false, true},
                ice.density);
            ice.friction = w.number_or("friction", {0.0, 1.0}, ice.friction);
            read_condition(w, ice);
            w.finish();
            s.model.ice_regions.push_back(std::move(reg));
        });
        // [ice_field.grid] file = CSV, interpolation: gridded properties (docs/model.md §2.7).
        if (auto g = f->optional_table("grid")) {
            if (f->raw().get("random")) f->fail_node(*f->raw().get("random"), "random", "given with [ice_field.grid] (allowed: one of them)");
            const std::string file = io::input_file(*g, "file", base.string());
            ice_interpolation interp = ice_interpolation::bilinear;
            if (auto i = g->optional_choice("interpolation", {"bilinear", "nearest"}))
                interp = *i == "nearest" ? ice_interpolation::nearest : ice_interpolation::bilinear;
            g->finish();
            try {
                ice_def bg = s.model.ice;  // the density column's bound: the water the hull floats in
                if (bg.water_density == 0.0) bg.water_density = water_density_for_scale(s.model.hull.scale);
                s.model.ice_grid = load_ice_grid(file, bg);
            } catch (const error& e) {
                if (!e.site().file.empty()) throw;  // names the grid file, line and column
                g->fail_node(*g->raw().get("file"), "file", e.what());
            }
            s.model.ice_grid.interpolation = interp;
        }
        // [ice_field.random]: a seeded random field of thickness and/or flexural strength.
        if (auto rf = f->optional_table("random")) {
            ice_random_field_def& d = s.model.ice_random;
            d.enabled = true;
            d.seed = static_cast<std::uint64_t>(rf->optional_integer("seed", 0, (1LL << 62)).value_or(1));
            d.cell_size = rf->number_or("cell_size_m", {0.0, 1e4, true}, 1.0);
            if (auto i = rf->optional_choice("interpolation", {"nearest", "bilinear"}))
                d.interpolation = *i == "bilinear" ? ice_interpolation::bilinear : ice_interpolation::nearest;
            bool any = false;
            auto prop = [&](const char* key, ice_random_property& p, double max_mean) {
                auto t = rf->optional_table(key);
                if (!t) return;
                any = true;
                p.mean = t->number_or("mean", {0.0, max_mean, true}, 0.0);
                p.std_dev = t->number("std_dev", {0.0, max_mean});
                p.correlation_length = t->number_or("correlation_length_m", {0.0, 1e5}, 0.0);
                t->finish();
            };
            prop("thickness", d.thickness, 5.0);
            prop("flexural_strength", d.flexural_strength, 2e6);
            if (!any)
                rf->fail("thickness",
                         "missing: a random field needs thickness = {...} and/or flexural_strength = {...} (keys mean, "
                         "std_dev, correlation_length_m)");
            if (const toml::node* e = rf->raw().get("extent_m")) {
                const std::vector<vec2> pts = points_of(e);
                if (pts.size() != 2 || !(pts[1].x > pts[0].x) || !(pts[1].y > pts[0].y))
                    rf->fail_node(*e, "extent_m",
                                  "expected [[x_min, y_min], [x_max, y_max]] in metres (ice frame), x_max > x_min, "
                                  "y_max > y_min");
                rf->optional_array("extent_m");
                d.x_min = pts[0].x, d.y_min = pts[0].y, d.x_max = pts[1].x, d.y_max = pts[1].y;
            } else {
                random_extent_from_track = true;
            }
            rf->finish();
        }
        const toml::node* v = f->raw().get("drift_velocity_mps");
        const bool table = f->raw().get("drift_table") != nullptr;
        if (v && table) f->fail_node(*v, "drift_velocity_mps", "given with drift_table (allowed: one of them)");
        if (v) {
            const toml::array* a = v->as_array();
            if (!a || a->size() != 2 || !(*a)[0].is_number() || !(*a)[1].is_number())
                f->fail_node(*v, "drift_velocity_mps", "expected [vx, vy] in m/s (earth frame)");
            const double vx = (*a)[0].value<double>().value_or(0.0), vy = (*a)[1].value<double>().value_or(0.0);
            if (!std::isfinite(vx) || !std::isfinite(vy) || std::hypot(vx, vy) > 20.0)
                f->fail_node(*v, "drift_velocity_mps", fmt::format("({:g}, {:g}) m/s (allowed: finite, speed <= 20 m/s)", vx, vy));
            f->optional_array("drift_velocity_mps");  // read
            s.model.ice_drift = {{0.0}, {vx}, {vy}};
        }
        if (table) {
            std::vector<std::string> notes;
            s.model.ice_drift = load_ice_drift_table(io::input_file(*f, "drift_table", base.string()), &notes);
            for (auto& n : notes) s.warnings.emplace_back("drift_direction_range", "ice_field.drift_table: " + n);
        }
        // Existing channels (docs/model.md §2.5): a previous run's channel.json, and/or a track
        // and width (an icebreaker's channel), added to the initial channel as open water.
        if (f->raw().get("channel_file")) {
            const std::string cf = io::input_file(*f, "channel_file", base.string());
            s.channel_source.file = **f->raw().get("channel_file")->as_string();
            try {
                const std::vector<ring> rings = load_channel_file(cf, s.channel_source.t_s, s.channel_source.step);
                old_rings.insert(old_rings.end(), rings.begin(), rings.end());
            } catch (const error& e) {
                f->fail_node(*f->raw().get("channel_file"), "channel_file", e.what());
            }
        }
        const toml::node* track = f->raw().get("channel_track_m");
        if (track) {
            const std::vector<vec2> pts = points_of(track);
            if (pts.empty()) f->fail_node(*track, "channel_track_m", "expected [[x, y], ...] in metres (earth frame), one point or more");
            if (pts.size() == 1)
                s.warnings.emplace_back(
                    "channel_track_one_point",
                    fmt::format("{}:{}: ice_field.channel_track_m: one point: the existing channel is a disc of "
                                "channel_width_m across, not a channel (give two points or more for a track)",
                                path, track->source().begin.line));
            f->optional_array("channel_track_m");
            const double width = f->number("channel_width_m", {0.0, 1e4, true});
            s.channel_source.track = pts;
            s.channel_source.width = width;
            try {
                const std::vector<ring> rings = channel_along_track(pts, width);
                old_rings.insert(old_rings.end(), rings.begin(), rings.end());
            } catch (const error& e) {
                f->fail_node(*track, "channel_track_m", e.what());
            }
        } else if (const toml::node* w = f->raw().get("channel_width_m")) {
            f->fail_node(*w, "channel_width_m", "given without channel_track_m (allowed: both, or neither)");
        }
        // An arbitrary initial ice edge: a polyline, open water on the ship's side (docs/model.md §2.2).
        if (const toml::node* edge = f->raw().get("ice_edge_m")) {
            const toml::array* a = edge->as_array();
            const char* allowed = "(allowed: [[x, y], ...] in metres, earth frame, two points or more)";
            if (!a) f->fail_node(*edge, "ice_edge_m", fmt::format("expected an array of points {}", allowed));
            for (std::size_t i = 0; i < a->size(); ++i) {
                const toml::node& n = (*a)[i];
                const toml::array* q = n.as_array();
                if (!q || q->size() != 2 || !(*q)[0].is_number() || !(*q)[1].is_number())
                    f->fail_node(n, "ice_edge_m",
                                 fmt::format("point {} is not [x, y] (two numbers; it has {}) {}", i + 1,
                                             q ? fmt::format("{} element(s)", q->size()) : std::string("no array"), allowed));
            }
            std::vector<vec2> pts = points_of(edge);
            if (pts.size() < 2)
                f->fail_node(*edge, "ice_edge_m", fmt::format("{} point(s) {}", pts.size(), allowed));
            try {
                validate_ice_edge(pts, "polyline");
            } catch (const error& e) {
                f->fail_node(*edge, "ice_edge_m", e.problem());
            }
            s.model.initial_channel.ice_edge = std::move(pts);
            edge_where = edge->source();
        }
        if (old_channel == "brash" && s.model.initial_channel.brash.empty())
            f->fail_node(*f->raw().get("old_channel"), "old_channel", "\"brash\" without an existing channel (allowed: with channel_file or channel_track_m)");
        f->finish();
        if (s.model.open_water && !s.model.ice_drift.empty())
            io::fail_at(path, f->raw().source(), "ice_field", "an open-water scenario has no ice to drift (allowed: remove [ice_field] or ice.open_water)");
    }
    // The polyline edge replaces the straight edge: its gap and dock are refused at their line.
    if (const initial_channel_def& c = s.model.initial_channel; edge_where && (c.edge_gap != 0.0 || c.dock_length != 0.0)) {
        const toml::table* cht = r.raw().get("channel") ? r.raw().get("channel")->as_table() : nullptr;
        const char* key = c.edge_gap != 0.0 ? "edge_gap" : "dock_length";
        const toml::node* n = cht ? cht->get(key) : nullptr;
        io::fail_at(path, n ? n->source() : *edge_where, std::string("channel.") + key,
                    "given with ice_field.ice_edge_m (allowed: either the polyline edge or the straight edge's gap and "
                    "dock)");
    }
    // [simulation]
    io::table_reader sim = r.table("simulation");
    const toml::source_region sim_where = sim.raw().source();
    s.model.dt = sim.number("dt", {0.0, 10.0, true});
    sim.finish();
    // [manoeuvre]: optional. Without it the scenario defines a model only, for a host that
    // drives the ship itself (C ABI, FMU): no duration, no statistics window.
    if (!r.raw().get("manoeuvre")) {
        if (r.raw().get("output")) io::fail_at(path, r.raw().get("output")->source(), "output", "a scenario without [manoeuvre] (host-driven use only) has no run to write (allowed: add a [manoeuvre] table, or remove [output])");
        if (random_extent_from_track)
            io::fail_at(
                path, r.raw().get("ice_field")->source(), "ice_field.random.extent_m",
                "missing: a scenario without [manoeuvre] has no track to take the random field's extent from (allowed: "
                "extent_m = [[x_min, y_min], [x_max, y_max]])");
        r.finish();
        make_model(s.model);  // the model's own checks
        return s;
    }
    io::table_reader mn = r.table("manoeuvre");
    const toml::source_region mn_where = mn.raw().source();
    s.duration = mn.number("duration", {0.0, 1e7, true});
    pose start;
    start.psi = mn.optional_angle("heading", {-360.0, 360.0}).value_or(0.0);
    const auto type_node = mn.raw().get("type");
    const std::optional<std::string> type_s = type_node && type_node->is_string() ? std::optional<std::string>(**type_node->as_string()) : std::nullopt;
    const bool is_free = type_s && std::find(free_types.begin(), free_types.end(), *type_s) != free_types.end();
    if (type_s && !is_free && std::find(motion_types.begin(), motion_types.end(), *type_s) == motion_types.end())
        mn.fail_node(*type_node, "type", fmt::format("'{}' is not a valid choice (allowed: straight, backing, constant_radius, pure_sway, pure_yaw, "
                                                     "star, table, sequence, stationary; free: turning_circle, zigzag, self_propelled, controls)", *type_s));
    if (is_free) {
        mn.optional_choice("type", free_types);
        s.free = read_free(mn, *type_s, base, s.model, start);
    } else {
        s.manoeuvre = read_motion(mn, base, start);
    }
    // A random field without an extent covers the prescribed track (the centre of mass sampled
    // at 2000 times over the run) widened by one waterline length on every side.
    if (random_extent_from_track) {
        if (!s.manoeuvre)
            io::fail_at(path, r.raw().get("ice_field")->source(), "ice_field.random.extent_m",
                        "missing: a free manoeuvre's track is not known before the run (allowed: extent_m = [[x_min, "
                        "y_min], [x_max, y_max]])");
        ice_random_field_def& d = s.model.ice_random;
        d.x_min = d.y_min = std::numeric_limits<double>::infinity();
        d.x_max = d.y_max = -std::numeric_limits<double>::infinity();
        for (int i = 0; i <= 2000; ++i) {
            const pose q = s.manoeuvre->sample(s.duration * i / 2000.0).pose;
            d.x_min = std::min(d.x_min, q.x), d.x_max = std::max(d.x_max, q.x);
            d.y_min = std::min(d.y_min, q.y), d.y_max = std::max(d.y_max, q.y);
        }
        const double L = s.model.hull.length;
        d.x_min -= L, d.y_min -= L, d.x_max += L, d.y_max += L;
    }
    // An ice edge polyline against the ship's start, at the edge's line in the file.
    if (edge_where) {
        const initial_channel_def& c = s.model.initial_channel;
        const motion_sample s0 = s.free ? s.free->initial : s.manoeuvre->sample(0.0);
        const vec2 p0{s0.pose.x, s0.pose.y};
        try {
            open_water_before_edge(c.ice_edge, p0, c.open_water_extent * s.model.hull.length);
        } catch (const error& e) {
            io::fail_at(path, *edge_where, "ice_field.ice_edge_m", e.problem());
        }
        // The ray of the initial heading (astern when the ship starts astern) should meet the edge;
        // else the ship runs into the undrawn side of the open-water box (docs/model.md §2.2).
        const double sgn = s0.velocity.u < 0.0 ? -1.0 : 1.0;
        const vec2 d{sgn * std::cos(s0.pose.psi), sgn * std::sin(s0.pose.psi)};
        if (s0.velocity.u != 0.0 && !ray_meets_polyline(p0, d, c.ice_edge))
            s.warnings.emplace_back(
                "ice_edge_not_ahead",
                fmt::format("ice_field.ice_edge_m: the ray of the initial {} from the start ({:g}, {:g}) does not meet "
                            "the edge: the ship meets ice only at the straight side of the open-water box "
                            "(channel.open_water_extent = {:g} ship lengths around the edge and the start)",
                            sgn > 0.0 ? "heading" : "course (astern)", p0.x, p0.y, c.open_water_extent));
    }
    // The entry transient is the hull's advance into the ice: the ship's speed, or a
    // stationary ship's speed over the drifting ice.
    double V = nominal_speed(s);
    if (!(V > 0.0) && !s.model.ice_drift.empty()) V = std::hypot(s.model.ice_drift.vx.front(), s.model.ice_drift.vy.front());
    // [output]
    const double L = s.model.hull.length;
    s.output.steady_from = V > 0 ? (1.5 * L + s.model.initial_channel.edge_gap + s.model.initial_channel.dock_length) / V : 0.0;
    s.output.steady_reason = "default: after the hull has travelled 1.5 waterline lengths into the ice (the entry transient)";
    // 1.5 L / V counts from an ice edge at the stem (plus its gap and dock): an ice edge polyline or
    // open water from t = 0 (an existing channel, leads) moves where the ice starts.
    const bool ice_elsewhere = !s.model.open_water && (!s.model.initial_channel.ice_edge.empty() ||
                                                       !s.model.initial_channel.existing.empty());
    const char* elsewhere_reason =
        "default: 1.5 L / V from t = 0; the ice does not start at the stem: set [output] steady_from";
    if (ice_elsewhere) s.output.steady_reason = elsewhere_reason;
    if (s.free) {
        s.output.steady_from = 0.75 * s.duration;
        s.output.steady_reason = "default for free manoeuvres: the last quarter of the run";
    }
    if (auto out = r.optional_table("output")) {
        const toml::node* sf = out->raw().get("steady_from");
        if (sf) s.output.steady_reason = "set in the scenario file";
        if (auto why = out->optional_string("steady_reason")) s.output.steady_reason = *why;
        s.output.steady_from = out->number_or("steady_from", {0.0, 1e7}, s.output.steady_from);
        s.output.timeseries_every = static_cast<int>(out->optional_integer("timeseries_every", 1, 1000000).value_or(1));
        s.output.snapshot_every = out->number_or("snapshot_every", {0.0, 1e7}, 0.0);
        s.output.smoothing_s = out->number_or("smoothing_s", {0.0, 1e7}, 0.0);
        s.output.width_spacing = out->number_or("width_spacing", {0.0, 1e6}, 0.0);
        // [[output.window]] name, from_s, to_s: statistics over named windows (summary.json "windows").
        out->for_each_table("window", [&](io::table_reader& w) {
            output_def::window win;
            win.name = w.optional_string("name").value_or(fmt::format("window_{}", s.output.windows.size() + 1));
            for (const auto& other : s.output.windows)
                if (other.name == win.name)
                    w.fail("name", fmt::format("'{}' is given twice (allowed: a name per window)", win.name));
            win.from = w.number("from_s", {0.0, 1e7});
            win.to = w.number_or("to_s", {0.0, 1e7}, s.duration);
            if (!(win.from < s.duration))
                w.fail(
                    "from_s",
                    fmt::format("{:g} s is not before the end of the run (allowed: [0, manoeuvre.duration = {:g} s))",
                                win.from, s.duration));
            if (!(win.to > win.from) || win.to > s.duration + 1e-9)
                w.fail(w.raw().get("to_s") ? "to_s" : "from_s",
                       fmt::format("to_s = {:g} s (allowed: from_s = {:g} s < to_s <= manoeuvre.duration = {:g} s)",
                                   win.to, win.from, s.duration));
            w.finish();
            s.output.windows.push_back(std::move(win));
        });
        if (sf && s.output.steady_from >= s.duration)
            io::fail_at(path, sf->source(), "output.steady_from",
                        fmt::format("{:g} s is not before the end of the run (allowed: [0, manoeuvre.duration = {:g} s))", s.output.steady_from, s.duration));
        out->finish();
    }
    r.finish();
    if (!s.free && ice_elsewhere && s.output.steady_reason == elsewhere_reason)
        s.warnings.emplace_back(
            "steady_window_from_t0",
            fmt::format("output.steady_from: the default window starts at 1.5 L / V = {:g} s from t = 0, but the ice "
                        "does not start at the stem ({}): set [output] steady_from",
                        s.output.steady_from,
                        s.model.initial_channel.ice_edge.empty() ? "open water from t = 0 in [ice_field]"
                                                                 : "ice_field.ice_edge_m"));
    // The geometry first (regions, channels, edges: at their own keys), then the window.
    std::shared_ptr<const model> made;
    try {
        made = make_model(s.model);
    } catch (const error& e) {
        fail_model_error(path, root, e, sim_where, "simulation.dt");
    }
    if (s.output.steady_from >= s.duration)
        io::fail_at(path, mn.raw().get("duration") ? mn.raw().get("duration")->source() : mn_where,
                    "manoeuvre.duration",
                    fmt::format("{:g} s leaves no steady window: the default window starts at {:g} s (after 1.5 ship "
                                "lengths in the ice); "
                                "allowed: > {:g} s, or set output.steady_from",
                                s.duration, s.output.steady_from, s.output.steady_from));
    try {
        validate_scenario(s, *made);  // the model made once, above
    } catch (const error& e) {
        fail_model_error(path, root, e, sim_where, "simulation.dt");
    }
    warn_unreached_regions(s, root);
    return s;
}

}  // namespace

std::string manoeuvre_type(const scenario& s) {
    if (s.free) return s.free->law ? s.free->law->type() : "host_controls";
    return s.manoeuvre ? s.manoeuvre->type() : "none";
}

double nominal_speed(const scenario& s) {
    if (s.free) return std::hypot(s.free->initial.velocity.u, s.free->initial.velocity.v);
    return s.manoeuvre ? s.manoeuvre->nominal_speed() : 0.0;
}

std::vector<std::pair<std::string, double>> manoeuvre_parameters(const scenario& s) {
    if (s.free) {
        auto p = s.free->law ? s.free->law->parameters() : std::vector<std::pair<std::string, double>>{};
        p.emplace_back("initial_speed_mps", nominal_speed(s));
        return p;
    }
    return s.manoeuvre ? s.manoeuvre->parameters() : std::vector<std::pair<std::string, double>>{};
}

bool is_host_only(const scenario& s) noexcept { return !s.manoeuvre && !s.free; }

model_options read_options_text(const std::string& text, const std::string& source_name) {
    toml::table root;
    try {
        root = toml::parse(text, source_name);
    } catch (const toml::parse_error& e) {
        const auto& b = e.source().begin;
        error_site at;
        at.file = source_name;
        at.line = static_cast<int>(b.line);
        at.column = static_cast<int>(b.column);
        at.problem = fmt::format("syntax: {}", e.description());
        throw error(errc::invalid_input, fmt::format("{}:{}:{}: {}", source_name, b.line, b.column, at.problem), at);
    }
    // The keys themselves, or an [options] table holding them (as options_toml() writes it).
    if (root.size() == 1 && root.get_as<toml::table>("options")) {
        io::table_reader t(*root.get_as<toml::table>("options"), source_name, "options");
        model_options o;
        read_options(t, o);
        return o;
    }
    io::table_reader t(root, source_name, "options");
    model_options o;
    read_options(t, o);
    return o;
}

namespace {
// The checks of validate_scenario() that need no model.
void check_run_inputs(const scenario& s) {
    if (is_host_only(s))
        throw error(errc::invalid_input, fmt::format("{}: no [manoeuvre]: this scenario defines a model for host-driven use only (C ABI, FMU); "
                                                     "add a [manoeuvre] table to run it", s.path.empty() ? "scenario" : s.path));
    if (s.free && !s.model.dynamics) throw error(errc::invalid_input, "scenario: a free manoeuvre needs ship dynamics");
    if (!std::isfinite(s.duration) || s.duration <= 0.0) throw error(errc::invalid_input, "scenario: duration must be > 0 s");
    if (!(s.output.steady_from >= 0.0 && s.output.steady_from < s.duration))
        throw error(errc::invalid_input, "scenario: output.steady_from must be in [0, duration)");
    if (!(std::isfinite(s.output.smoothing_s) && s.output.smoothing_s >= 0.0))
        throw error(
            errc::invalid_input,
            fmt::format("scenario: output.smoothing_s = {} (allowed: >= 0 s, finite; 0 = off)", s.output.smoothing_s));
    if (!(std::isfinite(s.output.width_spacing) && s.output.width_spacing >= 0.0))
        throw error(errc::invalid_input,
                    fmt::format("scenario: output.width_spacing = {} (allowed: >= 0 m, finite; 0 = one segment)",
                                s.output.width_spacing));
}

// The checks of validate_scenario() against the scenario's model.
void check_run_model(const scenario& s, const model& made) {
    const model* m = &made;
    if (s.duration / m->dt() > 2e9) throw error(errc::invalid_input, "scenario: more than 2e9 steps");
    if (s.free) return;  // a free ship's speed is checked every step (simulation: kinematics)
    // The hull must not jump more than one segment length per step (docs/model.md §2.2 asks for
    // 0.25; more than 1 would skip ice).
    const double half_len = 0.5 * (m->x_fore() - m->x_aft());
    double vmax = 0.0;
    for (int i = 0; i <= 256; ++i) {
        const auto v = s.manoeuvre->sample(s.duration * i / 256.0).velocity;
        vmax = std::max(vmax, std::hypot(std::abs(v.u) + std::abs(v.r) * 0.5 * m->max_beam(), std::abs(v.v) + std::abs(v.r) * half_len));
    }
    double drift_max = 0.0;  // the hull moves over the ice at up to its speed plus the ice's
    for (std::size_t i = 0; i < s.model.ice_drift.t.size(); ++i)
        drift_max = std::max(drift_max, std::hypot(s.model.ice_drift.vx[i], s.model.ice_drift.vy[i]));
    vmax += drift_max;
    const double jump = vmax * m->dt();
    if (jump > m->mean_segment_length())
        throw error(errc::invalid_input,
                    fmt::format("dt = {:g} s moves the hull {:.3g} m per step, more than one segment ({:.3g} m; allowed: dt <= {:.3g} s, "
                                "0.25 segment per step recommended)", m->dt(), jump, m->mean_segment_length(), m->mean_segment_length() / vmax));
}
}  // namespace

void validate_scenario(const scenario& s) {
    check_run_inputs(s);
    check_run_model(s, *make_model(s.model));
}

void validate_scenario(const scenario& s, const model& m) {
    check_run_inputs(s);
    check_run_model(s, m);
}

}  // namespace ihi
