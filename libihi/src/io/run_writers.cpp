// The run-directory writers (docs/architecture.md §5 "Outputs of ihi run"): timeseries.csv as the
// run goes, the other files from what the run driver leaves (io/run_driver.hpp).
#include "io/run_writers.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "ihi/error.hpp"
#include "ihi/lindqvist.hpp"
#include "ihi/signal.hpp"
#include "ihi/units.hpp"
#include "ihi/version.hpp"
#include "io/names.hpp"
#include "ihi/options.hpp"

namespace fs = std::filesystem;

namespace ihi::io {

std::string num(double v) { return fmt::format("{:.9g}", v); }

void write_file(const fs::path& p, const std::string& content) {
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    if (!out) throw error(errc::io_error, p.string() + ": cannot write file");
    out << content;
    out.flush();
    if (!out) throw error(errc::io_error, p.string() + ": write failed (disk full?)");
}

// The columns of timeseries.csv (docs/outputs.md), in order: one list for the file and for
// run_record::columns (Python's to_pandas), so that the two cannot drift apart.
timeseries_layout::timeseries_layout(const scenario& s) {
    auto add = [&](std::string name, column_kind k) {
        names_.push_back(std::move(name));
        kinds_.push_back(k);
    };
    add("t_s", column_kind::time);
    for (const char* c : {"x_m", "y_m", "psi_rad", "u_mps", "v_mps", "r_radps"}) add(c, column_kind::real);
    for (const char* mod : {"breaking", "clearing", "buoyancy", "total"}) {
        add(fmt::format("X_{}_N", mod), column_kind::real);
        add(fmt::format("Y_{}_N", mod), column_kind::real);
        add(fmt::format("N_{}_Nm", mod), column_kind::real);
    }
    add("contact_length_m", column_kind::real);
    for (const char* c : {"n_contact", "n_crushing", "n_bending", "n_shear"}) add(c, column_kind::integer);
    add("drift_rad", column_kind::real);
    const char* side[2] = {"port", "stbd"};
    const char* half[2] = {"aft", "fore"};
    const char* mode[4] = {"none", "crushing", "bending", "shear"};
    for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b)
            for (int c = 1; c < 4; ++c) add(fmt::format("n_{}_{}_{}", side[a], half[b], mode[c]), column_kind::integer);
    // The resultant horizontal ice load: its magnitude and the direction it acts towards, in the
    // body frame (from x towards y, starboard) and in the earth frame (from x_E towards y_E, as psi).
    add("F_total_N", column_kind::real);
    add("F_dir_body_deg", column_kind::real);
    add("F_dir_earth_deg", column_kind::real);
    free_ = s.free.has_value();
    if (free_)
        for (const char* c : {"rudder_rad", "rudder_order_rad", "propeller_rate_rps", "propeller_order_rps", "thrust_N",
                              "advance_ratio", "X_hull_N", "Y_hull_N", "N_hull_Nm", "X_propeller_N", "Y_propeller_N",
                              "N_propeller_Nm", "X_rudder_N", "Y_rudder_N", "N_rudder_Nm"})
            add(c, column_kind::real);
    drift_ = !s.model.ice_drift.empty();
    if (drift_)
        for (const char* c : {"ice_vx_mps", "ice_vy_mps", "ice_dx_m", "ice_dy_m"}) add(c, column_kind::real);
    local_ice_ = has_local_ice(s.model);
    if (local_ice_)
        for (const char* c : {"bow_ice_thickness_m", "bow_ice_flexural_strength_pa"}) add(c, column_kind::real);
    smoothed_ = s.output.smoothing_s > 0.0;
    if (smoothed_)
        for (const char* mod : {"breaking", "clearing", "buoyancy", "total"}) {
            add(fmt::format("X_{}_smoothed_N", mod), column_kind::real);
            add(fmt::format("Y_{}_smoothed_N", mod), column_kind::real);
            add(fmt::format("N_{}_smoothed_Nm", mod), column_kind::real);
        }
}

void timeseries_layout::values(const step_row& r, const force_breakdown* smoothed, std::vector<double>& out) const {
    const auto& q = r.s->pose;
    const auto& v = r.s->velocity;
    const force_breakdown& f = *r.f;
    const contact_summary& c = *r.c;
    auto g = [&](const generalized_force& x) {
        out.push_back(x.X);
        out.push_back(x.Y);
        out.push_back(x.N);
    };
    out.insert(out.end(), {r.t, q.x, q.y, q.psi, v.u, v.v, v.r});
    g(f.breaking);
    g(f.clearing);
    g(f.buoyancy);
    g(f.total);
    out.insert(out.end(), {c.contact_length, static_cast<double>(c.n_contact), static_cast<double>(c.n_crushing),
                           static_cast<double>(c.n_bending), static_cast<double>(c.n_shear), drift_angle(v)});
    for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b)
            for (int m = 1; m < 4; ++m) out.push_back(static_cast<double>(c.n[a][b][m]));
    const double F = std::hypot(f.total.X, f.total.Y);
    // (+ 0.0: a load of Y = -0 astern points to +180 deg, not -180: the range is (-180, 180])
    const double dir_body = F > 0.0 ? units::rad_to_deg(std::atan2(f.total.Y + 0.0, f.total.X)) : std::nan("");
    out.insert(out.end(), {F, dir_body, F > 0.0 ? load_direction_earth_deg(dir_body, q.psi) : std::nan("")});
    if (free_) {
        if (r.a && r.h) {
            const actuator_state& ac = *r.a;
            const hydro_breakdown& hy = *r.h;
            out.insert(out.end(), {ac.rudder, ac.order.rudder, ac.propeller_rate, ac.order.propeller_rate, hy.thrust,
                                   hy.advance_ratio});
            g(hy.hull);
            g(hy.propeller);
            g(hy.rudder);
        } else {
            out.insert(out.end(), 15, std::nan(""));
        }
    }
    if (drift_) {
        if (r.sim) {
            const vec2 dv = r.sim->ice_drift(), dx = r.sim->ice_drift_offset();
            out.insert(out.end(), {dv.x, dv.y, dx.x, dx.y});
        } else {
            out.insert(out.end(), 4, std::nan(""));
        }
    }
    if (local_ice_) {
        if (r.sim) {
            // The ice at the stem's waterline point (body (x_fore, 0)), in the ice frame.
            const double xf = r.sim->get_model().x_fore();
            const ice_def ice = r.sim->ice_at(q.x + std::cos(q.psi) * xf, q.y + std::sin(q.psi) * xf);
            out.insert(out.end(), {ice.thickness, ice.flexural_strength});
        } else {
            out.insert(out.end(), 2, std::nan(""));
        }
    }
    if (smoothed_) {
        if (smoothed) {
            g(smoothed->breaking);
            g(smoothed->clearing);
            g(smoothed->buoyancy);
            g(smoothed->total);
        } else {
            out.insert(out.end(), 12, std::nan(""));
        }
    }
}

double load_direction_earth_deg(double dir_body_deg, double psi) {
    const double d = std::remainder(dir_body_deg + units::rad_to_deg(psi), 360.0);  // [-180, 180]
    return d == -180.0 ? 180.0 : d;  // (-180, 180], as the body direction
}

