#include "ihi/model.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "geometry/channel.hpp"
#include "ihi/error.hpp"
#include "model_constants.hpp"
#include "ihi/options.hpp"
#include "ihi/units.hpp"

namespace ihi {
namespace {

// Resamples one side (stem to stern) into n segments. Corners (the ends and nodes where the
// direction turns by more than 15 deg) are kept; each stretch between corners gets segments in
// proportion to its length, equally spaced in arc length, psi interpolated linearly.
std::vector<hull_node> resample(const std::vector<hull_node>& in, int n) {
    const std::size_t m = in.size();
    std::vector<double> arc(m, 0.0);
    for (std::size_t i = 1; i < m; ++i) arc[i] = arc[i - 1] + std::hypot(in[i].x - in[i - 1].x, in[i].y - in[i - 1].y);
    std::vector<std::size_t> corners{0};
    for (std::size_t i = 1; i + 1 < m; ++i) {
        const double ax = in[i].x - in[i - 1].x, ay = in[i].y - in[i - 1].y;
        const double bx = in[i + 1].x - in[i].x, by = in[i + 1].y - in[i].y;
        const double turn = std::atan2(std::abs(ax * by - ay * bx), ax * bx + ay * by);
        if (turn > units::deg_to_rad(15.0)) corners.push_back(i);
    }
    corners.push_back(m - 1);
    const std::size_t stretches = corners.size() - 1;
    if (static_cast<std::size_t>(n) < stretches)
        throw error(errc::invalid_input, fmt::format("model: options.segments_per_side: {} is less than the {} corner-to-corner stretches of the waterline", n, stretches));
    // Largest-remainder allocation, at least one segment per stretch.
    std::vector<int> count(stretches, 1);
    int left = n - static_cast<int>(stretches);
    std::vector<std::pair<double, std::size_t>> rem;
    const double total = arc.back();
    for (std::size_t k = 0; k < stretches; ++k) {
        const double ideal = n * (arc[corners[k + 1]] - arc[corners[k]]) / total - 1.0;
        const int extra = std::max(0, std::min(left, static_cast<int>(std::floor(ideal))));
        count[k] += extra;
        left -= extra;
        rem.push_back({ideal - std::floor(ideal), k});
    }
    std::stable_sort(rem.begin(), rem.end(), [](auto& a, auto& b) { return a.first > b.first; });
    for (std::size_t j = 0; left > 0; j = (j + 1) % stretches, --left) ++count[rem[j].second];

    auto at_arc = [&](double s) {
        std::size_t i = static_cast<std::size_t>(std::upper_bound(arc.begin(), arc.end(), s) - arc.begin());
        i = std::clamp<std::size_t>(i, 1, m - 1);
        const double seg = arc[i] - arc[i - 1];
        const double w = seg > 0 ? std::clamp((s - arc[i - 1]) / seg, 0.0, 1.0) : 0.0;
        return hull_node{in[i - 1].x + w * (in[i].x - in[i - 1].x), in[i - 1].y + w * (in[i].y - in[i - 1].y),
                         in[i - 1].psi + w * (in[i].psi - in[i - 1].psi)};
    };
    std::vector<hull_node> out{in.front()};
    for (std::size_t k = 0; k < stretches; ++k) {
        const double s0 = arc[corners[k]], s1 = arc[corners[k + 1]];
        for (int j = 1; j < count[k]; ++j) out.push_back(at_arc(s0 + (s1 - s0) * j / count[k]));
        out.push_back(in[corners[k + 1]]);
    }
    return out;
}

hull_segment make_segment(const hull_node& a, const hull_node& b, int side) {
    hull_segment s;
    s.p1 = {a.x, a.y};
    s.p2 = {b.x, b.y};
    s.psi1 = a.psi;
    s.psi2 = b.psi;
    s.length = std::hypot(b.x - a.x, b.y - a.y);
    s.tangent = {(b.x - a.x) / s.length, (b.y - a.y) / s.length};
    s.normal = {s.tangent.y, -s.tangent.x};  // outward for a counter-clockwise polygon
    s.side = side;
    return s;
}

}  // namespace

model::model(model_def def, construct_key) : def_(std::move(def)) {
    const int n = def_.options.segments_per_side;
    const std::vector<hull_node> stbd = resample(def_.hull.starboard, n);
    std::vector<hull_node> port;
    if (def_.hull.port.empty()) {
        for (const auto& q : stbd) port.push_back({q.x, -q.y, q.psi});
    } else {
        port = resample(def_.hull.port, n);
    }
    // Starboard stem -> stern, then port stern -> stem: a counter-clockwise polygon.
    for (std::size_t i = 0; i + 1 < stbd.size(); ++i) segments_.push_back(make_segment(stbd[i], stbd[i + 1], +1));
    for (std::size_t i = port.size() - 1; i > 0; --i) segments_.push_back(make_segment(port[i], port[i - 1], -1));
    for (const auto& s : segments_) waterline_.push_back(s.p1);
    double total = 0.0;
    x_fore_ = x_aft_ = waterline_[0].x;
    for (const auto& s : segments_) {
        total += s.length;
        max_beam_ = std::max(max_beam_, 2.0 * std::abs(s.p1.y));
        x_fore_ = std::max(x_fore_, s.p1.x);
        x_aft_ = std::min(x_aft_, s.p1.x);
    }
    mean_segment_length_ = total / static_cast<double>(segments_.size());
    const model_options& o = def_.options;
    if (o.channel_update_distance > 0.0)
        channel_update_distance_ = std::max(o.channel_update_distance * mean_segment_length_,
                                            o.channel_update_min_distance * def_.hull.length);
    stem_psi_ = stbd.front().psi;
    stern_psi_ = stbd.back().psi;
    if (def_.dynamics) dynamics_ = std::make_shared<const ship_dynamics>(*def_.dynamics, def_.hull);
    constants_ = std::make_shared<const detail::model_constants>(detail::make_model_constants(*this));
}

std::vector<ring> channel_along_track(const std::vector<vec2>& track, double width) {
    if (track.empty() || !(width > 0.0) || !std::isfinite(width))
        throw error(errc::invalid_input, fmt::format("channel along a track: {} points, width {:g} m (allowed: >= 1 point, width > 0 m)",
                                                     track.size(), width));
    const double h = 0.5 * width;
    std::vector<ring> out;
    for (std::size_t i = 0; i < track.size(); ++i) {
        const vec2 p = track[i];
        if (!std::isfinite(p.x) || !std::isfinite(p.y))
            throw error(errc::invalid_input, fmt::format("channel along a track: point {} is not finite", i + 1));
        ring disc;  // 32-gon of radius h / cos(pi / 32): it contains the circle
        const double rr = h / std::cos(units::pi / 32.0);
        for (int k = 0; k < 32; ++k) disc.push_back({p.x + rr * std::cos(2.0 * units::pi * k / 32.0), p.y + rr * std::sin(2.0 * units::pi * k / 32.0)});
        out.push_back(disc);
        if (i == 0) continue;
        const vec2 a = track[i - 1];
        const double dx = p.x - a.x, dy = p.y - a.y, len = std::hypot(dx, dy);
        if (!(len > 0.0)) continue;
        const double nx = -dy / len * h, ny = dx / len * h;  // left normal x half width
        out.push_back({{a.x - nx, a.y - ny}, {p.x - nx, p.y - ny}, {p.x + nx, p.y + ny}, {a.x + nx, a.y + ny}});
    }
    return out;
}

namespace {

int orientation(const vec2& p, const vec2& q, const vec2& r) noexcept {
    const double v = (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x);
    return (v > 0.0) - (v < 0.0);
}

// Whether collinear point r lies within the bounding box of segment pq.
bool within(const vec2& p, const vec2& q, const vec2& r) noexcept {
    return std::min(p.x, q.x) <= r.x && r.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= r.y &&
           r.y <= std::max(p.y, q.y);
}

// Whether segments ab and cd have a point in common.
bool segments_meet(const vec2& a, const vec2& b, const vec2& c, const vec2& d) noexcept {
    const int o1 = orientation(a, b, c), o2 = orientation(a, b, d), o3 = orientation(c, d, a),
              o4 = orientation(c, d, b);
    if (o1 != o2 && o3 != o4) return true;
    return (o1 == 0 && within(a, b, c)) || (o2 == 0 && within(a, b, d)) || (o3 == 0 && within(c, d, a)) ||
           (o4 == 0 && within(c, d, b));
}

double distance_to_segment(const vec2& p, const vec2& a, const vec2& b) noexcept {
    const double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
    const double t = l2 > 0.0 ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / l2, 0.0, 1.0) : 0.0;
    return std::hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy));
}

