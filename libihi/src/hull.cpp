#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>

#include "geometry/channel.hpp"
#include "ihi/error.hpp"
#include "ihi/hull.hpp"
#include "ihi/ice.hpp"
#include "ihi/units.hpp"

namespace ihi {
namespace {

[[noreturn]] void bad(const std::string& where, const std::string& key, const std::string& problem) {
    error_site at;
    at.key = key;
    at.problem = problem;
    throw error(errc::invalid_input, where + ": " + key + ": " + problem, at);
}

void check_side(const std::vector<hull_node>& nodes, const char* side, double sign, double length,
                const std::string& where) {
    const std::string key = std::string("waterline.") + side;
    if (nodes.size() < 3) bad(where, key, fmt::format("{} nodes given (allowed: at least 3)", nodes.size()));
    const double tol = 1e-6 * length;
    if (std::abs(nodes.front().y) > tol)
        bad(where, key, fmt::format("node 1 (the stem) has y = {:g} m (allowed: 0, on the centreline)", nodes.front().y));
    if (std::abs(nodes.back().y) > tol)
        bad(where, key, fmt::format("node {} (the stern) has y = {:g} m (allowed: 0, on the centreline)", nodes.size(), nodes.back().y));
    for (std::size_t i = 0; i < nodes.size(); ++i) {
        const hull_node& n = nodes[i];
        if (!std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.psi))
            bad(where, key, fmt::format("node {} is not finite", i + 1));
        if (sign * n.y < -tol)
            bad(where, key, fmt::format("node {} has y = {:g} m on the wrong side (allowed: {} 0)", i + 1, n.y, sign > 0 ? ">=" : "<="));
        if (n.psi < units::deg_to_rad(1.0) || n.psi > units::pi / 2.0 + 1e-12)
            bad(where, key, fmt::format("node {} has psi = {:g} deg (allowed: [1, 90] deg)", i + 1, units::rad_to_deg(n.psi)));
        if (i > 0) {
            const double d = std::hypot(n.x - nodes[i - 1].x, n.y - nodes[i - 1].y);
            if (d <= tol) bad(where, key, fmt::format("nodes {} and {} coincide (zero-length segment)", i, i + 1));
        }
    }
    if (!(nodes.front().x > nodes.back().x))
        bad(where, key, "the first node must be the stem (foremost) and the last the stern (allowed: ordered stem to stern)");
}

}  // namespace

void validate_hull(const hull_def& h, const std::string& where) {
    auto positive = [&](const char* key, double v) {
        if (!std::isfinite(v) || v <= 0.0) bad(where, key, fmt::format("{:g} is out of range (allowed: > 0)", v));
    };
    positive("particulars.length_m", h.length);
    positive("particulars.beam_m", h.beam);
    positive("particulars.draught_m", h.draught);
    positive("mass.mass_kg", h.mass);
    positive("mass.yaw_inertia_kgm2", h.yaw_inertia);
    if (!std::isfinite(h.scale) || h.scale <= 0.0 || h.scale > 1.0)
        bad(where, "scale_ratio", fmt::format("{:g} is out of range (allowed: >= 1)", 1.0 / h.scale));
    check_side(h.starboard, "starboard", +1.0, h.length, where);
    if (!h.port.empty()) {
        check_side(h.port, "port", -1.0, h.length, where);
        const double tol = 1e-6 * h.length;
        if (std::hypot(h.port.front().x - h.starboard.front().x, h.port.front().y - h.starboard.front().y) > tol ||
            std::hypot(h.port.back().x - h.starboard.back().x, h.port.back().y - h.starboard.back().y) > tol)
            bad(where, "waterline.port", "the port side must start and end at the starboard side's stem and stern nodes");
    }
    // The closed waterline must be a simple polygon.
    ring r;
    for (const auto& n : h.starboard) r.push_back({n.x, n.y});
    if (h.port.empty()) {
        for (std::size_t i = h.starboard.size() - 1; i-- > 1;) r.push_back({h.starboard[i].x, -h.starboard[i].y});
    } else {
        for (std::size_t i = h.port.size() - 1; i-- > 1;) r.push_back({h.port[i].x, h.port[i].y});
    }
    if (!geometry::is_simple(r)) bad(where, "waterline", "the closed waterline is not a simple polygon (it crosses itself)");
    double ymax = 0.0, xmin = r[0].x, xmax = r[0].x;
    for (const auto& v : r) {
        ymax = std::max(ymax, std::abs(v.y));
        xmin = std::min(xmin, v.x);
        xmax = std::max(xmax, v.x);
    }
    if (std::abs(2.0 * ymax - h.beam) > 0.05 * h.beam)
        bad(where, "particulars.beam_m", fmt::format("{:g} m disagrees with the waterline's beam {:g} m (allowed: within 5%)", h.beam, 2.0 * ymax));
    if (std::abs((xmax - xmin) - h.length) > 0.05 * h.length)
        bad(where, "particulars.length_m", fmt::format("{:g} m disagrees with the waterline's length {:g} m (allowed: within 5%)", h.length, xmax - xmin));
}

}  // namespace ihi

