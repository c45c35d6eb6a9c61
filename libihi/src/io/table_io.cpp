// The CSV tables of motions and controls (docs/scenarios.md "Manoeuvres", "Free manoeuvres"): files and
// units are read here; the laws they define are motion/ and dynamics/ (SI only).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "ihi/dynamics.hpp"
#include "ihi/error.hpp"
#include "ihi/ice.hpp"
#include "ihi/motion.hpp"
#include "ihi/scenario.hpp"
#include "ihi/simulation.hpp"
#include "ihi/units.hpp"
#include "ihi/validation.hpp"
#include "io/numeric_csv.hpp"
#include "vec.hpp"

namespace ihi {

std::shared_ptr<const motion> load_motion_table(const std::string& path, pose start) {
    auto fail = [&](int ln, const std::string& what) { io::csv_fail(path, ln, what); };
    bool poses = false;
    double ang = 1.0;
    const io::numeric_csv csv =
        io::read_numeric_csv(path, 4, "t_s,x_m,y_m,psi_rad or t_s,u_mps,v_mps,r_radps", [&](const std::string& line) {
            if (line == "t_s,x_m,y_m,psi_rad")
                poses = true;
            else if (line == "t_s,x_m,y_m,psi_deg") {
                poses = true;
                ang = units::pi / 180.0;
            } else if (line == "t_s,u_mps,v_mps,r_radps")
                poses = false;
            else if (line == "t_s,u_mps,v_mps,r_degps")
                ang = units::pi / 180.0;
            else
                fail(1, "header '" + line +
                            "' (allowed: t_s,x_m,y_m,psi_rad | t_s,x_m,y_m,psi_deg | t_s,u_mps,v_mps,r_radps | "
                            "t_s,u_mps,v_mps,r_degps)");
        });
    std::vector<double> t;
    std::vector<pose> q;
    std::vector<twist> nu;
    for (const auto& v : csv.rows) {
        t.push_back(v[0]);
        if (poses)
            q.push_back({v[1], v[2], v[3] * ang});
        else
            nu.push_back({v[1], v[2], v[3] * ang});
    }
    try {
        if (poses) {
            std::vector<pose> moved;
            for (const auto& p : q) {
                const vec2 at = vec::to_earth(start, {p.x, p.y});  // p in the frame of the start pose
                moved.push_back({at.x, at.y, start.psi + p.psi});
            }
            return make_pose_table(std::move(t), std::move(moved));
        }
        return make_velocity_table(std::move(t), std::move(nu), start);
    } catch (const error& e) {
        // A row of the table (error field `row`) is reported at its line of the file.
        if (e.row() > 0 && static_cast<std::size_t>(e.row()) <= csv.lines.size())
            fail(csv.lines[static_cast<std::size_t>(e.row() - 1)], e.problem());
        throw;
    }
}

std::shared_ptr<const control_law> load_control_table(const std::string& path) {
    double ka = 1.0, kn = 1.0;
    const io::numeric_csv csv = io::read_numeric_csv(path, 3, "t_s,rudder_deg,rpm", [&](const std::string& line) {
        std::vector<std::string> head;
        std::stringstream ss(line);
        std::string c;
        while (std::getline(ss, c, ',')) head.push_back(c);
        const bool ok = head.size() == 3 && head[0] == "t_s" && (head[1] == "rudder_deg" || head[1] == "rudder_rad") &&
                        (head[2] == "rpm" || head[2] == "rps");
        if (!ok) io::csv_fail(path, 1, fmt::format("header '{}' (allowed: t_s,rudder_deg|rudder_rad,rpm|rps)", line));
        ka = head[1] == "rudder_deg" ? units::pi / 180.0 : 1.0;
        kn = head[2] == "rpm" ? 1.0 / 60.0 : 1.0;
    });
    std::vector<double> t;
    std::vector<controls> rows;
    for (std::size_t i = 0; i < csv.rows.size(); ++i) {
        const auto& v = csv.rows[i];
        if (std::abs(v[1] * ka) > units::pi / 2)
            io::csv_fail(path, csv.lines[i],
                         fmt::format("column 2: {:g} is out of range (allowed: [-90, 90] deg)", v[1]));
        t.push_back(v[0]);
        rows.push_back({v[1] * ka, v[2] * kn});
    }
    return make_control_table(std::move(t), std::move(rows));
}

ice_drift_def load_ice_drift_table(const std::string& path, std::vector<std::string>* warnings) {
    bool polar = false;
    const io::numeric_csv csv = io::read_numeric_csv(path, 3, "t_s,vx_mps,vy_mps or t_s,speed_mps,direction_deg", [&](const std::string& line) {
        if (line == "t_s,vx_mps,vy_mps") polar = false;
        else if (line == "t_s,speed_mps,direction_deg") polar = true;
        else io::csv_fail(path, 1, "header '" + line + "' (allowed: t_s,vx_mps,vy_mps | t_s,speed_mps,direction_deg)");
    }, 1);  // one row: a constant drift
    ice_drift_def d;
    for (std::size_t i = 0; i < csv.rows.size(); ++i) {
        const auto& v = csv.rows[i];
        d.t.push_back(v[0]);
        if (polar) {
            if (v[1] < 0.0) io::csv_fail(path, csv.lines[i], fmt::format("column 2: speed {:g} m/s (allowed: >= 0)", v[1]));
            if (warnings && (v[2] < 0.0 || v[2] >= 360.0) && warnings->empty())
                warnings->push_back(
                    fmt::format("{}:{}: direction_deg {:g} is outside [0, 360) deg; read as {:g} deg (check "
                                "the table's angle convention)",
                                path, csv.lines[i], v[2], std::fmod(std::fmod(v[2], 360.0) + 360.0, 360.0)));
            const double a = units::deg_to_rad(v[2]);
            d.vx.push_back(v[1] * std::cos(a));
            d.vy.push_back(v[1] * std::sin(a));
        } else {
            d.vx.push_back(v[1]);
            d.vy.push_back(v[2]);
        }
    }
    try {
        validate_ice_drift(d, "drift table");
    } catch (const error& e) {
        // A sample (error field `row`) is reported at its line of the file.
        if (e.row() > 0 && static_cast<std::size_t>(e.row()) <= csv.lines.size())
            io::csv_fail(path, csv.lines[static_cast<std::size_t>(e.row() - 1)], e.problem());
        throw;
    }
    return d;
}

std::vector<ring> load_channel_file(const std::string& path) {
    double t_s = 0.0;
    long long step = 0;
    return load_channel_file(path, t_s, step);
}

std::vector<ring> load_channel_file(const std::string& path, double& t_s, long long& step) {
    t_s = std::numeric_limits<double>::quiet_NaN();
    step = -1;
    std::ifstream in(path);
    if (!in) throw error(errc::io_error, path + ": cannot open file");
    auto bad = [&](const std::string& what) -> std::vector<ring> {
        error_site at;
        at.file = path;
        at.problem = what;
        throw error(errc::invalid_input, path + ": " + what, at);
    };
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
        return bad(fmt::format("not a channel.json of ihi (JSON: {})", e.what()));
    }
    if (!j.is_object() || !j.contains("channel") || !j["channel"].is_array() || !j.contains("frame"))
        return bad("not a channel.json of ihi (expected an object with \"frame\" and a \"channel\" array of polygons)");
    std::vector<ring> out;
    std::size_t holes = 0;
    for (std::size_t i = 0; i < j["channel"].size(); ++i) {
        const nlohmann::json& p = j["channel"][i];
        if (!p.is_object() || !p.contains("outer") || !p["outer"].is_array())
            return bad(fmt::format("channel[{}]: expected {{\"outer\": [[x, y], ...], \"holes\": [...]}}", i));
        ring r;
        for (const nlohmann::json& v : p["outer"]) {
            if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
                return bad(fmt::format("channel[{}].outer: expected [x, y] points in metres", i));
            r.push_back({v[0].get<double>(), v[1].get<double>()});
        }
        if (p.contains("holes") && p["holes"].is_array()) holes += p["holes"].size();
        out.push_back(std::move(r));
    }
    if (holes > 0)
        return bad(fmt::format("the channel has {} island(s) of intact ice (holes); starting from a channel with islands is not "
                               "supported (allowed: a channel without holes)", holes));
    if (out.empty()) return bad("the channel is empty");
    // A saved channel records its time and step; a run's channel.json is the channel at the end of
    // its track (the time of the track's last row).
    if (j.contains("t_s") && j["t_s"].is_number()) {
        t_s = j["t_s"].get<double>();
    } else if (j.contains("track") && j["track"].is_array() && !j["track"].empty() && j["track"].back().is_array() &&
               !j["track"].back().empty() && j["track"].back()[0].is_number()) {
        t_s = j["track"].back()[0].get<double>();
    }
    if (j.contains("step") && j["step"].is_number_integer()) step = j["step"].get<long long>();
    return out;
}

