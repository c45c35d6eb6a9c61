// The run driver (docs/architecture.md §5 "Outputs of ihi run"): the step loop, the statistics
// window, the running sums and the spill files. The writers are in io/run_writers.cpp.
#include "io/run_driver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "geometry/channel.hpp"
#include "geometry/contact.hpp"
#include "ihi/error.hpp"
#include "ihi/units.hpp"
#include "series_statistics.hpp"

namespace ihi::io {
namespace {

// Columns of a window row in the window spill: t, X/Y/N of breaking, clearing, buoyancy and
// total, then u, v, r, the drift angle and the heading psi.
constexpr std::size_t window_cols = 18;
constexpr std::size_t load_cols = 12;

// The resultant of the total load over `n` window rows (row[10], row[11]: total X, Y; row[17]:
// psi): statistics of hypot(X, Y), and the direction of the mean body and earth load vectors.
resultant_stats resultant_of(std::size_t n, const force_stats& total, double dt,
                             const std::function<void(const std::function<void(const double*)>&)>& rows) {
    resultant_stats out;
    if (n == 0) return out;
    double ex = 0.0, ey = 0.0;
    rows([&](const double* row) {
        const double c = std::cos(row[17]), s = std::sin(row[17]);
        ex += c * row[10] - s * row[11];
        ey += s * row[10] + c * row[11];
    });
    series_statistics m = window_statistics(1, n, 1.0 / dt, [&](const std::function<void(const double*)>& fn) {
        rows([&](const double* row) {
            const double F = std::hypot(row[10], row[11]);
            fn(&F);
        });
    });
    out.magnitude = m.stats[0];
    if (total.X.mean != 0.0 || total.Y.mean != 0.0)
        out.dir_body_deg = units::rad_to_deg(std::atan2(total.Y.mean + 0.0, total.X.mean));
    if (ex != 0.0 || ey != 0.0) out.dir_earth_deg = units::rad_to_deg(std::atan2(ey + 0.0, ex));
    return out;
}

void write_ring(spill_file& f, const ring& r) {
    f.write(static_cast<double>(r.size()));
    for (const auto& v : r) {
        const double xy[2] = {v.x, v.y};
        f.write(xy, 2);
    }
}

bool read_ring(spill_file& f, ring& r) {
    double n = 0.0;
    if (!f.read(&n, 1)) return false;
    r.resize(static_cast<std::size_t>(n));
    for (auto& v : r) {
        double xy[2];
        if (!f.read(xy, 2)) return false;
        v = {xy[0], xy[1]};
    }
    return true;
}

}  // namespace

bool read_snapshot(spill_file& f, double& t, std::vector<polygon_with_holes>& channel) {
    double hdr[2];
    if (!f.read(hdr, 2)) return false;
    t = hdr[0];
    channel.resize(static_cast<std::size_t>(hdr[1]));
    for (auto& p : channel) {
        if (!read_ring(f, p.outer)) return false;
        double nh = 0.0;
        if (!f.read(&nh, 1)) return false;
        p.holes.resize(static_cast<std::size_t>(nh));
        for (auto& h : p.holes)
            if (!read_ring(f, h)) return false;
    }
    return true;
}

bool read_width(spill_file& f, width_sample& w) {
    double v[6];
    if (!f.read(v, 6)) return false;
    w = {v[0], v[1], v[2], v[3], v[4], v[5] != 0.0};
    return true;
}

std::shared_ptr<const model> prepare_run(const scenario& s) {
    validate_scenario(s);
    auto m = make_model(s.model);
    // An ice edge polyline is checked against the ship's start before anything is written.
    const initial_channel_def& c = m->def().initial_channel;
    if (!c.ice_edge.empty()) {
        const motion_sample s0 = s.free ? s.free->initial : s.manoeuvre->sample(0.0);
        open_water_before_edge(c.ice_edge, {s0.pose.x, s0.pose.y}, c.open_water_extent * m->def().hull.length);
    }
    return m;
}

run_state drive_run(const scenario& s, const std::shared_ptr<const model>& m,
                    const std::vector<row_observer>& observers, const progress_fn& progress,
                    const std::atomic<bool>* cancel, const step_fn& on_step, const std::string& spill_dir) {
    simulation sim =
        s.free ? simulation(m, s.free->initial, s.free->actuators, s.free->law) : simulation(m, s.manoeuvre);
    run_state out;
    out.run_model = m;
    out.segs.resize(m->segments().size());
    // The open water at t = 0 (earth frame = ice frame then): a width sample there measures the
    // open-water box or the water before the ice edge, not a channel the hull cut.
    const std::vector<polygon_with_holes> open_at_start = sim.channel();
    const double dt = m->dt();
    const auto n_steps = static_cast<std::int64_t>(std::llround(s.duration / dt));
    const auto steady_k = static_cast<std::int64_t>(std::ceil(s.output.steady_from / dt - 1e-9));
    const std::int64_t snap_every =
        s.output.snapshot_every > 0 ? std::max<std::int64_t>(1, std::llround(s.output.snapshot_every / dt)) : 0;
    // The default window of a steady manoeuvre ends where the hull meets no intact ice for one
    // waterline length of travel (it has come back into its own channel, or into open water).
    const std::string type = manoeuvre_type(s);
    const bool watch_window = !s.free && s.output.steady_reason.rfind("default", 0) == 0 &&
                              (type == "straight" || type == "backing" || type == "constant_radius");
    std::int64_t end_k = n_steps + 1;    // first step after the window
    std::int64_t free_since = -1;        // first step of the current stretch without contact
    double free_travel = 0.0;            // distance the centre of mass travelled in that stretch
    std::int64_t free_steady_steps = 0;  // window steps in that stretch
    const double L = m->def().hull.length;

    // Spills: the window rows (statistics), the channel-width candidates and the tail of the
    // track (channel widths), the snapshots.
    spill_file window(spill_dir), candidates(spill_dir), tail(spill_dir), events(spill_dir);
    // The window spill holds the rows from the first window's start (steady or named) on.
    double spill_from = s.output.steady_from;
    for (const auto& w : s.output.windows) spill_from = std::min(spill_from, w.from);
    out.snapshots = std::make_unique<spill_file>(spill_dir);
    out.widths = std::make_unique<spill_file>(spill_dir);
    // Channel width candidates: every mean segment length of travel (docs/architecture.md §5).
    const double seg_len = s.output.width_spacing > 0.0 ? s.output.width_spacing : m->mean_segment_length();
    const double tail_from = s.duration - 2.0 * L / std::max(1e-9, nominal_speed(s));
    double travelled = 0.0, last_sample = -1e300;
    pose prev_pose{};
    // Decimated tracks (the row count n_steps + 1 is known in advance).
    const auto rows_total = static_cast<std::size_t>(n_steps + 1);
    const std::size_t every_json = std::max<std::size_t>(1, rows_total / 2000);
    const std::size_t every_svg = std::max<std::size_t>(1, rows_total / 1000);
    // Free manoeuvres: the standard indices need the whole track (a turning circle or zig-zag
    // test ends with its indices); the speed means are running sums.
    const bool keep_track = s.free && (type == "turning_circle" || type == "zigzag");
    std::vector<track_point> track;
    double free_su = 0.0, free_sn = 0.0;
    std::size_t free_n = 0;

    auto record_row = [&](std::int64_t k, double t) {
        const motion_sample st = sim.state();
        const force_breakdown& f = sim.forces();
        const contact_summary& c = sim.contact();
        actuator_state act{};
        hydro_breakdown hyd{};
        if (s.free) act = sim.actuators(), hyd = sim.hydro();
        step_row row{k, t, &st, &f, &c, s.free ? &act : nullptr, s.free ? &hyd : nullptr, &sim};
        for (const auto& o : observers) o(row);
        const pose& q = st.pose;
        const auto i = static_cast<std::size_t>(k);
        if (k == 0) out.first = st;
        out.last = st;
        out.t_last = t;
        out.xmin = std::min(out.xmin, q.x), out.xmax = std::max(out.xmax, q.x);
        out.ymin = std::min(out.ymin, q.y), out.ymax = std::max(out.ymax, q.y);
        if (i % every_json == 0) out.track_json.insert(out.track_json.end(), {t, q.x, q.y, q.psi});
        if (i % every_svg == 0) out.track_svg.insert(out.track_svg.end(), {q.x, q.y});
        // The window rows (filtered again by the window's end when it is known).
        if (t >= spill_from - 1e-9 && t > 0.0) {
            const double w[window_cols] = {t,
                                           f.breaking.X,
                                           f.breaking.Y,
                                           f.breaking.N,
                                           f.clearing.X,
                                           f.clearing.Y,
                                           f.clearing.N,
                                           f.buoyancy.X,
                                           f.buoyancy.Y,
                                           f.buoyancy.N,
                                           f.total.X,
                                           f.total.Y,
                                           f.total.N,
                                           st.velocity.u,
                                           st.velocity.v,
                                           st.velocity.r,
                                           drift_angle(st.velocity),
                                           st.pose.psi};
            window.write(w, window_cols);
        }
        // The breaking events of the step (filtered by the window's end later).
        if (t >= s.output.steady_from - 1e-9 && t > 0.0)
            for (const breaking_event& e : sim.breaking_events()) {
                const double ev[6] = {e.time,  e.radius,         e.angle,
                                      e.force, e.contact_length, static_cast<double>(static_cast<int>(e.mode))};
                events.write(ev, 6);
            }
        // Channel width candidates and the tail of the track, in the ice frame (where the channel
        // is cut: the earth frame in still ice) with the velocity over the ice.
        const vec2 off = sim.ice_drift_offset(), drift = sim.ice_drift();
        const bool drifting = off.x != 0.0 || off.y != 0.0 || drift.x != 0.0 || drift.y != 0.0;
        const pose qi = drifting ? pose{q.x - off.x, q.y - off.y, q.psi} : q;
        twist vi = st.velocity;
        if (drifting) {
            const double cs = std::cos(q.psi), sn = std::sin(q.psi);
            vi.u -= cs * drift.x + sn * drift.y;
            vi.v -= cs * drift.y - sn * drift.x;
        }
        if (k > 0) travelled += std::hypot(qi.x - prev_pose.x, qi.y - prev_pose.y);
        prev_pose = qi;
        if (t > tail_from) {
            const double p[3] = {static_cast<double>(k), qi.x, qi.y};
            tail.write(p, 3);
        }
        if (travelled - last_sample >= seg_len && std::hypot(vi.u, vi.v) > 0.0) {
            last_sample = travelled;
            const double course = qi.psi + std::atan2(vi.v, vi.u);
            const double cand[5] = {static_cast<double>(k), travelled, t, qi.x, qi.y};
            candidates.write(cand, 5);
            candidates.write(course);
        }
        if (s.free) {
            if (keep_track) track.push_back({t, q, st.velocity, act});
            if (!(t < s.output.steady_from - 1e-9 || t <= 0.0)) {
                free_su += st.velocity.u;
                free_sn += act.propeller_rate;
                ++free_n;
            }
        }
    };

    double ice_sum_h = 0.0, ice_sum_s = 0.0, ice_sum_l = 0.0;  // the ice met: length-weighted sums
    record_row(0, 0.0);
    const auto t0 = std::chrono::steady_clock::now();
    std::int64_t last_progress = -1;
    for (std::int64_t k = 1; k <= n_steps; ++k) {
        if (cancel && cancel->load(std::memory_order_relaxed))
            throw error(errc::interrupted, fmt::format("interrupted at t = {:g} s of {:g} s",
                                                       static_cast<double>(k - 1) * dt, s.duration));
        const pose p_before = sim.state().pose;
        sim.step();
        record_row(k, static_cast<double>(k) * dt);
        if (watch_window && k >= steady_k && k < end_k) {
            if (sim.contact().n_contact == 0) {
                const pose q = sim.state().pose;
                if (free_since < 0) free_since = k, free_travel = 0.0, free_steady_steps = 0;
                free_travel += std::hypot(q.x - p_before.x, q.y - p_before.y);
                if (free_travel >= L) {
                    end_k = free_since;
                    out.steady_steps -= free_steady_steps;  // those steps carry no segment load
                    out.result.window_note = fmt::format(
                        "the statistics window ends at t = {:g} s: from there the hull met no intact ice for one "
                        "waterline length "
                        "(back in its own channel, or in open water); set output.steady_from to override",
                        static_cast<double>(end_k) * dt);
                }
            } else {
                free_since = -1;
            }
        }
        if (k >= steady_k && k < end_k) {
            if (free_since >= 0) ++free_steady_steps;
            ++out.steady_steps;
            const contact_ice& ci = sim.contact_ice_met();
            if (ci.length > 0.0) {
                ice_met_stats& im = out.result.ice_met;
                const bool first = im.contact_length_time == 0.0;
                im.contact_length_time += ci.length * dt;
                ice_sum_h += ci.length * ci.thickness_mean;
                ice_sum_s += ci.length * ci.flexural_strength_mean;
                ice_sum_l += ci.length;
                if (first || ci.thickness_min < im.thickness_min) im.thickness_min = ci.thickness_min;
                if (first || ci.thickness_max > im.thickness_max) im.thickness_max = ci.thickness_max;
                if (first || ci.flexural_strength_min < im.flexural_strength_min)
                    im.flexural_strength_min = ci.flexural_strength_min;
                if (first || ci.flexural_strength_max > im.flexural_strength_max)
                    im.flexural_strength_max = ci.flexural_strength_max;
            }
            const auto& loads = sim.segment_loads();
            for (std::size_t i = 0; i < loads.size(); ++i) {
                const segment_load& l = loads[i];
                auto& a = out.segs[i];
                if (l.contact_length > 0.0) a.contact_time += 1.0;
                a.contact_length += l.contact_length;
                a.fn_mode[static_cast<int>(l.mode)] += l.breaking_normal_force;
                a.fn_clearing += l.clearing_normal_force;
                a.f_buoyancy += l.buoyancy_force;
                a.breaking += l.breaking;
                a.clearing += l.clearing;
                a.buoyancy += l.buoyancy;
            }
        }
        if (snap_every > 0 && k % snap_every == 0) {
            const auto ch = sim.channel();
            const double hdr[2] = {static_cast<double>(k) * dt, static_cast<double>(ch.size())};
            out.snapshots->write(hdr, 2);
            for (const auto& p : ch) {
                write_ring(*out.snapshots, p.outer);
                out.snapshots->write(static_cast<double>(p.holes.size()));
                for (const auto& h : p.holes) write_ring(*out.snapshots, h);
            }
            ++out.n_snapshots;
        }
        if (on_step) on_step(k, static_cast<double>(k) * dt);
        if (progress) {
            const std::int64_t pct = k * 100 / n_steps;
            if (pct != last_progress) {
                progress(static_cast<double>(k) / static_cast<double>(n_steps));
                last_progress = pct;
            }
        }
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (ice_sum_l > 0.0) {
        out.result.ice_met.thickness_mean = ice_sum_h / ice_sum_l;
        out.result.ice_met.flexural_strength_mean = ice_sum_s / ice_sum_l;
    }

    // Statistics over the steady window, from the window spill: sums in row order (the mean),
    // then the squared deviations (the standard deviation), then the exact 95th percentile.
    run_result& r = out.result;
    const double steady_to = end_k <= n_steps ? static_cast<double>(end_k - 1) * dt : s.duration;
    window.rewind();
    auto in_stats = [&](double t) { return t >= s.output.steady_from - 1e-9 && t > 0.0 && t < steady_to + 1e-9; };
    std::size_t n_stats = 0;
    {
        double row[window_cols];
        while (window.read(row, window_cols))
            if (in_stats(row[0])) ++n_stats;
    }
    // The rows of the spill in order; those of a window [from, to] (t > 0) as a row source.
    auto for_rows = [&](const std::function<void(const double*)>& fn) {
        window.rewind();
        double row[window_cols];
        while (window.read(row, window_cols)) fn(row);
    };
    auto rows_in = [&](double from, double to) {
        return [&for_rows, from, to](const std::function<void(const double*)>& fn) {
            for_rows([&](const double* row) {
                if (row[0] >= from - 1e-9 && row[0] > 0.0 && row[0] < to + 1e-9) fn(row);
            });
        };
    };
    const auto stats_rows = rows_in(s.output.steady_from, steady_to);
    double ksum[4] = {};
    std::size_t kn = 0;
    for_rows([&](const double* row) {
        const double t = row[0];
        if (!(t < s.output.steady_from || t <= 0.0 || t > steady_to + 1e-9)) {
            for (int c = 0; c < 4; ++c) ksum[c] += row[1 + load_cols + c];
            ++kn;
        }
    });
    series_statistics ws = window_statistics(
        load_cols, n_stats, 1.0 / dt,
        [&](const std::function<void(const double*)>& fn) { stats_rows([&](const double* row) { fn(row + 1); }); });
    force_stats* mods[4] = {&r.breaking, &r.clearing, &r.buoyancy, &r.total};
    for (std::size_t c = 0; c < load_cols; ++c) {
        load_stats& ls = c % 3 == 0 ? mods[c / 3]->X : c % 3 == 1 ? mods[c / 3]->Y : mods[c / 3]->N;
        ls = ws.stats[c];
    }
    r.resultant = resultant_of(n_stats, r.total, dt, stats_rows);
    // The named windows: every module and the resultant, over their own rows.
    for (const auto& w : s.output.windows) {
        window_stats out_w;
        out_w.name = w.name;
        out_w.from = w.from;
        out_w.to = std::min(w.to, s.duration);
        const auto rows = rows_in(w.from, out_w.to);
        rows([&](const double*) { ++out_w.samples; });
        series_statistics wst = window_statistics(
            load_cols, out_w.samples, 1.0 / dt,
            [&](const std::function<void(const double*)>& fn) { rows([&](const double* row) { fn(row + 1); }); });
        force_stats* wm[4] = {&out_w.breaking, &out_w.clearing, &out_w.buoyancy, &out_w.total};
        for (std::size_t c = 0; c < load_cols; ++c)
            (c % 3 == 0 ? wm[c / 3]->X : c % 3 == 1 ? wm[c / 3]->Y : wm[c / 3]->N) = wst.stats[c];
        out_w.resultant = resultant_of(out_w.samples, out_w.total, dt, rows);
        r.windows.push_back(std::move(out_w));
    }
    r.spectrum = ws.spectrum;
    out.psd = std::move(ws.psd);
    // The breaking events of the window.
    {
        event_accumulator acc;
        events.rewind();
        for (double e[6]; events.read(e, 6);) {
            if (!(e[0] < steady_to + 1e-9)) break;
            breaking_event ev;
            ev.time = e[0], ev.radius = e[1], ev.angle = e[2], ev.force = e[3], ev.contact_length = e[4];
            ev.mode = static_cast<failure_mode>(static_cast<int>(e[5]));
            acc.add(ev);
        }
        r.events = acc.result(std::max(0.0, steady_to - s.output.steady_from));
    }
    const double kk = kn ? 1.0 / static_cast<double>(kn) : 0.0;
    out.mean_u = ksum[0] * kk, out.mean_v = ksum[1] * kk, out.mean_r = ksum[2] * kk, out.mean_drift = ksum[3] * kk;
    r.steady_from = s.output.steady_from;
    r.steady_to = steady_to;
    r.duration = s.duration;
    r.steps = n_steps;
    r.channel_updates = sim.channel_updates();
    r.warnings = sim.warnings();
    r.wall_time = wall;
    r.real_time_factor = wall > 0.0 ? s.duration / wall : 0.0;
    r.wall_time_per_step = n_steps > 0 ? wall / static_cast<double>(n_steps) : 0.0;

    // Channel width along the track, across the course of the centre of mass, on the final channel,
    // every mean segment length of travel, up to one waterline length behind the final position
    // (the channel is still being cut beside the hull): the candidates before the first row of
    // the tail within one waterline length of the final position.
    out.channel = sim.channel();
    // In the ice frame, as the candidates: the earth-frame channel moved back by the ice's offset.
    const vec2 off_end = sim.ice_drift_offset();
    out.drift_offset_end = off_end;
    std::vector<polygon_with_holes> in_ice = out.channel;
    if (off_end.x != 0.0 || off_end.y != 0.0)
        for (polygon_with_holes& p : in_ice) {
            for (vec2& v : p.outer) v = {v.x - off_end.x, v.y - off_end.y};
            for (ring& h : p.holes)
                for (vec2& v : h) v = {v.x - off_end.x, v.y - off_end.y};
        }
    const geometry::channel_edges edges(in_ice);
    const pose final_pose{out.last.pose.x - off_end.x, out.last.pose.y - off_end.y, out.last.pose.psi};
    double k_break = static_cast<double>(n_steps) + 1.0;
    tail.rewind();
    for (double p[3]; tail.read(p, 3);)
        if (std::hypot(p[1] - final_pose.x, p[2] - final_pose.y) < L) {
            k_break = p[0];
            break;
        }
    candidates.rewind();
    double width_sum = 0.0;
    // Width samples in the open water of t = 0 (but not in an existing channel, whose width is the
    // one the ship widens) are left out: there is no channel across the course there.
    const geometry::channel_edges open0(open_at_start);
    const auto& ic = m->def().initial_channel;
    auto in_old_channel = [&](const vec2& p) {
        for (const auto* rings : {&ic.existing, &ic.brash})
            for (const ring& poly : *rings)
                if (geometry::ring_contains(poly, p)) return true;
        return false;
    };
    for (double c[6]; candidates.read(c, 6);) {
        if (c[0] >= k_break) break;
        if (open0.contains({c[3], c[4]}) && !in_old_channel({c[3], c[4]})) {
            ++out.n_widths_open_water;
            continue;
        }
        const double course = c[5];
        const vec2 n{-std::sin(course), std::cos(course)};
        const double w = geometry::channel_width_at(edges, {c[3], c[4]}, n);
        if (!(w > 0.0)) continue;
        const bool steady = c[2] >= s.output.steady_from && c[2] <= steady_to + 1e-9;
        const double wrow[6] = {c[1], c[2], c[3], c[4], w, steady ? 1.0 : 0.0};
        out.widths->write(wrow, 6);
        ++out.n_widths;
        if (!steady) continue;
        if (out.n_widths_steady == 0) r.channel_width_min = r.channel_width_max = w;
        width_sum += w;
        ++out.n_widths_steady;
        r.channel_width_min = std::min(r.channel_width_min, w);
        r.channel_width_max = std::max(r.channel_width_max, w);
    }
    if (out.n_widths_steady > 0) r.channel_width_mean = width_sum / static_cast<double>(out.n_widths_steady);
    if (out.n_widths_steady == 0 && out.n_widths + out.n_widths_open_water > 0 && !m->def().open_water)
        r.run_warnings.emplace_back(
            "channel_width_no_samples",
            fmt::format(
                "channel width: no sample in the statistics window ({:g} s .. {:g} s): widths are measured up to "
                "one waterline length behind the final position, where the channel is complete; the width is "
                "not reported (lengthen the run or start the window earlier)",
                s.output.steady_from, steady_to));

    // Free manoeuvres: the standard indices, the IMO criteria and the speed reached.
    if (s.free) {
        double rudder_deg = 0.0, check_deg = 0.0;
        for (const auto& [k, v] : manoeuvre_parameters(s)) {
            if (k == "rudder_deg") rudder_deg = std::abs(v);
            if (k == "switch_heading_deg") check_deg = v;
        }
        if (type == "turning_circle") {
            std::string refused;
            r.indices = turning_indices(track, L, &refused);
            if (!refused.empty()) r.run_warnings.emplace_back("turning_stalled", "turning circle: " + refused);
        }
        if (type == "zigzag") r.indices = zigzag_indices(track, units::deg_to_rad(check_deg), L);
        if (free_n > 0) {
            r.indices.push_back({"mean_surge_speed_mps", free_su / static_cast<double>(free_n)});
            r.indices.push_back({"mean_propeller_rate_rps", free_sn / static_cast<double>(free_n)});
        }
        const double U0 = nominal_speed(s);
        r.ship_L_over_V = U0 > 0.0 ? L / U0 / std::sqrt(m->def().hull.scale) : 0.0;
        r.imo = imo_msc137_criteria(type, rudder_deg, check_deg, r.ship_L_over_V, r.indices, m->def().open_water);
    }
    out.buffer_bytes = out.segs.capacity() * sizeof(segment_sums) +
                       (out.track_json.capacity() + out.track_svg.capacity()) * sizeof(double) +
                       track.capacity() * sizeof(track_point) + 6 * spill_buffer_bytes +
                       (out.psd ? out.psd->memory_bytes() : 0);
    return out;
}

}  // namespace ihi::io