namespace ihi {

double default_water_density(const hull_def& hull) { return water_density_for_scale(hull.scale); }

hull_particulars hull_check(const hull_def& h, double rho, int segments_per_side) {
    hull_particulars p;
    p.water_density = rho > 0.0 ? rho : default_water_density(h);
    p.block_coefficient = h.mass / (p.water_density * h.length * h.beam * h.draught);
    // Waterline polygon: starboard stem -> stern, port stern -> stem (mirror if absent).
    std::vector<hull_node> ring = h.starboard;
    if (h.port.empty()) {
        for (auto it = h.starboard.rbegin() + 1; it != h.starboard.rend() - 1; ++it)
            ring.push_back({it->x, -it->y, it->psi});
    } else {
        for (auto it = h.port.rbegin() + 1; it != h.port.rend() - 1; ++it) ring.push_back(*it);
    }
    double a2 = 0.0, perimeter = 0.0;
    for (std::size_t i = 0; i < ring.size(); ++i) {
        const hull_node& u = ring[i];
        const hull_node& w = ring[(i + 1) % ring.size()];
        a2 += u.x * w.y - w.x * u.y;
        perimeter += std::hypot(w.x - u.x, w.y - u.y);
    }
    p.waterplane_area = 0.5 * std::abs(a2);
    p.waterplane_coefficient = p.waterplane_area / (h.length * h.beam);
    const hull_node& s0 = h.starboard[0];
    const hull_node& s1 = h.starboard[1];
    p.stem_psi = s0.psi;
    p.stem_waterline_angle = std::atan2(std::abs(s1.y - s0.y), std::abs(s0.x - s1.x));
    p.stem_angle = std::atan(std::tan(s0.psi) * std::sin(p.stem_waterline_angle));
    p.quarter_beam_waterline_angle = p.stem_waterline_angle;
    for (std::size_t i = 0; i + 1 < h.starboard.size(); ++i)
        if (std::abs(h.starboard[i + 1].y) >= 0.25 * h.beam) {
            const hull_node &a = h.starboard[i], &b = h.starboard[i + 1];
            p.quarter_beam_waterline_angle = std::atan2(std::abs(b.y - a.y), std::abs(a.x - b.x));
            break;
        }
    p.psi_min = p.psi_max = s0.psi;
    for (const auto* side : {&h.starboard, &h.port})
        for (const hull_node& n : *side) {
            p.psi_min = std::min(p.psi_min, n.psi);
            p.psi_max = std::max(p.psi_max, n.psi);
        }
    p.gyration_radius_rel = std::sqrt(h.yaw_inertia / h.mass) / h.length;
    p.segments_per_side = segments_per_side;
    p.segment_length = perimeter / (2.0 * segments_per_side);

    auto deg = [](double a) { return units::rad_to_deg(a); };
    auto warn = [&](std::string w) { p.warnings.push_back(std::move(w)); };
    const double cb = p.block_coefficient;
    if (!(cb >= 0.35 && cb <= 0.90))
        warn(
            fmt::format("C_B = m / (rho L B T) = {:.3g} is implausible (plausible: [0.35, 0.90], fine naval vessels to "
                        "full tankers; "
                        "icebreakers 0.45-0.65): check mass_kg ({:.4g} kg) against L, B, T and rho = {:g} kg/m^3",
                        cb, h.mass, p.water_density));
    if (!(p.waterplane_coefficient >= 0.55 && p.waterplane_coefficient <= 0.95))
        warn(
            fmt::format("waterplane coefficient A_WP / (L B) = {:.3g} (plausible: [0.55, 0.95]): check the waterline "
                        "against beam_m",
                        p.waterplane_coefficient));
    else if (cb > p.waterplane_coefficient)
        warn(
            fmt::format("C_B {:.3g} exceeds the waterplane coefficient {:.3g} (a wall-sided hull has C_B = C_WP; more "
                        "is impossible "
                        "below a convex waterline): check mass_kg or draught_m",
                        cb, p.waterplane_coefficient));
    if (!(p.stem_angle >= units::deg_to_rad(10.0) && p.stem_angle <= units::deg_to_rad(60.0)))
        warn(
            fmt::format("stem angle phi = {:.1f} deg (plausible for an icebreaking bow: [10, 60] deg; the breaking "
                        "model and Lindqvist's "
                        "formula assume a sloping stem, icebreakers 20-35 deg)",
                        deg(p.stem_angle)));
    if (!(p.stem_waterline_angle >= units::deg_to_rad(10.0) && p.stem_waterline_angle <= units::deg_to_rad(70.0)))
        warn(fmt::format(
            "waterline entrance angle alpha at the stem = {:.1f} deg (plausible: [10, 70] deg; icebreakers 25-40 deg)",
            deg(p.stem_waterline_angle)));
    const double lb = h.length / h.beam, bt = h.beam / h.draught;
    if (!(lb >= 3.0 && lb <= 10.0)) warn(fmt::format("L/B = {:.3g} (plausible: [3, 10]; icebreakers 4-6)", lb));
    if (!(bt >= 1.5 && bt <= 6.0)) warn(fmt::format("B/T = {:.3g} (plausible: [1.5, 6]; icebreakers 2-3)", bt));
    if (!(p.gyration_radius_rel >= 0.15 && p.gyration_radius_rel <= 0.35))
        warn(fmt::format(
            "yaw radius of gyration sqrt(Iz/m) = {:.3g} L (plausible: [0.15, 0.35] L; the usual estimate is 0.25 L)",
            p.gyration_radius_rel));
    if (segments_per_side < converged_segments_per_side)
        warn(fmt::format(
            "options.segments_per_side = {} is below the converged range (>= {}: doubling 60 to 120 changes the mean "
            "X by < 2 %; 6 per side changed it by -25 %)",
            segments_per_side, converged_segments_per_side));
    return p;
}

}  // namespace ihi
