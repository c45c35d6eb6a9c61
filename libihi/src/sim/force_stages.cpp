// Stages 5-8: the force modules on the contact set (breaking, clearing, buoyancy; src/forces/) and
// their sum about the centre of mass.
#include "sim/simulation_impl.hpp"

namespace ihi {

// Stages 5-7, the force modules, each on the contact set (src/forces/). The cusp cycle
// breaks per contact and clears / buoys with the broken pieces (docs/model.md §3.10).
void simulation::impl::breaking() {
    if (!cusp_cycle()) {
        ctx.breaking = forces::breaking(ctx.contacts, modules);
        return;
    }
    ctx.cusps = forces::cusp_contacts(ctx.contacts, m->segments(), modules);
    for (forces::cusp_contact& c : ctx.cusps) c.ice = region_at(c.at);  // the ice at its middle
    ctx.failed.clear();
    ctx.breaking = forces::breaking_cusp(
        ctx.contacts, ctx.cusps, modules, [this](const vec2& at, double R) { return ice_share(at, R); }, ctx.failed,
        &m->segments(), [this](const vec2& at, bool before) { return depth_at(at, before); });
}

void simulation::impl::clearing() {
    if (cusp_cycle()) {
        ctx.clearing = {};
        ctx.clearing.segments.resize(ctx.contacts.segments.size());
        ctx.clearing.total = forces::clearing_pieces(pieces, time_now(), rel, ctx.contacts.ship_speed, modules);
        scale_module(ctx.clearing, m->options().clearing_factor);
        return;
    }
    forces::module_context with_modes = modules;
    with_modes.breaking = &ctx.breaking;  // clearing turns the cusps broken in bending
    ctx.clearing = forces::clearing(ctx.contacts, with_modes);
    warn(warning::turning_angle_floor, ctx.clearing.floors);
    scale_module(ctx.clearing, m->options().clearing_factor);
}

void simulation::impl::buoyancy() {
    if (cusp_cycle()) {
        ctx.buoyancy = {};
        ctx.buoyancy.segments.resize(ctx.contacts.segments.size());
        ctx.buoyancy.total = forces::buoyancy_pieces(pieces, time_now(), rel, ctx.contacts.ship_speed, modules);
        scale_module(ctx.buoyancy, m->options().buoyancy_factor);
        return;
    }
    ctx.buoyancy = forces::buoyancy(ctx.contacts, modules);
    scale_module(ctx.buoyancy, m->options().buoyancy_factor);
}

// The calibration factors clearing_factor and buoyancy_factor (docs/calibration.md): the whole
// module load, per segment and in total. A factor of exactly 1 leaves every bit as it was.
void simulation::impl::scale_module(forces::force_module_result& r, double k) {
    if (k == 1.0) return;
    auto mul = [k](generalized_force& f) { f = {f.X * k, f.Y * k, f.N * k}; };
    mul(r.total);
    for (auto& sf : r.segments) {
        mul(sf.load);
        sf.normal_force *= k;
    }
}

// Stage 8, sum: the per-segment records, the contact summary, and the loads per module and
// in total, X, Y, N about the centre of mass in body axes (docs/model.md §6).
void simulation::impl::sum() {
    const forces::contact_set& cs = ctx.contacts;
    const auto& segs = m->segments();
    for (segment_load& l : loads) l = {};
    contact = {};
    for (std::size_t n = 0; n < cs.segments.size(); ++n) {
        const forces::segment_contact& sc = cs.segments[n];
        const forces::segment_force& bk = ctx.breaking.segments[n];
        segment_load& out = loads[sc.segment];
        out.breaking = bk.load;
        out.clearing = ctx.clearing.segments[n].load;
        out.buoyancy = ctx.buoyancy.segments[n].load;
        if (sc.length <= 0.0) continue;
        out.contact_length = sc.length;
        out.penetration = sc.penetration;
        out.contact_area = sc.area;
        out.normal_speed = sc.normal_speed;
        out.mode = bk.mode;
        out.breaking_normal_force = bk.normal_force;
        out.clearing_normal_force = ctx.clearing.segments[n].normal_force;
        out.buoyancy_force = ctx.buoyancy.segments[n].normal_force;
        contact.n_contact += 1;
        const hull_segment& sg = segs[sc.segment];
        const double xmid = 0.5 * (sg.p1.x + sg.p2.x), ymid = 0.5 * (sg.p1.y + sg.p2.y);
        contact.n[ymid >= 0.0 ? 1 : 0][xmid >= mc->midship ? 1 : 0][static_cast<int>(out.mode)] += 1;
        contact.contact_length += out.contact_length;
        if (out.mode == failure_mode::crushing) ++contact.n_crushing;
        if (out.mode == failure_mode::bending) ++contact.n_bending;
        if (out.mode == failure_mode::shear) ++contact.n_shear;
    }
    f.breaking = ctx.breaking.total;
    f.clearing = ctx.clearing.total;
    f.buoyancy = ctx.buoyancy.total;
    f.total = f.breaking + f.clearing + f.buoyancy;
    summarise_ice();
}

}  // namespace ihi
