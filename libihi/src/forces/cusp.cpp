// The cusp cycle: crushing at the real ice edge, wedge failure, broken pieces (docs/model.md §3.10).
#include "forces/cusp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ihi/units.hpp"
#include "vec.hpp"

namespace ihi::forces {
namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr double end_eps = 1e-9;  // piece ends this close to a segment end touch the next segment

// Normal speeds below this do not stretch a piece's life beyond bounds [m/s].
constexpr double min_life_speed = 1e-3;

}  // namespace

std::vector<cusp_contact> cusp_contacts(const contact_set& cs, const std::vector<hull_segment>& segs,
                                        const module_context& ctx) {
    const std::size_t n_segments = segs.size();
    // 1. Zones: runs of pieces joined end to start (pieces are in waterline order).
    struct ref {
        std::size_t piece, segment;
    };
    std::vector<std::vector<ref>> zones;
    std::size_t prev_seg = 0;
    double prev_t1 = 0.0;
    for (const segment_contact& sc : cs.segments)
        for (std::size_t p = sc.first; p < sc.first + sc.count; ++p) {
            const contact_piece& pc = cs.pieces[p];
            const bool joined = !zones.empty() && ((prev_seg == sc.segment && pc.t0 <= prev_t1 + end_eps) ||
                                                   (prev_t1 >= 1.0 - end_eps && pc.t0 <= end_eps &&
                                                    (prev_seg + 1) % n_segments == sc.segment));
            if (!joined) zones.emplace_back();
            zones.back().push_back({p, sc.segment});
            prev_seg = sc.segment;
            prev_t1 = pc.t1;
        }
    // Across the stem: the last segment's end meets the first segment's start.
    if (zones.size() > 1) {
        const ref& last = zones.back().back();
        const ref& first = zones.front().front();
        if (last.segment == n_segments - 1 && cs.pieces[last.piece].t1 >= 1.0 - end_eps && first.segment == 0 &&
            cs.pieces[first.piece].t0 <= end_eps) {
            zones.back().insert(zones.back().end(), zones.front().begin(), zones.front().end());
            zones.erase(zones.begin());
        }
    }
    // 2. Each zone cut into equal parts of at most zone_length x R by the pieces' middles.
    const model_options& o = *ctx.options;
    std::vector<cusp_contact> out;
    for (const auto& z : zones) {
        double len = 0.0, vn_len = 0.0;
        for (const ref& r : z) {
            len += cs.pieces[r.piece].length;
            vn_len += cs.pieces[r.piece].vn_mean * cs.pieces[r.piece].length;
        }
        if (len <= 0.0) continue;
        // The zone's ice: that of the piece at its half length.
        const ice_constants* zone_ice = &ctx.ice;
        double upto = 0.0;
        for (const ref& r : z) {
            upto += cs.pieces[r.piece].length;
            if (upto >= 0.5 * len) {
                if (cs.pieces[r.piece].ice) zone_ice = cs.pieces[r.piece].ice;
                break;
            }
        }
        const double R0 = breaking_length(*zone_ice, o, vn_len / len);
        const std::size_t parts = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(len / (o.cusp_zone_length * R0))));
        const double part_len = len / static_cast<double>(parts);
        const std::size_t base = out.size();
        out.resize(base + parts);
        double s = 0.0;
        for (const ref& r : z) {
            const contact_piece& pc = cs.pieces[r.piece];
            const double mid = s + 0.5 * pc.length;
            s += pc.length;
            const std::size_t j = std::min(parts - 1, static_cast<std::size_t>(mid / part_len));
            cusp_contact& c = out[base + j];
            const hull_segment& sg = segs[r.segment];
            c.pieces.push_back(r.piece);
            c.length += pc.length;
            c.at.x += pc.length * pc.at.x;
            c.at.y += pc.length * pc.at.y;
            c.normal.x += pc.length * sg.normal.x;
            c.normal.y += pc.length * sg.normal.y;
            c.k.psi += pc.length * pc.km.psi;
            c.k.vn += pc.length * pc.vn_mean;
            c.k.vtau += pc.length * pc.km.vtau;
            c.max_depth = std::max({c.max_depth, pc.d0, pc.dm, pc.d1});
        }
        out.erase(std::remove_if(out.begin() + static_cast<std::ptrdiff_t>(base), out.end(),
                                 [](const cusp_contact& c) { return c.length <= 0.0; }),
                  out.end());
        for (std::size_t j = base; j < out.size(); ++j) {
            cusp_contact& c = out[j];
            c.at = {c.at.x / c.length, c.at.y / c.length};
            const double nl = std::hypot(c.normal.x, c.normal.y);
            c.normal = nl > 0.0 ? vec2{c.normal.x / nl, c.normal.y / nl} : vec2{1.0, 0.0};
            c.k = {c.k.psi / c.length, c.k.vn / c.length, c.k.vtau / c.length};
        }
    }
    return out;
}

