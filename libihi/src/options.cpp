// The table of model options (ihi/options.hpp): reading, validation, echo and docs/options.md's
// tables all come from here.
#include "ihi/options.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "ihi/error.hpp"
#include "ihi/units.hpp"
#include "io/names.hpp"

namespace ihi {
namespace {

using mo = model_options;

option_info flag(const char* key, const char* module, bool mo::*m, const char* doc) {
    option_info d;
    d.key = key, d.module = module, d.kind = option_kind::flag, d.lo = 0, d.hi = 1, d.doc = doc;
    d.get = [m](const mo& o) { return (o.*m) ? 1.0 : 0.0; };
    d.set = [m](mo& o, double v) { o.*m = v != 0.0; };
    return d;
}

option_info number(const char* key, const char* module, double mo::*m, double lo, double hi, const char* unit,
                   const char* doc, bool lo_open = false) {
    option_info d;
    d.key = key, d.module = module, d.kind = option_kind::number, d.lo = lo, d.hi = hi, d.lo_open = lo_open,
    d.unit = unit, d.doc = doc;
    d.get = [m](const mo& o) { return o.*m; };
    d.set = [m](mo& o, double v) { o.*m = v; };
    return d;
}

// An angle: a member in radians, a range in degrees.
option_info angle(const char* key, const char* module, double mo::*m, double lo_deg, double hi_deg, const char* doc) {
    option_info d = number(key, module, m, lo_deg, hi_deg, "deg", doc);
    d.kind = option_kind::angle;
    return d;
}

template <class I>
option_info integer(const char* key, const char* module, I mo::*m, double lo, double hi, const char* doc) {
    option_info d;
    d.key = key, d.module = module, d.kind = option_kind::integer, d.lo = lo, d.hi = hi, d.doc = doc;
    d.get = [m](const mo& o) { return static_cast<double>(o.*m); };
    d.set = [m](mo& o, double v) { o.*m = static_cast<I>(v); };
    return d;
}

template <class E>
option_info choice(const char* key, const char* module, E mo::*m, const io::choice_list<E>& list, const char* doc) {
    option_info d;
    d.key = key, d.module = module, d.kind = option_kind::choice, d.lo = 0, d.hi = static_cast<double>(list.size()) - 1,
    d.doc = doc;
    d.choices = io::names(list);
    // The index of the value in the list (-1 for a value that is none of the enum's: an
    // embedder's cast); the list is the file's names, so this does not rely on enum numbering.
    d.get = [m, &list](const mo& o) {
        for (std::size_t i = 0; i < list.size(); ++i)
            if (list[i].second == o.*m) return static_cast<double>(i);
        return -1.0;
    };
    d.set = [m, &list](mo& o, double v) { o.*m = list.at(static_cast<std::size_t>(v)).second; };
    return d;
}

std::vector<option_info> build_table() {
    std::vector<option_info> t;
    // --- breaking (docs/model.md §3)
    t.push_back(
        flag("breaking", "breaking", &mo::breaking, "module switch; a disabled module contributes exactly zero"));
    t.push_back(choice(
        "breaking_model", "breaking", &mo::breaking_model, io::breaking_formula_names(),
        "F2 Croasdale 2-D beam line load per contact width (the mean-load reading of §3.9), or F1 Kashtelyan's cusp "
        "load C_f (θ/π)² σ_f h² over the cusp base × the duty factor (§3.3, §3.9)"));
    t.push_back(choice(
        "breaking_process", "breaking", &mo::breaking_process, io::breaking_process_names(),
        "how the edge fails (§3.10): the mean failure line load on an edge that follows the hull, or the cusp cycle "
        "(crushing at the real ice edge until the wedge fails; the cusp joins the channel) [S process, Su et al. "
        "2010; D rules]"));
    t.push_back(number("breaking_factor", "breaking", &mo::breaking_factor, 0.0, 100.0, "",
                       "κ_b, calibration factor on breaking (not tuned) [G]"));
    t.push_back(flag("in_plane_correction", "breaking", &mo::in_plane_correction,
                     "apply the in-plane correction k_ip of §3.5 [D]"));
    t.push_back(number("in_plane_eccentricity", "breaking", &mo::in_plane_eccentricity, 0.0, 0.5, "",
                       "e/h, lever of the in-plane force above the mid-plane (§3.5) [G]"));
    t.push_back(choice("breaking_speed_factor", "breaking", &mo::breaking_speed_factor, io::speed_factor_names(),
                       "quasi-static failure loads, or × (1 + 1.4 v_n/√(g h)) on breaking (Lindqvist 1989; §3.9)"));
    t.push_back(number("cusp_coefficient", "breaking", &mo::cusp_coefficient, 0.0, 100.0, "",
                       "C_f of Kashtelyan's cusp load (kashtelyan_cusp and the cusp cycle; §3.3) [S]", true));
    t.push_back(
        angle("cusp_angle", "breaking", &mo::cusp_angle, 1.0, 180.0,
              "cusp opening angle θ of kashtelyan_cusp, and of the cusp cycle with cusp_angle_rule = fixed [G]"));
    t.push_back(number(
        "cusp_duty_factor", "breaking", &mo::cusp_duty_factor, 0.0, 1.0, "",
        "κ of kashtelyan_cusp; 0 = δ_f/(3R), the deflection at failure over the cusp's crushing travel (§3.9) [G]"));
    t.push_back(number("breaking_length_coeff", "breaking", &mo::breaking_length_coeff, 1e-3, 10.0, "",
                       "C_l in R = C_l l_c (1 + C_v v_n) (§3.8) [S]/[G]"));
    {
        option_info d =
            number("breaking_length_speed_coeff", "breaking", &mo::breaking_length_speed_coeff, -100.0, 100.0, "s/m",
                   "C_v: derived = −0.1 s/m at full scale × √(1/s) for a hull of scale s (−0.46690 s/m at 1:21.8); a "
                   "number overrides (§3.8) [G]");
        d.nan_is_derived = true;
        t.push_back(d);
    }
    t.push_back(number("min_breaking_length_factor", "breaking", &mo::min_breaking_length_factor, 1e-3, 1.0, "",
                       "floor on (1 + C_v v_n) (§3.8) [G]"));
    t.push_back(number("presawn_breaking_fraction", "breaking", &mo::presawn_breaking_fraction, 0.0, 1.0, "",
                       "residual breaking in pre-sawn ice, × the level-ice breaking load (0: none, Spencer's component "
                       "assumption; §3.11) [G]"));
    // --- the cusp cycle (breaking_process = cusp_cycle; docs/model.md §3.10)
    t.push_back(
        choice("cusp_angle_rule", "cusp_cycle", &mo::cusp_angle_rule, io::cusp_angle_rule_names(),
               "wedge angle θ at a contact: the share of intact ice on the circle of radius R around it, or cusp_angle "
               "everywhere [G]"));
    t.push_back(angle("cusp_angle_min", "cusp_cycle", &mo::cusp_angle_min, 1.0, 360.0,
                      "θ from local_edge is clipped to [min, max] [G]"));
    t.push_back(
        angle("cusp_angle_max", "cusp_cycle", &mo::cusp_angle_max, 1.0, 360.0, "(at least cusp_angle_min) [G]"));
    t.push_back(
        number("cusp_zone_length", "cusp_cycle", &mo::cusp_zone_length, 0.1, 10.0, "breaking lengths",
               "contact zones (connected waterline in intact ice) are cut into contacts of at most this many breaking "
               "lengths; each fails on its own [G]"));
    t.push_back(number("cusp_area_spacing", "cusp_cycle", &mo::cusp_area_spacing, 0.0, 1.0, "C_l l_c",
                       "a contact's crushing area: composite Simpson of slant(d) on parts of at most this length of each "
                       "contact piece; 0 = one Simpson rule of the mean penetration per piece (4/3 of a tent's area: the "
                       "means then move 3–5 % per doubling of the segments) [D]"));
    t.push_back(integer("cusp_arc_vertices", "cusp_cycle", &mo::cusp_arc_vertices, 8, 64,
                        "vertices of the full circle that outlines a cusp (its arc is the part in intact ice)"));
    t.push_back(
        number("cusp_scatter", "cusp_cycle", &mo::cusp_scatter, 0.0, 0.45, "",
               "coefficient of variation of R per cusp: R (1 + cov z), z standard normal clipped to ±2, seeded [G]"));
    t.push_back(integer("cusp_seed", "cusp_cycle", &mo::cusp_seed, 0, 4294967295.0,
                        "seed of the scatter (counter-based: deterministic, restored with the state)"));
    t.push_back(
        angle("cusp_sliding_angle", "cusp_cycle", &mo::cusp_sliding_angle, 0.0, 45.0,
              "a contact whose hull point moves within this angle of the ice edge (v_n < sin(angle) |v|) slides: its "
              "cusp goes at once, without load; 0 = never [G]"));
    t.push_back(
        number("cusp_clearing_advance", "cusp_cycle", &mo::cusp_clearing_advance, 0.01, 10.0, "breaking lengths",
               "a broken piece loads the hull (clearing) while the hull advances this far into it at its normal speed "
               "at birth [D]"));
    // --- clearing (docs/model.md §4)
    t.push_back(
        flag("clearing", "clearing", &mo::clearing, "module switch; a disabled module contributes exactly zero"));
    t.push_back(
        choice("turning_drag", "clearing", &mo::turning_drag, io::turning_drag_names(),
               "eq 3-47 read as the work of the drag moment about the hinge [D], or the thesis constant 0.1675 with "
               "G = 1/(cos ψ − μ sin ψ) [G] (§4.1)"));
    t.push_back(number("drag_coefficient", "clearing", &mo::drag_coefficient, 0.0, 10.0, "",
                       "C_d of the turning cusp, after Kotras et al. (1983) [T]"));
    t.push_back(number("added_mass_factor", "clearing", &mo::added_mass_factor, 0.0, 2.0, "",
                       "k_am on Blevins' plate added mass (0.5–1; 1 = the thesis' unbounded-fluid value; §4.3) [G]"));
    t.push_back(number("clearing_factor", "clearing", &mo::clearing_factor, 0.0, 100.0, "",
                       "κ_c, calibration factor on the whole clearing load, per segment and in total (1 = the model as "
                       "derived; fitted by `ihi calibrate`, docs/calibration.md)"));
    t.push_back(
        choice("clearing_velocity", "clearing", &mo::clearing_velocity, io::clearing_velocity_names(),
               "V of eqs 3-51/3-52: the hull point's speed over the ice (= ship speed straight ahead, as in the "
               "thesis), v_n [G], or the ship speed (§4.2)"));
    t.push_back(choice("double_counting", "clearing", &mo::double_counting, io::double_counting_names(),
                       "turning keeps drag only and the buoyancy strips start at the waterline, or turning keeps its "
                       "hydrostatic moment M_b and the strips start at D sin ψ (§4.1) [G]"));
    // --- buoyancy (docs/model.md §5)
    t.push_back(
        flag("buoyancy", "buoyancy", &mo::buoyancy, "module switch; a disabled module contributes exactly zero"));
    t.push_back(choice(
        "coverage", "buoyancy", &mo::coverage, io::coverage_names(),
        "each bottom half covered by (broken-ice area flux on its side)/(bottom area flux), or fully whenever its "
        "side breaks ice (§5.3) [G]"));
    t.push_back(number("bottom_length_fraction", "buoyancy", &mo::bottom_length_fraction, 0.0, 1.0, "waterline lengths",
                       "bottom covered from the leading end to this fraction of L (§5.3) [G]"));
    t.push_back(choice("buoyancy_speed_factor", "buoyancy", &mo::buoyancy_speed_factor, io::speed_factor_names(),
                       "none, or × (1 + 9.4 V/√(g L)) on buoyancy (Lindqvist 1989; §5)"));
    t.push_back(number("buoyancy_factor", "buoyancy", &mo::buoyancy_factor, 0.0, 100.0, "",
                       "κ_s, calibration factor on the whole buoyancy load (strips and bottom), per segment and in "
                       "total (1 = the model as derived; fitted by `ihi calibrate`, docs/calibration.md)"));
    // --- contact and channel numerics (docs/model.md §2)
    t.push_back(integer("segments_per_side", "channel", &mo::segments_per_side, 4, 4000,
                        "waterline segments per side after resampling"));
    t.push_back(number(
        "channel_update_distance", "channel", &mo::channel_update_distance, 0.0, 10.0, "segment lengths",
        "the channel absorbs the waterline once the hull has moved this far since the last absorption; 0 = every "
        "step (the reference, tested to agree within 1 %) (§2.2)"));
    t.push_back(number(
        "channel_update_min_distance", "channel", &mo::channel_update_min_distance, 0.0, 0.1, "waterline lengths",
        "floor of the update distance (7.5 mm at model scale), so that finer segments do not update more often; "
        "inactive up to 250 segments per side on any hull; 0 = no floor (§2.2)"));
    t.push_back(
        number("contact_tolerance", "channel", &mo::contact_tolerance, 1e-9, 0.1, "segment lengths",
               "exact-boundary guard: a piece is in intact ice only beyond this distance outside the channel (§2.3)"));
    t.push_back(number("channel_simplify", "channel", &mo::channel_simplify, 0.0, 1.0, "contact tolerances",
                       "channel vertex simplification"));
    t.push_back(
        number("channel_tile", "channel", &mo::channel_tile, 0.0, 100.0, "waterline lengths",
               "the channel is stored in square tiles of this side, so an update costs the same after 10 m or 10 km; "
               "0 = one polygon set (the reference); else at least 0.05"));
    t.push_back(
        choice("channel_absorb", "channel", &mo::channel_absorb, io::absorb_region_names(),
               "what an update unions into the channel: the waterline on the tiles that hold waterline outside the "
               "channel (exact: tested to 1e-6), or the whole waterline (the reference)"));
    t.push_back(number(
        "absorb_tolerance", "channel", &mo::absorb_tolerance, 0.0, 1.0, "contact tolerances",
        "with outside_box: pieces outside the channel by less than this are neither contact nor absorbed; 0 = any "
        "depth"));
    t.push_back(
        number("reentry_dilation", "channel", &mo::reentry_dilation, 0.0, 0.1, "segment lengths",
               "with outside_box: an update whose outside pieces are all shallower than this is a re-entry grazing the "
               "channel walls; it absorbs the waterline dilated by this distance; 0 = off"));
    t.push_back(choice(
        "channel_union", "channel", &mo::channel_union, io::channel_boolean_names(),
        "a double-precision union per tile (Boost.Geometry, accepted only if valid, else CGAL's exact union), or "
        "CGAL's exact union always (the reference); loads agree to 1e-6"));
    // --- free manoeuvres
    t.push_back(
        choice("free_ice_coupling", "free_manoeuvre", &mo::free_ice_coupling, io::ice_coupling_names(),
               "the ice loads of a step's start act over the step as reactions that may stop the ship but never push "
               "it (scaled so that the ice power is zero at the step's end), or in full (plain explicit coupling)"));
    return t;
}

std::string number_text(double v) { return fmt::format("{:g}", v); }

error_site site_of(const std::string& key, const std::string& problem) {
    error_site s;
    s.key = key;
    s.problem = problem;
    return s;
}

[[noreturn]] void out_of_range(const option_info& d, const std::string& value) {
    const std::string problem = fmt::format("{} is out of range (allowed: {})", value, d.allowed());
    throw error(errc::invalid_input, fmt::format("model: options.{}: {}", d.key, problem),
                site_of("options." + d.key, problem));
}

}  // namespace

namespace {
// The shortest decimal number of degrees that converts back to exactly `rad` (27, not
// 27.000000000000004, for 0.15 pi), so that an echoed angle reads back to the same bits.
double tidy_degrees(double rad) {
    const double deg = units::rad_to_deg(rad);
    if (!std::isfinite(deg)) return deg;
    for (int digits = 1; digits <= 17; ++digits) {
        const double d = std::stod(fmt::format("{:.{}g}", deg, digits));
        if (units::deg_to_rad(d) == rad) return d;
    }
    return deg;
}
}  // namespace

double option_info::file_value(const model_options& o) const {
    const double v = get(o);
    return kind == option_kind::angle ? tidy_degrees(v) : v;
}

std::string option_info::allowed() const {
    if (kind == option_kind::flag) return "true or false";
    if (kind == option_kind::choice) {
        std::string s = "one of: ";
        for (std::size_t i = 0; i < choices.size(); ++i) s += (i ? ", " : "") + choices[i];
        return s;
    }
    const auto bound = [&](double v) { return kind == option_kind::integer ? fmt::format("{:.0f}", v) : number_text(v); };
    std::string s = fmt::format("{}{}, {}{}", lo_open ? "(" : "[", bound(lo), bound(hi), hi_open ? ")" : "]");
    if (!unit.empty()) s += " " + unit;
    return s;
}

const std::vector<option_info>& model_option_table() {
    static const std::vector<option_info> t = build_table();
    return t;
}

const option_info* find_option(const std::string& key) {
    for (const option_info& d : model_option_table())
        if (d.key == key || d.file_key() == key) return &d;
    return nullptr;
}

void check_model_options(const model_options& o) {
    for (const option_info& d : model_option_table()) {
        const double v = d.get(o);
        switch (d.kind) {
            case option_kind::flag:
                break;
            case option_kind::choice:
                if (v < 0.0) out_of_range(d, "a value that is none of the choices");
                break;
            case option_kind::integer:
                if (!(v >= d.lo && v <= d.hi)) out_of_range(d, number_text(v));
                break;
            case option_kind::number:
            case option_kind::angle: {
                const double x = d.kind == option_kind::angle ? units::rad_to_deg(v) : v;
                const double lo = d.kind == option_kind::angle ? units::deg_to_rad(d.lo) : d.lo;
                const double hi = d.kind == option_kind::angle ? units::deg_to_rad(d.hi) : d.hi;
                const bool ok = std::isfinite(v) && (d.lo_open ? v > lo : v >= lo) && (d.hi_open ? v < hi : v <= hi);
                if (!ok)
                    out_of_range(
                        d, d.kind == option_kind::angle ? fmt::format("{:g} rad ({:g} deg)", v, x) : number_text(v));
                break;
            }
        }
    }
    // Rules between options.
    if (o.cusp_angle_max < o.cusp_angle_min)
        throw error(
            errc::invalid_input,
            fmt::format("model: options.cusp_angle_max: {:g} deg is less than options.cusp_angle_min ({:g} deg)",
                        units::rad_to_deg(o.cusp_angle_max), units::rad_to_deg(o.cusp_angle_min)),
            site_of("options.cusp_angle_max", "less than cusp_angle_min"));
    if (o.channel_tile > 0.0 && o.channel_tile < 0.05)
        throw error(
            errc::invalid_input,
            fmt::format("model: options.channel_tile: {:g} is out of range (allowed: 0 (no tiles) or [0.05, 100] "
                        "waterline lengths)",
                        o.channel_tile),
            site_of("options.channel_tile", "out of range (allowed: 0 (no tiles) or [0.05, 100] waterline lengths)"));
}

std::string options_toml(const model_options& o) {
    std::string s = "[options]\n";
    for (const option_info& d : model_option_table()) {
        const double v = d.file_value(o);
        switch (d.kind) {
            case option_kind::flag:
                s += fmt::format("{} = {}\n", d.key, v != 0.0 ? "true" : "false");
                break;
            case option_kind::integer:
                s += fmt::format("{} = {}\n", d.key, static_cast<long long>(v));
                break;
            case option_kind::choice:
                s += fmt::format("{} = \"{}\"\n", d.key,
                                 v >= 0.0 ? d.choices[static_cast<std::size_t>(v)] : std::string("?"));
                break;
            case option_kind::number:
            case option_kind::angle:
                if (std::isnan(v) && d.nan_is_derived) {  // derived: left to make_model(), said so
                    s += fmt::format("# {}: derived by the model (see `ihi options`); set a number to fix it\n", d.key);
                    break;
                }
                s += fmt::format("{} = {}\n", d.file_key(), v);  // shortest text that reads back to v
                break;
        }
    }
    return s;
}

std::string option_default_text(const option_info& d) {
    const double v = d.file_value(model_options{});
    switch (d.kind) {
        case option_kind::flag: return v != 0.0 ? "true" : "false";
        case option_kind::choice: return d.choices.at(static_cast<std::size_t>(v));
        case option_kind::integer: return fmt::format("{:.0f}", v);
        case option_kind::number:
        case option_kind::angle: break;
    }
    if (std::isnan(v) && d.nan_is_derived) return "derived";
    return d.unit.empty() ? number_text(v) : number_text(v) + " " + d.unit;
}

std::string options_markdown() {
    const std::vector<std::pair<const char*, const char*>> modules{
        {"breaking", "Breaking (docs/model.md §3)"},
        {"cusp_cycle", "The cusp cycle (`breaking_process = \"cusp_cycle\"`; docs/model.md §3.10)"},
        {"clearing", "Clearing (docs/model.md §4)"},
        {"buoyancy", "Buoyancy (docs/model.md §5)"},
        {"channel", "Contact and channel numerics (docs/model.md §2)"},
        {"free_manoeuvre", "Free manoeuvres"}};
    std::string s;
    for (const auto& [module, title] : modules) {
        s += fmt::format("\n#### {}\n\n| key | default | allowed | meaning |\n|---|---|---|---|\n", title);
        for (const option_info& d : model_option_table()) {
            if (d.module != module) continue;
            const bool code = d.kind == option_kind::flag || d.kind == option_kind::choice;
            const std::string dflt = code ? "`" + option_default_text(d) + "`" : option_default_text(d);
            s += fmt::format("| `{}` | {} | {} | {} |\n", d.file_key(), dflt, d.allowed(), d.doc);
        }
    }
    return s;
}

}  // namespace ihi
