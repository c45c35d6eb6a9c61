// `ihi hull import`, `import-offsets`, `export-mesh`, `show` and `bench-import`: hulls from real
// geometry (hulls/README.md, "Importing a hull"). Public API only.
#include "hull_import.hpp"

#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>

#include <fmt/format.h>

#include "data_path.hpp"
#include "ihi/error.hpp"
#include "ihi/hull.hpp"
#include "ihi/hull_import.hpp"
#include "ihi/units.hpp"
#include "ihi/version.hpp"
#include "svg_plot.hpp"

namespace fs = std::filesystem;

namespace {

struct import_flags {
    std::string source, out, name, units = "m";
    double draught = 0, trim_deg = 0, heel_deg = 0, scale_ratio = 1, source_scale_ratio = 1, density = 1025, band = 0,
           k_rel = 0.25, inertia = 0;
    int segments = 160;
    ihi::hull_import_options options() const {
        ihi::hull_import_options o;
        o.units = units;
        o.draught = draught;
        o.trim = ihi::units::deg_to_rad(trim_deg);
        o.heel = ihi::units::deg_to_rad(heel_deg);
        o.scale_ratio = scale_ratio;
        o.source_scale_ratio = source_scale_ratio;
        o.density = density;
        o.segments = segments;
        o.band_height = band;
        o.gyration_radius_rel = k_rel;
        o.yaw_inertia = inertia;
        o.name = name;
        return o;
    }
};

// Runs a command body; an ihi::error becomes the message and exit code the rest of `ihi` uses.
template <class F>
void guarded(F&& body) {
    int code = 0;
    try {
        code = body();
    } catch (const ihi::error& e) {
        fmt::print(stderr, "ihi: {}\n", e.what());
        code = e.code() == ihi::errc::invalid_input ? 2 : 1;
    } catch (const std::exception& e) {
        fmt::print(stderr, "ihi: internal error: {}\n", e.what());
        code = 1;
    }
    if (code != 0) throw CLI::RuntimeError(code);
}

// A relative input path not found from the current directory is looked up in the data folders
// (cli/data_path.hpp: $IHI_DATA_DIR, then the installed <prefix>/share/ihi), as for the other
// commands; a path found nowhere is a bad-input error naming the folders tried.
std::string input_path(const std::string& given) {
    const std::string p = ihi::cli::resolve_data_path(given);
    if (!fs::exists(p))
        throw ihi::error(ihi::errc::invalid_input, p + ": file not found" + ihi::cli::not_found_hint(p));
    return p;
}

// Writes `text` to `path` through a temporary sibling and a rename (never a partial file).
void publish(const std::string& path, const std::function<void(const std::string&)>& write_to) {
    const std::string tmp = path + ".incomplete";
    try {
        write_to(tmp);
    } catch (...) {
        std::remove(tmp.c_str());
        throw;
    }
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) {
        std::remove(tmp.c_str());
        throw ihi::error(ihi::errc::io_error, path + ": " + ec.message());
    }
}

void add_import_options(CLI::App* c, import_flags& f) {
    c->add_option(
         "--draught-m", f.draught,
         "draught T [m, at the source's scale, after --units] above its lowest point, at the middle of its length")
        ->required();
    c->add_option("--trim-deg", f.trim_deg,
                  "trim angle [deg], > 0 by the stern (bow up); about the draught's reference point (default 0)");
    c->add_option("--heel-deg", f.heel_deg, "heel angle [deg], > 0 starboard down (default 0)");
    c->add_option("--units", f.units,
                  "unit of the source's coordinates: m (default), mm, cm, in, ft; converted to metres")
        ->check(CLI::IsMember({"m", "mm", "cm", "in", "ft"}));
    c->add_option(
        "--scale-ratio", f.scale_ratio,
        "lambda: write a 1:lambda model of the (full-scale) source, with model ice and tank water (default 1); "
        "not a unit conversion: see --units");
    c->add_option(
        "--source-scale-ratio", f.source_scale_ratio,
        "the source's own scale ratio, e.g. 21.8 for a tank model's mesh at model scale (default 1: full scale)");
    c->add_option("--density-kgpm3", f.density, "water density at the written scale [kg/m^3] (default 1025)");
    c->add_option("--segments", f.segments, "waterline segments per side (default 160)");
    c->add_option(
        "--band-m", f.band,
        "half-height of the band the hull normals are averaged over [m, at the source's scale] (default 1 % of L)");
    c->add_option("--gyration-radius-rel", f.k_rel,
                  "yaw radius of gyration / L for the inertia estimate (default 0.25)");
    c->add_option("--yaw-inertia-kgm2", f.inertia, "yaw inertia [kg m^2], replaces the estimate");
    c->add_option("--name", f.name, "hull name (default: the source file's name)");
    c->add_option("-o,--output", f.out, "hull file to write (written complete or not at all)")->required();
}