timeseries_writer::timeseries_writer(const fs::path& path, const scenario& s) : path_(path), layout_(s) {
    out_.rdbuf()->pubsetbuf(buffer_, sizeof buffer_);
    out_.open(path, std::ios::binary | std::ios::trunc);
    if (!out_) throw error(errc::io_error, path.string() + ": cannot write file");
    every_ = std::max(1, s.output.timeseries_every);
    if (s.output.smoothing_s > 0.0) smoother_ = std::make_unique<load_smoother>(s.output.smoothing_s, s.model.dt);
    std::string h;
    for (const auto& n : layout_.names()) h += (h.empty() ? "" : ",") + n;
    out_ << h << "\n";
}

void timeseries_writer::row(const step_row& r) {
    // The moving mean sees every step; the file gets every `timeseries_every`-th row.
    const force_breakdown* smoothed = smoother_ ? &smoother_->push(*r.f) : nullptr;
    if (r.k % every_ != 0) return;
    values_.clear();
    layout_.values(r, smoothed, values_);
    line_.clear();
    const auto& kinds = layout_.kinds();
    for (std::size_t i = 0; i < values_.size(); ++i) {
        if (i > 0) line_ += ',';
        // Formatted in place (no temporary strings on this per-step path); num() is "{:.9g}".
        auto out = std::back_inserter(line_);
        switch (kinds[i]) {
            case column_kind::time:
                fmt::format_to(out, "{:.6f}", values_[i]);
                break;
            case column_kind::integer:
                fmt::format_to(out, "{}", static_cast<long long>(values_[i]));
                break;
            case column_kind::real:
                fmt::format_to(out, "{:.9g}", values_[i]);
                break;
        }
    }
    line_ += "\n";
    out_ << line_;
    if (!out_) throw error(errc::io_error, path_.string() + ": write failed (disk full?)");
}

void timeseries_writer::close() {
    out_.flush();
    if (!out_) throw error(errc::io_error, path_.string() + ": write failed (disk full?)");
    out_.close();
}

std::string waterline_csv(const model& m, const run_state& rec) {
    std::string out =
        "segment,side,x1_m,y1_m,x2_m,y2_m,psi1_deg,psi2_deg,length_m,contact_fraction,"
        "mean_contact_length_m,line_load_crushing_Npm,line_load_bending_Npm,line_load_shear_Npm,"
        "line_load_clearing_Npm,line_load_buoyancy_Npm,"
        "X_breaking_N,Y_breaking_N,X_clearing_N,Y_clearing_N,X_buoyancy_N,Y_buoyancy_N\n";
    const double n = std::max<double>(1.0, static_cast<double>(rec.steady_steps));
    const auto& segs = m.segments();
    for (std::size_t i = 0; i < segs.size(); ++i) {
        const auto& sg = segs[i];
        const auto& a = rec.segs[i];
        // Time-mean normal line load on the hull face: mean breaking normal force / segment length.
        auto ll = [&](failure_mode md) { return num(a.fn_mode[static_cast<int>(md)] / n / sg.length); };
        out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", i,
                           sg.side > 0 ? "starboard" : "port", num(sg.p1.x), num(sg.p1.y), num(sg.p2.x), num(sg.p2.y),
                           num(units::rad_to_deg(sg.psi1)), num(units::rad_to_deg(sg.psi2)), num(sg.length),
                           num(a.contact_time / n), num(a.contact_length / n), ll(failure_mode::crushing),
                           ll(failure_mode::bending), ll(failure_mode::shear), num(a.fn_clearing / n / sg.length),
                           num(a.f_buoyancy / n / sg.length), num(a.breaking.X / n), num(a.breaking.Y / n),
                           num(a.clearing.X / n), num(a.clearing.Y / n), num(a.buoyancy.X / n), num(a.buoyancy.Y / n));
    }
    return out;
}

void write_width_csv(const fs::path& path, run_state& st) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) throw error(errc::io_error, path.string() + ": cannot write file");
    out << "s_m,t_s,x_m,y_m,width_m,steady\n";
    st.widths->rewind();
    for (width_sample w; read_width(*st.widths, w);)
        out << fmt::format("{},{:.6f},{},{},{},{}\n", num(w.s), w.t, num(w.x), num(w.y), num(w.width),
                           w.steady ? 1 : 0);
    out.flush();
    if (!out) throw error(errc::io_error, path.string() + ": write failed (disk full?)");
}

nlohmann::json ring_json(const ring& r) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& v : r) a.push_back({v.x, v.y});
    return a;
}

nlohmann::json channel_json_of(const std::vector<polygon_with_holes>& channel) {
    nlohmann::json polys = nlohmann::json::array();
    for (const auto& p : channel) {
        nlohmann::json holes = nlohmann::json::array();
        for (const auto& h : p.holes) holes.push_back(ring_json(h));
        polys.push_back({{"outer", ring_json(p.outer)}, {"holes", holes}});
    }
    return polys;
}

// Text of `j` as nlohmann's dump(1) writes it at nesting depth `depth` (lines after the first indented).
std::string dump_at_depth(const nlohmann::json& j, int depth) {
    const std::string d = j.dump(1);
    std::string out;
    out.reserve(d.size());
    const std::string pad(static_cast<std::size_t>(depth), ' ');
    for (char c : d) {
        out += c;
        if (c == '\n') out += pad;
    }
    return out;
}

void write_channel_json(const fs::path& path, run_state& st) {
    // The document as one dump(1) of nlohmann::json, with the snapshots streamed from their spill
    // in the place of a marker (the same text as dumping the whole document at once).
    nlohmann::json j;
    const std::string marker = "@@ihi-snapshots@@";
    j["frame"] = "earth: x along the initial heading, y to starboard, metres";
    j["orientation"] = "outer boundaries counter-clockwise in (x, y) numbers, holes clockwise";
    j["channel"] = channel_json_of(st.channel);
    j["snapshots"] = marker;
    nlohmann::json track = nlohmann::json::array();
    for (std::size_t i = 0; i + 3 < st.track_json.size(); i += 4)
        track.push_back({st.track_json[i], st.track_json[i + 1], st.track_json[i + 2], st.track_json[i + 3]});
    j["track_columns"] = {"t_s", "x_m", "y_m", "psi_rad"};
    j["track"] = track;
    const std::string text = j.dump(1) + "\n";
    const std::string quoted = "\"" + marker + "\"";
    const std::size_t at = text.find(quoted);
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) throw error(errc::io_error, path.string() + ": cannot write file");
    out.write(text.data(), static_cast<std::streamsize>(at));
    if (st.n_snapshots == 0) {
        out << "[]";
    } else {
        out << "[\n";
        st.snapshots->rewind();
        double t = 0.0;
        std::vector<polygon_with_holes> ch;
        for (std::size_t i = 0; i < st.n_snapshots && read_snapshot(*st.snapshots, t, ch); ++i) {
            nlohmann::json snap = {{"t_s", t}, {"channel", channel_json_of(ch)}};
            out << "  " << dump_at_depth(snap, 2) << (i + 1 < st.n_snapshots ? ",\n" : "\n");
        }
        out << " ]";
    }
    out << text.substr(at + quoted.size());
    out.flush();
    if (!out) throw error(errc::io_error, path.string() + ": write failed (disk full?)");
}

