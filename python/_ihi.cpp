// The `ihi._ihi` extension: pybind11 bindings of the C++ API (docs/python.md). The pure Python
// layer (python/ihi/) adds the conveniences: Result, sweeps, Dask, pandas.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ihi/ihi.hpp"

namespace py = pybind11;
using namespace pybind11::literals;

namespace {

// --- errors: ihi::error -> the exception classes of ihi/_errors.py (same message) ----------------
void translate_error(const ihi::error& e) {
    const char* name = "Error";
    switch (e.code()) {
        case ihi::errc::invalid_input: name = "InputError"; break;
        case ihi::errc::simulation_error: name = "SimulationError"; break;
        case ihi::errc::geometry_error: name = "GeometryError"; break;
        case ihi::errc::io_error: name = "FileError"; break;
        case ihi::errc::illegal_state: name = "StateError"; break;
        case ihi::errc::interrupted: name = "Interrupted"; break;
    }
    py::object cls = py::module_::import("ihi._errors").attr(name);
    // The error's fields as attributes (None where absent).
    const ihi::error_site& at = e.site();
    py::dict fields;
    if (!at.file.empty()) fields["file"] = at.file;
    if (at.line > 0) fields["line"] = at.line;
    if (at.column > 0) fields["column"] = at.column;
    if (!at.key.empty()) fields["key"] = at.key;
    if (at.row > 0) fields["row"] = at.row;
    if (!at.problem.empty()) fields["problem"] = at.problem;
    if (at.step >= 0) {
        fields["step"] = at.step;
        fields["time"] = at.time;
    }
    if (!at.stage.empty()) fields["stage"] = at.stage;
    py::object exc = cls(e.what(), **fields);
    PyErr_SetObject(cls.ptr(), exc.ptr());
}

// A Python value of an options dict, grid or override as TOML value text.
std::string toml_text(const std::string& key, py::handle h) {
    const py::object v = py::reinterpret_borrow<py::object>(h);
    if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
    if (py::isinstance<py::int_>(v)) return py::str(v).cast<std::string>();
    if (py::isinstance<py::float_>(v)) return ihi::toml_number(v.cast<double>());
    if (py::isinstance<py::str>(v)) return ihi::toml_string(v.cast<std::string>());
    // numpy scalars and other numbers
    if (py::hasattr(v, "__float__") && !py::isinstance<py::str>(v)) {
        if (py::hasattr(v, "dtype") && py::str(v.attr("dtype").attr("kind")).cast<std::string>() == "b")
            return v.cast<bool>() ? "true" : "false";
        if (py::hasattr(v, "dtype") && py::str(v.attr("dtype").attr("kind")).cast<std::string>() == "i")
            return py::str(py::int_(v)).cast<std::string>();
        return ihi::toml_number(py::float_(v).cast<double>());
    }
    // A list or tuple (or a 1-D array) is a TOML array: [x, y] points, [[x, y], ...] polygons.
    if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v) || py::hasattr(v, "tolist")) {
        const py::object seq = py::hasattr(v, "tolist") ? v.attr("tolist")() : v;
        if (py::isinstance<py::list>(seq) || py::isinstance<py::tuple>(seq)) {
            std::string out = "[";
            for (const py::handle item : seq) out += (out.size() > 1 ? ", " : "") + toml_text(key, item);
            return out + "]";
        }
    }
    throw py::type_error(key + ": expected a bool, int, float, str or a list of them, got " +
                         py::str(py::type::handle_of(v).attr("__name__")).cast<std::string>());
}

std::vector<std::pair<std::string, std::string>> key_values(const py::object& d, const std::string& what) {
    std::vector<std::pair<std::string, std::string>> out;
    if (d.is_none()) return out;
    if (!py::isinstance<py::dict>(d)) throw py::type_error(what + ": expected a dict of key -> value");
    for (auto item : d.cast<py::dict>()) {
        const std::string key = py::str(item.first).cast<std::string>();
        out.emplace_back(key, toml_text(what + "[" + key + "]", item.second));
    }
    return out;
}

// --- arrays -----------------------------------------------------------------------------------
py::array_t<double> ring_array(const ihi::ring& r) {
    py::array_t<double> a({static_cast<py::ssize_t>(r.size()), py::ssize_t{2}});
    auto m = a.mutable_unchecked<2>();
    for (std::size_t i = 0; i < r.size(); ++i) {
        m(static_cast<py::ssize_t>(i), 0) = r[i].x;
        m(static_cast<py::ssize_t>(i), 1) = r[i].y;
    }
    return a;
}

// The channel as a list of polygons, each a list of rings (outer first, then the holes), each
// ring an (n, 2) array of earth-frame x, y [m].
py::list channel_list(const std::vector<ihi::polygon_with_holes>& ch) {
    py::list out;
    for (const auto& p : ch) {
        py::list rings;
        rings.append(ring_array(p.outer));
        for (const auto& h : p.holes) rings.append(ring_array(h));
        out.append(rings);
    }
    return out;
}

template <class F>
py::array_t<double> column(std::size_t n, F f) {
    py::array_t<double> a(static_cast<py::ssize_t>(n));
    auto m = a.mutable_unchecked<1>();
    for (std::size_t i = 0; i < n; ++i) m(static_cast<py::ssize_t>(i)) = f(i);
    return a;
}

// Time series: the columns of timeseries.csv, the same names in the same order (one definition:
// the library's timeseries layout, run_record::columns), a row per step.
py::dict series_dict(const ihi::run_record& rec) {
    py::dict d;
    const std::size_t nc = rec.columns.size(), n = nc > 0 ? rec.table.size() / nc : 0;
    for (std::size_t c = 0; c < nc; ++c)
        d[py::str(rec.columns[c])] = column(n, [&](std::size_t i) { return rec.table[i * nc + c]; });
    return d;
}