int run_import(import_flags f, bool offsets) {
    f.source = input_path(f.source);
    const ihi::hull_import_options o = f.options();
    ihi::hull_import_result r = offsets ? ihi::import_hull_offsets(f.source, o) : ihi::import_hull_mesh(f.source, o);
    for (const auto& w : r.warnings) fmt::print(stderr, "ihi: warning: {}: {}\n", f.source, w);
    const fs::path out_dir = fs::absolute(f.out).parent_path();
    r.hull.source.file = fs::relative(fs::absolute(f.source), out_dir).generic_string();
    // The command that reproduces this file (every option that differs from its default).
    const import_flags d;
    std::string cmd = fmt::format("ihi hull {} {} --draught-m {:g}", offsets ? "import-offsets" : "import",
                                  fs::path(f.source).filename().string(), f.draught);
    if (f.units != d.units) cmd += " --units " + f.units;
    if (f.trim_deg != d.trim_deg) cmd += fmt::format(" --trim-deg {:g}", f.trim_deg);
    if (f.heel_deg != d.heel_deg) cmd += fmt::format(" --heel-deg {:g}", f.heel_deg);
    if (f.scale_ratio != d.scale_ratio) cmd += fmt::format(" --scale-ratio {:g}", f.scale_ratio);
    if (f.source_scale_ratio != d.source_scale_ratio)
        cmd += fmt::format(" --source-scale-ratio {:g}", f.source_scale_ratio);
    if (f.density != d.density) cmd += fmt::format(" --density-kgpm3 {:g}", f.density);
    if (f.segments != d.segments) cmd += fmt::format(" --segments {}", f.segments);
    if (f.band != d.band) cmd += fmt::format(" --band-m {:g}", f.band);
    if (f.k_rel != d.k_rel) cmd += fmt::format(" --gyration-radius-rel {:g}", f.k_rel);
    if (f.inertia != d.inertia) cmd += fmt::format(" --yaw-inertia-kgm2 {:g}", f.inertia);
    if (!f.name.empty()) cmd += " --name " + f.name;
    const std::string header = fmt::format(
        "Imported by `{}` (ihi {}).\n"
        "Source: {} (sha256 {}).\n"
        "Submerged volume {:.6g} m^3, water {:g} kg/m^3; centre of buoyancy x = {:.6g} m (lcg_m, source x), y = {:.4g} "
        "m, z = {:.4g} m\n"
        "below the water plane; waterplane area {:.6g} m^2. Yaw inertia: {}.\n"
        "Frame: body axes, x forward, y starboard, metres; node x in the source's x (lcg_m is the centre of mass in "
        "it).\n"
        "Check the picture before trusting a run: ihi hull show {} -o hull.svg",
        cmd, ihi::library_version(), r.hull.source.file, r.hull.source.sha256, r.volume, o.density, r.lcg,
        std::abs(r.centre_of_buoyancy_y) < 1e-9 * r.hull.length
            ? 0.0
            : r.centre_of_buoyancy_y,  // rounding noise of a symmetric hull
        -r.centre_of_buoyancy_z, r.waterplane_area,
        o.yaw_inertia > 0 ? "given" : fmt::format("estimate m ({:g} L)^2", o.gyration_radius_rel),
        fs::path(f.out).filename().string());
    publish(f.out, [&](const std::string& tmp) { ihi::save_hull(r.hull, tmp, header, r.lcg); });
    const ihi::hull_def& h = r.hull;
    fmt::print("wrote {} ({} nodes per side{}, L {:.4g} m, B {:.4g} m, T {:.4g} m, mass {:.4g} kg, Iz {:.4g} kg m^2)\n",
               f.out, h.starboard.size(), h.port.empty() ? "" : ", port side written", h.length, h.beam, h.draught,
               h.mass, h.yaw_inertia);
    fmt::print(
        "  volume {:.6g} m^3, centre of buoyancy x {:.5g} m (lcg_m), waterplane area {:.5g} m^2 (C_WP {:.3f}), {} "
        "triangles\n",
        r.volume, r.lcg, r.waterplane_area, r.waterplane_area / (h.length * h.beam), r.triangles);
    fmt::print(
        "  stem: phi {:.2f} deg, entrance alpha {:.2f} deg, psi {:.2f} deg; stern psi {:.2f} deg; normals averaged "
        "over +-{:.3g} m\n",
        ihi::units::rad_to_deg(r.stem_angle), ihi::units::rad_to_deg(r.entrance_angle),
        ihi::units::rad_to_deg(h.starboard.front().psi), ihi::units::rad_to_deg(r.stern_angle), r.band_height);
    return 0;
}