// The part of a ring inside the box [x0, x1] x [y0, y1] (Sutherland & Hodgman 1974, one half-plane
// at a time; the box is convex, so the result is one ring, possibly with edges along the box). With
// the even-odd fill rule, clipping each ring of a polygon with holes gives the polygon inside the
// box. Moving a vertex onto the box instead (clamping) would turn the edges through it.
ring clip_ring_to_box(const ring& r, double x0, double x1, double y0, double y1) {
    ring cur = r;
    // Half-plane k: inside(v) >= 0; the crossing of the edge a-b with its border.
    auto side = [&](int k, const vec2& v) {
        switch (k) {
            case 0:
                return v.x - x0;
            case 1:
                return x1 - v.x;
            case 2:
                return v.y - y0;
            default:
                return y1 - v.y;
        }
    };
    for (int k = 0; k < 4 && !cur.empty(); ++k) {
        ring next;
        for (std::size_t i = 0; i < cur.size(); ++i) {
            const vec2& a = cur[i];
            const vec2& b = cur[(i + 1) % cur.size()];
            const double sa = side(k, a), sb = side(k, b);
            if (sa >= 0.0) next.push_back(a);
            if ((sa >= 0.0) != (sb >= 0.0)) {
                const double t = sa / (sa - sb);
                next.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
            }
        }
        cur = std::move(next);
    }
    return cur;
}

// The part of the segment a-b inside the box (Liang & Barsky 1984); false if none.
bool clip_segment_to_box(vec2& a, vec2& b, double x0, double x1, double y0, double y1) {
    double t0 = 0.0, t1 = 1.0;
    const double dx = b.x - a.x, dy = b.y - a.y;
    for (const auto& [p, q] : {std::pair{-dx, a.x - x0}, {dx, x1 - a.x}, {-dy, a.y - y0}, {dy, y1 - a.y}}) {
        if (p == 0.0) {
            if (q < 0.0) return false;
            continue;
        }
        const double t = q / p;
        if (p < 0.0)
            t0 = std::max(t0, t);
        else
            t1 = std::min(t1, t);
        if (t0 > t1) return false;
    }
    const vec2 a0 = a;
    a = {a0.x + t0 * dx, a0.y + t0 * dy};
    b = {a0.x + t1 * dx, a0.y + t1 * dy};
    return true;
}

// A step of 1, 2 or 5 x 10^k giving about `target` intervals over `span`.
double svg_nice_step(double span, int target) {
    const double raw = span / target;
    const double p = std::pow(10.0, std::floor(std::log10(raw)));
    for (double k : {1.0, 2.0, 5.0, 10.0})
        if (k * p >= raw) return k * p;
    return 10.0 * p;
}

