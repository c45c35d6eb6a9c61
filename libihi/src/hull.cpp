#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>

#include "geometry/channel.hpp"
#include "ihi/error.hpp"
#include "ihi/hull.hpp"
#include "ihi/units.hpp"

namespace ihi {
namespace {

[[noreturn]] void bad(const std::string& where, const std::string& key, const std::string& problem) {
    throw error(errc::invalid_input, where + ": " + key + ": " + problem);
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