std::string psi_colour(double psi_deg) {
    // 20 deg (red, strongly sloped) .. 90 deg (blue, vertical side)
    const double t = std::clamp((psi_deg - 20.0) / 70.0, 0.0, 1.0);
    const int r = static_cast<int>(std::lround(215 * (1 - t) + 30 * t)),
              g = static_cast<int>(std::lround(60 + 100 * std::sin(3.14159 * t))),
              b = static_cast<int>(std::lround(40 * (1 - t) + 200 * t));
    return fmt::format("#{:02x}{:02x}{:02x}", r, g, b);
}

std::vector<ihi::hull_node> port_side(const ihi::hull_def& h) {
    if (!h.port.empty()) return h.port;
    std::vector<ihi::hull_node> p = h.starboard;
    for (auto& n : p) n.y = -n.y;
    return p;
}

int run_show(const std::string& given, const std::string& out) {
    const std::string hull_path = input_path(given);
    const ihi::hull_def h = ihi::load_hull(hull_path);
    const auto& sb = h.starboard;
    const std::vector<ihi::hull_node> pt = port_side(h);
    const double W = 1200, H = 900;
    std::string svg = fmt::format(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0:.0f}\" height=\"{1:.0f}\" viewBox=\"0 0 {0:.0f} "
        "{1:.0f}\" "
        "font-family=\"sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
        W, H);
    svg += fmt::format("<text x=\"20\" y=\"30\" font-size=\"20\" font-weight=\"bold\">{}</text>\n",
                       ihi::cli::html_escape(h.name + " - " + hull_path));
    // The provenance on up to two lines, broken at a space (the rest elided).
    std::string prov = h.provenance, prov2;
    if (prov.size() > 180) {
        const std::size_t cut = prov.rfind(' ', 180);
        const std::size_t at = cut == std::string::npos || cut < 100 ? 180 : cut;
        prov2 = prov.substr(at + (prov[at] == ' ' ? 1 : 0));
        prov.resize(at);
        if (prov2.size() > 180) prov2 = prov2.substr(0, 177) + "...";
    }
    svg +=
        fmt::format("<text x=\"20\" y=\"48\" font-size=\"11\" fill=\"#555\">{}</text>\n", ihi::cli::html_escape(prov));
    if (!prov2.empty())
        svg += fmt::format("<text x=\"20\" y=\"62\" font-size=\"11\" fill=\"#555\">{}</text>\n",
                           ihi::cli::html_escape(prov2));
    // 1. Waterline plan, bow to the right, starboard down (seen from above), coloured by psi.
    double xmin = 1e300, xmax = -1e300, ymax = 0;
    for (const auto* side : {&sb, &pt})
        for (const auto& n : *side) {
            xmin = std::min(xmin, n.x);
            xmax = std::max(xmax, n.x);
            ymax = std::max(ymax, std::abs(n.y));
        }
    const double px0 = 60, px1 = 900, py_mid = 70 + 170;
    const double sc = std::min((px1 - px0) / (xmax - xmin), 150.0 / std::max(ymax, 1e-9));
    auto X = [&](double x) { return px0 + (x - xmin) * sc; };
    auto Y = [&](double y) { return py_mid + y * sc; };
    svg += fmt::format(
        "<text x=\"{:.0f}\" y=\"84\" font-size=\"14\" font-weight=\"bold\">Waterline plan (seen from above, bow right, "
        "starboard "
        "down), coloured by the normal frame angle psi</text>\n",
        px0);
    svg += fmt::format(
        "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#999\" stroke-dasharray=\"6,4\"/>\n",
        X(xmin) - 10, Y(0), X(xmax) + 10, Y(0));
    svg += fmt::format(
        "<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"4\" fill=\"black\"/><text x=\"{:.1f}\" y=\"{:.1f}\" "
        "font-size=\"11\">centre of "
        "mass</text>\n",
        X(0), Y(0), X(0) + 6, Y(0) - 6);
    svg += "<g class=\"data\">\n";
    for (const auto* side : {&sb, &pt})
        for (std::size_t i = 0; i + 1 < side->size(); ++i) {
            const auto& a = (*side)[i];
            const auto& b = (*side)[i + 1];
            const double psi = ihi::units::rad_to_deg(0.5 * (a.psi + b.psi));
            svg += fmt::format(
                "<line x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" y2=\"{:.2f}\" stroke=\"{}\" stroke-width=\"5\" "
                "stroke-linecap=\"round\"><title>psi {:.1f} deg</title></line>\n",
                X(a.x), Y(a.y), X(b.x), Y(b.y), psi_colour(psi), psi);
        }
    svg += "</g>\n";
    // psi labels at a few starboard nodes (below the hull).
    const std::size_t step = std::max<std::size_t>(1, sb.size() / 10);
    for (std::size_t i = 0; i < sb.size(); i += step)
        svg += fmt::format(
            "<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"10\" text-anchor=\"middle\" "
            "fill=\"#333\">{:.0f}&#176;</text>\n",
            X(sb[i].x), Y(sb[i].y) + 16, ihi::units::rad_to_deg(sb[i].psi));
    // Colour bar.
    for (int k = 0; k < 70; ++k)
        svg += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"3\" height=\"12\" fill=\"{}\"/>\n", 930 + 3 * k, 90,
                           psi_colour(20.0 + k));
    svg +=
        "<text x=\"930\" y=\"116\" font-size=\"11\">20&#176;</text><text x=\"1120\" y=\"116\" font-size=\"11\" "
        "text-anchor=\"end\">90&#176; (vertical)</text><text x=\"930\" y=\"84\" font-size=\"11\">psi</text>\n";
    // Stem and stern angles.
    const auto& s0 = sb.front();
    const auto& s1 = sb[1];
    const double alpha = std::atan2(std::abs(s1.y - s0.y), std::abs(s1.x - s0.x));
    const double phi = std::atan(std::tan(s0.psi) * std::sin(alpha));
    // Waterplane area by the shoelace formula over the closed waterline.
    double a2 = 0;
    std::vector<ihi::hull_node> ring = sb;
    for (std::size_t i = pt.size() - 1; i-- > 1;) ring.push_back(pt[i]);
    for (std::size_t i = 0; i < ring.size(); ++i) {
        const auto& a = ring[i];
        const auto& b = ring[(i + 1) % ring.size()];
        a2 += a.x * b.y - b.x * a.y;
    }
    const double awp = 0.5 * std::abs(a2);
    std::vector<std::string> lines = {
        fmt::format("L (waterline) {:.4g} m", h.length),
        fmt::format("B (waterline) {:.4g} m", h.beam),
        fmt::format("T {:.4g} m", h.draught),
        fmt::format("mass {:.5g} kg", h.mass),
        fmt::format("Iz {:.4g} kg m^2 (k {:.3f} L)", h.yaw_inertia, std::sqrt(h.yaw_inertia / h.mass) / h.length),
        fmt::format("waterplane {:.4g} m^2, C_WP {:.3f}", awp, awp / (h.length * h.beam)),
        fmt::format("scale ratio {:g}", 1.0 / h.scale),
        fmt::format("stem: psi {:.1f}, alpha {:.1f}, phi {:.1f} deg", ihi::units::rad_to_deg(s0.psi),
                    ihi::units::rad_to_deg(alpha), ihi::units::rad_to_deg(phi)),
        fmt::format("stern: psi {:.1f} deg", ihi::units::rad_to_deg(sb.back().psi)),
        fmt::format("{} nodes per side{}", sb.size(), h.port.empty() ? " (port = mirror)" : " (port given)"),
    };
    for (std::size_t i = 0; i < lines.size(); ++i)
        svg += fmt::format("<text x=\"925\" y=\"{}\" font-size=\"12\">{}</text>\n", 145 + 18 * i,
                           ihi::cli::html_escape(lines[i]));
    // 2. psi along x.
    ihi::cli::chart c;
    c.id = "psi";
    c.title = "Normal frame angle psi along the waterline";
    c.xlabel = "x from the centre of mass [m]";
    c.ylabel = "psi [deg]";
    c.width = 560;
    c.height = 430;
    c.ymin = 0;
    c.ymax = 95;
    for (const auto* side : {&sb, &pt}) {
        ihi::cli::series s;
        s.name = side == &sb ? "starboard" : "port";
        s.color = side == &sb ? "#2ca02c" : "#d62728";
        s.dashed = side != &sb;
        s.markers = side->size() < 80;
        for (const auto& n : *side) {
            s.x.push_back(n.x);
            s.y.push_back(ihi::units::rad_to_deg(n.psi));
        }
        c.data.push_back(s);
        if (h.port.empty()) break;
    }
    std::string chart_svg = ihi::cli::render_svg(c);
    chart_svg.replace(0, 4, "<svg x=\"20\" y=\"440\"");
    svg += chart_svg;
    // 3. Body plan from the source geometry.
    const double bx0 = 620, by0 = 450, bw = 560, bh = 420;
    svg += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#444\"/>\n", bx0, by0,
                       bw, bh);
    svg += fmt::format(
        "<text x=\"{}\" y=\"{}\" font-size=\"14\" font-weight=\"bold\">Body plan from the source geometry</text>\n",
        bx0 + 10, by0 - 6);
    std::string note;
    if (h.source.kind.empty()) {
        note = "no source geometry recorded (not an imported hull)";
    } else {
        const fs::path src = fs::path(hull_path).parent_path() / h.source.file;
        if (!fs::exists(src)) {
            note = "source " + h.source.file + " not found";
        } else {
            ihi::hull_import_options o;
            o.draught = h.source.draught;
            o.trim = h.source.trim;
            // A body plan is drawn in the ship's upright frame: a heeled hull's sections are cut
            // upright and its heeled waterline drawn inclined (below), not the sections as heeled.
            const double heel = h.source.heel;
            o.heel = 0.0;
            o.scale_ratio = h.source.scale_ratio;
            o.source_scale_ratio = h.source.source_scale_ratio;
            o.band_height = h.source.band_height;
            o.units = h.source.units;
            const ihi::hull_import_result r = h.source.kind == "mesh" ? ihi::import_hull_mesh(src.string(), o, 21)
                                                                      : ihi::import_hull_offsets(src.string(), o, 21);
            note = ihi::file_sha256(src.string()) == h.source.sha256
                       ? "source " + h.source.file + " (sha256 matches)"
                       : "WARNING: source " + h.source.file + " changed since the import (sha256 differs)";
            double ym = 1e-9, zlo = 1e300, zhi = -1e300;
            for (const auto& sec : r.sections)
                for (const auto& g : sec.segments) {
                    ym = std::max({ym, g[0], g[2]});
                    zlo = std::min({zlo, g[1], g[3]});
                    zhi = std::max({zhi, g[1], g[3]});
                }
            const double s2 = std::min((bw - 40) / (2 * ym), (bh - 60) / std::max(zhi - zlo, 1e-9));
            const double cx = bx0 + bw / 2, zb = by0 + bh - 20;
            auto ZY = [&](double z) { return zb - (z - zlo) * s2; };
            svg += fmt::format(
                "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#999\" "
                "stroke-dasharray=\"6,4\"/>\n",
                cx, by0 + 20, cx, zb);
            svg += fmt::format(
                "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#1f77b4\" "
                "stroke-width=\"1.5\"/>"
                "<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"11\" fill=\"#1f77b4\">waterline</text>\n",
                bx0 + 10, ZY(0), bx0 + bw - 10, ZY(0), bx0 + bw - 70, ZY(0) - 4);
            if (heel != 0.0) {
                // The heeled water plane in the upright frame: through the centre plane at the
                // draught, rising to starboard by tan(heel) (heel > 0: starboard down). Both halves
                // of the body plan show the starboard side, so it rises towards both edges.
                const double y_end = (bw / 2 - 10) / s2, dz = y_end * std::tan(heel);
                svg += fmt::format(
                    "<polyline points=\"{:.1f},{:.1f} {:.1f},{:.1f} {:.1f},{:.1f}\" fill=\"none\" stroke=\"#d62728\" "
                    "stroke-width=\"1.5\"/><text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"11\" fill=\"#d62728\">"
                    "waterline heeled {:g} deg (starboard side)</text>\n",
                    cx - y_end * s2, ZY(dz), cx, ZY(0), cx + y_end * s2, ZY(dz), bx0 + 10, ZY(dz) - 4,
                    ihi::units::rad_to_deg(heel));
            }
            svg += fmt::format(
                "<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"11\">aft body</text><text x=\"{:.1f}\" y=\"{:.1f}\" "
                "font-size=\"11\" "
                "text-anchor=\"end\">fore body</text>\n",
                bx0 + 10, by0 + 34, bx0 + bw - 10, by0 + 34);
            svg += "<g class=\"data\">\n";
            for (const auto& sec : r.sections) {
                const double side = sec.x >= 0.5 * (xmin + xmax) ? 1.0 : -1.0;  // fore body right, aft body left
                for (const auto& g : sec.segments)
                    svg += fmt::format(
                        "<line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#333\" "
                        "stroke-width=\"1\"/>\n",
                        cx + side * g[0] * s2, ZY(g[1]), cx + side * g[2] * s2, ZY(g[3]));
            }
            svg += "</g>\n";
            note += fmt::format("; {} sections, equally spaced", r.sections.size());
            if (h.source.trim != 0.0)  // the sections are cut from the hull at its trim
                note += fmt::format("; at trim {:g} deg", ihi::units::rad_to_deg(h.source.trim));
            if (heel != 0.0) note += "; upright, heeled waterline in red";
        }
    }
    svg += fmt::format("<text x=\"{}\" y=\"{}\" font-size=\"11\" fill=\"#555\">{}</text>\n", bx0 + 10, by0 + 16,
                       ihi::cli::html_escape(note));
    svg += "</svg>\n";
    publish(out, [&](const std::string& tmp) {
        std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
        f << svg;
        f.flush();
        if (!f) throw ihi::error(ihi::errc::io_error, out + ": cannot write");
    });
    fmt::print("wrote {}\n", out);
    return 0;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

