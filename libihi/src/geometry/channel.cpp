// The only translation unit that includes CGAL (docs/architecture.md §1: CGAL stays in src/geometry/).
#include "geometry/channel.hpp"

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/Polygon_with_holes_2.h>
#include <CGAL/exceptions.h>

#include <boost/exception/diagnostic_information.hpp>
#include <boost/throw_exception.hpp>

#include <algorithm>
#include <cmath>
#include <new>
#include <stdexcept>
#include <string>

#include "fault.hpp"
#include "geometry/fast_union.hpp"
#include "ihi/error.hpp"
#include "internal_assert.hpp"

// The fault boundary and its test hook (fault.hpp) live here: this translation unit can name
// CGAL's exceptions.
namespace ihi::detail {
namespace {
thread_local fault_hook hook = nullptr;
}  // namespace

void set_fault_hook(fault_hook h) noexcept { hook = h; }

void fault_point(const char* site) {
    if (!hook) return;
    const std::string where = std::string("injected at ") + site;
    switch (hook(site)) {
        case fault::none:
            return;
        case fault::cgal_failure:
            throw CGAL::Failure_exception("CGAL", "", __FILE__, __LINE__, where, "failure");
        case fault::cgal_precondition:
            throw CGAL::Precondition_exception("CGAL", "injected(precondition)", __FILE__, __LINE__, where);
        case fault::boost_error:
            boost::throw_exception(std::runtime_error(where));
        case fault::bad_alloc:
            throw std::bad_alloc();
        case fault::std_exception:
            throw std::runtime_error(where);
        case fault::unknown:
            throw 42;
    }
}

std::string describe_current_exception() {
    try {
        throw;
    } catch (const CGAL::Failure_exception& e) {
        // One line of CGAL's multi-line what(): the kind, the expression, where, why.
        std::string s = std::string(dynamic_cast<const CGAL::Precondition_exception*>(&e) ? "CGAL precondition violated"
                                                                                          : "CGAL failure");
        if (!e.expression().empty()) s += ": " + e.expression();
        s += " (" + e.filename() + ":" + std::to_string(e.line_number()) + ")";
        if (!e.message().empty()) s += ": " + e.message();
        return s;
    } catch (const std::bad_alloc&) {
        return "out of memory (std::bad_alloc)";
    } catch (const boost::exception& e) {
        const auto* se = dynamic_cast<const std::exception*>(&e);
        std::string s = se ? se->what() : boost::diagnostic_information(e);
        std::replace(s.begin(), s.end(), '\n', ' ');
        return "Boost exception: " + s;
    } catch (const std::exception& e) {
        return e.what();
    } catch (...) {
        return "unknown exception";
    }
}

}  // namespace ihi::detail