cusp_strength cusp_failure_load(const ice_constants& ice, const model_options& o, const point_kinematics& k,
                                double theta) noexcept {
    cusp_strength out;
    out.theta = theta;
    out.R = breaking_length(ice, o, k.vn);
    const double s = std::sin(k.psi), c = std::cos(k.psi);
    const double mu_eff = effective_friction(ice.mu, k);
    const double vert = c - mu_eff * s;
    const double horiz = s + mu_eff * c;
    double fn_bend = inf;
    if (vert > 0.0) {
        const double k_ip = o.in_plane_correction ? in_plane_factor(ice, horiz / vert, o.in_plane_eccentricity * ice.h) : 1.0;
        const double q = theta / units::pi;
        if (std::isfinite(k_ip)) fn_bend = o.cusp_coefficient * q * q * ice.sigma_f * ice.h * ice.h * k_ip / vert;
    }
    const double base = 2.0 * out.R * std::sin(0.5 * std::min(theta, units::pi));
    const double fn_shear = ice.tau_s * ice.h * base / horiz;
    out.fn = fn_bend;
    out.mode = std::isfinite(fn_bend) ? failure_mode::bending : failure_mode::none;
    if (fn_shear < out.fn) {
        out.fn = fn_shear;
        out.mode = failure_mode::shear;
    }
    out.fn *= o.breaking_factor;
    return out;
}

