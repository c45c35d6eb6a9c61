// The only translation unit that includes CGAL (DESIGN.md §1: CGAL stays in src/geometry/).
#include "geometry/channel.hpp"

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/Polygon_with_holes_2.h>

#include <cmath>
#include <string>

#include "ihi/error.hpp"

namespace ihi::geometry {
namespace {

// Exact constructions are required: Boolean operations with an inexact-constructions kernel
// crash or return garbage (measured, issue 5).
using kernel = CGAL::Exact_predicates_exact_constructions_kernel;
using point = kernel::Point_2;
using cgal_polygon = CGAL::Polygon_2<kernel>;
using cgal_pwh = CGAL::Polygon_with_holes_2<kernel>;
using cgal_set = CGAL::Polygon_set_2<kernel>;

cgal_polygon to_cgal(const ring& r) {
    cgal_polygon p;
    for (const vec2& v : r) p.push_back(point(v.x, v.y));
    return p;
}

ring to_double(const cgal_polygon& p) {
    ring r;
    r.reserve(p.size());
    for (auto it = p.vertices_begin(); it != p.vertices_end(); ++it)
        r.push_back({CGAL::to_double(it->x()), CGAL::to_double(it->y())});
    return r;
}

double dist_to_line(const vec2& p, const vec2& a, const vec2& b) {
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double len = std::hypot(dx, dy);
    if (len == 0.0) return std::hypot(p.x - a.x, p.y - a.y);
    return std::abs((p.x - a.x) * dy - (p.y - a.y) * dx) / len;
}

// Removes duplicate and near-collinear vertices: a vertex is dropped when it lies within `tol`
// of the line through its (kept) neighbours. One forward pass, then wrap-around passes until
// nothing changes; deterministic.
ring simplify(const ring& in, double tol) {
    if (tol <= 0.0 || in.size() <= 3) return in;
    ring r = in;
    bool changed = true;
    while (changed && r.size() > 3) {
        changed = false;
        ring out;
        out.reserve(r.size());
        const std::size_t n = r.size();
        for (std::size_t i = 0; i < n; ++i) {
            const vec2& prev = out.empty() ? r[n - 1] : out.back();
            const vec2& next = r[(i + 1) % n];
            if (r.size() - (i - out.size()) > 3 && dist_to_line(r[i], prev, next) < tol) {
                changed = true;
                continue;
            }
            out.push_back(r[i]);
        }
        if (out.size() < 3) break;
        r.swap(out);
    }
    return r;
}

double perimeter(const ring& r) {
    double p = 0.0;
    for (std::size_t i = 0; i < r.size(); ++i) {
        const vec2& a = r[i];
        const vec2& b = r[(i + 1) % r.size()];
        p += std::hypot(b.x - a.x, b.y - a.y);
    }
    return p;
}

}  // namespace

double signed_area(const ring& r) noexcept {
    double a = 0.0;
    for (std::size_t i = 0; i < r.size(); ++i) {
        const vec2& p = r[i];
        const vec2& q = r[(i + 1) % r.size()];
        a += p.x * q.y - q.x * p.y;
    }
    return 0.5 * a;
}

bool is_counterclockwise(const ring& r) {
    return r.size() >= 3 && to_cgal(r).orientation() == CGAL::COUNTERCLOCKWISE;
}

bool is_simple(const ring& r) { return r.size() >= 3 && to_cgal(r).is_simple(); }

struct channel_tracker::impl {
    cgal_set set;
    std::vector<polygon_with_holes> view;
    double area = 0.0;
    double simplify_tol = 0.0;
    double min_hole_width = 0.0;

    // Rounds a CGAL boundary to double and simplifies it; returns false if no valid ring
    // results (degenerate sliver).
    bool round_ring(const cgal_polygon& p, ring& out) const {
        ring raw = to_double(p);
        ring simp = simplify(raw, simplify_tol);
        if (simp.size() >= 3 && is_simple(simp)) {
            out.swap(simp);
            return true;
        }
        if (raw.size() >= 3 && is_simple(raw)) {
            out.swap(raw);
            return true;
        }
        return false;
    }