namespace ihi::geometry {
namespace {

// The geometry boundary: runs `f`; any exception but ihi::error leaves as
// ihi::error{geometry_error} "WHAT: <the exception in one line>".
template <class F>
auto guarded(const char* what, F&& f) -> decltype(f()) {
    try {
        return f();
    } catch (const error&) {
        throw;
    } catch (const detail::assertion_failure&) {
        throw;  // a bug of ours, not of the geometry: passed on as it is
    } catch (...) {
        throw error(errc::geometry_error, std::string(what) + ": " + detail::describe_current_exception());
    }
}

// Exact constructions are required: Boolean operations with an inexact-constructions kernel
// crash or return garbage (measured).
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

double perimeter(const ring& r) {
    double p = 0.0;
    for (std::size_t i = 0; i < r.size(); ++i) {
        const vec2& a = r[i];
        const vec2& b = r[(i + 1) % r.size()];
        p += std::hypot(b.x - a.x, b.y - a.y);
    }
    return p;
}

// Clips a convex counter-clockwise ring to the tile box (Sutherland-Hodgman, in double; the
// crossing with a border line is computed from the edge alone, so neighbouring tiles get
// bit-identical border points and x or y exactly on the line).
ring clip_convex_box(const ring& in, double x0, double x1, double y0, double y1) {
    const struct { double x0, x1, y0, y1; } b{x0, x1, y0, y1};
    ring cur = in;
    auto pass = [&](auto inside, auto cross) {
        ring out;
        const std::size_t n = cur.size();
        for (std::size_t i = 0; i < n; ++i) {
            const vec2& p = cur[i];
            const vec2& q = cur[(i + 1) % n];
            const bool ip = inside(p), iq = inside(q);
            if (ip) out.push_back(p);
            if (ip != iq) out.push_back(cross(p, q));
        }
        cur.swap(out);
    };
    auto at_x = [](double X) {
        return [X](const vec2& p, const vec2& q) {
            // Orient the edge so that neighbouring tiles compute the same point.
            const bool fwd = p.x < q.x || (p.x == q.x && p.y < q.y);
            const vec2& a = fwd ? p : q;
            const vec2& c = fwd ? q : p;
            return vec2{X, a.y + (X - a.x) * (c.y - a.y) / (c.x - a.x)};
        };
    };
    auto at_y = [](double Y) {
        return [Y](const vec2& p, const vec2& q) {
            const bool fwd = p.y < q.y || (p.y == q.y && p.x < q.x);
            const vec2& a = fwd ? p : q;
            const vec2& c = fwd ? q : p;
            return vec2{a.x + (Y - a.y) * (c.x - a.x) / (c.y - a.y), Y};
        };
    };
    pass([&](const vec2& p) { return p.x >= b.x0; }, at_x(b.x0));
    if (cur.size() >= 3) pass([&](const vec2& p) { return p.x <= b.x1; }, at_x(b.x1));
    if (cur.size() >= 3) pass([&](const vec2& p) { return p.y >= b.y0; }, at_y(b.y0));
    if (cur.size() >= 3) pass([&](const vec2& p) { return p.y <= b.y1; }, at_y(b.y1));
    // Drop repeated points (a vertex exactly on a border line).
    ring out;
    for (const vec2& v : cur)
        if (out.empty() || v.x != out.back().x || v.y != out.back().y) out.push_back(v);
    while (out.size() > 1 && out.front().x == out.back().x && out.front().y == out.back().y) out.pop_back();
    return out;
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
    return guarded("orientation test",
                   [&] { return r.size() >= 3 && to_cgal(r).orientation() == CGAL::COUNTERCLOCKWISE; });
}

bool is_simple(const ring& r) {
    return guarded("simplicity test", [&] { return r.size() >= 3 && to_cgal(r).is_simple(); });
}

bool rings_overlap(const ring& a, const ring& b) {
    return guarded("overlap test", [&] {
        cgal_polygon pa = to_cgal(a), pb = to_cgal(b);
        if (pa.orientation() != CGAL::COUNTERCLOCKWISE) pa.reverse_orientation();
        if (pb.orientation() != CGAL::COUNTERCLOCKWISE) pb.reverse_orientation();
        // Regularised: polygons that share only boundary points (adjacent regions) do not overlap.
        cgal_set s(pa);
        s.intersection(pb);
        return !s.is_empty();
    });
}

struct channel_tracker::impl {
    double tile = 0.0;  // tile size [m], 0 = one tile
    double ox = 0.0, oy = 0.0;  // origin of the tile grid [m]
    double simplify_tol = 0.0;
    double min_hole_width = 0.0;
    bool fast = false;  // double-precision union first, exact CGAL as the fallback
    std::int64_t fast_unions = 0, exact_fallbacks = 0;
    std::map<tile_key, std::vector<polygon_with_holes>> tiles;
    std::vector<tile_key> changed;

    // Tile box and its border lines (exact doubles).
    struct box {
        double x0, x1, y0, y1;
    };
    box box_of(tile_key k) const {
        return {ox + tile_i(k) * tile, ox + (tile_i(k) + 1) * tile, oy + tile_j(k) * tile, oy + (tile_j(k) + 1) * tile};
    }

    // Which border lines of the tile a vertex lies on (bit mask).
    unsigned border_mask(const vec2& v, const box& b) const {
        if (tile <= 0.0) return 0u;
        return (v.x == b.x0 ? 1u : 0u) | (v.x == b.x1 ? 2u : 0u) | (v.y == b.y0 ? 4u : 0u) | (v.y == b.y1 ? 8u : 0u);
    }