force_module_result breaking_cusp(const contact_set& cs, const std::vector<cusp_contact>& contacts,
                                  const module_context& ctx,
                                  const std::function<double(const vec2&, double)>& ice_share,
                                  std::vector<cusp_failure>& failed, const std::vector<hull_segment>* segs,
                                  const std::function<double(const vec2&, bool)>& depth) {
    const model_options& o = *ctx.options;
    force_module_result r;
    r.segments.resize(cs.segments.size());
    r.end_modes.assign(2 * cs.pieces.size(), failure_mode::none);
    // Piece -> its segment_contact.
    std::vector<std::size_t> seg_of(cs.pieces.size());
    for (std::size_t i = 0; i < cs.segments.size(); ++i)
        for (std::size_t p = cs.segments[i].first; p < cs.segments[i].first + cs.segments[i].count; ++p) seg_of[p] = i;
    std::vector<double> mode_len(cs.segments.size(), 0.0);
    std::vector<double> piece_area(cs.pieces.size(), 0.0);  // crushing area now, per piece
    // The crushing area of a piece now, and one step ago (each penetration less its normal speed
    // x dt): the step's load is the trapezoidal mean over the step, so that the impulse of a
    // loading cycle does not depend on dt to first order (docs/model.md §3.10).
    // With the geometry (`depth` and the segments), the penetrations one step ago are those of
    // the same hull points at their positions one step ago, into today's ice (the ramp since the
    // last cusp there); otherwise each penetration less v_n dt.
    // The area is Simpson's rule on the piece's mean penetration, or, with cusp_area_spacing > 0
    // and the geometry, composite Simpson of slant(d) on m = ceil(length / (spacing x C_l l_c))
    // equal parts of it (a piece between two crossings of a cusp's edge is a tent, d = 0 at its
    // ends, on which one Simpson rule is 4/3 of the exact area).
    // Thickness and area spacing are those of the contact's ice.
    double h = 0.0, spacing = 0.0;
    auto areas = [&](std::size_t p, double& now, double& before) {
        const contact_piece& pc = cs.pieces[p];
        if (!(depth && segs)) {
            now = pc.length * slant_height((pc.d0 + 4.0 * pc.dm + pc.d1) / 6.0, pc.km.psi, h);
            const double e0 = std::max(0.0, pc.d0 - std::max(0.0, pc.k0.vn) * ctx.dt);
            const double em = std::max(0.0, pc.dm - std::max(0.0, pc.km.vn) * ctx.dt);
            const double e1 = std::max(0.0, pc.d1 - std::max(0.0, pc.k1.vn) * ctx.dt);
            before = pc.length * slant_height((e0 + 4.0 * em + e1) / 6.0, pc.km.psi, h);
            return;
        }
        if (spacing <= 0.0) {  // Simpson's rule on the mean penetration, as without the geometry
            now = pc.length * slant_height((pc.d0 + 4.0 * pc.dm + pc.d1) / 6.0, pc.km.psi, h);
            const hull_segment& sg = (*segs)[cs.segments[seg_of[p]].segment];
            auto at = [&](double t) { return vec2{sg.p1.x + t * (sg.p2.x - sg.p1.x), sg.p1.y + t * (sg.p2.y - sg.p1.y)}; };
            const double e0 = std::min(pc.d0, depth(at(pc.t0), true)), em = std::min(pc.dm, depth(pc.at, true));
            const double e1 = std::min(pc.d1, depth(at(pc.t1), true));
            before = pc.length * slant_height((e0 + 4.0 * em + e1) / 6.0, pc.km.psi, h);
            return;
        }
        const hull_segment& sg = (*segs)[cs.segments[seg_of[p]].segment];
        auto at = [&](double t) { return vec2{sg.p1.x + t * (sg.p2.x - sg.p1.x), sg.p1.y + t * (sg.p2.y - sg.p1.y)}; };
        const std::size_t m = static_cast<std::size_t>(std::max(1.0, std::ceil(pc.length / spacing)));
        now = before = 0.0;
        for (std::size_t j = 0; j <= 2 * m; ++j) {
            const double t = pc.t0 + (pc.t1 - pc.t0) * static_cast<double>(j) / static_cast<double>(2 * m);
            const vec2 q = j == m ? pc.at : at(t);
            const double dn = j == 0 ? pc.d0 : j == 2 * m ? pc.d1 : j == m ? pc.dm : depth(q, false);
            const double db = std::min(dn, depth(q, true));
            const double w = j == 0 || j == 2 * m ? 1.0 : j % 2 == 1 ? 4.0 : 2.0;
            now += w * slant_height(dn, pc.km.psi, h);
            before += w * slant_height(db, pc.km.psi, h);
        }
        const double k = pc.length / static_cast<double>(6 * m);
        now *= k;
        before *= k;
    };
    for (std::size_t n = 0; n < contacts.size(); ++n) {
        const cusp_contact& c = contacts[n];
        const ice_constants& ice = ice_of(ctx, c.ice);  // the ice at the contact's middle
        h = ice.h;
        spacing = o.cusp_area_spacing * o.breaking_length_coeff * ice.lc;
        const double crush = o.breaking_factor * ice.sigma_c;
        const double R = breaking_length(ice, o, c.k.vn);
        double theta = o.cusp_angle;
        if (o.cusp_angle_rule == cusp_angle_rule_kind::local_edge && ice_share)
            theta = std::clamp(2.0 * units::pi * ice_share(c.at, R), o.cusp_angle_min, o.cusp_angle_max);
        const cusp_strength st = cusp_failure_load(ice, o, c.k, theta);
        double a_now = 0.0, a_before = 0.0;
        for (std::size_t p : c.pieces) {
            double ab;
            areas(p, piece_area[p], ab);
            a_now += piece_area[p];
            a_before += ab;
        }
        const double f_now = crush * a_now, f_before = crush * std::min(a_before, a_now);
        // Mean normal force over the step: the trapezoid of the loading ramp, or, if the failure
        // load is reached within the step, the ramp's mean up to the failure (linear in time).
        double f_step = 0.5 * (f_before + f_now);
        failure_mode mode = failure_mode::crushing;  // loading: the edge crushes
        // Failure: at the strength within the step; crushed deeper than R (the cusp goes, mode
        // crushing); or sliding along the edge: what lies behind a sliding contact's leading edge
        // is crushed debris, not intact ice, so the cusp goes at once, without load.
        const bool fails = f_now >= st.fn;
        const bool through = !fails && c.max_depth >= R;
        const bool sliding = !fails && !through && o.cusp_sliding_angle > 0.0 &&
                             c.k.vn < std::sin(o.cusp_sliding_angle) * std::hypot(c.k.vn, c.k.vtau);
        if (fails) {
            const double alpha = f_now > f_before ? std::clamp((st.fn - f_before) / (f_now - f_before), 0.0, 1.0) : 1.0;
            f_step = alpha * 0.5 * (std::min(f_before, st.fn) + st.fn);
            mode = st.mode;
        } else if (sliding) {
            f_step = 0.0;
        }
        if (fails || through || sliding) {
            cusp_failure f{n, st, fails ? st.fn : through ? f_now : 0.0};
            if (!fails) f.strength.mode = sliding ? failure_mode::sliding : failure_mode::crushing;
            failed.push_back(f);
        }
        if (!o.breaking || a_now <= 0.0) continue;
        for (std::size_t p : c.pieces) {
            const contact_piece& pc = cs.pieces[p];
            const std::size_t i = seg_of[p];
            const segment_contact& sc = cs.segments[i];
            const double fp = f_step * piece_area[p] / a_now;
            const vec2 F = contact_force(fp, ice.mu, resolution_kinematics(pc), sc.normal, sc.tangent);
            segment_force& out = r.segments[i];
            out.load += vec::moment_about_cg(pc.at, F);
            out.normal_force += fp;
            r.end_modes[2 * p] = r.end_modes[2 * p + 1] = mode;
            if (pc.length > mode_len[i]) {
                mode_len[i] = pc.length;
                out.mode = mode;
            }
        }
    }
    for (std::size_t i = 0; i < cs.segments.size(); ++i)
        if (cs.segments[i].length > 0.0) r.total += r.segments[i].load;
    return r;
}

