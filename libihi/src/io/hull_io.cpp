// Hull files and hull-generator parameter files (format: hulls/README.md).
#include <algorithm>
#include <cmath>
#include <fstream>

#include <fmt/format.h>

#include "ihi/error.hpp"
#include "ihi/hull.hpp"
#include "ihi/sweep.hpp"  // toml_string
#include "ihi/units.hpp"
#include "io/toml_reader.hpp"

namespace ihi {
namespace {

std::string position(const std::string& file, const toml::source_region& r) {
    return fmt::format("{}:{}:{}", file, r.begin.line, r.begin.column);
}

enum class angle_column { psi, phi, beta };

std::vector<hull_node> read_side(io::table_reader& wl, const std::string& key, angle_column col,
                                 double sign, double lcg) {
    const toml::array* arr = wl.optional_array(key);
    if (!arr) return {};
    std::vector<hull_node> nodes;
    for (const toml::node& n : *arr) {
        const toml::array* row = n.as_array();
        if (!row || row->size() != 3)
            wl.fail_node(n, key, fmt::format("node {}: expected [x_m, y_m, angle] (allowed: 3 numbers)", nodes.size() + 1));
        const std::string k = fmt::format("{}[{}]", key, nodes.size() + 1);
        hull_node h;
        h.x = io::array_number(wl, *row->get(0), k) - lcg;
        h.y = io::array_number(wl, *row->get(1), k);
        const double a = io::array_number(wl, *row->get(2), k);
        if (!(a >= 1.0 && a <= 90.0))
            wl.fail_node(*row->get(2), k, fmt::format("angle {:g} deg is out of range (allowed: [1, 90] deg)", a));
        if (sign * h.y < -1e-12)
            wl.fail_node(*row->get(1), k, fmt::format("y = {:g} m is on the wrong side (allowed: {} 0)", h.y, sign > 0 ? ">=" : "<="));
        h.psi = units::deg_to_rad(a);
        if (!nodes.empty() && std::hypot(h.x - nodes.back().x, h.y - nodes.back().y) <= 1e-9)
            wl.fail_node(n, k, "coincides with the previous node (zero-length segment)");
        nodes.push_back(h);
    }
    // Convert stem (phi) or frame (beta) angles to the normal frame angle psi using the local
    // waterline angle alpha (docs/model.md §1.4): tan psi = tan phi / sin alpha,
    // tan psi = 1 / (tan beta cos alpha).
    if (col != angle_column::psi) {
        const std::size_t n = nodes.size();
        std::vector<double> psi(n);
        for (std::size_t i = 0; i < n; ++i) {
            const hull_node& a = nodes[i == 0 ? 0 : i - 1];
            const hull_node& b = nodes[i + 1 < n ? i + 1 : n - 1];
            const double alpha = std::atan2(std::abs(b.y - a.y), std::abs(b.x - a.x));
            const double ang = nodes[i].psi;  // the column's angle, in radians
            if (col == angle_column::phi) {
                const double s = std::sin(alpha);
                psi[i] = s < 1e-9 ? units::pi / 2.0 : std::atan(std::tan(ang) / s);
            } else {
                psi[i] = std::atan2(1.0, std::tan(ang) * std::cos(alpha));
            }
            psi[i] = std::clamp(psi[i], units::deg_to_rad(1.0), units::pi / 2.0);
        }
        for (std::size_t i = 0; i < n; ++i) nodes[i].psi = psi[i];
    }
    return nodes;
}

}  // namespace

hull_def load_hull(const std::string& path) {
    const toml::table root = io::parse_toml_file(path);
    io::table_reader r(root, path, "");
    hull_def h;
    h.name = r.string("name");
    h.provenance = r.optional_string("provenance").value_or("");
    h.scale = 1.0 / r.number_or("scale_ratio", {1.0, 1000.0}, 1.0);
    {
        io::table_reader p = r.table("particulars");
        h.length = p.number("length_m", {0.0, 500.0, true});
        h.beam = p.number("beam_m", {0.0, 100.0, true});
        h.draught = p.number("draught_m", {0.0, 50.0, true});
        p.finish();
    }
    double lcg = 0.0;
    {
        io::table_reader m = r.table("mass");
        h.mass = m.number("mass_kg", {0.0, 1e10, true});
        h.yaw_inertia = m.number("yaw_inertia_kgm2", {0.0, 1e16, true});
        lcg = m.number_or("lcg_m", {-1e3, 1e3}, 0.0);
        m.finish();
    }
    io::table_reader wl = r.table("waterline");
    const toml::source_region wl_where = wl.raw().source();
    angle_column col = angle_column::psi;
    if (const toml::array* cols = wl.optional_array("columns")) {
        std::vector<std::string> c;
        for (const auto& n : *cols)
            if (auto s = n.as_string()) c.push_back(s->get());
        const std::string third = c.size() == 3 ? c[2] : "";
        if (c.size() != 3 || c[0] != "x_m" || c[1] != "y_m" ||
            (third != "psi_deg" && third != "phi_deg" && third != "beta_deg"))
            wl.fail_node(*cols, "columns", "must be [\"x_m\", \"y_m\", A] (allowed: A = \"psi_deg\", \"phi_deg\" or \"beta_deg\")");
        col = third == "psi_deg" ? angle_column::psi : third == "phi_deg" ? angle_column::phi : angle_column::beta;
    }
    h.starboard = read_side(wl, "starboard", col, +1.0, lcg);
    if (h.starboard.empty()) wl.fail("starboard", "missing required key (allowed: an array of [x_m, y_m, angle] nodes, stem to stern)");
    h.port = read_side(wl, "port", col, -1.0, lcg);
    wl.finish();
    if (auto src = r.optional_table("source")) {
        h.source.kind = src->optional_choice("kind", {"mesh", "offsets"}).value_or("");
        if (h.source.kind.empty()) src->fail("kind", "missing required key (allowed: \"mesh\" or \"offsets\")");
        h.source.file = src->string("file");
        h.source.sha256 = src->optional_string("sha256").value_or("");
        h.source.draught = src->number("draught_m", {0.0, 1e4, true});
        h.source.trim = src->optional_angle("trim", {-45.0, 45.0}).value_or(0.0);
        h.source.heel = src->optional_angle("heel", {-45.0, 45.0}).value_or(0.0);
        h.source.scale_ratio = src->number_or("scale_ratio", {1.0, 1000.0}, 1.0);
        h.source.source_scale_ratio = src->number_or("source_scale_ratio", {1.0, 1000.0}, 1.0);
        h.source.band_height = src->number_or("band_m", {0.0, 1e4}, 0.0);
        h.source.units = src->optional_choice("units", {"m", "mm", "cm", "in", "ft"}).value_or("m");
        src->finish();
    }
    r.finish();
    try {
        validate_hull(h, position(path, wl_where));
    } catch (const error& e) {
        // The same message, with the file and the waterline table's position as fields.
        error_site at = e.site();
        at.file = path;
        at.line = static_cast<int>(wl_where.begin.line);
        at.column = static_cast<int>(wl_where.begin.column);
        throw error(e.code(), e.what(), at);
    }
    return h;
}

void save_hull(const hull_def& h, const std::string& path, const std::string& header_comment, double lcg) {
    std::string s;
    if (!header_comment.empty()) {
        std::size_t start = 0;
        while (start <= header_comment.size()) {
            const std::size_t end = header_comment.find('\n', start);
            const std::string line = header_comment.substr(start, end == std::string::npos ? std::string::npos : end - start);
            s += line.empty() ? "#\n" : "# " + line + "\n";
            if (end == std::string::npos) break;
            start = end + 1;
        }
        s += "\n";
    }
    // Strings as TOML strings (quotes, backslashes and control characters escaped).
    s += fmt::format("name = {}\nprovenance = {}\nscale_ratio = {:.6g}\n\n", toml_string(h.name),
                     toml_string(h.provenance), 1.0 / h.scale);
    s += fmt::format("[particulars]\nlength_m = {:.9g}\nbeam_m = {:.9g}\ndraught_m = {:.9g}\n\n", h.length, h.beam, h.draught);
    s += fmt::format("[mass]\nmass_kg = {:.9g}\nyaw_inertia_kgm2 = {:.9g}\n", h.mass, h.yaw_inertia);
    s += lcg == 0.0 ? "lcg_m = 0.0   # node x is measured from the centre of mass\n\n"
                    : fmt::format("lcg_m = {:.9g}   # x of the centre of mass in the node frame\n\n", lcg);
    s += "[waterline]\ncolumns = [\"x_m\", \"y_m\", \"psi_deg\"]   # psi: normal frame angle from the horizontal\n";
    auto side = [&](const char* name, const std::vector<hull_node>& nodes) {
        s += fmt::format("{} = [\n", name);
        for (const auto& n : nodes)
            s += fmt::format("  [{:.9g}, {:.9g}, {:.6f}],\n", n.x + lcg, n.y, units::rad_to_deg(n.psi));
        s += "]\n";
    };
    side("starboard", h.starboard);
    if (!h.port.empty()) side("port", h.port);
    if (!h.source.kind.empty()) {
        const hull_source& q = h.source;
        s += fmt::format(
            "\n[source]   # the geometry this hull was cut from (ihi hull show draws its sections)\n"
            "kind = \"{}\"\nfile = {}\nsha256 = \"{}\"\ndraught_m = {:.9g}\ntrim_deg = {:.9g}\nheel_deg = {:.9g}\n"
            "scale_ratio = {:.9g}\nsource_scale_ratio = {:.9g}\nband_m = {:.9g}\n",
            q.kind, toml_string(q.file), q.sha256, q.draught, units::rad_to_deg(q.trim), units::rad_to_deg(q.heel),
            q.scale_ratio, q.source_scale_ratio, q.band_height);
        if (q.units != "m") s += fmt::format("units = \"{}\"\n", q.units);
    }
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) throw error(errc::io_error, path + ": cannot write file");
    out << s;
    if (!out.flush()) throw error(errc::io_error, path + ": write failed");
}