// The summary of a run: the sweep table's columns, the manoeuvre indices, the IMO criteria and
// the timing (the only entries that change between identical runs).
py::dict summary_dict(const ihi::run_result& r) {
    py::dict d;
    for (const auto& [name, value] : ihi::summary_columns(r)) d[py::str(name)] = value;
    py::dict idx;
    for (const auto& [name, value] : r.indices) idx[py::str(name)] = value;
    d["indices"] = idx;
    py::list imo;
    for (const auto& c : r.imo) imo.append(py::dict("name"_a = c.name, "value"_a = c.value, "limit"_a = c.limit, "pass"_a = c.pass));
    d["imo"] = imo;
    d["ship_L_over_V_s"] = r.ship_L_over_V;
    d["performance"] = py::dict("wall_time_s"_a = r.wall_time, "wall_time_per_step_s"_a = r.wall_time_per_step,
                                "real_time_factor"_a = r.real_time_factor);
    return d;
}

// --- state serialisation (ihi::simulation_state::serialize / simulation::deserialize_state) ----
// A saved state: the C++ snapshot, or its bytes (after unpickling) until a simulation restores it
// (deserialize_state checks the bytes against that simulation's model and mode).
struct py_state {
    ihi::simulation_state state;
    std::optional<std::string> bytes;
    std::int64_t step_index = 0;
};

std::string serialize_state(const ihi::simulation_state& s) {
    const std::vector<std::uint8_t> v = s.serialize();
    return std::string(reinterpret_cast<const char*>(v.data()), v.size());
}

ihi::simulation_state deserialize_state(const ihi::simulation& sim, const std::string& b) {
    return sim.deserialize_state(reinterpret_cast<const std::uint8_t*>(b.data()), b.size());
}

std::string state_bytes(const py_state& s) { return s.bytes ? *s.bytes : serialize_state(s.state); }

// --- scenario and simulation ------------------------------------------------------------------
using scenario_ptr = std::shared_ptr<ihi::scenario>;

std::unique_ptr<ihi::simulation> simulation_of(const ihi::scenario& s) {
    auto m = ihi::make_model(s.model);
    if (s.free) return std::make_unique<ihi::simulation>(m, s.free->initial, s.free->actuators, s.free->law);
    if (ihi::is_host_only(s)) return std::make_unique<ihi::simulation>(m, ihi::motion_sample{});  // a model for a host (mode 2)
    return std::make_unique<ihi::simulation>(m, s.manoeuvre);
}

ihi::motion_sample ship_state(double x, double y, double psi, double u, double v, double r) {
    ihi::motion_sample s;
    s.pose = {x, y, psi};
    s.velocity = {u, v, r};
    return s;
}

py::dict record_dict(ihi::run_record rec) {
    return py::dict("timeseries"_a = series_dict(rec), "summary"_a = summary_dict(rec.result), "channel"_a = channel_list(rec.channel));
}

}  // namespace

