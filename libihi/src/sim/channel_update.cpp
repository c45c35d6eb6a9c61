// The channel: the open water at t = 0, the waterline absorbed when the hull has moved the update
// distance (stage 9), and the cusp cycle's cusps breaking out of the edge (docs/model.md §2, §3.10).
#include "sim/simulation_impl.hpp"

namespace ihi {

// Open water behind a straight ice edge across the track at the hull's leading end, plus an
// optional pre-cut dock (docs/model.md §2.2), in the earth frame.
std::vector<ring> simulation::impl::initial_rings(const model& m, const motion_sample& s) {
    const auto& c = m.def().initial_channel;
    if (!c.ice_edge.empty()) {
        // An arbitrary ice edge: open water on the ship's side of it (docs/model.md §2.2).
        std::vector<ring> out{
            open_water_before_edge(c.ice_edge, {s.pose.x, s.pose.y}, c.open_water_extent * m.def().hull.length)};
        out.insert(out.end(), c.existing.begin(), c.existing.end());
        return out;
    }
    const bool ahead = s.velocity.u >= 0.0;
    const double L = m.def().hull.length, W = c.open_water_extent * L;
    const double dir = ahead ? 1.0 : -1.0;
    const double x_edge = (ahead ? m.x_fore() : m.x_aft()) + dir * c.edge_gap;
    auto box = [&](double xa, double xb, double ya, double yb) {
        ring r{{xa, ya}, {xb, ya}, {xb, yb}, {xa, yb}};
        for (auto& v : r) v = vec::to_earth(s.pose, v);
        if (geometry::signed_area(r) < 0) std::reverse(r.begin(), r.end());
        return r;
    };
    // Open water from the edge back past the trailing end of the hull by `W`.
    const double x_back = (ahead ? m.x_aft() : m.x_fore()) - dir * W;
    std::vector<ring> out{box(std::min(x_edge, x_back), std::max(x_edge, x_back), -W, W)};
    if (c.dock_length > 0.0) {
        const double half = 0.5 * m.max_beam();
        out.push_back(box(std::min(x_edge, x_edge + dir * c.dock_length),
                          std::max(x_edge, x_edge + dir * c.dock_length), -half, half));
    }
    // Channels cut before t = 0: open water (docs/model.md §2.5), earth frame (= the ice
    // frame at t = 0).
    out.insert(out.end(), c.existing.begin(), c.existing.end());
    return out;
}

// The waterline to absorb, scaled about the centre of mass by 1 + s with s a few 1e-9 that
// cycles with the update count. Consecutive waterlines of a straight run have exactly
// collinear, overlapping sides; exact Boolean operations on such overlaps fall back from
// interval filters to exact rational arithmetic (measured: most of the update cost). The
// scaled polygon contains the waterline and differs from it by < 1e-8 of its size, far
// below the contact tolerance, so no contact changes.
const ring& simulation::impl::inflated_waterline() {
    const double s = 1.0 + 2e-9 * static_cast<double>(1 + updates % 5);
    const vec::rotation rot(geo.psi);
    const ring& body = m->waterline();
    ctx.absorb.resize(body.size());
    for (std::size_t i = 0; i < body.size(); ++i)
        ctx.absorb[i] = rot.place(geo.x, geo.y, {body[i].x * s, body[i].y * s});
    return ctx.absorb;
}

// Stage 9 of the cusp cycle, break ice: each failed contact's cusp (the circle of radius R
// around it, R scattered per cusp_scatter) joins the channel; what it broke becomes a piece.
void simulation::impl::break_ice() {
    const double t = time_now();
    pieces.erase(
        std::remove_if(pieces.begin(), pieces.end(),
                       [t](const forces::broken_piece& b) { return t >= b.clear_until && t >= b.press_until; }),
        pieces.end());
    if (ctx.failed.empty()) return;
    const model_options& o = m->options();
    ctx.tiles.clear();
    const int nv = o.cusp_arc_vertices;
    for (const forces::cusp_failure& fl : ctx.failed) {
        const forces::cusp_contact& c = ctx.cusps[fl.contact];
        double R = fl.strength.R;
        if (o.cusp_scatter > 0.0)
            R *= 1.0 + o.cusp_scatter * std::clamp(forces::standard_normal(o.cusp_seed, n_events), -2.0, 2.0);
        ++n_events;
        const vec2 ce = vec::to_earth(geo, c.at);  // ice frame
        ring disc(static_cast<std::size_t>(nv));
        for (int i = 0; i < nv; ++i) {
            const double a = 2.0 * units::pi * i / nv;
            disc[static_cast<std::size_t>(i)] = {ce.x + R * std::cos(a), ce.y + R * std::sin(a)};
        }
        const auto keys = channel.tiles_over(ce.x - R, ce.x + R, ce.y - R, ce.y + R);
        const double before = channel.area_of(keys);
        channel.absorb(disc, true);
        const double broken = std::max(0.0, channel.area_of(keys) - before);
        ctx.tiles.insert(ctx.tiles.end(), channel.changed().begin(), channel.changed().end());
        forces::cusp_failure f = fl;
        f.strength.R = R;
        pieces.push_back(forces::make_broken_piece(modules, c, f, broken, t));
        breaking_event e;
        e.time = t;
        e.at = still_ice() ? ce : vec2{ce.x + drift_off.x, ce.y + drift_off.y};  // earth frame
        e.at_body = c.at;
        e.radius = R;
        e.angle = fl.strength.theta;
        e.force = fl.force;
        e.contact_length = c.length;
        e.mode = fl.strength.mode;
        events.push_back(e);
    }
    ++updates;
    std::sort(ctx.tiles.begin(), ctx.tiles.end());
    ctx.tiles.erase(std::unique(ctx.tiles.begin(), ctx.tiles.end()), ctx.tiles.end());
    edges.update(channel.tiles(), channel.tile_size(), &ctx.tiles, channel.tile_origin());
}

// A convex counter-clockwise ring offset outwards by d (mitred corners; d is far smaller
// than the edges, so the offset ring stays convex and simple).
ring simulation::impl::dilated(const ring& r, double d) {
    const std::size_t n = r.size();
    ring out(n);
    for (std::size_t i = 0; i < n; ++i) {
        const vec2& p = r[(i + n - 1) % n];
        const vec2& q = r[i];
        const vec2& t = r[(i + 1) % n];
        const double l1 = std::hypot(q.x - p.x, q.y - p.y), l2 = std::hypot(t.x - q.x, t.y - q.y);
        const vec2 n1{(q.y - p.y) / l1, -(q.x - p.x) / l1}, n2{(t.y - q.y) / l2, -(t.x - q.x) / l2};  // outward (CCW)
        const double k = d / (1.0 + n1.x * n2.x + n1.y * n2.y);
        out[i] = {q.x + k * (n1.x + n2.x), q.y + k * (n1.y + n2.y)};
    }
    return out;
}

// Whether this step ends with a channel update (the hull has moved far enough).
bool simulation::impl::update_is_due() const {
    double moved = 0.0;
    for (std::size_t i = 0; i < wl_earth.size(); ++i)
        moved = std::max(moved, std::hypot(wl_earth[i].x - wl_at_update[i].x, wl_earth[i].y - wl_at_update[i].y));
    return moved >= mc->update_distance && moved > 0.0;
}

// Stage 9, update channel, once the hull has moved the update distance.
void simulation::impl::update_channel() {
    if (cusp_cycle()) {
        break_ice();
        return;
    }
    if (!ctx.update_due) return;
    ++updates;
    wl_at_update = wl_earth;
    if (ctx.collect_outside) {
        if (!absorb_outside()) return;  // the waterline lies in the channel: nothing to absorb
    } else {
        channel.absorb(inflated_waterline(), mc->convex);
    }
    edges.update(channel.tiles(), channel.tile_size(), &channel.changed(), channel.tile_origin());
}

// An outside_box update: channel U waterline == channel U waterline restricted to the tiles
// that hold a part of the waterline outside the channel. The segments find_contacts()
// clipped bring their outside pieces in the contact set; the others are clipped here.
// False if no part of the waterline is outside the channel (nothing absorbed).
bool simulation::impl::absorb_outside() {
    const double cap = penetration_cap();
    const forces::contact_set& cs = ctx.contacts;
    const std::size_t n = wl_earth.size();
    outside_region reg;
    ctx.tiles.clear();
    for (const forces::clipped_segment& c : cs.clipped)
        note_outside(wl_earth[c.segment], wl_earth[(c.segment + 1) % n], cs.outside.data() + c.first, c.count, cap,
                     reg);
    std::size_t next_clipped = 0;
    for (std::size_t i = 0; i < n && !reg.deep; ++i) {
        if (next_clipped < cs.clipped.size() && cs.clipped[next_clipped].segment == i) {
            ++next_clipped;
            continue;
        }
        const vec2& a = wl_earth[i];
        const vec2& b = wl_earth[(i + 1) % n];
        ctx.clip.clear();
        warn(warning::crossings_truncated, geometry::clip_segment(edges, a, b, absorb_tol(), cap, ctx.clip) > 0);
        note_outside(a, b, ctx.clip.data(), ctx.clip.size(), cap, reg);
    }
    if (reg.deep) {
        channel.absorb(inflated_waterline(), mc->convex);
        return true;
    }
    if (ctx.tiles.empty()) return false;
    std::sort(ctx.tiles.begin(), ctx.tiles.end());
    ctx.tiles.erase(std::unique(ctx.tiles.begin(), ctx.tiles.end()), ctx.tiles.end());
    const double delta = m->options().reentry_dilation * m->mean_segment_length();
    if (delta > 0.0 && reg.max_depth < delta) {
        // Nothing deeper than delta anywhere: the hull is re-entering its own channel
        // and only grazes the scallops that discrete absorptions leave along the walls.
        // Absorbing the waterline dilated by delta fills them, so later passes at
        // another phase find nothing to absorb (and no contact).
        channel.absorb(dilated(inflated_waterline(), delta), true, &ctx.tiles);
    } else {
        channel.absorb(inflated_waterline(), true, &ctx.tiles);
    }
    return true;
}

}  // namespace ihi