void write_channel_svg(const fs::path& file, run_state& st, const model& m) {
    std::ofstream os(file, std::ios::binary | std::ios::trunc);
    if (!os) throw error(errc::io_error, file.string() + ": cannot write file");
    // Chart view: x (north) up, y (east) to the right: screen X = y, screen Y = -x. The drawing
    // is in metres inside a group mapped to pixels, with axes in metres, a scale bar and the
    // initial ice edge around it.
    double xmin = st.xmin, xmax = st.xmax, ymin = st.ymin, ymax = st.ymax;
    const double L = m.def().hull.length;
    xmin -= L;
    xmax += L;
    ymin -= L;
    ymax += L;
    // Geometry is clipped to the view widened by a margin (the nested <svg> then clips at the
    // frame, and the edges a clip adds along the box stay out of sight).
    const double cm = 0.05 * std::max(xmax - xmin, ymax - ymin);
    const double cx0 = xmin - cm, cx1 = xmax + cm, cy0 = ymin - cm, cy1 = ymax + cm;
    const double w = ymax - ymin, h = xmax - xmin;
    const double scale = 800.0 / std::max(w, h);
    const bool drift = !m.def().ice_drift.empty();
    // Ice of its own (regions, a grid or a random field): shaded by thickness, with a scale.
    const bool local = has_local_ice(m.def());
    const bool open_at_start = !m.def().initial_channel.existing.empty();
    const double ml = 70, mt = 34, mb = (drift ? 122 : 104) + (local ? 18 : 0) + (open_at_start ? 18 : 0) +
                        (st.n_snapshots > 0 ? 18 : 0);  // pixels
    const double pw = w * scale, ph = h * scale;
    const double mr =
        std::max(local ? 130.0 : 20.0, 660.0 - ml - pw);  // room for the notes below a narrow channel, the legend
    auto PX = [&](double y) { return ml + (y - ymin) * scale; };
    auto PY = [&](double x) { return mt + (xmax - x) * scale; };
    std::string out = fmt::format(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0f}\" height=\"{:.0f}\" viewBox=\"0 0 {:.0f} {:.0f}\" "
        "font-family=\"sans-serif\" font-size=\"12\">\n<rect x=\"0\" y=\"0\" width=\"100%\" height=\"100%\" "
        "fill=\"white\"/>\n",
        ml + pw + mr, mt + ph + mb, ml + pw + mr, mt + ph + mb);
    out += fmt::format(
        "<text x=\"{:.1f}\" y=\"20\" text-anchor=\"middle\" font-weight=\"bold\">Channel at t = {:g} s (earth frame, "
        "north up)</text>\n",
        ml + pw / 2, st.t_last);
    // Axes in metres: ticks along y (east, bottom) and x (north, left).
    const double step = std::min(svg_nice_step(w, 4), svg_nice_step(h, 4));
    out += "<g class=\"axes\" stroke=\"#bbb\" stroke-width=\"0.5\">";
    for (double v = std::ceil(ymin / step) * step; v <= ymax; v += step)
        out += fmt::format("<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\"/>", PX(v), mt, mt + ph);
    for (double v = std::ceil(xmin / step) * step; v <= xmax; v += step)
        out += fmt::format("<line x1=\"{1:.1f}\" y1=\"{0:.1f}\" x2=\"{2:.1f}\" y2=\"{0:.1f}\"/>", PY(v), ml, ml + pw);
    out += "</g>\n<g class=\"labels\" fill=\"#222\">";
    auto lbl = [&](double v) { return fmt::format("{:g}", std::abs(v) < 1e-9 * step ? 0.0 : v); };
    for (double v = std::ceil(ymin / step) * step; v <= ymax; v += step)
        out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{}</text>", PX(v), mt + ph + 15,
                           lbl(v));
    for (double v = std::ceil(xmin / step) * step; v <= xmax; v += step)
        out += fmt::format("<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"end\">{}</text>", ml - 5, PY(v) + 4, lbl(v));
    out += fmt::format(
        "<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">y [m] (east: starboard of the initial heading)</text>",
        ml + pw / 2, mt + ph + 32);
    out += fmt::format(
        "<text transform=\"translate(16,{:.1f}) rotate(-90)\" text-anchor=\"middle\">x [m] (north: the initial "
        "heading)</text>",
        mt + ph / 2);
    out += "</g>\n";
    // Scale bar (below the axis labels, at the left), its length written beside it.
    const double bar = svg_nice_step(w, 3);
    const double bar_x0 = ml, bar_x1 = ml + bar * scale, bar_y = mt + ph + 50;
    out += fmt::format(
        "<g class=\"scale-bar\"><line x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#000\" "
        "stroke-width=\"3\"/>"
        "<text x=\"{:.1f}\" y=\"{:.1f}\">{:g} m</text></g>\n",
        bar_x0, bar_y, bar_x1, bar_y, bar_x1 + 6, bar_y + 4, bar);
    // Thickness shading: light (thinnest) to dark slate (thickest) over the ice of the run.
    double hlo = m.ice().thickness, hhi = hlo;
    for (const ice_region_def& r : m.def().ice_regions)
        hlo = std::min(hlo, r.ice.thickness), hhi = std::max(hhi, r.ice.thickness);
    for (const ice_def& n : m.def().ice_grid.nodes) hlo = std::min(hlo, n.thickness), hhi = std::max(hhi, n.thickness);
    constexpr int shades = 32;
    auto shade_of = [&](double th) {
        const double u = hhi > hlo ? std::clamp((th - hlo) / (hhi - hlo), 0.0, 1.0) : 0.0;
        return static_cast<int>(std::lround(u * (shades - 1)));
    };
    auto colour = [&](int k) {
        const double u = static_cast<double>(k) / (shades - 1);
        return fmt::format("#{:02x}{:02x}{:02x}", static_cast<int>(std::lround(236 - u * (236 - 70))),
                           static_cast<int>(std::lround(240 - u * (240 - 84))),
                           static_cast<int>(std::lround(244 - u * (244 - 110))));
    };
    out += fmt::format(
        "<rect class=\"frame\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"{}\" "
        "stroke=\"#444\"/>\n",
        ml, mt, pw, ph, local ? colour(shade_of(m.ice().thickness)) : std::string("#e8f0f8"));
    out += fmt::format("<svg x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" viewBox=\"{} {} {} {}\">\n",
                       ml, mt, pw, ph, num(ymin), num(-xmax), num(w), num(h));
    auto path = [&](const ring& full) {
        const ring r = clip_ring_to_box(full, cx0, cx1, cy0, cy1);
        if (r.size() < 3) return std::string();
        std::string d;
        for (std::size_t i = 0; i < r.size(); ++i)
            d += fmt::format("{}{} {} ", i == 0 ? "M" : "L", num(r[i].y), num(-r[i].x));
        return d + "Z ";
    };
    // The ice field where the ice has carried it by the end of the run (ice frame + offset): the
    // grid's cells (blocks of k x k cells, their mean thickness, if the view holds many), then
    // the regions.
    const vec2 ice_off = st.drift_offset_end;
    std::size_t grid_block = 0;
    const ice_grid_def& grid = m.def().ice_grid;
    if (!grid.empty()) {
        const double gx0 = grid.x0 - 0.5 * grid.dx + ice_off.x, gy0 = grid.y0 - 0.5 * grid.dy + ice_off.y;
        auto first = [](double lo, double o, double d, std::size_t n) {
            return static_cast<std::size_t>(std::clamp(std::floor((lo - o) / d), 0.0, static_cast<double>(n)));
        };
        const std::size_t i0 = first(cx0, gx0, grid.dx, grid.nx), i1 = first(cx1, gx0, grid.dx, grid.nx - 1) + 1;
        const std::size_t j0 = first(cy0, gy0, grid.dy, grid.ny), j1 = first(cy1, gy0, grid.dy, grid.ny - 1) + 1;
        if (i1 > i0 && j1 > j0) {
            const double n_view = static_cast<double>(i1 - i0) * static_cast<double>(j1 - j0);
            grid_block = static_cast<std::size_t>(std::max(1.0, std::ceil(std::sqrt(n_view / 20000.0))));
            std::vector<std::string> by_shade(shades);
            for (std::size_t j = j0; j < j1; j += grid_block)
                for (std::size_t i = i0; i < i1; i += grid_block) {
                    const std::size_t ie = std::min(i + grid_block, i1), je = std::min(j + grid_block, j1);
                    double sum = 0.0;
                    for (std::size_t jj = j; jj < je; ++jj)
                        for (std::size_t ii = i; ii < ie; ++ii) sum += grid.nodes[jj * grid.nx + ii].thickness;
                    const double mean = sum / static_cast<double>((ie - i) * (je - j));
                    // Chart view: screen x = earth y, screen y = -earth x.
                    const double sx = gy0 + static_cast<double>(j) * grid.dy,
                                 sy = -(gx0 + static_cast<double>(ie) * grid.dx);
                    by_shade[static_cast<std::size_t>(shade_of(mean))] += fmt::format(
                        "M{} {}h{}v{}h{}Z", num(sx), num(sy), num(static_cast<double>(je - j) * grid.dy),
                        num(static_cast<double>(ie - i) * grid.dx), num(-static_cast<double>(je - j) * grid.dy));
                }
            out += "<g class=\"ice-grid\" stroke=\"none\">";
            for (int k = 0; k < shades; ++k)
                if (!by_shade[static_cast<std::size_t>(k)].empty())
                    out +=
                        fmt::format("<path fill=\"{}\" d=\"{}\"/>", colour(k), by_shade[static_cast<std::size_t>(k)]);
            out += "</g>\n";
        }
    }
    auto moved = [&](const ring& r) {
        ring q = r;
        for (vec2& v : q) v = {v.x + ice_off.x, v.y + ice_off.y};
        return q;
    };
    for (const ice_region_def& r : m.def().ice_regions)
        out += fmt::format("<path class=\"ice-region\" d=\"{}\" fill=\"{}\" stroke=\"#333\" stroke-width=\"{}\"/>\n",
                           path(moved(r.polygon)), colour(shade_of(r.ice.thickness)), num(0.004 * L));
    std::string d;
    for (const auto& p : st.channel) {
        d += path(p.outer);
        for (const auto& hh : p.holes) d += path(hh);
    }
    out += fmt::format(
        "<path d=\"{}\" fill=\"#2a6fb0\" fill-opacity=\"{}\" fill-rule=\"evenodd\" stroke=\"#123\" "
        "stroke-width=\"{}\"/>\n",
        d, local ? "0.9" : "0.55", num(0.002 * L));
    os << out;
    out.clear();
    st.snapshots->rewind();
    double snap_t = 0.0;
    std::vector<polygon_with_holes> snap_channel;
    for (std::size_t i = 0; i < st.n_snapshots && read_snapshot(*st.snapshots, snap_t, snap_channel); ++i) {
        std::string ds;
        for (const auto& p : snap_channel) {
            ds += path(p.outer);
            for (const auto& hh : p.holes) ds += path(hh);
        }
        os << fmt::format(
            "<path d=\"{}\" fill=\"none\" stroke=\"#2a6fb0\" stroke-opacity=\"0.5\" stroke-width=\"{}\"/>\n", ds,
            num(0.002 * L));
    }
    std::string t;
    for (std::size_t i = 0; i + 1 < st.track_svg.size(); i += 2)
        t += fmt::format("{}{} {} ", i == 0 ? "M" : "L", num(st.track_svg[i + 1]), num(-st.track_svg[i]));
    out += fmt::format("<path d=\"{}\" fill=\"none\" stroke=\"#c00\" stroke-width=\"{}\"/>\n", t, num(0.01 * L));
    // Open water at t = 0 (leads, polynyas, channels cut before the run), carried with the ice.
    if (open_at_start) {
        std::string ow;
        for (const ring& r : m.def().initial_channel.existing) ow += path(moved(r));
        out += fmt::format(
            "<path class=\"open-water-at-start\" d=\"{}\" fill=\"none\" stroke=\"#00b3b3\" stroke-width=\"{}\" "
            "stroke-dasharray=\"{} {}\"/>\n",
            ow, num(0.015 * L), num(0.06 * L), num(0.03 * L));
    }
    // The initial ice edge: a straight line across the initial heading at the hull's leading end
    // (as the simulation lays it, docs/model.md §2.2), drawn over the extent of the initial open water.
    std::string edge_note;
    if (!m.def().open_water && !m.def().initial_channel.ice_edge.empty()) {
        // An ice edge polyline (ice_field.ice_edge_m), moved with drifting ice like the straight one.
        const std::vector<vec2>& e = m.def().initial_channel.ice_edge;
        const vec2 off = st.drift_offset_end;
        for (std::size_t i = 0; i + 1 < e.size(); ++i) {
            vec2 a{e[i].x + off.x, e[i].y + off.y}, b{e[i + 1].x + off.x, e[i + 1].y + off.y};
            if (clip_segment_to_box(a, b, cx0, cx1, cy0, cy1))
                out += fmt::format(
                    "<line class=\"ice-edge\" x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"#000\" "
                    "stroke-width=\"{}\" "
                    "stroke-dasharray=\"{} {}\"/>\n",
                    num(a.y), num(-a.x), num(b.y), num(-b.x), num(0.006 * L), num(0.05 * L), num(0.03 * L));
        }
        edge_note = fmt::format("dashed: initial ice edge{}, ice_field.ice_edge_m ({} points)",
                                drift ? " (moved with the ice)" : "", e.size());
    } else if (!m.def().open_water) {
        const auto& s0 = st.first;
        const auto& c = m.def().initial_channel;
        const bool ahead = s0.velocity.u >= 0.0;
        const double xe = (ahead ? m.x_fore() : m.x_aft()) + (ahead ? 1.0 : -1.0) * c.edge_gap,
                     half = c.open_water_extent * L;
        auto earth = [&](double bx, double by) {
            return std::pair{s0.pose.x + std::cos(s0.pose.psi) * bx - std::sin(s0.pose.psi) * by,
                             s0.pose.y + std::sin(s0.pose.psi) * bx + std::cos(s0.pose.psi) * by};
        };
        const auto [ax, ay] = earth(xe, -half);
        const auto [bx, by] = earth(xe, half);
        // Drifting ice carries its edge: drawn where the ice has moved it by the run's end.
        const vec2 off = st.drift_offset_end;
        vec2 a{ax + off.x, ay + off.y}, b{bx + off.x, by + off.y};
        if (clip_segment_to_box(a, b, cx0, cx1, cy0, cy1))
            out += fmt::format(
                "<line class=\"ice-edge\" x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"#000\" stroke-width=\"{}\" "
                "stroke-dasharray=\"{} {}\"/>\n",
                num(a.y), num(-a.x), num(b.y), num(-b.x), num(0.006 * L), num(0.05 * L), num(0.03 * L));
        double edge_heading = std::fmod(units::rad_to_deg(s0.pose.psi) + 90.0, 180.0);
        if (edge_heading < 0.0) edge_heading += 180.0;
        edge_note = fmt::format(
            "dashed: initial ice edge{}, running {:.1f} deg / {:.1f} deg (across the initial heading {:.1f} deg)",
            drift ? " (moved with the ice)" : "", edge_heading, edge_heading + 180.0, units::rad_to_deg(s0.pose.psi));
    }
    // The hull at the end of the run, over the initial ice edge and under the drift arrow.
    const pose& q = st.last.pose;
    std::string hull;
    const auto& wl = m.waterline();
    for (std::size_t i = 0; i < wl.size(); ++i) {
        const double X = q.x + std::cos(q.psi) * wl[i].x - std::sin(q.psi) * wl[i].y;
        const double Y = q.y + std::sin(q.psi) * wl[i].x + std::cos(q.psi) * wl[i].y;
        hull += fmt::format("{}{} {} ", i == 0 ? "M" : "L", num(Y), num(-X));
    }
    if (local)  // outlined: it may lie on dark (thick) ice
        out +=
            fmt::format("<path d=\"{}Z\" fill=\"#444\" stroke=\"#fff\" stroke-width=\"{}\"/>\n", hull, num(0.01 * L));
    else
        out += fmt::format("<path d=\"{}Z\" fill=\"#444\" stroke=\"none\"/>\n", hull);
    // Drifting ice: an arrow from the hull along the final drift, 0.4 L long (direction only).
    std::string drift_note;
    if (drift) {
        const ice_drift_def& dd = m.def().ice_drift;
        const double vx = dd.vx.back(), vy = dd.vy.back(), sp = std::hypot(vx, vy);
        if (sp > 0.0) {
            const double ux = vx / sp, uy = vy / sp, len = 0.4 * L, hw = 0.06 * L;
            const vec2 p0{q.x, q.y}, p1{q.x + len * ux, q.y + len * uy};
            const vec2 tip{p1.x + hw * ux, p1.y + hw * uy};
            const vec2 b1{p1.x - 0.6 * hw * uy, p1.y + 0.6 * hw * ux}, b2{p1.x + 0.6 * hw * uy, p1.y - 0.6 * hw * ux};
            out += fmt::format(
                "<g class=\"ice-drift\" fill=\"#e07000\" stroke=\"#e07000\"><line x1=\"{}\" y1=\"{}\" x2=\"{}\" "
                "y2=\"{}\" stroke-width=\"{}\"/><path d=\"M{} {} L{} {} L{} {} Z\" stroke=\"none\"/></g>\n",
                num(p0.y), num(-p0.x), num(p1.y), num(-p1.x), num(0.012 * L), num(tip.y), num(-tip.x), num(b1.y),
                num(-b1.x), num(b2.y), num(-b2.x));
        }
        double dir = units::rad_to_deg(std::atan2(vy, vx));
        if (dir < 0.0) dir += 360.0;
        drift_note = fmt::format(
            "orange: ice drift at the end, {:.3g} m/s towards {:.1f} deg; the ice moved ({:.3g}, {:.3g}) m over the run", sp,
            dir, st.drift_offset_end.x, st.drift_offset_end.y);
    }
    out += "</svg>\n";
    out += fmt::format(
        "<text class=\"legend\" x=\"{:.1f}\" y=\"{:.1f}\" fill=\"#222\">blue: open water, broken ice; {}: intact ice; "
        "red: track of the centre of mass; grey: final hull</text>\n",
        ml, mt + ph + 72, local ? "shaded" : "pale");
    if (!edge_note.empty())
        out += fmt::format("<text class=\"ice-edge-note\" x=\"{:.1f}\" y=\"{:.1f}\" fill=\"#222\">{}</text>\n", ml,
                           mt + ph + 90, edge_note);
    if (!drift_note.empty())
        out += fmt::format("<text class=\"ice-drift-note\" x=\"{:.1f}\" y=\"{:.1f}\" fill=\"#222\">{}</text>\n", ml,
                           mt + ph + 108, drift_note);
    double note_y = mt + ph + (drift ? 126 : 108);
    if (local) {
        std::string note = "shaded: level-ice thickness (scale at the right)";
        if (!grid.empty())
            note +=
                fmt::format("; squares: {} cells{}", m.def().ice_random.enabled ? "random-field" : "ice-grid",
                            grid_block > 1 ? fmt::format(" (each the mean of {0} x {0})", grid_block) : std::string());
        if (!m.def().ice_regions.empty()) note += "; outlined: ice regions";
        out += fmt::format("<text class=\"ice-field-note\" x=\"{:.1f}\" y=\"{:.1f}\" fill=\"#222\">{}</text>\n", ml,
                           note_y, note);
        note_y += 18;
    }
    if (open_at_start)
        out += fmt::format(
            "<text class=\"open-water-note\" x=\"{:.1f}\" y=\"{:.1f}\" fill=\"#222\">teal dashed: open water at t = 0 "
            "(leads, polynyas, channels cut before the run)</text>\n",
            ml, note_y);
    if (open_at_start) note_y += 18;
    if (st.n_snapshots > 0)
        out += fmt::format(
            "<text class=\"snapshot-note\" x=\"{:.1f}\" y=\"{:.1f}\" fill=\"#222\">thin blue lines: the channel at {} "
            "earlier times (output.snapshot_every; channel.json)</text>\n",
            ml, note_y, st.n_snapshots);
    if (local) {
        // The thickness scale beside the plot (clear of the data): thickest at the top.
        const double bx = ml + pw + 24, by = mt + 16, bh = std::min(220.0, std::max(80.0, ph - 32)), bw = 16;
        out += fmt::format(
            "<g class=\"ice-thickness-legend\"><text x=\"{:.1f}\" y=\"{:.1f}\" fill=\"#222\">ice thickness [mm]</text>",
            bx - 6, mt + 4);
        out += "<defs><linearGradient id=\"ice-thickness-scale\" x1=\"0\" y1=\"1\" x2=\"0\" y2=\"0\">";
        for (int k = 0; k < shades; k += shades - 1)
            out += fmt::format("<stop offset=\"{}\" stop-color=\"{}\"/>", k / (shades - 1), colour(k));
        out += "</linearGradient></defs>";
        out += fmt::format(
            "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"url(#ice-thickness-scale)\" "
            "stroke=\"#444\"/>",
            bx, by, bw, bh);
        const int ticks = hhi > hlo ? 5 : 1;
        for (int k = 0; k < ticks; ++k) {
            const double u = ticks > 1 ? static_cast<double>(k) / (ticks - 1) : 0.0, yy = by + bh * (1.0 - u);
            out += fmt::format(
                "<line x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{2:.1f}\" y2=\"{1:.1f}\" stroke=\"#444\"/><text "
                "x=\"{3:.1f}\" "
                "y=\"{4:.1f}\" fill=\"#222\">{5:.3g}</text>",
                bx + bw, yy, bx + bw + 4, bx + bw + 7, yy + 4, 1000.0 * (hlo + u * (hhi - hlo)));
        }
        out += "</g>\n";
    }
    out += "</svg>\n";
    os << out;
    os.flush();
    if (!os) throw error(errc::io_error, file.string() + ": write failed (disk full?)");
}

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json stats_json(const load_stats& s) {
    return {{"mean", s.mean}, {"mean_se", finite_or_null(s.mean_se)},
            {"std", s.std},   {"p5", s.p5},
            {"p95", s.p95},   {"min", s.min},
            {"max", s.max},   {"dominant_frequency_Hz", finite_or_null(s.dominant_frequency)}};
}