int run_bench_import(int repeats, const std::string& params) {
    ihi::hull_params p = ihi::load_hull_params(input_path(params));
    // About 500 000 triangles: 2500 points per side on 54 levels.
    const ihi::tri_surface s = ihi::parametric_hull_surface(p, 2500, 36);
    const fs::path dir = fs::temp_directory_path() / fmt::format("ihi_bench_import_{}", ::getpid());
    fs::create_directories(dir);
    const std::string stl = (dir / "hull.stl").string();
    ihi::write_stl(s, stl);
    ihi::hull_import_options o;
    o.draught = p.draught;
    std::vector<double> t;
    ihi::hull_import_result r;
    for (int i = 0; i < repeats; ++i) {
        const auto a = std::chrono::steady_clock::now();
        r = ihi::import_hull_mesh(stl, o);
        t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
    }
    fs::remove_all(dir);
    fmt::print(
        "ihi hull bench-import: {} triangles ({:.1f} MB binary STL), {} imports: median {:.2f} s (min {:.2f}, max "
        "{:.2f}); L {:.4g} m, "
        "volume {:.6g} m^3\n",
        s.triangles.size(), (84 + 50 * s.triangles.size()) / 1e6, repeats, median(t),
        *std::min_element(t.begin(), t.end()), *std::max_element(t.begin(), t.end()), r.hull.length, r.volume);
    return 0;
}

}  // namespace

