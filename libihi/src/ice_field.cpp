// Gridded ice properties and seeded random fields (docs/model.md §2.7).
#include "ice_field.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "ihi/error.hpp"
#include "ihi/random.hpp"  // standard_normal: the counter-based draws

namespace ihi {

const char* to_string(ice_interpolation i) noexcept {
    switch (i) {
        case ice_interpolation::bilinear:
            return "bilinear";
        case ice_interpolation::nearest:
            return "nearest";
    }
    return "?";
}

bool has_local_ice(const model_def& def) noexcept {
    return !def.ice_regions.empty() || !def.ice_grid.empty() || def.ice_random.enabled;
}

namespace {

// Largest number of random-field cells, padding for the kernel included (memory: 8 bytes each,
// twice, while drawing).
constexpr double max_random_cells = 1.6e7;

// A unit-variance Gaussian field on nx x ny cells of size c: white noise on the cells (and on a
// margin of M cells around them) convolved with the sampled Gaussian kernel
// a_m = exp(-2 (m c)^2 / l^2), |m| <= M = ceil(2 l / c), separable in x and y and normalised to
// sum a_m^2 = 1 per axis (so unit variance exactly). The continuous kernel is a Gaussian of
// standard deviation l / 2, whose self-convolution gives the correlation exp(-r^2 / l^2). The
// noise of cell (i, j), counted from the field's first cell (negative in the margin), is
// standard_normal(key, n(i, j)): a cell's value depends on the seed, the property and the cells
// around it only, not on the extent.
std::vector<double> gaussian_field(std::uint64_t key, std::size_t nx, std::size_t ny, double c, double l) {
    const long M = l > 0.0 ? static_cast<long>(std::ceil(2.0 * l / c)) : 0;
    std::vector<double> a(static_cast<std::size_t>(2 * M + 1));
    double s2 = 0.0;
    for (long m = -M; m <= M; ++m) {
        const double x = static_cast<double>(m) * c;
        a[static_cast<std::size_t>(m + M)] = l > 0.0 ? std::exp(-2.0 * x * x / (l * l)) : 1.0;
        s2 += a[static_cast<std::size_t>(m + M)] * a[static_cast<std::size_t>(m + M)];
    }
    for (double& v : a) v /= std::sqrt(s2);
    const std::size_t NX = nx + 2 * static_cast<std::size_t>(M), NY = ny + 2 * static_cast<std::size_t>(M);
    auto noise_key = [](long i, long j) {
        return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(i)) << 31) ^ static_cast<std::uint32_t>(j);
    };
    // Along x: rows of the padded field, columns of the field.
    std::vector<double> row(NX), tx(nx * NY);
    for (std::size_t J = 0; J < NY; ++J) {
        const long j = static_cast<long>(J) - M;
        for (std::size_t I = 0; I < NX; ++I)
            row[I] = random::standard_normal(key, noise_key(static_cast<long>(I) - M, j));
        for (std::size_t i = 0; i < nx; ++i) {
            double s = 0.0;
            for (std::size_t m = 0; m < a.size(); ++m) s += a[m] * row[i + m];
            tx[J * nx + i] = s;
        }
    }
    // Along y.
    std::vector<double> g(nx * ny);
    for (std::size_t j = 0; j < ny; ++j)
        for (std::size_t i = 0; i < nx; ++i) {
            double s = 0.0;
            for (std::size_t m = 0; m < a.size(); ++m) s += a[m] * tx[(j + m) * nx + i];
            g[j * nx + i] = s;
        }
    return g;
}

void check_property(const ice_random_property& p, const char* name) {
    auto bad = [&](const char* key, double v, const char* allowed) {
        throw error(errc::invalid_input,
                    fmt::format("model: ice_field.random.{}.{}: {:g} (allowed: {})", name, key, v, allowed));
    };
    if (!std::isfinite(p.mean) || p.mean < 0.0) bad("mean", p.mean, "> 0, or 0 for the value of [ice]");
    if (!std::isfinite(p.std_dev) || p.std_dev < 0.0) bad("std_dev", p.std_dev, ">= 0");
    if (!std::isfinite(p.correlation_length) || p.correlation_length < 0.0)
        bad("correlation_length_m", p.correlation_length, ">= 0 m");
}

}  // namespace

