// Dynamics files (format: hulls/README.md "Dynamics files"). Every key is checked.
#include <cmath>
#include <fstream>

#include <fmt/format.h>

#include "ihi/dynamics.hpp"
#include "ihi/error.hpp"
#include "ihi/sweep.hpp"  // toml_string
#include "ihi/units.hpp"
#include "io/toml_reader.hpp"

namespace ihi {
namespace {

const io::range any{-100.0, 100.0};

double x_position(io::table_reader& t, double L, const char* what) {
    auto m = t.optional_number("x_m", {-1000.0, 1000.0});
    auto nd = t.optional_number("x_nd", {-1.0, 1.0});
    if (m && nd) t.fail_node(*t.raw().get("x_nd"), "x_nd", "position given twice (x_m and x_nd); keep one");
    if (!m && !nd) t.fail("x_m", fmt::format("missing the {} position (allowed: x_m from midship, or x_nd = x / L)", what));
    return m ? *m : *nd * L;
}

}  // namespace

ship_dynamics_def load_dynamics(const std::string& path) {
    const toml::table root = io::parse_toml_file(path);
    io::table_reader r(root, path, "");
    ship_dynamics_def d;
    d.name = r.string("name");
    d.provenance = r.optional_string("provenance").value_or("");
    d.water_density = r.number_or("water_density_kgpm3", {900.0, 1100.0}, d.water_density);
    d.length = r.number("length_m", {0.0, 500.0, true});
    d.draught = r.number("draught_m", {0.0, 50.0, true});
    d.x_G = r.number_or("lcg_from_midship_m", {-0.5 * d.length, 0.5 * d.length}, 0.0);
    const double L = d.length, q = 0.5 * d.water_density * L * L * d.draught;
    if (auto am = r.optional_table("added_mass")) {
        const auto est = am->optional_choice("estimate", {"clarke"});
        auto nd = [&](const char* key, double scale, double& target) {
            if (auto v = am->optional_number(key, {0.0, 10.0})) {
                if (est) am->fail_node(*am->raw().get(key), key, "given together with estimate = \"clarke\"; keep one");
                target = *v * scale;
            }
        };
        nd("m_x_nd", q, d.m_x);
        nd("m_y_nd", q, d.m_y);
        nd("J_z_nd", q * L * L, d.J_z);
        am->finish();
    }
    {
        io::table_reader h = r.table("hull");
        const std::string res = h.optional_choice("resistance", {"constant_r0", "ittc57"}).value_or("constant_r0");
        mmg_hull_def& c = d.hull;
        if (res == "constant_r0") {
            c.resistance = resistance_model::constant_r0;
            c.R0 = h.number("R0", {0.0, 1.0});
        } else {
            c.resistance = resistance_model::ittc57;
            c.wetted_surface = h.number("wetted_surface_m2", {0.0, 1e6, true});
            c.form_factor = h.number_or("form_factor", {0.0, 2.0}, 0.0);
            c.kinematic_viscosity = h.number_or("kinematic_viscosity_m2ps", {1e-7, 1e-4}, c.kinematic_viscosity);
        }
        auto k = [&](const char* key, double& target) { target = h.number_or(key, any, 0.0); };
        k("Xvv", c.Xvv); k("Xvr", c.Xvr); k("Xrr", c.Xrr); k("Xvvvv", c.Xvvvv);
        c.clarke_linear = h.optional_choice("linear_estimate", {"clarke1983"}).has_value();
        if (c.clarke_linear) {
            for (const char* key : {"Yv", "Yr", "Nv", "Nr"})
                if (const toml::node* nd = h.raw().get(key)) h.fail_node(*nd, key, "given together with linear_estimate = \"clarke1983\"; keep one");
        } else {
            c.Yv = h.number("Yv", any);
            c.Yr = h.number("Yr", any);
            c.Nv = h.number("Nv", any);
            c.Nr = h.number("Nr", any);
        }
        k("Yvvv", c.Yvvv); k("Yvvr", c.Yvvr); k("Yvrr", c.Yvrr); k("Yrrr", c.Yrrr);
        k("Nvvv", c.Nvvv); k("Nvvr", c.Nvvr); k("Nvrr", c.Nvrr); k("Nrrr", c.Nrrr);
        h.finish();
    }
    r.for_each_table("propeller", [&](io::table_reader& p) {
        propeller_def pd;
        pd.diameter = p.number("diameter_m", {0.0, 20.0, true});
        pd.x = x_position(p, L, "propeller");
        pd.y = p.number_or("y_m", {-100.0, 100.0}, 0.0);
        pd.k0 = p.number("k0", {0.0, 2.0, true});
        pd.k1 = p.number("k1", {-5.0, 5.0});
        pd.k2 = p.number("k2", {-5.0, 5.0});
        pd.wake_fraction = p.number_or("wake_fraction", {0.0, 0.9}, 0.0);
        pd.wake_decay = p.number_or("wake_decay", {0.0, 100.0}, pd.wake_decay);
        pd.thrust_deduction = p.number_or("thrust_deduction", {0.0, 0.9}, 0.0);
        pd.max_rate = p.number("max_rpm", {0.0, 1e5, true}) / 60.0;
        pd.rate_limit = p.number_or("rate_limit_rpmps", {0.0, 1e6}, 0.0) / 60.0;
        p.finish();
        d.propellers.push_back(pd);
    }, "expected a [[propeller]] table");
    r.for_each_table("rudder", [&](io::table_reader& p) {
        rudder_def rd;
        rd.area = p.number("area_m2", {0.0, 1000.0, true});
        rd.height = p.number("height_m", {0.0, 50.0, true});
        rd.x = x_position(p, L, "rudder");
        rd.y = p.number_or("y_m", {-100.0, 100.0}, 0.0);
        const long long np = static_cast<long long>(d.propellers.size());
        rd.propeller = static_cast<int>(p.optional_integer("propeller", 0, np).value_or(np > 0 ? 1 : 0)) - 1;
        rd.f_alpha = p.number("f_alpha", {0.0, 10.0, true});
        rd.epsilon = p.number_or("epsilon", {0.0, 3.0, true}, rd.epsilon);
        rd.kappa = p.number_or("kappa", {0.0, 2.0}, rd.kappa);
        rd.gamma_plus = p.number_or("gamma_plus", {0.0, 2.0}, rd.gamma_plus);
        rd.gamma_minus = p.number_or("gamma_minus", {0.0, 2.0}, rd.gamma_minus);
        rd.lever = p.number_or("lever_nd", {-2.0, 2.0}, rd.lever);
        rd.t_R = p.number_or("t_R", {0.0, 1.0}, 0.0);
        rd.a_H = p.number_or("a_H", {0.0, 2.0}, 0.0);
        rd.x_H = p.number_or("x_H_nd", {-1.0, 1.0}, 0.0);
        if (auto a = p.optional_angle("max_angle", {0.0, 90.0})) rd.max_angle = *a;
        rd.rate_limit = units::deg_to_rad(p.number_or("rate_limit_degps", {0.0, 1000.0}, 0.0));
        p.finish();
        d.rudders.push_back(rd);
    }, "expected a [[rudder]] table");
    if (auto ls = r.optional_table("low_speed")) {
        d.low_speed.floor_speed = ls->number_or("floor_speed_mps", {0.0, 100.0}, 0.0);
        ls->finish();
    }
    r.finish();
    return d;
}

void validate_dynamics(const ship_dynamics_def& d, const hull_def& hull, const std::string& where) {
    auto bad = [&](const std::string& what) { throw error(errc::invalid_input, fmt::format("{}: {}", where, what)); };
    if (!(d.water_density > 0.0)) bad("water_density must be > 0");
    if (!(hull.mass > 0.0 && hull.yaw_inertia > 0.0)) bad("the hull needs a positive mass and yaw inertia for a free manoeuvre");
    const double L = d.length > 0.0 ? d.length : hull.length;
    if (std::abs(L - hull.length) > 0.2 * hull.length)
        bad(fmt::format("length {:g} m differs from the hull's {:g} m by more than 20 % (a dynamics file of another ship or scale?)", L, hull.length));
    if (!(std::abs(d.x_G) < 0.5 * L)) bad("lcg_from_midship must lie within the length");
    if (d.propellers.size() > max_units || d.rudders.size() > max_units)
        bad(fmt::format("{} propellers and {} rudders (allowed: at most {} of each)", d.propellers.size(), d.rudders.size(), max_units));
    for (std::size_t i = 0; i < d.propellers.size(); ++i) {
        const auto& p = d.propellers[i];
        if (!(p.diameter > 0.0 && p.max_rate > 0.0)) bad(fmt::format("propeller[{}]: diameter and max_rpm must be > 0", i + 1));
        if (!(p.k0 > 0.0)) bad(fmt::format("propeller[{}]: k0 must be > 0", i + 1));
    }
    for (std::size_t j = 0; j < d.rudders.size(); ++j) {
        const auto& rd = d.rudders[j];
        if (!(rd.area > 0.0 && rd.height > 0.0 && rd.f_alpha > 0.0)) bad(fmt::format("rudder[{}]: area, height and f_alpha must be > 0", j + 1));
        if (rd.propeller >= static_cast<int>(d.propellers.size())) bad(fmt::format("rudder[{}]: propeller index out of range", j + 1));
        if (rd.propeller >= 0 && d.propellers[static_cast<std::size_t>(rd.propeller)].diameter > 1.5 * rd.height)
            bad(fmt::format("rudder[{}]: propeller diameter more than 1.5 x the rudder height (allowed eta = D/H <= 1.5)", j + 1));
        if (!(rd.max_angle > 0.0)) bad(fmt::format("rudder[{}]: max_angle must be > 0", j + 1));
    }
}

void save_dynamics_estimate(const dynamics_estimate& e, const std::string& path, const std::string& header) {
    const ship_dynamics_def& d = e.def;
    std::string s;
    for (std::size_t start = 0; !header.empty();) {
        const std::size_t end = header.find('\n', start);
        s += "# " + header.substr(start, end == std::string::npos ? std::string::npos : end - start) + "\n";
        if (end == std::string::npos) break;
        start = end + 1;
    }
    s += fmt::format(
        "# ESTIMATED, not measured: each value is followed by the formula that gave it; [A] = assumed.\n"
        "# C_B = m / (rho L B d) = {:.4f}. Format: hulls/README.md \"Dynamics files\".\n",
        e.block_coefficient);
    // One line `key = value` padded to a column, then `# formula`.
    auto line = [&](const std::string& key, const std::string& value, const std::string& fkey) {
        const std::string kv = key + " = " + value;
        const std::string f = e.formula(fkey);
        s += f.empty() ? kv + "\n" : fmt::format("{:<34} # {}\n", kv, f);
    };
    auto num = [](double v) { return fmt::format("{:.8g}", v); };
    line("name", toml_string(d.name), "");
    line("provenance", toml_string(d.provenance), "");
    line("water_density_kgpm3", num(d.water_density), "water_density_kgpm3");
    line("length_m", fmt::format("{:.9g}", d.length), "length_m");
    line("draught_m", fmt::format("{:.9g}", d.draught), "draught_m");
    line("lcg_from_midship_m", fmt::format("{:.9g}", d.x_G), "lcg_from_midship_m");
    const double q = 0.5 * d.water_density * d.length * d.length * d.draught;
    s += "\n[added_mass]\n";
    line("m_x_nd", num(d.m_x / q), "added_mass.m_x_nd");
    line("m_y_nd", num(d.m_y / q), "added_mass.m_y_nd");
    line("J_z_nd", num(d.J_z / (q * d.length * d.length)), "added_mass.J_z_nd");
    const mmg_hull_def& h = d.hull;
    s += "\n[hull]\n";
    line("resistance", "\"ittc57\"", "");
    line("wetted_surface_m2", num(h.wetted_surface), "hull.wetted_surface_m2");
    line("form_factor", num(h.form_factor), "hull.form_factor");
    line("kinematic_viscosity_m2ps", num(h.kinematic_viscosity), "hull.kinematic_viscosity_m2ps");
    const std::pair<const char*, double> coeffs[] = {
        {"Yv", h.Yv},     {"Yr", h.Yr},       {"Nv", h.Nv},     {"Nr", h.Nr},     {"Xvv", h.Xvv},   {"Xvr", h.Xvr},
        {"Xrr", h.Xrr},   {"Xvvvv", h.Xvvvv}, {"Yvvv", h.Yvvv}, {"Yvvr", h.Yvvr}, {"Yvrr", h.Yvrr}, {"Yrrr", h.Yrrr},
        {"Nvvv", h.Nvvv}, {"Nvvr", h.Nvvr},   {"Nvrr", h.Nvrr}, {"Nrrr", h.Nrrr}};
    for (const auto& [k, v] : coeffs) {
        const std::string fkey = std::string("hull.") + k;
        if (v != 0.0 || !e.formula(fkey).empty()) line(k, num(v), fkey);
    }
    for (const propeller_def& p : d.propellers) {
        s += "\n[[propeller]]\n";
        line("diameter_m", num(p.diameter), "propeller.diameter_m");
        line("x_nd", num(p.x / d.length), "propeller.x_nd");
        line("y_m", num(p.y), "propeller.y_m");
        line("k0", num(p.k0), "propeller.k0");
        line("k1", num(p.k1), "");
        line("k2", num(p.k2), "");
        line("wake_fraction", num(p.wake_fraction), "propeller.wake_fraction");
        line("thrust_deduction", num(p.thrust_deduction), "propeller.thrust_deduction");
        line("max_rpm", num(p.max_rate * 60.0), "propeller.max_rpm");
        line("rate_limit_rpmps", num(p.rate_limit * 60.0), "propeller.rate_limit_rpmps");
    }
    for (const rudder_def& r : d.rudders) {
        s += "\n[[rudder]]\n";
        line("area_m2", num(r.area), "rudder.area_m2");
        line("height_m", num(r.height), "rudder.height_m");
        line("x_nd", num(r.x / d.length), "rudder.x_nd");
        line("y_m", num(r.y), "");
        line("propeller", fmt::format("{}", r.propeller + 1), "");
        line("f_alpha", num(r.f_alpha), "rudder.f_alpha");
        line("epsilon", num(r.epsilon), "rudder.epsilon");
        line("kappa", num(r.kappa), "");
        line("gamma_plus", num(r.gamma_plus), "");
        line("gamma_minus", num(r.gamma_minus), "");
        line("lever_nd", num(r.lever), "");
        line("t_R", num(r.t_R), "");
        line("a_H", num(r.a_H), "");
        line("x_H_nd", num(r.x_H), "");
        line("max_angle_deg", num(units::rad_to_deg(r.max_angle)), "");
        line("rate_limit_degps", num(units::rad_to_deg(r.rate_limit)), "rudder.rate_limit_degps");
    }
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) throw error(errc::io_error, path + ": cannot write file");
    out << s;
    if (!out.flush()) throw error(errc::io_error, path + ": write failed");
}

}  // namespace ihi