broken_piece make_broken_piece(const module_context& ctx, const cusp_contact& c, const cusp_failure& f, double area,
                               double t) {
    const model_options& o = *ctx.options;
    broken_piece b;
    b.born = t;
    b.at = c.at;
    b.normal = c.normal;
    b.tangent = {-c.normal.y, c.normal.x};
    b.psi = c.k.psi;
    b.area = area;
    b.R = f.strength.R;
    // A sliding contact's cusp is cleared as crushed ice (its event alone says sliding).
    b.mode = f.strength.mode == failure_mode::sliding ? failure_mode::crushing : f.strength.mode;
    b.ice = c.ice;
    b.advance = o.cusp_clearing_advance * b.R;
    const double vn = std::max(c.k.vn, min_life_speed);
    b.clear_until = t + b.advance / vn;
    // Pressed on the face while the hull advances the face's slant height into the ice: for a
    // steadily broken edge the mean pressed area per unit edge length is then T / sin(psi), the
    // strip of the mean-line-load buoyancy (docs/model.md §3.10).
    b.press_until = t + ctx.draught / std::max(std::sin(b.psi), 1e-3) / vn;
    return b;
}

namespace {

point_kinematics piece_kinematics(const broken_piece& b, const twist& nu) noexcept {
    const vec2 v = vec::point_velocity(nu, b.at);
    return {b.psi, vec::dot(v, b.normal), vec::dot(v, b.tangent)};
}

}  // namespace

generalized_force clearing_pieces(const std::vector<broken_piece>& pieces, double t, const twist& nu, double ship_speed,
                                  const module_context& ctx) {
    generalized_force total;
    const model_options& o = *ctx.options;
    if (!o.clearing) return total;
    for (const broken_piece& b : pieces) {
        if (t >= b.clear_until || b.advance <= 0.0) continue;
        const point_kinematics k = piece_kinematics(b, nu);
        if (k.vn <= 0.0) continue;
        const ice_constants& ice = ice_of(ctx, b.ice);
        const double fn = clearing_line_load(ice, o, k, b.mode, ship_speed, b.R, nullptr) * b.area / b.advance;
        total += vec::moment_about_cg(b.at, contact_force(fn, ice.mu, k, b.normal, b.tangent));
    }
    return total;
}

generalized_force buoyancy_pieces(const std::vector<broken_piece>& pieces, double t, const twist& nu, double ship_speed,
                                  const module_context& ctx) {
    generalized_force total;
    const model_options& o = *ctx.options;
    if (!o.buoyancy) return total;
    bottom_cover flux;
    for (const broken_piece& b : pieces) {
        if (t >= b.press_until) continue;
        const ice_constants& ice = ice_of(ctx, b.ice);
        const vec2 F = panel_buoyancy_force(ice, b.area, b.psi, b.normal, vec::point_velocity(nu, b.at));
        total += vec::moment_about_cg(b.at, F);
        flux.add(b.at.y >= 0.0 ? 1 : 0, b.area / (b.press_until - b.born), ice);
    }
    add_bottom_friction(ctx, nu, flux, total);
    if (o.buoyancy_speed_factor == speed_factor::lindqvist) {
        const double k = 1.0 + 9.4 * ship_speed / std::sqrt(units::g * ctx.hull_length);
        total = {total.X * k, total.Y * k, total.N * k};
    }
    return total;
}

}  // namespace ihi::forces