    // Removes duplicate and near-collinear vertices (within `tol` of the line through the kept
    // neighbours), never a vertex on the tile border; deterministic.
    ring simplify_ring(const ring& in, const box& b) const {
        const double tol = simplify_tol;
        if (tol <= 0.0 || in.size() <= 3) return in;
        ring r = in;
        bool again = true;
        while (again && r.size() > 3) {
            again = false;
            ring out;
            out.reserve(r.size());
            const std::size_t n = r.size();
            for (std::size_t i = 0; i < n; ++i) {
                const vec2& prev = out.empty() ? r[n - 1] : out.back();
                const vec2& next = r[(i + 1) % n];
                const std::size_t removed = i - out.size();
                // A vertex on a tile border may go only when both neighbours lie on the same border
                // line (the border stays exactly where the neighbouring tile has it).
                const unsigned mb = border_mask(r[i], b);
                const bool movable = mb == 0u || (mb & border_mask(prev, b) & border_mask(next, b)) != 0u;
                if (n - removed > 3 && movable && dist_to_line(r[i], prev, next) < tol) {
                    again = true;
                    continue;
                }
                out.push_back(r[i]);
            }
            if (out.size() < 3) break;
            r.swap(out);
        }
        return r;
    }

    // Simplified if the result stays simple (exact CGAL test), else as it is if that is simple;
    // unchecked (`check` false): simplified only, the caller validates the whole set.
    bool finish_ring(ring raw, const box& b, ring& out, bool check) const {
        ring simp = simplify_ring(raw, b);
        if (!check) {
            out.swap(simp);
            return out.size() >= 3;
        }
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

    static std::vector<cgal_pwh> to_cgal_pwhs(const std::vector<polygon_with_holes>& view) {
        std::vector<cgal_pwh> pwhs;
        pwhs.reserve(view.size());
        for (const polygon_with_holes& p : view) {
            std::vector<cgal_polygon> holes;
            for (const ring& h : p.holes) holes.push_back(to_cgal(h));
            pwhs.emplace_back(to_cgal(p.outer), holes.begin(), holes.end());
        }
        return pwhs;
    }

    // How a union's rings (in double) become the stored tile: simplified and checked ring by ring
    // (the exact path), simplified only (the fast path validates the whole set), or kept as they are.
    enum class finish_mode { checked, simplified, raw };

    // Finishes a union's rings: dust-sized fragments of open water and slivers of ice (holes
    // thinner than min_hole_width) are dropped. Returns false if an outer ring fails
    // (`bad_vertices`: its vertex count).
    bool finish_set(const std::vector<polygon_with_holes>& u, const box& b, finish_mode mode, std::vector<polygon_with_holes>& next,
                    std::size_t& bad_vertices) const {
        next.clear();
        next.reserve(u.size());
        for (const polygon_with_holes& p : u) {
            polygon_with_holes out;
            if (mode == finish_mode::raw) {
                out.outer = p.outer;
            } else if (!finish_ring(p.outer, b, out.outer, mode == finish_mode::checked)) {
                if (std::abs(signed_area(p.outer)) < min_hole_width * min_hole_width) continue;  // dust: ignore
                bad_vertices = p.outer.size();
                return false;
            }
            for (const ring& h : p.holes) {
                ring hole;
                if (mode == finish_mode::raw)
                    hole = h;
                else if (!finish_ring(h, b, hole, mode == finish_mode::checked))
                    continue;  // degenerate island: broken
                if (2.0 * std::abs(signed_area(hole)) / perimeter(hole) < min_hole_width) continue;  // sliver of ice
                out.holes.push_back(std::move(hole));
            }
            next.push_back(std::move(out));
        }
        return true;
    }

    // Rounds the exact set to a double view (simplified, checked).
    std::vector<polygon_with_holes> round_set(const cgal_set& set, const box& b) const {
        std::vector<cgal_pwh> pwhs;
        set.polygons_with_holes(std::back_inserter(pwhs));
        std::vector<polygon_with_holes> raw(pwhs.size());
        for (std::size_t i = 0; i < pwhs.size(); ++i) {
            raw[i].outer = to_double(pwhs[i].outer_boundary());
            for (auto h = pwhs[i].holes_begin(); h != pwhs[i].holes_end(); ++h) raw[i].holes.push_back(to_double(*h));
        }
        std::vector<polygon_with_holes> next;
        std::size_t bad = 0;
        if (!finish_set(raw, b, finish_mode::checked, next, bad))
            throw error(errc::geometry_error,
                        "channel update: a channel boundary became non-simple after rounding (" + std::to_string(bad) + " vertices)");
        return next;
    }

    // The fast union's result is checked once, after simplification, on the whole set
    // (Boost.Geometry validity, in double); if that fails the unsimplified union is checked and
    // kept if valid; otherwise the caller falls back to the exact union.
    bool finish_fast(const std::vector<polygon_with_holes>& u, const box& b, std::vector<polygon_with_holes>& next) const {
        std::size_t bad = 0;
        if (finish_set(u, b, finish_mode::simplified, next, bad) && is_valid_set(next)) return true;
        return finish_set(u, b, finish_mode::raw, next, bad) && is_valid_set(next);
    }

    // Tiles overlapped by a bounding box.
    std::vector<tile_key> tiles_over(double xmin, double xmax, double ymin, double ymax) const {
        if (tile <= 0.0) return {make_tile_key(0, 0)};
        std::vector<tile_key> out;
        const int i0 = static_cast<int>(std::floor((xmin - ox) / tile)), i1 = static_cast<int>(std::floor((xmax - ox) / tile));
        const int j0 = static_cast<int>(std::floor((ymin - oy) / tile)), j1 = static_cast<int>(std::floor((ymax - oy) / tile));
        for (int i = i0; i <= i1; ++i)
            for (int j = j0; j <= j1; ++j) out.push_back(make_tile_key(i, j));
        return out;
    }

    static ring clip_convex(const ring& in, const box& b) { return clip_convex_box(in, b.x0, b.x1, b.y0, b.y1); }

    // The stored orientation (CONVENTIONS.md): outer rings counter-clockwise, holes clockwise,
    // but for dust (|area| below min_hole_width^2, the dust rule of finish_set()): an exact
    // sliver at a tile border can round to a ring of zero area, which is kept as it is.
    [[maybe_unused]] bool oriented(const std::vector<polygon_with_holes>& set) const {
        const double dust = min_hole_width * min_hole_width;
        auto ok = [dust](const ring& r, double sign) {
            const double a = signed_area(r);
            return std::abs(a) < dust || sign * a > 0.0;
        };
        for (const polygon_with_holes& p : set) {
            if (!ok(p.outer, 1.0)) return false;
            for (const ring& h : p.holes)
                if (!ok(h, -1.0)) return false;
        }
        return true;
    }

    // tile <- tile U (polygon n tile box). `convex`: the polygon is convex (clipped in double).
    void add(const cgal_polygon& p, const ring& pd, bool convex, const std::vector<tile_key>* only = nullptr) {
        const CGAL::Bbox_2 bb = p.bbox();
        changed.clear();
        for (tile_key k : tiles_over(bb.xmin(), bb.xmax(), bb.ymin(), bb.ymax())) {
            if (only && !std::binary_search(only->begin(), only->end(), k)) continue;
            detail::fault_point("channel union");  // tests: a failure after some tiles changed
            const box b = box_of(k);
            cgal_set piece;
            const bool inside = bb.xmin() >= b.x0 && bb.xmax() <= b.x1 && bb.ymin() >= b.y0 && bb.ymax() <= b.y1;
            if (fast && tile > 0.0 && convex) {
                // Double-precision union (Boost.Geometry), certified valid, else the exact path.
                const ring c = inside ? pd : clip_convex(pd, b);
                if (c.size() < 3 || std::abs(signed_area(c)) <= 0.0) continue;
                static const std::vector<polygon_with_holes> none;
                auto it = tiles.find(k);
                std::vector<polygon_with_holes> u, next;
                if (fast_union(it != tiles.end() ? it->second : none, c, b.x0, b.x1, b.y0, b.y1, 1e-9, u) && finish_fast(u, b, next)) {
                    IHI_ASSERT(oriented(next));
                    tiles[k] = std::move(next);
                    changed.push_back(k);
                    ++fast_unions;
                    continue;
                }
                ++exact_fallbacks;
            }
            if (tile > 0.0 && convex && !inside) {
                const ring c = clip_convex(pd, b);
                if (c.size() < 3 || std::abs(signed_area(c)) <= 0.0) continue;
                piece.insert(to_cgal(c));
            } else if (tile > 0.0 && !inside) {
                cgal_polygon bx;
                bx.push_back(point(b.x0, b.y0));
                bx.push_back(point(b.x1, b.y0));
                bx.push_back(point(b.x1, b.y1));
                bx.push_back(point(b.x0, b.y1));
                piece.insert(bx);
                piece.intersection(p);
                if (piece.is_empty()) continue;
            } else {
                piece.insert(p);
            }
            auto it = tiles.find(k);
            if (it != tiles.end() && !it->second.empty()) {
                const std::vector<cgal_pwh> old = to_cgal_pwhs(it->second);
                piece.join(old.begin(), old.end());
            }
            tiles[k] = round_set(piece, b);
            IHI_ASSERT(oriented(tiles[k]));
            changed.push_back(k);
        }
    }
};

channel_tracker::channel_tracker(const std::vector<ring>& initial, double tile_size, double simplify_tol,
                                 double min_hole_width, vec2 tile_origin, bool fast_double_union)
    : impl_(std::make_unique<impl>()) {
    guarded("initial channel",
            [&] { init(initial, tile_size, simplify_tol, min_hole_width, tile_origin, fast_double_union); });
}

void channel_tracker::init(const std::vector<ring>& initial, double tile_size, double simplify_tol,
                           double min_hole_width, vec2 tile_origin, bool fast_double_union) {
    impl_->fast = fast_double_union;
    impl_->tile = tile_size;
    impl_->ox = tile_origin.x;
    impl_->oy = tile_origin.y;
    impl_->simplify_tol = simplify_tol;
    impl_->min_hole_width = min_hole_width;
    std::vector<tile_key> all;
    for (const ring& r : initial) {
        if (r.size() < 3 || !is_simple(r))
            throw error(errc::geometry_error, "initial channel: a polygon is not simple");
        cgal_polygon p = to_cgal(r);
        if (p.orientation() != CGAL::COUNTERCLOCKWISE) p.reverse_orientation();
        impl_->add(p, {}, false);
        all.insert(all.end(), impl_->changed.begin(), impl_->changed.end());
    }
    std::sort(all.begin(), all.end());
    all.erase(std::unique(all.begin(), all.end()), all.end());
    impl_->changed = all;
}

channel_tracker::~channel_tracker() = default;

channel_tracker::channel_tracker(const channel_tracker& o) : impl_(std::make_unique<impl>(*o.impl_)) {}

channel_tracker& channel_tracker::operator=(const channel_tracker& o) {
    if (this != &o) impl_ = std::make_unique<impl>(*o.impl_);
    return *this;
}

void channel_tracker::absorb(const ring& polygon, bool convex, const std::vector<tile_key>* only_tiles) {
    guarded("channel update", [&] { absorb_unguarded(polygon, convex, only_tiles); });
}

void channel_tracker::absorb_unguarded(const ring& polygon, bool convex, const std::vector<tile_key>* only_tiles) {
    cgal_polygon p = to_cgal(polygon);
    if (!convex && !p.is_simple())
        throw error(errc::geometry_error, "channel update: the waterline polygon is not simple");
    if (p.orientation() != CGAL::COUNTERCLOCKWISE) {
        if (convex) throw error(errc::geometry_error, "channel update: a convex waterline must be counter-clockwise");
        p.reverse_orientation();
    }
    if (only_tiles && !std::is_sorted(only_tiles->begin(), only_tiles->end()))
        throw error(errc::illegal_state, "channel update: the tile list must be sorted");
    impl_->add(p, polygon, convex, only_tiles);
}

std::vector<tile_key> channel_tracker::tiles_over(double xmin, double xmax, double ymin, double ymax) const {
    return impl_->tiles_over(xmin, xmax, ymin, ymax);
}

ring clip_convex_to_box(const ring& convex, double x0, double x1, double y0, double y1) {
    ring r = clip_convex_box(convex, x0, x1, y0, y1);
    if (r.size() < 3) r.clear();
    return r;
}

bool is_convex(const ring& r) {
    return guarded("convexity test", [&] { return r.size() >= 3 && to_cgal(r).is_convex(); });
}

bool is_convex_to_rounding(const ring& r, double max_reflex_turn) {
    if (r.size() < 3 || !is_simple(r) || !is_counterclockwise(r)) return false;
    // A simple ring turns by +2 pi in all; if no turn is to the right by more than the
    // tolerance, it is convex but for vertices a rounding error off the line of their neighbours.
    const double sin_tol = std::sin(max_reflex_turn);
    const std::size_t n = r.size();
    for (std::size_t i = 0; i < n; ++i) {
        const vec2& a = r[(i + n - 1) % n];
        const vec2& b = r[i];
        const vec2& c = r[(i + 1) % n];
        const double ux = b.x - a.x, uy = b.y - a.y, vx = c.x - b.x, vy = c.y - b.y;
        const double cross = ux * vy - uy * vx, dot = ux * vx + uy * vy;
        if (cross < -sin_tol * std::hypot(ux, uy) * std::hypot(vx, vy) || (cross <= 0.0 && dot < 0.0)) return false;
    }
    return true;
}

std::vector<polygon_with_holes> channel_tracker::view() const {
    if (impl_->tiles.size() == 1) return impl_->tiles.begin()->second;
    return guarded("channel view", [&] {
        cgal_set set;
        std::vector<cgal_pwh> all;
        for (const auto& [k, v] : impl_->tiles) {
            const auto pwhs = impl::to_cgal_pwhs(v);
            all.insert(all.end(), pwhs.begin(), pwhs.end());
        }
        set.join(all.begin(), all.end());
        return impl_->round_set(set, impl::box{0, 0, 0, 0});
    });
}

const std::map<tile_key, std::vector<polygon_with_holes>>& channel_tracker::tiles() const noexcept { return impl_->tiles; }
const std::vector<tile_key>& channel_tracker::changed() const noexcept { return impl_->changed; }
std::int64_t channel_tracker::exact_fallbacks() const noexcept { return impl_->exact_fallbacks; }
std::int64_t channel_tracker::fast_unions() const noexcept { return impl_->fast_unions; }
void channel_tracker::restore(std::map<tile_key, std::vector<polygon_with_holes>> tiles, std::int64_t fast_unions, std::int64_t exact_fallbacks) {
    impl_->tiles = std::move(tiles);
    impl_->fast_unions = fast_unions;
    impl_->exact_fallbacks = exact_fallbacks;
    impl_->changed.clear();
}
double channel_tracker::tile_size() const noexcept { return impl_->tile; }
vec2 channel_tracker::tile_origin() const noexcept { return {impl_->ox, impl_->oy}; }

double channel_tracker::area() const noexcept {
    double a = 0.0;
    for (const auto& [k, v] : impl_->tiles)
        for (const auto& p : v) {
            a += signed_area(p.outer);
            for (const auto& h : p.holes) a += signed_area(h);
        }
    return a;
}

double channel_tracker::area_of(const std::vector<tile_key>& keys) const noexcept {
    double a = 0.0;
    for (tile_key k : keys) {
        const auto it = impl_->tiles.find(k);
        if (it == impl_->tiles.end()) continue;
        for (const auto& p : it->second) {
            a += signed_area(p.outer);
            for (const auto& h : p.holes) a += signed_area(h);
        }
    }
    return a;
}

std::size_t channel_tracker::vertex_count() const noexcept {
    std::size_t n = 0;
    for (const auto& [k, v] : impl_->tiles)
        for (const auto& p : v) {
            n += p.outer.size();
            for (const auto& h : p.holes) n += h.size();
        }
    return n;
}

}  // namespace ihi::geometry