PYBIND11_MODULE(_ihi, m) {
    m.doc() = "ihi._ihi: bindings of the ihi C++ library (ship manoeuvring in level ice, the IHI model). "
              "Use the package `ihi`, which re-exports these names.";
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const ihi::error& e) {
            translate_error(e);
        }
    });
    m.attr("__version__") = std::string(ihi::library_version());
    m.def("_raise_library_error", [](const std::string& code, const std::string& message) {
        for (ihi::errc c : {ihi::errc::invalid_input, ihi::errc::geometry_error, ihi::errc::simulation_error, ihi::errc::io_error,
                            ihi::errc::illegal_state, ihi::errc::interrupted})
            if (code == ihi::to_string(c)) throw ihi::error(c, message);
        throw py::value_error("_raise_library_error: unknown code '" + code + "'");
    }, "code"_a, "message"_a, "Throws ihi::error{code, message} in C++ (for the tests of the exception translation).");

    py::class_<ihi::generalized_force>(m, "Load", "Planar load on the hull in body axes about the centre of mass: X surge [N] "
                                                  "(resistance negative), Y sway [N] (to starboard), N yaw moment [N m] (bow to starboard).")
        .def(py::init([](double X, double Y, double N) { return ihi::generalized_force{X, Y, N}; }), "X"_a = 0.0, "Y"_a = 0.0, "N"_a = 0.0)
        .def_readwrite("X", &ihi::generalized_force::X, "surge force [N]")
        .def_readwrite("Y", &ihi::generalized_force::Y, "sway force [N]")
        .def_readwrite("N", &ihi::generalized_force::N, "yaw moment [N m]")
        .def("__iter__", [](const ihi::generalized_force& f) { return py::iter(py::make_tuple(f.X, f.Y, f.N)); })
        .def("__eq__", [](const ihi::generalized_force& a, const ihi::generalized_force& b) { return a.X == b.X && a.Y == b.Y && a.N == b.N; })
        .def("__repr__", [](const ihi::generalized_force& f) {
            return "Load(X=" + py::repr(py::float_(f.X)).cast<std::string>() + ", Y=" + py::repr(py::float_(f.Y)).cast<std::string>() +
                   ", N=" + py::repr(py::float_(f.N)).cast<std::string>() + ")";
        });

    py::class_<ihi::force_breakdown>(m, "Forces", "Ice loads of one step by module; total = breaking + clearing + buoyancy.")
        .def_readonly("breaking", &ihi::force_breakdown::breaking, "breaking (bending, shear or crushing) load")
        .def_readonly("clearing", &ihi::force_breakdown::clearing, "clearing (turning, sliding, submergence) load")
        .def_readonly("buoyancy", &ihi::force_breakdown::buoyancy, "buoyancy load of the submerged broken ice")
        .def_readonly("total", &ihi::force_breakdown::total, "sum of the three modules")
        .def("as_dict", [](const ihi::force_breakdown& f) {
            py::dict d;
            const std::pair<const char*, const ihi::generalized_force*> mods[] = {
                {"breaking", &f.breaking}, {"clearing", &f.clearing}, {"buoyancy", &f.buoyancy}, {"total", &f.total}};
            for (const auto& [name, g] : mods) d[name] = py::dict("X"_a = g->X, "Y"_a = g->Y, "N"_a = g->N);
            return d;
        }, "the loads as {module: {'X':, 'Y':, 'N':}}")
        .def("__repr__", [](const ihi::force_breakdown& f) {
            return "Forces(total=" + py::repr(py::cast(f.total)).cast<std::string>() + ")";
        });

    py::class_<ihi::load_smoother>(
        m, "LoadSmoother",
        "Trailing moving mean of the loads of every module over window_s seconds of steps of dt "
        "(max(1, round(window_s / dt)) steps, the current one included; [output] smoothing_s). "
        "window_s = 0 is off (the smoothed loads are the raw ones).")
        .def(py::init<double, double>(), "window_s"_a, "dt"_a)
        .def(
            "push", [](ihi::load_smoother& sm, const ihi::force_breakdown& raw) { return sm.push(raw); }, "raw"_a,
            "adds one step's raw Forces; returns the smoothed Forces (the raw ones are unchanged)")
        .def_property_readonly("value", &ihi::load_smoother::value, "the last smoothed Forces")
        .def_property_readonly("window_steps", &ihi::load_smoother::window_steps, "steps in the window (1 when off)");

    py::class_<ihi::hydro_breakdown>(m, "HydroForces", "Open-water forces of a free manoeuvre (hull, propellers, rudders), body axes.")
        .def_readonly("hull", &ihi::hydro_breakdown::hull, "hull (manoeuvring) forces, MMG [N, N m]")
        .def_readonly("propeller", &ihi::hydro_breakdown::propeller, "sum of the propeller forces [N, N m]")
        .def_readonly("rudder", &ihi::hydro_breakdown::rudder, "sum of the rudder forces [N, N m]")
        .def_readonly("total", &ihi::hydro_breakdown::total, "hull + propeller + rudder [N, N m]")
        .def_readonly("thrust", &ihi::hydro_breakdown::thrust, "sum of the propeller thrusts [N]")
        .def_readonly("advance_ratio", &ihi::hydro_breakdown::advance_ratio, "J of the first propeller [-]");

    py::class_<ihi::motion_sample>(m, "ShipState", "Pose of the centre of mass (earth frame: x, y [m], heading psi [rad], bow to "
                                                   "starboard positive) and body velocities (u, v [m/s], r [rad/s]).")
        .def(py::init(&ship_state), "x"_a = 0.0, "y"_a = 0.0, "psi"_a = 0.0, "u"_a = 0.0, "v"_a = 0.0, "r"_a = 0.0)
        .def_property("x", [](const ihi::motion_sample& s) { return s.pose.x; }, [](ihi::motion_sample& s, double v) { s.pose.x = v; }, "[m]")
        .def_property("y", [](const ihi::motion_sample& s) { return s.pose.y; }, [](ihi::motion_sample& s, double v) { s.pose.y = v; }, "[m]")
        .def_property("psi", [](const ihi::motion_sample& s) { return s.pose.psi; }, [](ihi::motion_sample& s, double v) { s.pose.psi = v; },
                      "heading [rad]")
        .def_property("u", [](const ihi::motion_sample& s) { return s.velocity.u; }, [](ihi::motion_sample& s, double v) { s.velocity.u = v; },
                      "surge velocity [m/s]")
        .def_property("v", [](const ihi::motion_sample& s) { return s.velocity.v; }, [](ihi::motion_sample& s, double v) { s.velocity.v = v; },
                      "sway velocity [m/s]")
        .def_property("r", [](const ihi::motion_sample& s) { return s.velocity.r; }, [](ihi::motion_sample& s, double v) { s.velocity.r = v; },
                      "yaw rate [rad/s]")
        .def_property_readonly("drift", [](const ihi::motion_sample& s) { return ihi::drift_angle(s.velocity); },
                               "drift angle atan2(-v, u) [rad]")
        .def("__eq__", [](const ihi::motion_sample& a, const ihi::motion_sample& b) {
            return a.pose.x == b.pose.x && a.pose.y == b.pose.y && a.pose.psi == b.pose.psi && a.velocity.u == b.velocity.u &&
                   a.velocity.v == b.velocity.v && a.velocity.r == b.velocity.r;
        })
        .def("__repr__", [](const ihi::motion_sample& s) {
            return py::str("ShipState(x={!r}, y={!r}, psi={!r}, u={!r}, v={!r}, r={!r})")
                .format(s.pose.x, s.pose.y, s.pose.psi, s.velocity.u, s.velocity.v, s.velocity.r)
                .cast<std::string>();
        });

    py::class_<ihi::ice_def>(
        m, "Ice",
        "Level-ice and water properties (SI). Values left at their 'derived' default (0; -1 for the "
        "friction) are filled when a Model is built, from the preset and the hull's scale: thickness "
        "and flexural strength of the Terry Fox tank ice (40 mm, 31.5 kPa at 1:21.8) Froude-scaled to the "
        "hull, then E, crushing and shear strength and friction from the preset (model_ice: ratios of "
        "tank ice; sea_ice: first-year sea ice; automatic: by the hull's scale).")
        .def(py::init([](double thickness, double flexural_strength, double crushing_strength, double shear_strength,
                         double elastic_modulus, double poisson, double density, double water_density, double friction,
                         const std::string& preset) {
                 ihi::ice_def d{thickness, flexural_strength, crushing_strength, shear_strength, elastic_modulus,
                                poisson, density, water_density, friction, ihi::ice_preset::automatic};
                 if (preset == "model_ice")
                     d.preset = ihi::ice_preset::model_ice;
                 else if (preset == "sea_ice")
                     d.preset = ihi::ice_preset::sea_ice;
                 else if (preset != "automatic")
                     throw ihi::error(ihi::errc::invalid_input, "ice.preset: '" + preset + "' is not a valid choice (allowed: automatic, model_ice, sea_ice)");
                 return d;
             }),
             "thickness"_a = 0.0, "flexural_strength"_a = 0.0, "crushing_strength"_a = 0.0, "shear_strength"_a = 0.0,
             "elastic_modulus"_a = 0.0, "poisson"_a = 0.3, "density"_a = 900.0, "water_density"_a = 0.0,
             "friction"_a = -1.0, "preset"_a = "automatic",
             "Level ice; the values are checked when a Model is built (ihi.InputError names the field and the allowed "
             "range).")
        .def_property_readonly(
            "preset", [](const ihi::ice_def& i) { return std::string(ihi::to_string(i.preset)); },
            "automatic, model_ice or sea_ice")
        .def_readwrite("thickness", &ihi::ice_def::thickness,
                       "h [m]; 0 = the Terry Fox tank ice (40 mm) Froude-scaled to the hull")
        .def_readwrite("flexural_strength", &ihi::ice_def::flexural_strength,
                       "sigma_f [Pa]; 0 = the Terry Fox tank ice (31.5 kPa) Froude-scaled to the hull")
        .def_readwrite("crushing_strength", &ihi::ice_def::crushing_strength,
                       "sigma_c [Pa]; 0 = from the preset (model_ice: 2.5 sigma_f; sea_ice: 3 MPa)")
        .def_readwrite("shear_strength", &ihi::ice_def::shear_strength, "tau_s [Pa]; 0 = 1.25 sigma_f (both presets)")
        .def_readwrite("elastic_modulus", &ihi::ice_def::elastic_modulus,
                       "E [Pa]; 0 = from the preset (model_ice: 2000 sigma_f; sea_ice: 5 GPa)")
        .def_readwrite("poisson", &ihi::ice_def::poisson, "nu [-]")
        .def_readwrite("density", &ihi::ice_def::density, "rho_i [kg/m^3]")
        .def_readwrite("water_density", &ihi::ice_def::water_density,
                       "rho_w [kg/m^3]; 0 = from the hull's scale: 1000 for a model, 1025 (sea water) at full scale")
        .def_readwrite("friction", &ihi::ice_def::friction,
                       "hull-ice friction coefficient [-]; -1 = from the preset (model_ice: 0.01; sea_ice: 0.1)")
        .def_property_readonly(
            "characteristic_length",
            [](const ihi::ice_def& i) { return ihi::characteristic_length(ihi::complete_ice(i)); },
            "l_c [m] (derived values completed for the Terry Fox model's scale; Model.ice has the model's)")
        .def("__repr__", [](const ihi::ice_def& i) {
            return py::str("Ice(thickness={!r}, flexural_strength={!r})").format(i.thickness, i.flexural_strength).cast<std::string>();
        });

    py::class_<ihi::hull_def>(m, "Hull", "A hull: waterline nodes (body frame, x forward, y starboard) with their frame angles, "
                                         "main particulars and mass. Load with ihi.load_hull().")
        .def_readonly("name", &ihi::hull_def::name, "the hull's name (hull file key name)")
        .def_readonly("provenance", &ihi::hull_def::provenance, "where the geometry comes from (hull file key provenance)")
        .def_readonly("scale", &ihi::hull_def::scale, "geometric scale (model / full) [-]")
        .def_readonly("length", &ihi::hull_def::length, "waterline length [m]")
        .def_readonly("beam", &ihi::hull_def::beam, "waterline beam [m]")
        .def_readonly("draught", &ihi::hull_def::draught, "[m]")
        .def_readonly("mass", &ihi::hull_def::mass, "[kg]")
        .def_readonly("yaw_inertia", &ihi::hull_def::yaw_inertia, "[kg m^2]")
        .def_property_readonly("starboard", [](const ihi::hull_def& h) {
            py::array_t<double> a({static_cast<py::ssize_t>(h.starboard.size()), py::ssize_t{3}});
            auto w = a.mutable_unchecked<2>();
            for (std::size_t i = 0; i < h.starboard.size(); ++i) {
                w(static_cast<py::ssize_t>(i), 0) = h.starboard[i].x;
                w(static_cast<py::ssize_t>(i), 1) = h.starboard[i].y;
                w(static_cast<py::ssize_t>(i), 2) = h.starboard[i].psi;
            }
            return a;
        }, "starboard waterline nodes, stem to stern: (n, 3) array of x [m], y [m], psi [rad]")
        .def("__repr__", [](const ihi::hull_def& h) { return py::str("Hull({!r}, length={!r})").format(h.name, h.length).cast<std::string>(); });
    m.def("load_hull", &ihi::load_hull, "path"_a, "Loads and validates a hull file (TOML). Raises ihi.InputError naming the file, line and key.");
    m.def(
        "import_hull",
        [](const std::string& source, double draught_m, const std::string& output, const std::string& units,
           double trim_deg, double heel_deg, double scale_ratio, double source_scale_ratio, double density,
           int segments, const std::string& name, bool offsets) {
            ihi::hull_import_options o;
            o.units = units;
            o.draught = draught_m;
            o.trim = ihi::units::deg_to_rad(trim_deg);
            o.heel = ihi::units::deg_to_rad(heel_deg);
            o.scale_ratio = scale_ratio;
            o.source_scale_ratio = source_scale_ratio;
            o.density = density;
            o.segments = segments;
            o.name = name;
            ihi::hull_import_result r;
            {
                py::gil_scoped_release release;
                r = offsets ? ihi::import_hull_offsets(source, o) : ihi::import_hull_mesh(source, o);
            }
            if (!output.empty()) {
                namespace fs = std::filesystem;
                const fs::path out_dir = fs::absolute(output).parent_path();
                r.hull.source.file = fs::relative(fs::absolute(source), out_dir).generic_string();
                const std::string header =
                    "Imported by ihi.import_hull (Python, ihi " + std::string(ihi::library_version()) + ") from " +
                    r.hull.source.file + " (sha256 " + r.hull.source.sha256 + ").\n" + r.hull.provenance +
                    ".\nFrame: body axes, x forward, y starboard, metres. Check the picture: ihi hull show " +
                    fs::path(output).filename().string() + " -o hull.svg";
                const std::string tmp = output + ".incomplete";
                try {
                    ihi::save_hull(r.hull, tmp, header, r.lcg);
                    fs::rename(tmp, output);
                } catch (...) {
                    std::error_code ec;
                    fs::remove(tmp, ec);
                    throw;
                }
            }
            py::dict d;
            d["hull"] = r.hull;
            d["volume_m3"] = r.volume;
            d["lcg_m"] = r.lcg;
            d["waterplane_area_m2"] = r.waterplane_area;
            d["stem_angle_rad"] = r.stem_angle;
            d["entrance_angle_rad"] = r.entrance_angle;
            d["warnings"] = r.warnings;
            return d;
        },
        "source"_a, "draught_m"_a, "output"_a = "", "units"_a = "m", "trim_deg"_a = 0.0, "heel_deg"_a = 0.0,
        "scale_ratio"_a = 1.0, "source_scale_ratio"_a = 1.0, "density_kgpm3"_a = 1025.0, "segments"_a = 160,
        "name"_a = "", "offsets"_a = false,
        "Imports a hull from a surface mesh (STL, OBJ, OFF, PLY) or, with offsets=True, an offsets table, as `ihi hull "
        "import`: units of the source (m, mm, cm, in, ft), draught [m], trim and heel [deg], scale_ratio (a 1:lambda "
        "model of a full-scale source; not a unit conversion). With `output` the hull file is written (complete or not "
        "at all). Returns {'hull': Hull, 'volume_m3', 'lcg_m', 'waterplane_area_m2', 'stem_angle_rad', "
        "'entrance_angle_rad', 'warnings': [str]}. Raises ihi.InputError for bad geometry or options.");

    py::class_<ihi::ship_dynamics_def>(m, "Dynamics", "Open-water hull forces, propellers and rudders of a free manoeuvre (MMG). "
                                                      "Load with ihi.load_dynamics().");
    m.def("load_dynamics", &ihi::load_dynamics, "path"_a, "Loads a dynamics file (TOML) for free manoeuvres.");

    py::class_<ihi::motion, std::shared_ptr<ihi::motion>>(m, "Motion", "A prescribed manoeuvre: pose and body velocities as pure functions "
                                                                        "of time (one motion may drive many simulations).")
        .def("sample", &ihi::motion::sample, "t"_a, "ShipState at time t [s]")
        .def_property_readonly("type", &ihi::motion::type, "manoeuvre type name")
        .def_property_readonly("nominal_speed", &ihi::motion::nominal_speed, "[m/s]")
        .def_property_readonly("parameters", [](const ihi::motion& mo) {
            py::dict d;
            for (const auto& [k, v] : mo.parameters()) d[py::str(k)] = v;
            return d;
        }, "the manoeuvre's parameters (name with unit -> value)")
        .def("__repr__", [](const ihi::motion& mo) { return "Motion(" + mo.type() + ")"; });
    auto motion_ptr = [](std::shared_ptr<const ihi::motion> p) { return std::const_pointer_cast<ihi::motion>(std::move(p)); };
    m.def("straight", [=](double speed, double heading) { return motion_ptr(ihi::make_straight(speed, {0.0, 0.0, heading})); }, "speed"_a,
          "heading"_a = 0.0, "Straight ahead at `speed` [m/s] on `heading` [rad].");
    m.def("backing", [=](double speed, double heading) { return motion_ptr(ihi::make_backing(speed, {0.0, 0.0, heading})); }, "speed"_a,
          "heading"_a = 0.0, "Stern first at `speed` [m/s] (u = -speed).");
    m.def("constant_radius", [=](double speed, double radius, double drift, const std::string& turn) {
              if (turn != "starboard" && turn != "port")
                  throw ihi::error(ihi::errc::invalid_input, "turn: '" + turn + "' (allowed: starboard, port)");
              return motion_ptr(ihi::make_constant_radius(speed, radius, drift,
                                                          turn == "port" ? ihi::turn_direction::port : ihi::turn_direction::starboard));
          },
          "speed"_a, "radius"_a, "drift"_a = 0.0, "turn"_a = "starboard",
          "Constant-radius turn: tangential `speed` [m/s], `radius` [m], `drift` [rad] (bow inside the turn positive).");
    m.def("pure_sway", [=](double speed, double amplitude, double period) { return motion_ptr(ihi::make_pure_sway(speed, amplitude, period)); },
          "speed"_a, "amplitude"_a, "period"_a, "PMM pure sway: x = U t, y = A sin(2 pi t / T), heading fixed.");
    m.def("pure_yaw", [=](double speed, double amplitude, double period) { return motion_ptr(ihi::make_pure_yaw(speed, amplitude, period)); },
          "speed"_a, "amplitude"_a, "period"_a, "PMM pure yaw: the pure sway path with the heading along it.");
    m.def("motion_table", [=](const std::string& path) { return motion_ptr(ihi::load_motion_table(path)); }, "path"_a,
          "A motion from a CSV table of poses (t_s,x_m,y_m,psi_rad) or body velocities (t_s,u_mps,v_mps,r_radps).");

    py::class_<ihi::control_law, std::shared_ptr<ihi::control_law>>(m, "ControlLaw", "Actuator orders of a free manoeuvre as a function of time "
                                                                                       "and state (from a scenario).")
        .def_property_readonly("type", &ihi::control_law::type, "control law type name (e.g. zigzag, turning_circle)");

    py::class_<ihi::model, std::shared_ptr<ihi::model>>(m, "Model", "A validated, immutable model (hull, ice, options, dt), shareable by "
                                                                     "many simulations and threads.")
        .def(py::init([](const ihi::hull_def& hull, std::optional<ihi::ice_def> ice, const py::object& options, double dt, bool open_water,
                         std::optional<ihi::ship_dynamics_def> dynamics, const py::object& initial_channel) {
                 ihi::model_def d;
                 d.hull = hull;
                 if (ice) d.ice = *ice;
                 std::string text;  // the dict as the text of an [options] table, read by the scenario reader
                 for (const auto& [key, value] : key_values(options, "options")) text += ihi::toml_string(key) + " = " + value + "\n";
                 d.options = ihi::read_options_text(text, "options");
                 d.dt = dt;
                 d.open_water = open_water;
                 d.dynamics = std::move(dynamics);
                 if (!initial_channel.is_none()) {
                     for (auto item : initial_channel.cast<py::dict>()) {
                         const std::string k = py::str(item.first).cast<std::string>();
                         const double v = item.second.cast<double>();
                         if (k == "edge_gap") d.initial_channel.edge_gap = v;
                         else if (k == "dock_length") d.initial_channel.dock_length = v;
                         else if (k == "open_water_extent") d.initial_channel.open_water_extent = v;
                         else throw ihi::error(ihi::errc::invalid_input, "initial_channel: unknown key '" + k +
                                                                         "' (allowed: edge_gap, dock_length, open_water_extent)");
                     }
                 }
                 return std::const_pointer_cast<ihi::model>(ihi::make_model(std::move(d)));
             }),
             "hull"_a, "ice"_a = py::none(), "options"_a = py::none(), "dt"_a = 0.01, "open_water"_a = false, "dynamics"_a = py::none(),
             "initial_channel"_a = py::none(),
             "Builds and validates a model. `options` is a dict with the keys of a scenario's [options] table, e.g. "
             "{'segments_per_side': 40, 'breaking_model': 'kashtelyan_cusp'}; `initial_channel` a dict with edge_gap, dock_length, "
             "open_water_extent. Raises ihi.InputError.")
        .def_property_readonly("dt", &ihi::model::dt, "time step [s]")
        .def_property_readonly("ice", [](const ihi::model& mo) { return mo.ice(); }, "the ice (with derived strengths filled in)")
        .def_property_readonly("hull", [](const ihi::model& mo) { return mo.def().hull; }, "the Hull (a copy)")
        .def_property_readonly("open_water", [](const ihi::model& mo) { return mo.def().open_water; }, "True: no ice at all (open-water runs)")
        .def_property_readonly("segment_count", [](const ihi::model& mo) { return mo.segments().size(); }, "waterline segments")
        .def_property_readonly("mean_segment_length", &ihi::model::mean_segment_length, "[m]")
        .def_property_readonly("channel_update_distance", &ihi::model::channel_update_distance,
                               "distance the hull moves between channel updates [m] (0 = every step)")
        .def_property_readonly("max_beam", &ihi::model::max_beam, "[m]")
        .def_property_readonly("waterline", [](const ihi::model& mo) { return ring_array(mo.waterline()); },
                               "the resampled waterline (CCW), body frame: (n, 2) array [m]")
        .def("__repr__", [](const ihi::model& mo) {
            return py::str("Model(hull={!r}, thickness={!r}, dt={!r})").format(mo.def().hull.name, mo.ice().thickness, mo.dt()).cast<std::string>();
        });

    py::class_<ihi::actuator_state>(m, "Actuators", "Actual rudder angle [rad] and propeller rate [1/s] of a free manoeuvre, and the orders.")
        .def_readonly("rudder", &ihi::actuator_state::rudder, "actual rudder angle [rad] (> 0: starboard rudder)")
        .def_readonly("propeller_rate", &ihi::actuator_state::propeller_rate, "actual propeller rate [1/s] (> 0: ahead)")
        .def_property_readonly("rudder_order", [](const ihi::actuator_state& a) { return a.order.rudder; }, "ordered rudder angle [rad]")
        .def_property_readonly("propeller_order", [](const ihi::actuator_state& a) { return a.order.propeller_rate; }, "ordered propeller rate [1/s]");

    py::class_<py_state>(m, "State", "A saved simulation state (Simulation.save_state()). Picklable: the bytes of the state "
                                     "serialisation, restored by Simulation.restore_state() of a simulation on the same model.")
        .def_readonly("step_index", &py_state::step_index, "the step index of the saved state (-1 if unknown: from_bytes() without it)")
        .def("to_bytes", [](const py_state& s) { return py::bytes(state_bytes(s)); }, "the serialised state")
        .def_static("from_bytes", [](py::bytes b, std::int64_t step_index) {
            py_state s;
            s.bytes = b.cast<std::string>();
            s.step_index = step_index;
            return s;
        }, "data"_a, "step_index"_a = -1, "a state from to_bytes() (checked when restored)")
        .def(py::pickle([](const py_state& s) { return py::make_tuple(py::bytes(state_bytes(s)), s.step_index); },
                        [](const py::tuple& t) {
                            py_state s;
                            s.bytes = t[0].cast<std::string>();
                            s.step_index = t[1].cast<std::int64_t>();
                            return s;
                        }))
        .def("__repr__", [](const py_state& s) { return "State(step_index=" + std::to_string(s.step_index) + ")"; });

    py::class_<ihi::scenario, std::shared_ptr<ihi::scenario>>(m, "Scenario", "A run description loaded from a scenario file.")
        .def_readonly("path", &ihi::scenario::path, "the scenario file")
        .def_readonly("name", &ihi::scenario::name, "the scenario's name (key name, else the file stem)")
        .def_readonly("duration", &ihi::scenario::duration, "[s]")
        .def_property_readonly("dt", [](const ihi::scenario& s) { return s.model.dt; }, "[s]")
        .def_property_readonly("type", [](const ihi::scenario& s) { return ihi::manoeuvre_type(s); }, "manoeuvre type")
        .def_property_readonly("nominal_speed", [](const ihi::scenario& s) { return ihi::nominal_speed(s); }, "[m/s]")
        .def_property_readonly("parameters", [](const ihi::scenario& s) {
            py::dict d;
            for (const auto& [k, v] : ihi::manoeuvre_parameters(s)) d[py::str(k)] = v;
            return d;
        }, "the manoeuvre's parameters")
        .def_property_readonly("is_free", [](const ihi::scenario& s) { return s.free.has_value(); }, "a free manoeuvre (mode 3)")
        .def_property_readonly("is_host_only", [](const ihi::scenario& s) { return ihi::is_host_only(s); },
                               "no [manoeuvre]: a model for a host (Simulation.from_scenario gives a host-driven one)")
        .def_property_readonly("ice", [](const ihi::scenario& s) { return s.model.ice; }, "the Ice as read (derived values still 0; Scenario.model().ice has them)")
        .def_property_readonly("hull", [](const ihi::scenario& s) { return s.model.hull; }, "the Hull of [ship]")
        .def_property_readonly("steady_from", [](const ihi::scenario& s) { return s.output.steady_from; }, "start of the statistics window [s]")
        .def_property_readonly("motion", [](const ihi::scenario& s) { return std::const_pointer_cast<ihi::motion>(s.manoeuvre); },
                               "the prescribed Motion (None for a free manoeuvre)")
        .def("model", [](const ihi::scenario& s) { return std::const_pointer_cast<ihi::model>(ihi::make_model(s.model)); },
             "builds the scenario's Model")
        .def("__repr__", [](const ihi::scenario& s) { return "Scenario(" + s.name + ", " + ihi::manoeuvre_type(s) + ")"; });
    py::class_<ihi::simulation>(
        m, "Simulation",
        "One run: pose, velocities, channel, step index and the last loads.\n\n"
        "Simulation(model, motion)            mode 1: ihi moves the ship along a prescribed motion\n"
        "Simulation.host_driven(model, state) mode 2: the host sets the ship state before each step\n"
        "Simulation.free(model, state, ...)   mode 3: ihi integrates the ship's dynamics\n"
        "Simulation.from_scenario(scenario)   the scenario's own manoeuvre\n\n"
        "step(n) releases the GIL: simulations on several threads run in parallel.")
        .def(py::init([](std::shared_ptr<ihi::model> mo, std::shared_ptr<ihi::motion> mn) {
                 return std::make_unique<ihi::simulation>(mo, mn);
             }),
             "model"_a, "motion"_a, "Mode 1: the ship follows `motion` (sampled at step_index * dt).")
        .def_static(
            "host_driven",
            [](std::shared_ptr<ihi::model> mo, const ihi::motion_sample& initial) {
                return std::make_unique<ihi::simulation>(mo, initial);
            },
            "model"_a, "initial"_a = ihi::motion_sample{}, "Mode 2: call set_ship_state() before each step().")
        .def_static(
            "free",
            [](std::shared_ptr<ihi::model> mo, const ihi::motion_sample& initial, double rudder, double propeller_rate,
               std::shared_ptr<ihi::control_law> law) {
                return std::make_unique<ihi::simulation>(
                    mo, initial, ihi::actuator_state{{rudder, propeller_rate}, rudder, propeller_rate}, law);
            },
            "model"_a, "initial"_a, "rudder"_a = 0.0, "propeller_rate"_a = 0.0, "law"_a = nullptr,
            "Mode 3, free manoeuvre (the model needs dynamics): from `initial` with the rudder [rad] and propeller "
            "rate [1/s]; the orders "
            "come from `law` or, without one, from set_controls().")
        .def_static(
            "from_scenario", [](const scenario_ptr& s) { return simulation_of(*s); }, "scenario"_a,
            "A simulation of the scenario's model and manoeuvre (what ihi.run() steps).")
        .def(
            "step",
            [](ihi::simulation& sim, std::int64_t n) {
                if (n < 0)
                    throw ihi::error(ihi::errc::invalid_input, "step: n = " + std::to_string(n) + " (allowed: >= 0)");
                py::gil_scoped_release release;
                for (std::int64_t k = 0; k < n; ++k) sim.step();
            },
            "n"_a = 1, "Advances n steps of dt (the GIL is released). Raises ihi.SimulationError on non-finite values.")
        .def("set_ship_state", &ihi::simulation::set_ship_state, "state"_a,
             "Mode 2: the pose and velocities for the next step().")
        .def("set_ice", &ihi::simulation::set_ice, "ice"_a,
             "The ice of the next steps (derived values completed for the model's hull; bit-identical to a run in that "
             "ice).")
        .def_property_readonly(
            "ice", [](const ihi::simulation& sim) { return sim.ice(); }, "the ice of the next step")
        .def("ice_at", &ihi::simulation::ice_at, "x"_a, "y"_a,
             "The level ice (Ice, complete) at earth point (x, y) [m] now: the ice region there, else the ice grid or "
             "random "
             "field, else the current ice (docs/model.md §2.7).")
        .def("set_ice_drift", &ihi::simulation::set_ice_drift, "vx"_a, "vy"_a,
             "From the next step on the ice drifts at (vx, vy) [m/s], earth frame (the channel moves with it).")
        .def_property_readonly("ice_drift", [](const ihi::simulation& sim) { const auto v = sim.ice_drift(); return std::make_pair(v.x, v.y); },
                               "the ice's drift velocity (vx, vy) [m/s], earth frame")
        .def_property_readonly("ice_drift_offset", [](const ihi::simulation& sim) { const auto d = sim.ice_drift_offset(); return std::make_pair(d.x, d.y); },
                               "how far the ice has moved since t = 0 (dx, dy) [m], earth frame")
        .def("save_channel", [](const ihi::simulation& sim, const std::string& path) { ihi::save_channel_file(sim, path); }, "path"_a,
             "Writes the channel now as a channel.json (earth frame, with t_s and step; written to PATH.incomplete, then "
             "renamed): a scenario's [ice_field] channel_file reads it back as an existing channel.")
        .def("set_controls", [](ihi::simulation& sim, double rudder, double propeller_rate) { sim.set_controls({rudder, propeller_rate}); },
             "rudder"_a, "propeller_rate"_a, "Mode 3 without a control law: rudder [rad] and propeller rate [1/s] orders.")
        .def_property_readonly("state", [](const ihi::simulation& sim) { return sim.state(); }, "the ShipState (pose and body velocities)")
        .def_property_readonly("forces", [](const ihi::simulation& sim) { return sim.forces(); }, "ice loads of the last step by module (Forces)")
        .def_property_readonly("actuators", [](const ihi::simulation& sim) { return sim.actuators(); }, "mode 3: Actuators")
        .def_property_readonly("hydro", [](const ihi::simulation& sim) { return sim.hydro(); }, "mode 3: open-water forces (HydroForces)")
        .def_property_readonly("is_free", &ihi::simulation::is_free, "mode 3 (free manoeuvre)")
        .def_property_readonly("step_index", &ihi::simulation::step_index, "steps taken")
        .def_property_readonly("time", &ihi::simulation::time, "step_index * dt [s]")
        .def_property_readonly(
            "contact",
            [](const ihi::simulation& sim) {
                const auto& c = sim.contact();
                return py::dict("n_contact"_a = c.n_contact, "n_crushing"_a = c.n_crushing, "n_bending"_a = c.n_bending,
                                "n_shear"_a = c.n_shear, "contact_length"_a = c.contact_length);
            },
            "contact counts of the last step (segments in contact, by failure mode, total length [m])")
        .def_property_readonly(
            "channel", [](const ihi::simulation& sim) { return channel_list(sim.channel()); },
            "the channel (open water and broken ice), earth frame: a list of polygons, each a list of rings "
            "(outer first, then holes) as (n, 2) arrays")
        .def_property_readonly("channel_area", &ihi::simulation::channel_area, "[m^2]")
        .def_property_readonly("channel_updates", &ihi::simulation::channel_updates,
                               "times the channel absorbed the waterline")
        .def_property_readonly(
            "model",
            [](const ihi::simulation& sim) {
                // A non-owning alias is not safe in Python: copy the definition into a new model.
                return std::const_pointer_cast<ihi::model>(ihi::make_model(sim.get_model().def()));
            },
            "a model equal to the simulation's (a copy)")
        .def(
            "save_state",
            [](const ihi::simulation& sim) {
                py_state s;
                s.state = sim.save_state();
                s.step_index = s.state.step_index();
                return s;
            },
            "Snapshot of the whole state (State).")
        .def(
            "restore_state",
            [](ihi::simulation& sim, const py_state& s) {
                if (s.bytes)
                    sim.restore_state(deserialize_state(sim, *s.bytes));
                else
                    sim.restore_state(s.state);
            },
            "state"_a,
            "Continues bit-identically from a State of this simulation, of one on the same model and motion, or an "
            "unpickled one. Raises ihi.InputError otherwise.");

    m.def("load_scenario", [](const std::string& path, const py::object& overrides) {
        return std::make_shared<ihi::scenario>(ihi::load_scenario(path, key_values(overrides, "overrides")));
    }, "path"_a, "overrides"_a = py::none(),
       "Loads a scenario file; `overrides` maps dotted keys to values, e.g. {'ice.thickness': 0.05, 'manoeuvre.turn': 'port'}. "
       "Raises ihi.InputError with the file, line and key.");

    m.def("_run", [](const scenario_ptr& s) {
        ihi::run_record rec;
        {
            py::gil_scoped_release release;
            rec = ihi::run_scenario_recorded(*s);
        }
        return record_dict(std::move(rec));
    }, "scenario"_a, "Runs a scenario in memory: {'timeseries': {column: array}, 'summary': dict, 'channel': list} (use ihi.run).");

    m.def("_expand_sweep", [](const std::string& base, const py::object& grid, std::int64_t samples, const py::object& distributions,
                              std::uint64_t seed) {
        ihi::sweep_def def;
        def.base = base;
        if (!grid.is_none()) {
            for (auto item : grid.cast<py::dict>()) {
                ihi::sweep_axis a{py::str(item.first).cast<std::string>(), {}};
                for (auto v : py::iter(item.second)) a.values.push_back(toml_text("grid[" + a.key + "]", v));
                def.grid.push_back(std::move(a));
            }
        }
        def.samples = samples;
        def.seed = seed;
        if (!distributions.is_none()) {
            for (auto item : distributions.cast<py::dict>()) {
                ihi::sweep_distribution d;
                d.key = py::str(item.first).cast<std::string>();
                auto spec = item.second.cast<py::tuple>();
                const std::string kind = spec[0].cast<std::string>();
                if (kind == "uniform") d.type = ihi::sweep_distribution::kind::uniform;
                else if (kind == "normal") d.type = ihi::sweep_distribution::kind::normal;
                else throw ihi::error(ihi::errc::invalid_input, "distributions[" + d.key + "]: '" + kind + "' (allowed: uniform, normal)");
                d.a = spec[1].cast<double>();
                d.b = spec[2].cast<double>();
                def.random.push_back(d);
            }
        }
        py::list out;
        const std::vector<ihi::sweep_case> cases = ihi::expand_sweep(def);
        // Before any case runs: the swept keys are keys of the scenario (as `ihi sweep` checks them).
        if (!cases.empty()) ihi::check_sweep_keys(def, cases.front());
        for (const auto& c : cases) {
            py::list values;
            for (const auto& v : c.values) values.append(py::make_tuple(v.key, v.toml, v.text));
            out.append(py::make_tuple(c.index, c.name, values));
        }
        return out;
    }, "base"_a, "grid"_a, "samples"_a, "distributions"_a, "seed"_a, "The cases of a sweep: [(index, name, [(key, toml, text)])].");

    m.def("_run_cases", [](const std::string& base, const std::vector<std::vector<std::pair<std::string, std::string>>>& cases, int threads,
                           const std::function<void(std::size_t, py::object)>& on_done) {
        auto convert = [](const ihi::sweep_outcome& o) -> py::object {
            if (!o.ok()) return py::str(o.error);
            return summary_dict(o.result);
        };
        std::vector<ihi::sweep_outcome> res;
        std::string callback_error;  // the first exception of on_done (raised after the pool has stopped)
        {
            py::gil_scoped_release release;
            res = ihi::run_sweep_outcomes(
                cases.size(), [&](std::size_t i) { return ihi::load_scenario(base, cases[i]); }, threads,
                [&](std::size_t i, const ihi::sweep_outcome& o) {
                    if (!on_done) return;
                    py::gil_scoped_acquire acquire;
                    try {
                        if (callback_error.empty()) on_done(i, convert(o));
                    } catch (const std::exception& e) {
                        if (callback_error.empty()) callback_error = std::string("on_done: ") + e.what();
                    }
                });
        }
        if (!callback_error.empty()) throw std::runtime_error(callback_error);
        py::list out;
        for (const auto& o : res) out.append(convert(o));
        return out;
    }, "base"_a, "cases"_a, "threads"_a = 0, "on_done"_a = nullptr,
       "Runs sweep cases (lists of (key, TOML text)) on the library's pool: per case its summary dict, or its error message (str).");
}
