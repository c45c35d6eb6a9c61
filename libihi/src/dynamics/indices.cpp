// Standard manoeuvre indices from a recorded track (IMO MSC.137(76); ITTC 7.5-04-02-01).
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "ihi/dynamics.hpp"
#include "ihi/units.hpp"
#include "vec.hpp"

namespace ihi {

double index_value(const std::vector<manoeuvre_index>& indices, const std::string& name) {
    for (const auto& [k, v] : indices)
        if (k == name) return v;
    return std::nan("");
}

std::vector<manoeuvre_index> turning_indices(const std::vector<track_point>& tr, double L, std::string* refused) {
    std::vector<manoeuvre_index> out;
    if (refused) refused->clear();
    std::size_t i0 = 0;
    while (i0 < tr.size() && tr[i0].actuators.order.rudder == 0.0) ++i0;
    if (i0 >= tr.size()) return out;
    const track_point& e = tr[i0];
    const double sgn = e.actuators.order.rudder > 0.0 ? 1.0 : -1.0;
    const vec::rotation course(e.pose.psi);
    const double U0 = std::hypot(e.velocity.u, e.velocity.v);
    // Along (advance) and across (transfer, towards the turn) the approach course.
    auto along = [&](const track_point& p) { return course.to_body({p.pose.x - e.pose.x, p.pose.y - e.pose.y}).x; };
    auto across = [&](const track_point& p) { return sgn * course.to_body({p.pose.x - e.pose.x, p.pose.y - e.pose.y}).y; };
    auto at_heading = [&](double target, auto value, double& t_at) {
        for (std::size_t i = i0 + 1; i < tr.size(); ++i) {
            const double a = sgn * (tr[i - 1].pose.psi - e.pose.psi), b = sgn * (tr[i].pose.psi - e.pose.psi);
            if (a < target && b >= target) {
                const double w = (target - a) / (b - a);
                t_at = tr[i - 1].t + w * (tr[i].t - tr[i - 1].t) - e.t;
                return value(tr[i - 1]) + w * (value(tr[i]) - value(tr[i - 1]));
            }
        }
        return std::nan("");
    };
    double t90 = 0.0, t180 = 0.0;
    const double adv = at_heading(units::pi / 2, along, t90);
    const double trf = at_heading(units::pi / 2, across, t90);
    const double td = at_heading(units::pi, across, t180);
    if (std::isfinite(adv)) {
        out.push_back({"advance_m", adv});
        out.push_back({"advance_L", adv / L});
        out.push_back({"transfer_m", trf});
        out.push_back({"transfer_L", trf / L});
        out.push_back({"time_to_90deg_s", t90});
    }
    if (std::isfinite(td)) {
        out.push_back({"tactical_diameter_m", td});
        out.push_back({"tactical_diameter_L", td / L});
        out.push_back({"time_to_180deg_s", t180});
    }
    // Steady turn over the last quarter.
    const std::size_t from = tr.size() - (tr.size() - i0) / 4;
    double su = 0.0, sr = 0.0;
    std::size_t n = 0;
    for (std::size_t i = from; i < tr.size(); ++i, ++n) {
        su += std::hypot(tr[i].velocity.u, tr[i].velocity.v);
        sr += std::abs(tr[i].velocity.r);
    }
    const double ratio = n > 0 && U0 > 0.0 ? su / static_cast<double>(n) / U0 : 1.0;
    if (n > 0 && ratio < turning_stall_ratio) {
        if (refused)
            *refused = fmt::format(
                "stalled: the speed fell to {:.2g} % of the approach speed ({:.3g} of {:.3g} m/s, mean over the last "
                "quarter of the run; below {:g} % the turn is not steady): no steady turning diameter or speed ratio",
                100.0 * ratio, su / static_cast<double>(n), U0, 100.0 * turning_stall_ratio);
    } else if (n > 0 && sr > 0.0) {
        out.push_back({"steady_diameter_m", 2.0 * su / sr});
        out.push_back({"steady_diameter_L", 2.0 * su / sr / L});
        if (U0 > 0.0) out.push_back({"steady_speed_ratio", su / static_cast<double>(n) / U0});
    }
    return out;
}

std::vector<manoeuvre_index> zigzag_indices(const std::vector<track_point>& tr, double check, double L) {
    std::vector<manoeuvre_index> out;
    std::size_t i0 = 0;
    while (i0 < tr.size() && tr[i0].actuators.order.rudder == 0.0) ++i0;
    if (i0 >= tr.size()) return out;
    const double psi0 = tr.front().pose.psi;
    const double sgn = tr[i0].actuators.order.rudder > 0.0 ? 1.0 : -1.0;
    std::vector<std::size_t> rev;  // indices where the order changes sign
    for (std::size_t i = i0 + 1; i < tr.size(); ++i)
        if (tr[i].actuators.order.rudder * tr[i - 1].actuators.order.rudder < 0.0) rev.push_back(i);
    if (!rev.empty()) {
        double dist = 0.0;
        for (std::size_t i = i0 + 1; i <= rev[0]; ++i) dist += std::hypot(tr[i].pose.x - tr[i - 1].pose.x, tr[i].pose.y - tr[i - 1].pose.y);
        out.push_back({"initial_turning_time_s", tr[rev[0]].t - tr[i0].t});
        out.push_back({"initial_turning_distance_m", dist});
        out.push_back({"initial_turning_distance_L", dist / L});
    }
    const char* names[3] = {"first_overshoot_deg", "second_overshoot_deg", "third_overshoot_deg"};
    for (std::size_t k = 0; k < rev.size() && k < 3; ++k) {
        // After reversal k the heading keeps going to side (+sgn for even k) until it turns back.
        const double side = (k % 2 == 0) ? sgn : -sgn;
        const std::size_t end = k + 1 < rev.size() ? rev[k + 1] : tr.size();
        if (k + 1 >= rev.size()) {
            // The overshoot is complete only once the heading has turned back (the next reversal
            // or a decreasing heading change at the end of the record).
            const double last = side * (tr.back().pose.psi - psi0), prev = side * (tr[tr.size() - 2].pose.psi - psi0);
            if (!(last < prev)) break;
        }
        double peak = -1e300;
        for (std::size_t i = rev[k]; i < end; ++i) peak = std::max(peak, side * (tr[i].pose.psi - psi0));
        out.push_back({names[k], units::rad_to_deg(peak - check)});
    }
    for (std::size_t k = 0; k < rev.size() && k < 4; ++k)
        out.push_back({"reversal_" + std::to_string(k + 1) + "_s", tr[rev[k]].t});
    return out;
}

const char* imo_status_name(imo_status s) {
    switch (s) {
        case imo_status::pass:
            return "pass";
        case imo_status::fail:
            return "fail";
        case imo_status::not_reached:
            return "not reached";
        case imo_status::not_applicable:
            return "not applicable";
    }
    return "?";
}

std::vector<imo_criterion> imo_msc137_criteria(const std::string& type, double rudder, double check, double lv,
                                               const std::vector<manoeuvre_index>& indices, bool open_water) {
    auto crit = [&](const char* name, double limit) {
        const double v = index_value(indices, name);
        const imo_status st = !open_water         ? imo_status::not_applicable
                              : !std::isfinite(v) ? imo_status::not_reached
                              : v <= limit        ? imo_status::pass
                                                  : imo_status::fail;
        return imo_criterion{name, v, limit, st == imo_status::pass, st};
    };
    auto is = [](double a, double b) { return std::abs(a - b) < 1e-9; };
    if (type == "turning_circle" && is(rudder, 35.0)) return {crit("advance_L", 4.5), crit("tactical_diameter_L", 5.0)};
    if (type == "zigzag" && is(rudder, 10.0) && is(check, 10.0)) {
        const double a1 = lv < 10.0 ? 10.0 : (lv >= 30.0 ? 20.0 : 5.0 + 0.5 * lv);
        const double a2 = lv < 10.0 ? 25.0 : (lv >= 30.0 ? 40.0 : 17.5 + 0.75 * lv);
        return {crit("first_overshoot_deg", a1), crit("second_overshoot_deg", a2), crit("initial_turning_distance_L", 2.5)};
    }
    if (type == "zigzag" && is(rudder, 20.0) && is(check, 20.0)) return {crit("first_overshoot_deg", 25.0)};
    return {};
}

}  // namespace ihi