// An invalid ice edge: `what: problem`, with the problem and the key as fields of the error, so a
// reader can put its own file position in front.
[[noreturn]] void fail_edge(const std::string& what, const std::string& problem) {
    error_site at;
    at.key = what;
    at.problem = problem;
    throw error(errc::invalid_input, fmt::format("{}: {}", what, problem), at);
}

}  // namespace

void validate_ice_edge(const std::vector<vec2>& e, const std::string& what) {
    if (e.size() < 2)
        fail_edge(what, fmt::format("{} point(s) (allowed: a polyline of 2 points or more, [[x, y], ...] in metres)",
                                    e.size()));
    for (std::size_t i = 0; i < e.size(); ++i) {
        if (!std::isfinite(e[i].x) || !std::isfinite(e[i].y))
            fail_edge(what, fmt::format("point {} is not finite (allowed: finite coordinates in metres)", i + 1));
        if (i > 0 && e[i].x == e[i - 1].x && e[i].y == e[i - 1].y)
            fail_edge(what, fmt::format("points {} and {} coincide (allowed: distinct points in a row)", i, i + 1));
    }
    for (std::size_t i = 0; i + 1 < e.size(); ++i)
        for (std::size_t j = i + 1; j + 1 < e.size(); ++j) {
            const vec2 &a = e[i], &b = e[i + 1], &c = e[j], &d = e[j + 1];
            // Neighbours share b = c: they cross only by folding back along each other.
            const bool fold =
                j == i + 1 && orientation(a, b, d) == 0 && (b.x - a.x) * (d.x - c.x) + (b.y - a.y) * (d.y - c.y) < 0.0;
            if (fold || (j > i + 1 && segments_meet(a, b, c, d)))
                fail_edge(what, fmt::format("segments {} and {} cross or touch (allowed: a polyline that does not "
                                            "cross itself)",
                                            i + 1, j + 1));
        }
}