    // Rebuilds the double view (and the exact set from it, so coordinates stay short doubles
    // instead of growing rationals).
    void rebuild_from_set() {
        std::vector<cgal_pwh> pwhs;
        set.polygons_with_holes(std::back_inserter(pwhs));
        std::vector<polygon_with_holes> next;
        next.reserve(pwhs.size());
        for (const cgal_pwh& pwh : pwhs) {
            polygon_with_holes out;
            if (!round_ring(pwh.outer_boundary(), out.outer)) {
                if (std::abs(CGAL::to_double(pwh.outer_boundary().area())) <
                    min_hole_width * min_hole_width)
                    continue;  // a dust-sized fragment of open water: ignore
                throw error(errc::geometry_error,
                            "channel update: a channel boundary became non-simple after rounding (" +
                                std::to_string(pwh.outer_boundary().size()) + " vertices)");
            }
            for (auto h = pwh.holes_begin(); h != pwh.holes_end(); ++h) {
                ring hole;
                if (!round_ring(*h, hole)) continue;  // degenerate island: broken
                const double a = std::abs(signed_area(hole));
                if (2.0 * a / perimeter(hole) < min_hole_width) continue;  // sliver of ice
                out.holes.push_back(std::move(hole));
            }
            next.push_back(std::move(out));
        }
        view.swap(next);
        rebuild_set_from_view();
    }

    void rebuild_set_from_view() {
        std::vector<cgal_pwh> pwhs;
        pwhs.reserve(view.size());
        area = 0.0;
        for (const polygon_with_holes& p : view) {
            std::vector<cgal_polygon> holes;
            for (const ring& h : p.holes) {
                holes.push_back(to_cgal(h));
                area += signed_area(h);  // negative (clockwise)
            }
            area += signed_area(p.outer);
            pwhs.emplace_back(to_cgal(p.outer), holes.begin(), holes.end());
        }
        set = cgal_set();
        set.join(pwhs.begin(), pwhs.end());
    }
};

channel_tracker::channel_tracker(const std::vector<ring>& initial, double simplify_tol,
                                 double min_hole_width)
    : impl_(std::make_unique<impl>()) {
    impl_->simplify_tol = simplify_tol;
    impl_->min_hole_width = min_hole_width;
    for (const ring& r : initial) {
        if (r.size() < 3 || !is_simple(r))
            throw error(errc::geometry_error, "initial channel: a polygon is not simple");
        cgal_polygon p = to_cgal(r);
        if (p.orientation() != CGAL::COUNTERCLOCKWISE) p.reverse_orientation();
        impl_->set.join(p);
    }
    impl_->rebuild_from_set();
}

channel_tracker::~channel_tracker() = default;

channel_tracker::channel_tracker(const channel_tracker& o) : impl_(std::make_unique<impl>()) {
    impl_->simplify_tol = o.impl_->simplify_tol;
    impl_->min_hole_width = o.impl_->min_hole_width;
    impl_->view = o.impl_->view;
    impl_->rebuild_set_from_view();
}

channel_tracker& channel_tracker::operator=(const channel_tracker& o) {
    if (this != &o) {
        channel_tracker copy(o);
        impl_.swap(copy.impl_);
    }
    return *this;
}

void channel_tracker::absorb(const ring& polygon) {
    cgal_polygon p = to_cgal(polygon);
    if (!p.is_simple())
        throw error(errc::geometry_error, "channel update: the waterline polygon is not simple");
    if (p.orientation() != CGAL::COUNTERCLOCKWISE) p.reverse_orientation();
    impl_->set.join(p);
    impl_->rebuild_from_set();
}

const std::vector<polygon_with_holes>& channel_tracker::view() const noexcept { return impl_->view; }
double channel_tracker::area() const noexcept { return impl_->area; }

std::size_t channel_tracker::vertex_count() const noexcept {
    std::size_t n = 0;
    for (const auto& p : impl_->view) {
        n += p.outer.size();
        for (const auto& h : p.holes) n += h.size();
    }
    return n;
}

}  // namespace ihi::geometry