void register_hull_import_commands(CLI::App& hull) {
    auto mesh = std::make_shared<import_flags>();
    auto* imp = hull.add_subcommand("import",
                                    "cut a hull file out of a surface mesh (STL, OBJ, OFF, PLY) at a draught and trim");
    imp->add_option("mesh", mesh->source, "surface mesh: x forward, y to port, z up, metres")->required();
    add_import_options(imp, *mesh);
    imp->callback([mesh] { guarded([&] { return run_import(*mesh, false); }); });

    auto off = std::make_shared<import_flags>();
    auto* impo =
        hull.add_subcommand("import-offsets", "cut a hull file out of an offsets table (CSV, long or wide format)");
    impo->add_option("offsets", off->source, "offsets table (hulls/README.md): station_x_m, z_m, half_breadth_m")
        ->required();
    add_import_options(impo, *off);
    impo->callback([off] { guarded([&] { return run_import(*off, true); }); });

    auto ex = std::make_shared<std::array<std::string, 2>>();
    auto scale = std::make_shared<double>(0.0);
    auto* exp = hull.add_subcommand("export-mesh", "write the closed surface mesh (binary STL) of a parametric hull");
    exp->add_option("params", (*ex)[0], "hull parameter file (TOML, full scale)")->required();
    exp->add_option("-o,--output", (*ex)[1], "STL file to write")->required();
    exp->add_option("--scale-ratio", *scale, "geometric scale ratio lambda (full/model), overrides the file");
    exp->callback([ex, scale] {
        guarded([&] {
            ihi::hull_params p = ihi::load_hull_params(input_path((*ex)[0]));
            if (*scale != 0.0) {
                if (!(*scale >= 1.0 && *scale <= 1000.0))
                    throw ihi::error(ihi::errc::invalid_input,
                                     fmt::format("--scale-ratio: {:g} is out of range (allowed: [1, 1000])", *scale));
                p.scale = 1.0 / *scale;
            }
            const ihi::tri_surface s = ihi::parametric_hull_surface(p);
            ihi::write_stl(s, (*ex)[1], fmt::format("ihi {} parametric hull {}", ihi::library_version(), p.name));
            fmt::print(
                "wrote {} ({} triangles; x forward from the transom, y to port, z up from the keel; draught {:.4g} "
                "m)\n",
                (*ex)[1], s.triangles.size(), p.draught * p.scale);
            return 0;
        });
    });

    auto sh = std::make_shared<std::array<std::string, 2>>();
    auto* show = hull.add_subcommand(
        "show", "draw a hull file as SVG: waterline plan with psi, angles, dimensions, body plan of the source");
    show->add_option("hull", (*sh)[0], "hull file")->required();
    show->add_option("-o,--output", (*sh)[1], "SVG file to write")->required();
    show->callback([sh] { guarded([&] { return run_show((*sh)[0], (*sh)[1]); }); });

    auto bn = std::make_shared<std::pair<int, std::string>>(5, "hulls/terry_fox.params.toml");
    auto* bench = hull.add_subcommand("bench-import", "time the import of a 500 000-triangle mesh (median of repeats)");
    bench->add_option("--repeats", bn->first, "imports to time (default 5)")->check(CLI::Range(1, 100));
    bench->add_option("--params", bn->second, "parametric hull to mesh (default hulls/terry_fox.params.toml)");
    bench->callback([bn] { guarded([&] { return run_bench_import(bn->first, bn->second); }); });
}
