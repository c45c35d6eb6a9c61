// `ihi validate --samples N --seed S [--uncertainty FILE]`: every matrix case run N more times
// with its inputs drawn from their uncertainties (validation/README.md, "Uncertainty bands"),
// the P5 / P50 / P95 of every load, and the band a measured value is judged against.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "ihi/random.hpp"
#include "options_file.hpp"
#include "validate_sections.hpp"

namespace ihi::cli::validate {

namespace {

[[noreturn]] void bad(const std::string& what) { throw ihi::error(ihi::errc::invalid_input, what); }

// SplitMix64 (ihi/random.hpp) as a counter-based generator: each draw is a function of
// (seed, case, sample, input, draw) only, so it does not depend on threads, shards or order.
constexpr std::uint64_t mix(std::uint64_t z) { return ihi::random::splitmix64(z); }

std::uint64_t hash_id(const std::string& id) {
    std::uint64_t h = 14695981039346656037ull;  // FNV-1a
    for (const unsigned char c : id) {
        h ^= c;
        h *= 1099511628211ull;
    }
    return h;
}

// Uniform on (0, 1): 53 random bits, never 0 (the normal's logarithm).
double unit(std::uint64_t seed, const std::string& case_id, int sample, int input, int draw) {
    const std::uint64_t z = mix(mix(mix(seed ^ hash_id(case_id)) + static_cast<std::uint64_t>(sample)) +
                                static_cast<std::uint64_t>(4 * input + draw));
    return (static_cast<double>(z >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

double draw(const input_distribution& d, std::uint64_t seed, const std::string& case_id, int sample, int input) {
    switch (d.type) {
        case input_distribution::kind::none: return d.a;
        case input_distribution::kind::uniform: return d.a + (d.b - d.a) * unit(seed, case_id, sample, input, 0);
        case input_distribution::kind::normal: {
            // Box-Muller, the cosine branch.
            const double u1 = unit(seed, case_id, sample, input, 0), u2 = unit(seed, case_id, sample, input, 1);
            return d.a + d.b * std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
        }
    }
    return d.a;
}

struct input_rule {
    const char* key;
    const char* applies;  // how the drawn value is used (for messages)
    double lo, hi;        // allowed range of min/max/mean
    double sd_max;        // allowed range of sd: [0, sd_max]
};

// thickness: a factor on the nominal; flexural_strength: the value [Pa]; friction: a factor on
// the nominal; drift_deg: an offset [deg] added to the commanded drift.
const input_rule rules[] = {
    {"thickness", "factor on the nominal thickness", 0.5, 1.5, 0.1},
    {"flexural_strength", "flexural strength [Pa]", 1.0, 2e6, 2e5},
    {"friction", "factor on the nominal friction", 0.0, 10.0, 1.0},
    {"drift_deg", "offset added to the commanded drift [deg]", -10.0, 10.0, 3.0},
};

input_distribution& slot(uncertainty_def& u, int i) {
    return i == 0 ? u.thickness : i == 1 ? u.flexural_strength : i == 2 ? u.friction : u.drift_deg;
}

std::string where(const std::string& path, const toml::node& n) {
    const auto& s = n.source();
    return fmt::format("{}:{}:{}", path, s.begin.line, s.begin.column);
}

// The nearest-rank percentile (rank ceil(q n)), as the run statistics' p95.
double percentile(std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    const auto n = v.size();
    std::size_t rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(n) - 1e-9));
    rank = std::min(std::max<std::size_t>(rank, 1), n);
    return v[rank - 1];
}

double param_of(const ihi::scenario& s, const std::string& key) {
    for (const auto& [k, v] : s.manoeuvre->parameters())
        if (k == key) return v;
    return 0.0;
}

}  // namespace

uncertainty_def default_uncertainty() {
    uncertainty_def u;
    u.thickness = {input_distribution::kind::normal, 1.0, 0.025};
    u.flexural_strength = {input_distribution::kind::uniform, 31.5e3, 35e3};
    u.friction = {input_distribution::kind::uniform, 0.5, 2.0};
    u.drift_deg = {input_distribution::kind::uniform, -3.8, 3.8};
    return u;
}

uncertainty_def load_uncertainty(const std::string& path) {
    uncertainty_def u = default_uncertainty();
    if (path.empty()) return u;
    toml::table root;
    try {
        root = toml::parse_file(path);
    } catch (const toml::parse_error& e) {
        bad(fmt::format("{}:{}:{}: {}", path, e.source().begin.line, e.source().begin.column, e.description()));
    }
    std::string allowed;
    for (const auto& r : rules) allowed += (allowed.empty() ? "" : ", ") + std::string(r.key);
    for (const auto& [k, node] : root) {
        int i = -1;
        for (int j = 0; j < 4; ++j)
            if (k.str() == rules[j].key) i = j;
        if (i < 0) bad(fmt::format("{}: {}: unknown input (allowed: {})", where(path, node), k.str(), allowed));
        const input_rule& r = rules[i];
        const toml::table* t = node.as_table();
        if (!t) bad(fmt::format("{}: {}: expected a table [{}]", where(path, node), r.key, r.key));
        const auto dist = (*t)["distribution"].value<std::string>();
        if (!dist) bad(fmt::format("{}: {}.distribution: missing or not a string (allowed: \"normal\", \"uniform\", \"none\")", where(path, node), r.key));
        input_distribution d;
        std::set<std::string> fields;
        if (*dist == "normal") {
            d.type = input_distribution::kind::normal;
            fields = {"distribution", "mean", "sd"};
        } else if (*dist == "uniform") {
            d.type = input_distribution::kind::uniform;
            fields = {"distribution", "min", "max"};
        } else if (*dist == "none") {
            d.type = input_distribution::kind::none;
            fields = {"distribution"};
        } else {
            bad(fmt::format("{}: {}.distribution: '{}' is not a distribution (allowed: \"normal\", \"uniform\", \"none\")",
                            where(path, *t->get("distribution")), r.key, *dist));
        }
        for (const auto& [f, fnode] : *t)
            if (!fields.count(std::string(f.str()))) {
                std::string list;
                for (const auto& x : fields) list += (list.empty() ? "" : ", ") + x;
                bad(fmt::format("{}: {}.{}: not a field of a {} distribution (allowed: {})", where(path, fnode), r.key, f.str(), *dist, list));
            }
        auto number = [&](const char* f, double lo, double hi) {
            const toml::node* n = t->get(f);
            if (!n) bad(fmt::format("{}: {}.{}: missing (a {} distribution needs {})", where(path, *t), r.key, f, *dist,
                                    d.type == input_distribution::kind::normal ? "mean and sd" : "min and max"));
            const auto v = n->value<double>();
            if (!v || !std::isfinite(*v)) bad(fmt::format("{}: {}.{}: expected a number", where(path, *n), r.key, f));
            if (!(*v >= lo && *v <= hi))
                bad(fmt::format("{}: {}.{}: {:g} is out of range (allowed: [{:g}, {:g}]; {} is the {})", where(path, *n), r.key, f, *v, lo,
                                hi, r.key, r.applies));
            return *v;
        };
        if (d.type == input_distribution::kind::normal) {
            d.a = number("mean", r.lo, r.hi);
            d.b = number("sd", 0.0, r.sd_max);
        } else if (d.type == input_distribution::kind::uniform) {
            d.a = number("min", r.lo, r.hi);
            d.b = number("max", r.lo, r.hi);
            if (d.b < d.a)
                bad(fmt::format("{}: {}.max: {:g} is below min {:g} (allowed: max >= min)", where(path, *t->get("max")), r.key, d.b, d.a));
        } else {
            d.a = i == 1 ? std::numeric_limits<double>::quiet_NaN() : (i == 3 ? 0.0 : 1.0);  // nominal
        }
        slot(u, i) = d;
    }
    return u;
}

sampled_inputs sample_inputs(const uncertainty_def& u, std::uint64_t seed, const std::string& case_id, int sample) {
    sampled_inputs s;
    s.thickness_factor = draw(u.thickness, seed, case_id, sample, 0);
    s.flexural_strength = draw(u.flexural_strength, seed, case_id, sample, 1);
    s.friction_factor = draw(u.friction, seed, case_id, sample, 2);
    s.drift_offset_deg = draw(u.drift_deg, seed, case_id, sample, 3);
    return s;
}

std::vector<job> sample_jobs(const validate_options& o, const matrix& mx, const uncertainty_def& u) {
    std::vector<job> out;
    if (o.samples <= 0) return out;
    std::vector<std::string> ids;
    for (const auto& j : mx.jobs)
        if (j.write_dir) ids.push_back(j.id);
    std::sort(ids.begin(), ids.end());
    for (const auto& id : ids) {
        const ihi::scenario& nominal = mx.base.at(id);
        for (int k = 0; k < o.samples; ++k) {
            const sampled_inputs x = sample_inputs(u, o.seed, id, k);
            job j{fmt::format("{}#{:04d}", id, k), nominal, false, {}, {}, {}, -1, {}};
            j.sample_of = id;
            j.sample = k;
            const ihi::ice_def ice = ihi::complete_ice(nominal.model.ice, nominal.model.hull.scale);
            // Only what is uncertain changes: a "none" input keeps the nominal value bit for bit.
            if (u.thickness.type != input_distribution::kind::none) j.sc.model.ice.thickness = ice.thickness * x.thickness_factor;
            if (u.flexural_strength.type != input_distribution::kind::none) j.sc.model.ice.flexural_strength = x.flexural_strength;
            if (u.friction.type != input_distribution::kind::none)
                j.sc.model.ice.friction = std::min(1.0, ice.friction * x.friction_factor);  // mu <= 1 (its allowed range)
            if (nominal.manoeuvre->type() == std::string("constant_radius") && u.drift_deg.type != input_distribution::kind::none) {
                // The commanded drift plus the error: the case file read again with drift_deg replaced.
                const double drift = ihi::units::rad_to_deg(param_of(nominal, "drift_rad")) + x.drift_offset_deg;
                auto overrides = ihi::cli::scenario_overrides(o.options_file, o.sets);
                overrides.emplace_back("manoeuvre.drift_deg", ihi::toml_number(drift));
                const ihi::model_def model = j.sc.model;
                j.sc = ihi::load_scenario(nominal.path, overrides);
                shorten_for_quick(o, j.sc);
                j.sc.model = model;
            }
            out.push_back(std::move(j));
        }
    }
    return out;
}

bands compute_bands(const std::vector<job>& jobs) {
    std::map<std::string, std::map<std::string, std::vector<double>>> values;
    for (const auto& j : jobs) {
        if (j.sample < 0) continue;
        auto& v = values[j.sample_of];
        const std::pair<const char*, const ihi::force_stats*> mods[] = {
            {"total", &j.r.total}, {"breaking", &j.r.breaking}, {"clearing", &j.r.clearing}, {"buoyancy", &j.r.buoyancy}};
        for (const auto& [m, f] : mods) {
            v[std::string(m) + ".X"].push_back(f->X.mean);
            v[std::string(m) + ".Y"].push_back(f->Y.mean);
            v[std::string(m) + ".N"].push_back(f->N.mean);
        }
        v["channel_width"].push_back(j.r.channel_width_mean);
    }
    bands out;
    for (const auto& [id, qs] : values) {
        case_band b;
        for (const auto& [q, v] : qs) {
            b.n = static_cast<int>(v.size());
            b.q[q] = {percentile(v, 0.05), percentile(v, 0.50), percentile(v, 0.95)};
        }
        out[id] = b;
    }
    return out;
}

const quantity_band* band_of(const bands& b, const std::string& case_id, const std::string& quantity) {
    const auto it = b.find(case_id);
    if (it == b.end()) return nullptr;
    const std::string key = quantity == "channel_width" ? quantity : "total." + quantity;
    const auto q = it->second.q.find(key);
    return q == it->second.q.end() ? nullptr : &q->second;
}

band_verdict judge_band(const quantity_band& b, const ihi::measured_value& m) {
    band_verdict v;
    v.lo = std::min(b.p5, b.p95) - m.uncertainty;
    v.hi = std::max(b.p5, b.p95) + m.uncertainty;
    v.inside = m.value >= v.lo && m.value <= v.hi;
    return v;
}

}  // namespace ihi::cli::validate