void save_channel_file(const simulation& sim, const std::string& path) {
    auto ring_json = [](const ring& r) {
        nlohmann::json a = nlohmann::json::array();
        for (const vec2& v : r) a.push_back({v.x, v.y});
        return a;
    };
    nlohmann::json polys = nlohmann::json::array();
    for (const polygon_with_holes& p : sim.channel()) {
        nlohmann::json holes = nlohmann::json::array();
        for (const ring& h : p.holes) holes.push_back(ring_json(h));
        polys.push_back({{"outer", ring_json(p.outer)}, {"holes", holes}});
    }
    const vec2 off = sim.ice_drift_offset();
    nlohmann::json j;
    j["frame"] = "earth: x along the initial heading, y to starboard, metres";
    j["orientation"] = "outer boundaries counter-clockwise in (x, y) numbers, holes clockwise";
    j["t_s"] = sim.time();
    j["step"] = sim.step_index();
    j["ice_drift_offset_m"] = {off.x, off.y};
    j["channel"] = std::move(polys);
    const std::string text = j.dump(1) + "\n";
    // Written to a temporary sibling and renamed: a failed write never leaves a partial file.
    // The name is unique per process and call (pid + counter), as the output directory's staging
    // name is: two writers of the same PATH never share a temporary file.
    static std::atomic<unsigned long> serial{0};
    const std::string tmp = fmt::format("{}.incomplete-{}-{}", path, ::getpid(), serial.fetch_add(1));
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) throw error(errc::io_error, path + ": cannot write file (" + tmp + " cannot be created)");
        out << text;
        out.flush();
        if (!out) {
            out.close();
            std::remove(tmp.c_str());
            throw error(errc::io_error, path + ": write failed (disk full?)");
        }
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) {
        std::remove(tmp.c_str());
        throw error(errc::io_error, path + ": cannot write file (" + ec.message() + ")");
    }
}

}  // namespace ihi