ring open_water_before_edge(const std::vector<vec2>& e, const vec2& start, double margin) {
    const std::string what = "ice_field.ice_edge_m";
    validate_ice_edge(e, what);
    for (std::size_t i = 0; i + 1 < e.size(); ++i)
        if (distance_to_segment(start, e[i], e[i + 1]) <= 1e-6)
            fail_edge(what, fmt::format("the ship's start ({:g}, {:g}) lies on segment {} (allowed: a start on one "
                                        "side of the edge, which is open water)",
                                        start.x, start.y, i + 1));
    double x0 = start.x, x1 = start.x, y0 = start.y, y1 = start.y;
    for (const vec2& p : e)
        x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
    x0 -= margin, x1 += margin, y0 -= margin, y1 += margin;
    // Where the ray from p along d leaves the box, on its boundary.
    auto exit = [&](const vec2& p, const vec2& q) {
        const double l = std::hypot(p.x - q.x, p.y - q.y), dx = (p.x - q.x) / l, dy = (p.y - q.y) / l;
        const double tx = dx > 0.0 ? (x1 - p.x) / dx : dx < 0.0 ? (x0 - p.x) / dx : HUGE_VAL;
        const double ty = dy > 0.0 ? (y1 - p.y) / dy : dy < 0.0 ? (y0 - p.y) / dy : HUGE_VAL;
        if (tx <= ty) return vec2{dx > 0.0 ? x1 : x0, std::clamp(p.y + tx * dy, y0, y1)};
        return vec2{std::clamp(p.x + ty * dx, x0, x1), dy > 0.0 ? y1 : y0};
    };
    const vec2 a = exit(e[0], e[1]), b = exit(e.back(), e[e.size() - 2]);
    // Position along the box boundary, counter-clockwise in (x, y) numbers from (x0, y0): corner k at k.
    auto along = [&](const vec2& p) {
        if (p.y == y0 && p.x < x1) return (p.x - x0) / (x1 - x0);
        if (p.x == x1 && p.y < y1) return 1.0 + (p.y - y0) / (y1 - y0);
        if (p.y == y1 && p.x > x0) return 2.0 + (x1 - p.x) / (x1 - x0);
        return 3.0 + (y1 - p.y) / (y1 - y0);
    };
    const vec2 corner[4] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    const double sa = along(a), sb = along(b);
    ring best;
    for (int dir : {1, -1}) {
        ring r{a};
        r.insert(r.end(), e.begin(), e.end());
        r.push_back(b);
        // From b back to a along the box, through the corners between them.
        if (dir > 0) {
            const double to = sa > sb ? sa : sa + 4.0;
            for (double c = std::floor(sb) + 1.0; c < to; c += 1.0) r.push_back(corner[static_cast<int>(c) % 4]);
        } else {
            const double to = sa < sb ? sa : sa - 4.0;
            for (double c = std::ceil(sb) - 1.0; c > to; c -= 1.0)
                r.push_back(corner[(static_cast<int>(c) % 4 + 4) % 4]);
        }
        if (geometry::ring_contains(r, start)) {
            best = std::move(r);
            break;
        }
    }
    if (best.empty() || !geometry::is_simple(best))
        fail_edge(what, "the edge with its end segments extended to infinity crosses itself (allowed: an edge whose "
                        "first and last segments run out into the ice field without crossing it)");
    if (geometry::signed_area(best) < 0.0) std::reverse(best.begin(), best.end());
    return best;
}