hull_params load_hull_params(const std::string& path) {
    const toml::table root = io::parse_toml_file(path);
    io::table_reader r(root, path, "");
    hull_params p;
    p.name = r.string("name");
    p.provenance = r.optional_string("provenance").value_or("");
    p.scale = 1.0 / r.number_or("scale_ratio", {1.0, 1000.0}, 1.0);
    p.length = r.number("length_m", {0.0, 500.0, true});
    p.beam = r.number("beam_m", {0.0, 100.0, true});
    p.draught = r.number("draught_m", {0.0, 50.0, true});
    p.displacement_mass = r.number("displacement_t", {0.0, 1e7, true}) * 1000.0;
    p.bow_length = r.number("bow_length_m", {0.0, 500.0, true});
    p.midbody_length = r.number("midbody_length_m", {0.0, 500.0});
    p.transom_half_beam = r.number("transom_half_beam_m", {0.0, 50.0, true});
    auto angle = [&](const char* base, io::range rr) {
        auto v = r.optional_angle(base, rr);
        if (!v) r.fail(std::string(base) + "_deg", "missing required key (allowed: " + rr.text() + " deg)");
        return *v;
    };
    p.entrance_angle = angle("entrance_angle", {1.0, 89.0});
    p.stem_angle = angle("stem_angle", {5.0, 89.0});
    p.midbody_flare = angle("midbody_flare", {0.0, 60.0});
    p.run_angle = angle("run_angle", {0.0, 89.0});
    p.stern_flare = angle("stern_flare", {0.0, 80.0});
    p.transom_rake = angle("transom_rake", {5.0, 90.0});
    p.lcg_from_midship = r.number_or("lcg_from_midship_m", {-100.0, 100.0}, 0.0);
    p.gyration_radius_rel = r.number_or("gyration_radius_rel", {0.05, 0.5}, 0.25);
    p.density_ratio = r.number_or("water_density_ratio", {0.9, 1.1}, 1.0);
    p.nodes_per_side = static_cast<int>(r.optional_integer("nodes_per_side", 8, 10000).value_or(161));
    r.finish();
    // The generator's consistency rules, reported at the key (an angle may be given in _rad).
    if (auto problem = check_hull_params(p)) {
        std::string key = problem->key;
        const std::string deg = "_deg";
        if (!root.get(key) && key.size() > deg.size() && key.compare(key.size() - deg.size(), deg.size(), deg) == 0)
            key = key.substr(0, key.size() - deg.size()) + "_rad";
        r.fail(key, problem->problem);
    }
    return p;
}

}  // namespace ihi