namespace ihi {

namespace {

// The property columns of an ice grid file (docs/model.md §2.7): name, field, range as [ice].
struct grid_column {
    const char* name;
    double ice_def::*field;
    double lo, hi;
    bool lo_open, hi_open;
};
const grid_column grid_columns[] = {
    {"thickness_m", &ice_def::thickness, 0.0, 5.0, true, false},
    {"flexural_strength_pa", &ice_def::flexural_strength, 0.0, 2e6, true, false},
    {"crushing_strength_pa", &ice_def::crushing_strength, 0.0, 20e6, true, false},
    {"shear_strength_pa", &ice_def::shear_strength, 0.0, 5e6, true, false},
    {"elastic_modulus_pa", &ice_def::elastic_modulus, 0.0, 20e9, true, false},
    {"poisson", &ice_def::poisson, 0.0, 0.5, false, true},
    {"density_kgpm3", &ice_def::density, 700.0, 1100.0, false, true},
    {"friction", &ice_def::friction, 0.0, 1.0, false, false},
};

std::string grid_column_names() {
    std::string s;
    for (const grid_column& c : grid_columns) s += (s.empty() ? "" : ", ") + std::string(c.name);
    return s;
}

std::string trimmed(std::string s) {
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.pop_back();
    std::size_t b = 0;
    while (b < s.size() && (s[b] == ' ' || s[b] == '\t')) ++b;
    return s.substr(b);
}

}  // namespace

ice_grid_def load_ice_grid(const std::string& path, const ice_def& background) {
    std::ifstream in(path);
    if (!in) throw error(errc::io_error, path + ": cannot open file");
    auto fail = [&](int ln, const std::string& what) { io::csv_fail(path, ln, what); };
    std::string line;
    if (!std::getline(in, line))
        fail(1, "empty file (allowed: a header x_m,y_m,<properties>; properties: " + grid_column_names() + ")");
    std::vector<std::string> head = split_csv_fields(trimmed(line));
    for (std::string& h : head) h = trimmed(h);
    if (head.size() < 3 || head[0] != "x_m" || head[1] != "y_m")
        fail(1, "header '" + trimmed(line) + "' (allowed: x_m,y_m and one or more of " + grid_column_names() + ")");
    std::vector<const grid_column*> cols;
    for (std::size_t c = 2; c < head.size(); ++c) {
        const grid_column* found = nullptr;
        for (const grid_column& g : grid_columns)
            if (head[c] == g.name) found = &g;
        if (!found)
            fail(1, fmt::format("column {} '{}' is not a property (allowed: {})", c + 1, head[c], grid_column_names()));
        for (const grid_column* o : cols)
            if (o == found) fail(1, fmt::format("column {} '{}' is given twice", c + 1, head[c]));
        cols.push_back(found);
    }
    struct row {
        double x, y;
        std::vector<double> v;
        int line;
    };
    std::vector<row> rows;
    int ln = 1;
    while (std::getline(in, line)) {
        ++ln;
        const std::string t = trimmed(line);
        if (t.empty() || t[0] == '#') continue;
        std::vector<std::string> f = split_csv_fields(t);
        if (f.size() != head.size())
            fail(ln, fmt::format("{} fields (allowed: {}, as the header)", f.size(), head.size()));
        row r{0.0, 0.0, {}, ln};
        for (std::size_t c = 0; c < f.size(); ++c) {
            const std::string cell = trimmed(f[c]);
            char* end = nullptr;
            const double v = std::strtod(cell.c_str(), &end);
            if (cell.empty() || end != cell.c_str() + cell.size())
                fail(ln, fmt::format("column {} ({}): '{}' is not a number", c + 1, head[c], cell));
            if (!std::isfinite(v))
                fail(ln, fmt::format("column {} ({}): {} (allowed: a finite number)", c + 1, head[c], cell));
            if (c == 0)
                r.x = v;
            else if (c == 1)
                r.y = v;
            else {
                const grid_column& g = *cols[c - 2];
                const double rho_w = background.water_density > 0.0 ? background.water_density : 1000.0;
                const double hi = g.field == &ice_def::density ? rho_w : g.hi;
                const bool ok = (g.lo_open ? v > g.lo : v >= g.lo) && (g.hi_open ? v < hi : v <= hi);
                if (!ok)
                    fail(ln, fmt::format("column {} ({}): {:g} is out of range (allowed: {}{:g}, {:g}{})", c + 1,
                                         head[c], v, g.lo_open ? "(" : "[", g.lo, hi, g.hi_open ? ")" : "]"));
                r.v.push_back(v);
            }
        }
        rows.push_back(std::move(r));
    }
    if (rows.size() < 4)
        fail(ln, fmt::format("{} nodes (allowed: a regular grid of at least 2 x 2 nodes)", rows.size()));
    // The distinct x and y, which must lie at a regular spacing (to 1e-6 of it).
    auto axis = [&](double row::*c, const char* name, int column, double& origin, double& spacing) {
        std::vector<double> v;
        v.reserve(rows.size());
        for (const row& r : rows) v.push_back(r.*c);
        std::sort(v.begin(), v.end());
        v.erase(std::unique(v.begin(), v.end()), v.end());
        if (v.size() < 2)
            fail(rows.front().line,
                 fmt::format("column {} ({}): every node at {:g} (allowed: at least two distinct values)", column, name,
                             v[0]));
        origin = v.front();
        spacing = (v.back() - v.front()) / static_cast<double>(v.size() - 1);
        for (std::size_t k = 0; k < v.size(); ++k)
            if (std::abs(v[k] - (origin + static_cast<double>(k) * spacing)) > 1e-6 * spacing) {
                int at = 0;
                for (const row& r : rows)
                    if (r.*c == v[k] && at == 0) at = r.line;
                fail(at, fmt::format("column {} ({}): {:g} breaks the regular spacing ({} distinct values from {:g} to "
                                     "{:g}: a spacing of {:g} m; "
                                     "allowed: a regular rectangular grid, every value at {:g} + k x {:g})",
                                     column, name, v[k], v.size(), v.front(), v.back(), spacing, origin, spacing));
            }
        return v.size();
    };
    ice_grid_def g;
    g.nx = axis(&row::x, "x_m", 1, g.x0, g.dx);
    g.ny = axis(&row::y, "y_m", 2, g.y0, g.dy);
    if (static_cast<double>(g.nx) * static_cast<double>(g.ny) > 4e6)
        fail(1, fmt::format("{} x {} nodes (allowed: at most 4e6)", g.nx, g.ny));
    g.nodes.assign(g.nx * g.ny, background);
    std::vector<int> seen(g.nodes.size(), 0);
    for (const row& r : rows) {
        const auto i = static_cast<std::size_t>(std::llround((r.x - g.x0) / g.dx)),
                   j = static_cast<std::size_t>(std::llround((r.y - g.y0) / g.dy));
        const std::size_t n = j * g.nx + i;
        if (seen[n] != 0)
            fail(
                r.line,
                fmt::format(
                    "columns 1-2 (x_m, y_m): the node ({:g}, {:g}) again (first on line {}; allowed: one row per node)",
                    r.x, r.y, seen[n]));
        seen[n] = r.line;
        for (std::size_t c = 0; c < cols.size(); ++c) g.nodes[n].*(cols[c]->field) = r.v[c];
    }
    for (std::size_t n = 0; n < seen.size(); ++n)
        if (seen[n] == 0) {
            const double x = g.x0 + static_cast<double>(n % g.nx) * g.dx,
                         y = g.y0 + static_cast<double>(n / g.nx) * g.dy;
            error_site at;
            at.file = path;
            at.key = "x_m,y_m";
            at.problem = fmt::format(
                "columns 1-2 (x_m, y_m): no row for the node ({:g}, {:g}) of the {} x {} grid: a hole (allowed: a row "
                "for "
                "every node of the regular grid; {} rows given)",
                x, y, g.nx, g.ny, rows.size());
            throw error(errc::invalid_input, path + ": " + at.problem, at);
        }
    return g;
}

}  // namespace ihi
