// Stage 4, find contacts: the waterline clipped against the channel, and the ice at a point.
#include "sim/simulation_impl.hpp"

namespace ihi {

// Stage 4, find contacts: the contact set. Each segment moving into the ice at an end is
// clipped against the channel of the last update (geometry::clip_segment()); its pieces
// deeper than the contact tolerance that move into the ice on average are the contacts,
// with their kinematics. When the channel update collects the tiles with waterline outside
// the channel, the clipping also keeps the pieces down to the absorb tolerance, for it.
void simulation::impl::find_contacts() {
    forces::contact_set& cs = ctx.contacts;
    cs.reset(rel);
    // Penetrations are recorded up to one segment (plus what the floor of the update
    // distance adds to it, penetration_cap()); in the cusp cycle, where the edge is the real
    // ice edge and a contact crushes until it fails, up to the largest breaking length.
    const double cap = cusp_cycle() ? std::max(m->mean_segment_length(), cusp_depth_cap()) : penetration_cap();
    const double clip_tol = ctx.collect_outside ? std::min(mc->tol, absorb_tol()) : mc->tol;
    const auto& segs = m->segments();
    ctx.vertex_pen.assign(segs.size(), std::numeric_limits<double>::quiet_NaN());
    for (std::size_t i = 0; i < segs.size(); ++i) {
        const hull_segment& sg = segs[i];
        const double vn1 = vec::dot(vec::point_velocity(cs.nu, sg.p1), sg.normal);
        const double vn2 = vec::dot(vec::point_velocity(cs.nu, sg.p2), sg.normal);
        if (vn1 <= 0.0 && vn2 <= 0.0) continue;  // moving away from (or along) the ice
        const std::size_t j = (i + 1) % segs.size();
        ctx.clip.clear();
        warn(warning::crossings_truncated,
             geometry::clip_segment(edges, wl_earth[i], wl_earth[j], clip_tol, cap, ctx.clip, &ctx.vertex_pen[i],
                                    &ctx.vertex_pen[j]) > 0);
        const std::size_t first = cs.outside.size();
        for (const geometry::contact_piece& pc : ctx.clip) {
            cs.outside.push_back({pc.t0, pc.t1, pc.d0, pc.dm, pc.d1});
            warn(warning::penetration_capped, pc.dm > mc->tol && std::max({pc.d0, pc.dm, pc.d1}) >= cap);
        }
        forces::add_clipped_segment(cs, i, sg, first, mc->tol, modules.ice.h);
    }
    // Ice regions (docs/model.md §2.6) and the ice grid (§2.7): each piece takes the ice at
    // its middle, a region's before the grid's; bilinear grids write the piece's constants to
    // the step's scratch (sized once here: the pointers stay valid through the step).
    if (!mc->region_polygons.empty() || !mc->grid.empty()) {
        ctx.piece_ice.resize(cs.pieces.size());
        for (std::size_t p = 0; p < cs.pieces.size(); ++p) {
            forces::contact_piece& pc = cs.pieces[p];
            if (const std::uint32_t r = region_at(pc.at); r > 0) {
                pc.ice = &mc->region_ice[r - 1];
            } else if (!mc->grid.empty()) {
                const vec2 at = vec::to_earth(geo, pc.at);  // ice frame
                if (mc->grid.covers(at)) pc.ice = mc->grid.constants_at(at, ctx.piece_ice[p]);
            }
        }
        // The contact area on the hull face with each piece's own ice thickness (the clipping
        // summed it with the background's), in the same order: the same ice gives the same bits.
        for (forces::segment_contact& sc : cs.segments) {
            sc.area = 0.0;
            for (std::size_t p = sc.first; p < sc.first + sc.count; ++p) {
                const forces::contact_piece& pc = cs.pieces[p];
                const double pen = (pc.d0 + 4.0 * pc.dm + pc.d1) / 6.0;
                sc.area += pc.length * forces::slant_height(pen, pc.km.psi, pc.ice ? pc.ice->h : modules.ice.h);
            }
        }
    }
}

// The ice at body point `at` (placed in the ice frame): the index of the region containing
// it plus one, or 0 (the background ice) outside every region (forces::ice_of()).
std::uint32_t simulation::impl::region_at(const vec2& at) const {
    if (mc->region_polygons.empty()) return 0;
    const vec2 p = vec::to_earth(geo, at);  // ice frame
    for (std::size_t r = 0; r < mc->region_polygons.size(); ++r)
        if (ring_contains(mc->region_polygons[r], p)) return static_cast<std::uint32_t>(r + 1);
    return 0;
}

// The ice the contact pieces meet (contact_ice_met()).
void simulation::impl::summarise_ice() {
    ice_met = {};
    bool first = true;
    double sh = 0.0, ss = 0.0;
    for (const forces::contact_piece& pc : ctx.contacts.pieces) {
        const forces::ice_constants& ice = pc.ice ? *pc.ice : modules.ice;
        if (!(pc.length > 0.0)) continue;
        ice_met.length += pc.length;
        sh += pc.length * ice.h;
        ss += pc.length * ice.sigma_f;
        if (first || ice.h < ice_met.thickness_min) ice_met.thickness_min = ice.h;
        if (first || ice.h > ice_met.thickness_max) ice_met.thickness_max = ice.h;
        if (first || ice.sigma_f < ice_met.flexural_strength_min) ice_met.flexural_strength_min = ice.sigma_f;
        if (first || ice.sigma_f > ice_met.flexural_strength_max) ice_met.flexural_strength_max = ice.sigma_f;
        first = false;
    }
    if (ice_met.length > 0.0) {
        ice_met.thickness_mean = sh / ice_met.length;
        ice_met.flexural_strength_mean = ss / ice_met.length;
    }
}

// The ice at ice-frame point p (simulation::ice_at()).
ice_def simulation::impl::ice_in_frame(const vec2& p) const {
    const auto& regions = m->def().ice_regions;
    for (std::size_t r = 0; r < mc->region_polygons.size(); ++r)
        if (ring_contains(mc->region_polygons[r], p)) return regions[r].ice;
    if (!mc->grid.empty() && mc->grid.covers(p)) return mc->grid.ice_at(p);
    return ice_now;  // complete (the model's, or set_ice()'s)
}

// Deepest penetration the cusp cycle must see: above the breaking length at rest (C_v < 0
// only shortens it; with C_v > 0, at a normal speed of 1 m/s), in the ice of the longest
// characteristic length (the simulation's or a region's).
double simulation::impl::cusp_depth_cap() const {
    const model_options& o = m->options();
    double lc = modules.ice.lc;
    for (const forces::ice_constants& i : mc->region_ice) lc = std::max(lc, i.lc);
    return 1.05 * o.breaking_length_coeff * lc * std::max(1.0, 1.0 + o.breaking_length_speed_coeff);
}

// Share of the circle of radius R around body point `at` that is intact ice (16 samples).
double simulation::impl::ice_share(const vec2& at, double R) const {
    constexpr int n = 16;
    const vec2 c = vec::to_earth(geo, at);
    int ice = 0;
    for (int i = 0; i < n; ++i) {
        const double a = (i + 0.5) * 2.0 * units::pi / n;
        if (!edges.contains({c.x + R * std::cos(a), c.y + R * std::sin(a)})) ++ice;
    }
    return static_cast<double>(ice) / n;
}

// The penetration into today's ice of the hull point now at body point `at`, now or one step
// ago (its position in the ice frame less its velocity relative to the ice x dt); 0 in the
// channel.
double simulation::impl::depth_at(const vec2& at, bool before) const {
    const vec::rotation rot(geo.psi);
    vec2 q = rot.place(geo.x, geo.y, at);
    if (before) {
        const vec2 v = rot.to_earth(vec::point_velocity(rel, at));
        q = {q.x - v.x * m->dt(), q.y - v.y * m->dt()};
    }
    if (edges.contains(q)) return 0.0;
    return edges.distance(q, std::max(m->mean_segment_length(), cusp_depth_cap()));
}

}  // namespace ihi