ice_grid_def make_random_ice_grid(const ice_random_field_def& f, const ice_def& background, double hull_scale) {
    const double c = f.cell_size;
    if (!std::isfinite(c) || c <= 0.0)
        throw error(errc::invalid_input, fmt::format("model: ice_field.random.cell_size_m: {:g} (allowed: > 0 m)", c));
    for (double v : {f.x_min, f.x_max, f.y_min, f.y_max})
        if (!std::isfinite(v)) throw error(errc::invalid_input, "model: ice_field.random.extent_m: not finite");
    if (!(f.x_max - f.x_min >= 2.0 * c) || !(f.y_max - f.y_min >= 2.0 * c))
        throw error(
            errc::invalid_input,
            fmt::format(
                "model: ice_field.random.extent_m: [{:g}, {:g}] x [{:g}, {:g}] m (allowed: at least two cells of "
                "{:g} m along x and y)",
                f.x_min, f.x_max, f.y_min, f.y_max, c));
    check_property(f.thickness, "thickness");
    check_property(f.flexural_strength, "flexural_strength");
    // Whole cells from (x_min, y_min) covering the extent (the last may reach beyond it).
    const double cx = std::ceil((f.x_max - f.x_min) / c - 1e-9), cy = std::ceil((f.y_max - f.y_min) / c - 1e-9);
    const double margin =
        2.0 * std::ceil(2.0 * std::max(f.thickness.correlation_length, f.flexural_strength.correlation_length) / c);
    if ((cx + margin) * (cy + margin) > max_random_cells)
        throw error(errc::invalid_input, fmt::format("model: ice_field.random: {:.3g} x {:.3g} cells of {:g} m with "
                                                     "the kernel's margin (allowed: up to {:g} "
                                                     "cells; a larger cell_size_m or a smaller extent)",
                                                     cx, cy, c, max_random_cells));
    const ice_def bg = complete_ice(background, hull_scale);
    ice_grid_def g;
    g.nx = static_cast<std::size_t>(cx);
    g.ny = static_cast<std::size_t>(cy);
    g.x0 = f.x_min + 0.5 * c;
    g.y0 = f.y_min + 0.5 * c;
    g.dx = g.dy = c;
    g.interpolation = f.interpolation;
    g.nodes.assign(g.nx * g.ny, background);
    // Lognormal of the property's mean mu and standard deviation sd: exp(m + s g) with
    // s^2 = ln(1 + (sd / mu)^2) and m = ln mu - s^2 / 2 (positive values, mean and standard
    // deviation exactly those asked for); sd = 0 is the mean itself, bit for bit.
    auto draw = [&](const ice_random_property& p, double base, std::uint64_t property, double ice_def::*field) {
        const double mu = p.mean > 0.0 ? p.mean : base;
        if (p.std_dev == 0.0) {
            if (p.mean > 0.0)
                for (ice_def& n : g.nodes) n.*field = mu;
            return;
        }
        const double s2 = std::log1p((p.std_dev / mu) * (p.std_dev / mu)), s = std::sqrt(s2),
                     m = std::log(mu) - 0.5 * s2;
        const std::vector<double> z = gaussian_field(2 * f.seed + property, g.nx, g.ny, c, p.correlation_length);
        for (std::size_t i = 0; i < z.size(); ++i) g.nodes[i].*field = std::exp(m + s * z[i]);
    };
    draw(f.thickness, bg.thickness, 0, &ice_def::thickness);
    draw(f.flexural_strength, bg.flexural_strength, 1, &ice_def::flexural_strength);
    return g;
}

namespace detail {

ice_grid_lookup::ice_grid_lookup(const ice_grid_def& g) : g_(&g) {
    if (g.interpolation == ice_interpolation::nearest) {
        node_constants_.reserve(g.nodes.size());
        for (const ice_def& n : g.nodes) node_constants_.push_back(forces::make_ice_constants(n));
    }
}

bool ice_grid_lookup::covers(const vec2& p) const noexcept {
    const double fx = (p.x - g_->x0) / g_->dx, fy = (p.y - g_->y0) / g_->dy;
    return fx >= -0.5 && fx <= static_cast<double>(g_->nx) - 0.5 && fy >= -0.5 &&
           fy <= static_cast<double>(g_->ny) - 0.5;
}

std::size_t ice_grid_lookup::nearest_node(const vec2& p) const noexcept {
    const double fx = (p.x - g_->x0) / g_->dx, fy = (p.y - g_->y0) / g_->dy;
    const auto i = static_cast<std::size_t>(std::clamp(std::floor(fx + 0.5), 0.0, static_cast<double>(g_->nx - 1)));
    const auto j = static_cast<std::size_t>(std::clamp(std::floor(fy + 0.5), 0.0, static_cast<double>(g_->ny - 1)));
    return j * g_->nx + i;
}

const forces::ice_constants* ice_grid_lookup::constants_at(const vec2& p, forces::ice_constants& scratch) const {
    if (g_->interpolation == ice_interpolation::nearest) return &node_constants_[nearest_node(p)];
    scratch = forces::make_ice_constants(ice_at(p));
    return &scratch;
}

ice_def ice_grid_lookup::ice_at(const vec2& p) const {
    if (g_->interpolation == ice_interpolation::nearest) return g_->nodes[nearest_node(p)];
    // Bilinear, constant beyond the outer nodes; a + t (b - a) is a exactly where b = a, so a
    // grid of one ice everywhere is that ice bit for bit.
    const double u = std::clamp((p.x - g_->x0) / g_->dx, 0.0, static_cast<double>(g_->nx - 1));
    const double v = std::clamp((p.y - g_->y0) / g_->dy, 0.0, static_cast<double>(g_->ny - 1));
    const std::size_t i = std::min(static_cast<std::size_t>(u), g_->nx - 2),
                      j = std::min(static_cast<std::size_t>(v), g_->ny - 2);
    const double tu = u - static_cast<double>(i), tv = v - static_cast<double>(j);
    const ice_def& a = g_->nodes[j * g_->nx + i];
    const ice_def& b = g_->nodes[j * g_->nx + i + 1];
    const ice_def& c = g_->nodes[(j + 1) * g_->nx + i];
    const ice_def& d = g_->nodes[(j + 1) * g_->nx + i + 1];
    auto lerp = [](double x, double y, double t) { return x + t * (y - x); };
    auto at = [&](double ice_def::*f) { return lerp(lerp(a.*f, b.*f, tu), lerp(c.*f, d.*f, tu), tv); };
    ice_def out = a;
    out.thickness = at(&ice_def::thickness);
    out.flexural_strength = at(&ice_def::flexural_strength);
    out.crushing_strength = at(&ice_def::crushing_strength);
    out.shear_strength = at(&ice_def::shear_strength);
    out.elastic_modulus = at(&ice_def::elastic_modulus);
    out.poisson = at(&ice_def::poisson);
    out.density = at(&ice_def::density);
    out.water_density = at(&ice_def::water_density);
    out.friction = at(&ice_def::friction);
    return out;
}

}  // namespace detail
}  // namespace ihi