nlohmann::json events_json(const event_stats& e) {
    return {{"count", e.count},
            {"rate_per_s", e.rate},
            {"mean_radius_m", e.mean_radius},
            {"mean_angle_rad", e.mean_angle},
            {"mean_angle_deg", units::rad_to_deg(e.mean_angle)},
            {"mean_force_N", e.mean_force},
            {"mean_contact_length_m", e.mean_contact_length}};
}
nlohmann::json force_json(const force_stats& f) {
    return {{"X_N", stats_json(f.X)}, {"Y_N", stats_json(f.Y)}, {"N_Nm", stats_json(f.N)}};
}

nlohmann::json resultant_json(const resultant_stats& r) {
    return {{"F_total_N", stats_json(r.magnitude)},
            {"F_dir_body_deg", finite_or_null(r.dir_body_deg)},
            {"F_dir_earth_deg", finite_or_null(r.dir_earth_deg)},
            {"note",
             "|F| = hypot(X, Y) of the total ice load at each step; the directions are those of the mean load "
             "vector (towards which it acts), in the body frame (from x towards starboard) and in the earth frame "
             "(each step's load turned by its heading, then averaged)"}};
}

std::string summary_json(const scenario& s, const model& m, const run_state& st) {
    const auto& r = st.result;
    const auto& o = m.options();
    const auto& ice = m.ice();
    nlohmann::json j;
    j["software"] = {{"name", "ihi"}, {"version", library_version()}};
    j["scenario"] = {{"name", s.name},
                     {"file", s.path},
                     {"hull", m.def().hull.name},
                     {"manoeuvre", manoeuvre_type(s)},
                     {"speed_mps", nominal_speed(s)},
                     {"duration_s", s.duration},
                     {"dt_s", m.dt()}};
    j["ice"] = {{"preset", to_string(ice.preset)},
                {"preset_from", s.model.ice.preset == ice_preset::automatic
                                    ? fmt::format("automatic: hull scale {:.6g} ({})", m.def().hull.scale,
                                                  m.def().hull.scale < 0.999 ? "model scale" : "full scale")
                                    : std::string("set in the scenario")},
                {"thickness_m", ice.thickness},
                {"flexural_strength_Pa", ice.flexural_strength},
                {"crushing_strength_Pa", ice.crushing_strength},
                {"shear_strength_Pa", ice.shear_strength},
                {"elastic_modulus_Pa", ice.elastic_modulus},
                {"poisson", ice.poisson},
                {"density_kgpm3", ice.density},
                {"water_density_kgpm3", ice.water_density},
                {"water_density_from", s.model.ice.water_density > 0.0 ? "set in the scenario"
                                       : m.def().hull.scale < 1.0 ? "default for a model-scale hull: fresh tank water"
                                                                  : "default for a full-scale hull: sea water"},
                {"friction", ice.friction},
                {"characteristic_length_m", characteristic_length(ice)},
                {"croasdale_line_load_Npm", croasdale_line_load(ice)}};
    if (ice.condition != ice_condition::level)  // (level ice: the block as before)
        j["ice"]["condition"] = {
            {"condition", to_string(ice.condition)},
            {"piece_length_m", ice.presawn_piece_length},
            {"piece_length_rule",
             ice.presawn_piece_length > 0.0 ? "given" : "the breaking length R at each contact (docs/model.md §3.11)"},
            {"lane_width_m", ice.presawn_lane_width},
            {"kerf_m", ice.presawn_kerf}};
    if (!s.model.ice_drift.empty()) {
        const ice_drift_def& d = s.model.ice_drift;
        j["ice_field"] = {{"drift",
                           {{"samples", d.t.size()},
                            {"first_velocity_mps", {d.vx.front(), d.vy.front()}},
                            {"last_velocity_mps", {d.vx.back(), d.vy.back()}},
                            {"offset_at_end_m", {st.drift_offset_end.x, st.drift_offset_end.y}},
                            {"frame", "earth; the channel moves with the ice (docs/model.md §2.4)"}}}};
    }
    if (!s.model.ice_regions.empty())
        j["ice_field"]["regions"] = {{"count", s.model.ice_regions.size()},
                                     {"rule", "each contact piece takes the ice of the region at its middle (docs/model.md §2.6)"}};
    const ice_grid_def& grid = m.def().ice_grid;  // a random field's cells included
    if (!grid.empty()) {
        nlohmann::json g = {
            {"nodes", {grid.nx, grid.ny}},
            {"first_node_m", {grid.x0, grid.y0}},
            {"spacing_m", {grid.dx, grid.dy}},
            {"interpolation", to_string(grid.interpolation)},
            {"rule",
             "outside the ice regions each contact piece takes the grid's ice at its middle; outside the grid's "
             "cells the ice of [ice] (docs/model.md §2.7)"}};
        if (s.model.ice_random.enabled) {
            const ice_random_field_def& f = s.model.ice_random;
            auto prop = [](const ice_random_property& p, double background) {
                return nlohmann::json{{"mean", p.mean > 0.0 ? p.mean : background},
                                      {"std_dev", p.std_dev},
                                      {"correlation_length_m", p.correlation_length}};
            };
            g["random"] = {
                {"seed", f.seed},
                {"cell_size_m", f.cell_size},
                {"extent_m", {{f.x_min, f.y_min}, {f.x_max, f.y_max}}},
                {"thickness", prop(f.thickness, m.ice().thickness)},
                {"flexural_strength", prop(f.flexural_strength, m.ice().flexural_strength)},
                {"note",
                 "lognormal cells of the mean and standard deviation (SI: m, Pa); Gaussian correlation exp(-r^2/l^2), "
                 "l = correlation_length_m"}};
        }
        j["ice_field"]["grid"] = std::move(g);
    }
    if (has_local_ice(s.model)) {
        const ice_met_stats& im = r.ice_met;
        j["ice_field"]["ice_met"] = {
            {"contact_length_time_m_s", im.contact_length_time},
            {"thickness_m", {{"mean", im.thickness_mean}, {"min", im.thickness_min}, {"max", im.thickness_max}}},
            {"flexural_strength_pa",
             {{"mean", im.flexural_strength_mean},
              {"min", im.flexural_strength_min},
              {"max", im.flexural_strength_max}}},
            {"note",
             "over the steady window: every contact piece with the ice at its middle, the mean weighted by contact "
             "length "
             "and time (docs/model.md §2.7)"}};
    }
    if (!s.model.initial_channel.existing.empty()) {
        nlohmann::json& ec = j["ice_field"]["existing_channel"];
        ec = {{"polygons", s.model.initial_channel.existing.size()},
              {"polygons_are",
               "the pieces the open water is built from: a disc per track point and a strip per track segment, a "
               "channel file's outlines, each [[ice_field.open_water]] lead; their union is the open water"},
              {"taken_as", "open water from t = 0 (docs/model.md §2.5)"}};
        const auto& src = s.channel_source;
        if (!src.file.empty())
            ec["channel_file"] = {{"file", src.file},
                                  {"t_s", std::isfinite(src.t_s) ? nlohmann::json(src.t_s) : nlohmann::json(nullptr)},
                                  {"step", src.step >= 0 ? nlohmann::json(src.step) : nlohmann::json(nullptr)}};
        if (!src.track.empty()) {
            nlohmann::json pts = nlohmann::json::array();
            for (const vec2& p : src.track) pts.push_back({p.x, p.y});
            ec["track"] = {{"points_m", pts}, {"width_m", src.width}};
        }
    }
    if (!s.model.initial_channel.ice_edge.empty()) {
        nlohmann::json pts = nlohmann::json::array();
        for (const vec2& p : s.model.initial_channel.ice_edge) pts.push_back({p.x, p.y});
        j["ice_field"]["ice_edge_m"] = {
            {"polyline", pts},
            {"rule", "open water on the side of the ship's start, the ends extended (docs/model.md §2.2)"}};
    }
    if (!s.model.initial_channel.brash.empty())
        j["ice_field"]["brash_channel"] = {
            {"polygons", s.model.initial_channel.brash.size()},
            {"taken_as",
             "pre-sawn ice of [ice], pieces of the breaking length R: clearing and buoyancy, no breaking "
             "(docs/model.md §2.5, §3.11)"}};
    // The [options] table of the run, key for key as a scenario takes it (ihi/options.hpp).
    nlohmann::json opts = nlohmann::json::object();
    for (const option_info& d : model_option_table()) {
        const double v = d.file_value(o);
        switch (d.kind) {
            case option_kind::flag: opts[d.key] = v != 0.0; break;
            case option_kind::integer: opts[d.key] = static_cast<long long>(v); break;
            case option_kind::choice: opts[d.key] = d.choices.at(static_cast<std::size_t>(v)); break;
            case option_kind::number:
            case option_kind::angle: opts[d.file_key()] = v; break;
        }
    }
    j["options"] = std::move(opts);
    j["numerics"] = {{"mean_segment_length_m", m.mean_segment_length()}, {"channel_update_distance_m", m.channel_update_distance()}};
    nlohmann::json params = nlohmann::json::object();
    for (const auto& [k, v] : manoeuvre_parameters(s)) params[k] = v;
    j["scenario"]["manoeuvre_parameters"] = params;
    // Mean kinematics over the steady window.
    j["kinematics"] = {{"u_mps", st.mean_u},
                       {"v_mps", st.mean_v},
                       {"r_radps", st.mean_r},
                       {"drift_rad", st.mean_drift},
                       {"note", "means over the steady window; drift = atan2(-v, u)"}};
    j["window"] = {{"steady_from_s", r.steady_from}, {"to_s", r.steady_to}, {"reason", s.output.steady_reason}};
    if (!r.window_note.empty()) j["window"]["ended_early"] = r.window_note;
    j["window"]["mean_se_method"] = fmt::format(
        "mean_se: standard error of each mean by batch means (the window cut into {} consecutive batches, the "
        "standard deviation of their means / sqrt({})); null for windows of fewer than {} samples",
        load_stats_batches, load_stats_batches, 2 * load_stats_batches);
    j["loads"] = {{"breaking", force_json(r.breaking)},
                  {"clearing", force_json(r.clearing)},
                  {"buoyancy", force_json(r.buoyancy)},
                  {"total", force_json(r.total)},
                  {"resultant", resultant_json(r.resultant)}};
    if (!r.windows.empty()) {
        nlohmann::json ws = nlohmann::json::array();
        for (const auto& w : r.windows)
            ws.push_back({{"name", w.name},
                          {"from_s", w.from},
                          {"to_s", w.to},
                          {"samples", w.samples},
                          {"loads",
                           {{"breaking", force_json(w.breaking)},
                            {"clearing", force_json(w.clearing)},
                            {"buoyancy", force_json(w.buoyancy)},
                            {"total", force_json(w.total)},
                            {"resultant", resultant_json(w.resultant)}}}});
        j["windows"] = std::move(ws);
    }
    j["spectrum"] = {{"file", r.spectrum.segment_samples > 0 ? nlohmann::json("psd.csv") : nlohmann::json(nullptr)},
                     {"method",
                      "Welch (1967): periodic Hann window, 50 % overlap, each segment detrended by its mean, "
                      "one-sided density averaged over the segments"},
                     {"segment_samples", r.spectrum.segment_samples},
                     {"segment_s", static_cast<double>(r.spectrum.segment_samples) * m.dt()},
                     {"segments", r.spectrum.segments},
                     {"resolution_Hz", r.spectrum.resolution},
                     {"note",
                      "segment: the largest power of two <= window samples / 8, within [16, 4096] samples; "
                      "dominant_frequency_Hz: the bin of the largest density above 0 Hz, null when the load does "
                      "not fluctuate (std <= 1e-9 of its magnitude)"}};
    j["breaking_events"] = {{"all", events_json(r.events.all)},
                            {"by_mode",
                             {{"bending", events_json(r.events.bending)},
                              {"shear", events_json(r.events.shear)},
                              {"crushing", events_json(r.events.crushing)}}},
                            {"window_s", std::max(0.0, r.steady_to - r.steady_from)},
                            {"note",
                             "events of simulation::breaking_events() in the steady window; R = breaking length, "
                             "angle = opening angle theta of the ice wedge"}};
    // The cusp cycle's sliding contacts (docs/model.md §3.10 item 4) are events without load of
    // their own mode; the mean line load has none (its summaries keep the three modes).
    if (m.options().breaking_process == breaking_process_kind::cusp_cycle || r.events.sliding.count > 0)
        j["breaking_events"]["by_mode"]["sliding"] = events_json(r.events.sliding);
    j["output"] = {
        {"smoothing_s", s.output.smoothing_s},
        {"smoothing_steps",
         s.output.smoothing_s > 0.0 ? load_smoother(s.output.smoothing_s, m.dt()).window_steps() : 0},
        {"timeseries_every", s.output.timeseries_every},
        {"snapshot_every_s", s.output.snapshot_every},
        {"width_spacing_m", s.output.width_spacing > 0.0 ? s.output.width_spacing : m.mean_segment_length()}};
    // No width sample in the window (it ends within a waterline length of the run's end): null, not 0.
    auto width = [&](double w) { return st.n_widths_steady > 0 ? nlohmann::json(w) : nlohmann::json(nullptr); };
    j["channel"] = {
        {"width_mean_m", width(r.channel_width_mean)},
        {"width_min_m", width(r.channel_width_min)},
        {"width_max_m", width(r.channel_width_max)},
        {"width_samples", st.n_widths_steady},
        {"width_samples_left_out", st.n_widths_open_water},
        {"width_rule",
         "across the course of the centre of mass, on the final channel; samples in the open water of t = 0 "
         "(the water before the ice edge) are left out: no channel was cut there; the last waterline length of "
         "the track is not sampled (the channel beside the hull is still being cut)"},
        {"updates", r.channel_updates}};
    if (s.free) {
        nlohmann::json idx = nlohmann::json::object();
        for (const auto& [k, v] : r.indices) idx[k] = v;
        const ship_dynamics& dy = *m.dynamics();
        // IMO MSC.137(76) §5.3 criteria where the manoeuvre is one of the standard ones.
        nlohmann::json imo = nullptr;
        if (!r.imo.empty()) {
            imo = {{"ship_L_over_V_s", r.ship_L_over_V}};
            for (const auto& c : r.imo) {
                // Only a reached index in open water passes or fails; otherwise pass is null and
                // the status says why (never pass: false with a null value).
                const bool judged = c.status == imo_status::pass || c.status == imo_status::fail;
                imo[c.name] = {{"value", std::isfinite(c.value) ? nlohmann::json(c.value) : nlohmann::json(nullptr)},
                               {"limit", c.limit},
                               {"pass", judged ? nlohmann::json(c.pass) : nlohmann::json(nullptr)},
                               {"status", imo_status_name(c.status)}};
            }
            if (!m.def().open_water)
                imo["note"] =
                    "not applicable: the IMO MSC.137(76) standards are for deep, unrestricted open water; this run is "
                    "in ice";
        }
        j["free_manoeuvre"] = {{"indices", idx},
                               {"imo_msc137_76", imo},
                               {"dynamics", dy.def().name},
                               {"open_water", m.def().open_water},
                               {"added_mass", {{"m_x_kg", dy.m_x()}, {"m_y_kg", dy.m_y()}, {"J_z_kgm2", dy.J_z()}}},
                               {"low_speed_floor_mps", dy.floor_speed()},
                               {"note",
                                "indices measured from the centre of mass at the first non-zero rudder order "
                                "(IMO MSC.137(76) definitions); speeds are means over the statistics window"}};
        for (const auto& [kind, text] : r.run_warnings)
            if (kind == "turning_stalled") j["free_manoeuvre"]["indices_refused"] = text;
    }
    if (manoeuvre_type(s) == "straight" || manoeuvre_type(s) == "backing") {
        // Lindqvist (1989) for the same hull angles and ice (docs/terry_fox.md §5.1); straight ahead only.
        const lindqvist_result l = lindqvist_resistance(m, nominal_speed(s));
        j["cross_check"] = {
            {"lindqvist_1989",
             {{"R_total_N", l.total},
              {"R_crushing_N", l.crushing},
              {"R_bending_N", l.bending},
              {"R_submersion_N", l.submersion},
              {"stem_angle_deg", units::rad_to_deg(l.stem_angle)},
              {"waterline_angle_at_B4_deg", units::rad_to_deg(l.entrance_angle)},
              {"note", !has_local_ice(s.model) && s.model.initial_channel.existing.empty() &&
                               s.model.initial_channel.ice_edge.empty()
                           ? "for the bow; a backing run uses the same bow formula as an order of magnitude only"
                           : "for the bow; a backing run uses the same bow formula as an order of magnitude only; "
                             "for the background [ice] only (the ice field's regions, grid, open water and edge are "
                             "not in the formula)"}}}};
    }
    j["steps"] = r.steps;
    // How often the pipeline hit a counted cap, floor or fallback (ihi::warning), every kind.
    j["warnings"] = nlohmann::json::object();
    for (int w = 0; w < warning_kinds; ++w) j["warnings"][to_string(static_cast<warning>(w))] = r.warnings.count[w];
    // Doubtful input found by the scenario reader (scenario::warnings): its kinds, once each, and the
    // messages (absent when there are none, so other summaries are unchanged).
    if (!s.warnings.empty() || !r.run_warnings.empty()) {
        nlohmann::json notes = nlohmann::json::array();
        for (const auto* list : {&s.warnings, &r.run_warnings})
            for (const auto& [kind, text] : *list) {
                j["warnings"][kind] = 1;
                notes.push_back(text);
            }
        j["warning_notes"] = std::move(notes);
    }
    // Timing varies run to run; it is the only block that does (determinism tests skip it).
    j["performance"] = {{"wall_time_s", r.wall_time},
                        {"wall_time_per_step_s", r.wall_time_per_step},
                        {"real_time_factor", r.real_time_factor}};
    return j.dump(2) + "\n";
}

void write_psd_csv(const fs::path& path, const run_state& st) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) throw error(errc::io_error, path.string() + ": cannot write file");
    out << "f_Hz";
    for (const char* mod : {"breaking", "clearing", "buoyancy", "total"})
        out << fmt::format(",X_{0}_N2pHz,Y_{0}_N2pHz,N_{0}_Nm2pHz", mod);
    out << "\n";
    if (st.psd)
        for (std::size_t k = 0; k < st.psd->bins(); ++k) {
            out << num(st.psd->frequency(k));
            for (std::size_t c = 0; c < 12; ++c) out << ',' << num(st.psd->density(c, k));
            out << "\n";
        }
    out.flush();
    if (!out) throw error(errc::io_error, path.string() + ": write failed (disk full?)");
}

}  // namespace ihi::io