namespace detail {

// Turns to the right up to this [rad] still count as straight when deciding whether the
// waterline is convex: rounding in the resampling leaves up to ~1e-14 rad (measured: 72 such
// vertices at 480 segments per side on the Terry Fox model); a real notch turns far more.
constexpr double convex_rounding_turn = 1e-9;

model_constants make_model_constants(const model& m) {
    const model_options& o = m.options();
    model_constants c;
    c.modules = forces::make_module_context(m);
    c.update_distance = m.channel_update_distance();
    if (c.update_distance > 0.0) c.update_excess = c.update_distance - o.channel_update_distance * m.mean_segment_length();
    c.tol = o.contact_tolerance * m.mean_segment_length();
    c.midship = 0.5 * (m.x_fore() + m.x_aft());
    // Resampled points on a straight stretch of the hull's waterline lie a rounding error on
    // either side of it: a waterline convex to rounding takes the convex path of the channel
    // update (outside_box, double-precision clipping and union; docs/model.md §2.2), as an
    // exactly convex one does (placed in the earth frame, both are convex to rounding only).
    c.convex = geometry::is_convex(m.waterline()) || geometry::is_convex_to_rounding(m.waterline(), convex_rounding_turn);
    c.drift = drift_law(m.def().ice_drift);
    // Old channels of brash ice (docs/model.md §2.5) come first: the model's ice, pre-sawn into
    // pieces of the breaking length.
    for (const ring& r : m.def().initial_channel.brash) {
        ice_def brash = m.ice();
        brash.condition = ice_condition::pre_sawn;
        brash.presawn_piece_length = brash.presawn_lane_width = brash.presawn_kerf = 0.0;
        c.region_polygons.push_back(r);
        c.region_ice.push_back(forces::make_ice_constants(brash));
    }
    for (const ice_region_def& r : m.def().ice_regions) {
        c.region_polygons.push_back(r.polygon);
        c.region_ice.push_back(forces::make_ice_constants(r.ice));
    }
    if (!m.def().ice_grid.empty()) c.grid = ice_grid_lookup(m.def().ice_grid);
    return c;
}

}  // namespace detail

namespace {

// The grid's layout and every node's ice; completes the nodes.
void validate_ice_grid(model_def& def) {
    ice_grid_def& g = def.ice_grid;
    auto bad = [](const std::string& what) { throw error(errc::invalid_input, "model: ice_field.grid: " + what); };
    if (g.nx < 2 || g.ny < 2 || static_cast<double>(g.nx) * static_cast<double>(g.ny) > 4e6)
        bad(fmt::format("{} x {} nodes (allowed: at least 2 along x and along y, at most 4e6 in all)", g.nx, g.ny));
    if (g.nodes.size() != g.nx * g.ny)
        bad(fmt::format("{} nodes for {} x {} (allowed: nx ny nodes, x fastest)", g.nodes.size(), g.nx, g.ny));
    if (!std::isfinite(g.x0) || !std::isfinite(g.y0)) bad("the first node (x0, y0) is not finite");
    if (!std::isfinite(g.dx) || !std::isfinite(g.dy) || g.dx <= 0.0 || g.dy <= 0.0)
        bad(fmt::format("spacing dx = {:g}, dy = {:g} m (allowed: finite, > 0)", g.dx, g.dy));
    if (g.interpolation != ice_interpolation::bilinear && g.interpolation != ice_interpolation::nearest)
        bad("interpolation is not bilinear or nearest");
    for (std::size_t n = 0; n < g.nodes.size(); ++n) {
        try {
            validate_ice(g.nodes[n], "node", def.hull.scale);
        } catch (const error& e) {
            bad(fmt::format("the node at x = {:g} m, y = {:g} m (node {}): {}: {}",
                            g.x0 + static_cast<double>(n % g.nx) * g.dx, g.y0 + static_cast<double>(n / g.nx) * g.dy,
                            n + 1, e.site().key, e.site().problem));
        }
        g.nodes[n] = complete_ice(g.nodes[n], def.hull.scale);
    }
    if (def.open_water) bad("an open-water model has no ice");
    if (def.options.breaking_process == breaking_process_kind::cusp_cycle)
        bad("gridded ice works with breaking_process = \"mean_line_load\" only (the cusp cycle does not take local ice "
            "yet)");
}

}  // namespace

std::shared_ptr<const model> make_model(model_def def) {
    validate_hull(def.hull);
    validate_ice(def.ice, "ice", def.hull.scale);
    // Scale-dependent option defaults (NaN = derived): C_v = -0.1 s/m at full scale, Froude-scaled
    // (C_v v dimensionless: C_v x sqrt(lambda) at model scale).
    if (std::isnan(def.options.breaking_length_speed_coeff))
        def.options.breaking_length_speed_coeff = full_scale_breaking_length_speed_coeff / std::sqrt(def.hull.scale);
    check_model_options(def.options);  // the table of options (ihi/options.hpp)
    if (!std::isfinite(def.dt) || def.dt <= 0.0 || def.dt > 10.0)
        throw error(errc::invalid_input, fmt::format("model: simulation.dt: {:g} s is out of range (allowed: (0, 10] s)", def.dt));
    const auto& c = def.initial_channel;
    if (!std::isfinite(c.edge_gap) || c.edge_gap < 0.0) throw error(errc::invalid_input, "model: channel.edge_gap_m: must be >= 0");
    if (!std::isfinite(c.dock_length) || c.dock_length < 0.0) throw error(errc::invalid_input, "model: channel.dock_length_m: must be >= 0");
    if (!std::isfinite(c.open_water_extent) || c.open_water_extent < 1.0 || c.open_water_extent > 100.0)
        throw error(errc::invalid_input, "model: channel.open_water_extent: must be in [1, 100] ship lengths");
    for (std::size_t i = 0; i < c.existing.size() + c.brash.size(); ++i) {
        const ring& r = i < c.existing.size() ? c.existing[i] : c.brash[i - c.existing.size()];
        bool finite = r.size() >= 3;
        for (const vec2& p : r) finite = finite && std::isfinite(p.x) && std::isfinite(p.y);
        if (!finite || !geometry::is_simple(r) || std::abs(geometry::signed_area(r)) <= 0.0)
            throw error(errc::invalid_input,
                        fmt::format("model: ice_field.channel: polygon {} of {} ({} vertices) is not a simple polygon of finite "
                                    "points with an area (allowed: >= 3 vertices, no self-crossings)",
                                    i + 1, c.existing.size() + c.brash.size(), r.size()));
    }
    // The channel is stored in tiles about one waterline length wide: bound the tiles an existing
    // channel covers (a typo of km for m would otherwise build millions of tiles).
    double tiles = 0.0;
    for (const ring& r : c.existing) {  // (brash channels are not stored in the tiles)
        double x0 = r[0].x, x1 = r[0].x, y0 = r[0].y, y1 = r[0].y;
        for (const vec2& p : r) x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
        tiles += ((x1 - x0) / def.hull.length + 1.0) * ((y1 - y0) / def.hull.length + 1.0);
    }
    if (tiles > 1e5)
        throw error(errc::invalid_input,
                    fmt::format("model: ice_field.channel: the existing channel spans {:.3g} squares of one waterline length "
                                "({:g} m; allowed: up to 100000)", tiles, def.hull.length));
    if (!c.ice_edge.empty()) {
        validate_ice_edge(c.ice_edge, "model: ice_field.ice_edge_m");
        if (c.edge_gap != 0.0 || c.dock_length != 0.0)
            throw error(errc::invalid_input,
                        "model: ice_field.ice_edge_m: given with channel.edge_gap or channel.dock_length (allowed: "
                        "either the polyline edge or the straight edge's gap and dock)");
        double x0 = c.ice_edge[0].x, x1 = x0, y0 = c.ice_edge[0].y, y1 = y0;
        for (const vec2& p : c.ice_edge)
            x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
        const double grow = 2.0 * c.open_water_extent * def.hull.length;
        const double edge_tiles =
            ((x1 - x0 + grow) / def.hull.length + 1.0) * ((y1 - y0 + grow) / def.hull.length + 1.0);
        if (edge_tiles > 1e5)
            throw error(
                errc::invalid_input,
                fmt::format(
                    "model: ice_field.ice_edge_m: the open water before the edge spans {:.3g} squares of one waterline "
                    "length ({:g} m; allowed: up to 100000)",
                    edge_tiles, def.hull.length));
    }
    validate_ice_drift(def.ice_drift);
    for (std::size_t i = 0; i < def.ice_regions.size(); ++i) {
        ice_region_def& r = def.ice_regions[i];
        const std::string where = fmt::format("ice_field.region[{}]", i + 1);
        bool finite = r.polygon.size() >= 3;
        for (const vec2& p : r.polygon) finite = finite && std::isfinite(p.x) && std::isfinite(p.y);
        if (!finite || !geometry::is_simple(r.polygon) || std::abs(geometry::signed_area(r.polygon)) <= 0.0)
            throw error(errc::invalid_input, fmt::format("model: {}.polygon_m: not a simple polygon of finite points with an area "
                                                         "(allowed: >= 3 vertices, no self-crossings)", where));
        validate_ice(r.ice, where, def.hull.scale);
        r.ice = complete_ice(r.ice, def.hull.scale);
        for (std::size_t j = 0; j < i; ++j)
            if (geometry::rings_overlap(r.polygon, def.ice_regions[j].polygon))
                throw error(errc::invalid_input, fmt::format("model: {} overlaps ice_field.region[{}] (allowed: regions that do not "
                                                             "overlap; a point belongs to one ice)", where, j + 1));
    }
    if (!def.ice_regions.empty() && def.open_water)
        throw error(errc::invalid_input, "model: ice_field.region: an open-water model has no ice");
    // Pre-sawn ice (docs/model.md §3.11) is a property of the mean-line-load process: the cusp
    // cycle breaks cusps out of the channel edge, which a pre-cut sheet does not have.
    bool presawn = def.ice.condition == ice_condition::pre_sawn;
    for (const ice_region_def& r : def.ice_regions) presawn = presawn || r.ice.condition == ice_condition::pre_sawn;
    if (!c.brash.empty() && def.open_water)
        throw error(errc::invalid_input, "model: ice_field.old_channel: \"brash\" in an open-water model (allowed: a model with ice)");
    if (!c.brash.empty() && def.options.breaking_process == breaking_process_kind::cusp_cycle)
        throw error(errc::invalid_input, "model: ice_field.old_channel: \"brash\" works with breaking_process = \"mean_line_load\" only "
                                         "(the old channel's broken ice is pre-sawn ice, docs/model.md §3.11)");
    if (presawn && def.options.breaking_process == breaking_process_kind::cusp_cycle)
        throw error(errc::invalid_input, "model: ice.condition: \"pre_sawn\" works with breaking_process = \"mean_line_load\" only (the "
                                         "cusp cycle breaks cusps out of an intact edge; a pre-sawn sheet has none)");
    if (!def.ice_drift.empty() && def.open_water)
        throw error(errc::invalid_input, "model: ice_field.drift: an open-water model has no ice to drift");
    // Gridded ice (docs/model.md §2.7): a random field is drawn into the grid over [ice] as given
    // (its derived values then follow each cell's thickness and strength, as in a region).
    if (def.ice_random.enabled) {
        if (!def.ice_grid.empty())
            throw error(errc::invalid_input,
                        "model: ice_field: a grid and a random field given (allowed: one of them)");
        def.ice_grid = make_random_ice_grid(def.ice_random, def.ice, def.hull.scale);
    }
    if (!def.ice_grid.empty()) validate_ice_grid(def);
    def.ice = complete_ice(def.ice, def.hull.scale);
    return std::make_shared<const model>(std::move(def), model::construct_key{});
}

}  // namespace ihi
