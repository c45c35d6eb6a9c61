// Measured-data files for `ihi validate` (ihi/validation.hpp, validation/README.md).
#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "ihi/error.hpp"
#include "ihi/validation.hpp"
#include "io/toml_reader.hpp"

namespace ihi {
namespace {

struct unit_factor {
    const char* unit;
    double to_si;
};

const std::vector<unit_factor>& units_of(const std::string& q) {
    static const std::vector<unit_factor> force{{"N", 1.0}, {"kN", 1e3}, {"MN", 1e6}};
    static const std::vector<unit_factor> moment{{"N*m", 1.0}, {"N m", 1.0}, {"Nm", 1.0}, {"kN*m", 1e3}, {"kN m", 1e3}, {"kNm", 1e3},
                                                 {"MN*m", 1e6}, {"MNm", 1e6}};
    static const std::vector<unit_factor> length{{"m", 1.0}, {"cm", 1e-2}, {"mm", 1e-3}};
    static const std::vector<unit_factor> none{};
    if (q == "X" || q == "Y") return force;
    if (q == "N") return moment;
    if (q == "channel_width") return length;
    return none;
}

std::string allowed_units(const std::string& q) {
    std::string s;
    for (const auto& u : units_of(q)) s += (s.empty() ? "" : ", ") + std::string(u.unit);
    return s;
}

std::string trim(const std::string& s) {
    const auto a = s.find_first_not_of(" \t\r");
    if (a == std::string::npos) return "";
    const auto b = s.find_last_not_of(" \t\r");
    return s.substr(a, b - a + 1);
}

// Splits a CSV line; fields may be double-quoted ("" inside quotes is a quote).
std::vector<std::string> split_csv(const std::string& line) {
    std::vector<std::string> out;
    std::string cur;
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        if (quoted) {
            if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
                cur += '"';
                ++i;
            } else if (c == '"') {
                quoted = false;
            } else {
                cur += c;
            }
        } else if (c == '"') {
            quoted = true;
        } else if (c == ',') {
            out.push_back(trim(cur));
            cur.clear();
        } else {
            cur += c;
        }
    }
    out.push_back(trim(cur));
    return out;
}

}  // namespace

std::vector<std::string> split_csv_fields(const std::string& line) { return split_csv(line); }

const std::vector<std::pair<std::string, std::string>>& measured_quantities() {
    static const std::vector<std::pair<std::string, std::string>> q{
        {"X", "N"}, {"Y", "N"}, {"N", "N*m"}, {"channel_width", "m"}};
    return q;
}

double default_tolerance(const std::string& quantity) {
    if (quantity == "X") return 0.15;
    if (quantity == "Y" || quantity == "N") return 0.25;
    if (quantity == "channel_width") return 0.10;
    throw error(errc::invalid_input, "unknown quantity '" + quantity + "'");
}

double to_si(const std::string& quantity, const std::string& unit, double value) {
    for (const auto& u : units_of(quantity))
        if (unit == u.unit) return value * u.to_si;
    throw error(errc::invalid_input,
                fmt::format("unit '{}' does not fit quantity {} (allowed: {})", unit, quantity, allowed_units(quantity)));
}

std::vector<measured_value> load_measured(const std::string& path, const std::vector<std::string>& known_cases) {
    std::ifstream in(path);
    if (!in) throw error(errc::invalid_input, io::cannot_open(path, "cannot open the measured-data file"));
    const std::set<std::string> known(known_cases.begin(), known_cases.end());
    std::string line;
    int n = 0;
    auto fail = [&](const std::string& field, const std::string& what) {
        error_site at;
        at.file = path;
        at.line = n;
        at.key = field;
        at.problem = what;
        throw error(errc::invalid_input, fmt::format("{}:{}: {}: {}", path, n, field, what), at);
    };
    if (!std::getline(in, line)) {
        n = 1;
        fail("header", "empty file (expected: case_id,quantity,value,unit,uncertainty,source[,tolerance_pct])");
    }
    n = 1;
    const std::vector<std::string> head = split_csv(line);
    const std::vector<std::string> want{"case_id", "quantity", "value", "unit", "uncertainty", "source"};
    const bool has_tol = head.size() == 7 && head[6] == "tolerance_pct";
    if (!(head.size() == 6 || has_tol) || !std::equal(want.begin(), want.end(), head.begin()))
        fail("header", "'" + trim(line) + "' (expected: case_id,quantity,value,unit,uncertainty,source[,tolerance_pct])");
    std::vector<measured_value> out;
    std::set<std::pair<std::string, std::string>> seen;
    std::string known_list;
    for (const auto& k : known_cases) known_list += (known_list.empty() ? "" : ", ") + k;
    std::string quantity_list;
    for (const auto& q : measured_quantities()) quantity_list += (quantity_list.empty() ? "" : ", ") + q.first;
    auto number = [&](const std::string& field, const std::string& text, double& v) {
        std::size_t used = 0;
        try {
            v = std::stod(text, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used != text.size() || !std::isfinite(v)) fail(field, "'" + text + "' is not a finite number");
    };
    while (std::getline(in, line)) {
        ++n;
        if (trim(line).empty() || trim(line)[0] == '#') continue;
        const std::vector<std::string> f = split_csv(line);
        if (f.size() != head.size())
            fail("row", fmt::format("{} fields, expected {} ({})", f.size(), head.size(), trim(line)));
        measured_value m;
        m.line = n;
        m.case_id = f[0];
        m.quantity = f[1];
        if (!known.count(m.case_id)) fail("case_id", "unknown case '" + m.case_id + "' (allowed: " + known_list + ")");
        if (units_of(m.quantity).empty()) fail("quantity", "unknown quantity '" + m.quantity + "' (allowed: " + quantity_list + ")");
        if (f[2].empty()) continue;  // the template's empty rows
        m.unit = f[3];
        double v = 0.0;
        number("value", f[2], v);
        try {
            m.value = to_si(m.quantity, m.unit, v);
        } catch (const error& e) {
            fail("unit", e.what());
        }
        if (!f[4].empty()) {
            double u = 0.0;
            number("uncertainty", f[4], u);
            if (u < 0.0) fail("uncertainty", fmt::format("{:g} is negative (allowed: >= 0, same unit as value)", u));
            m.uncertainty = to_si(m.quantity, m.unit, u);
        }
        m.source = f[5];
        m.tolerance = default_tolerance(m.quantity);
        if (has_tol && !f[6].empty()) {
            double t = 0.0;
            number("tolerance_pct", f[6], t);
            if (!(t > 0.0 && t <= 100.0)) fail("tolerance_pct", fmt::format("{:g} is out of range (allowed: (0, 100])", t));
            m.tolerance = t / 100.0;
        }
        if (!seen.insert({m.case_id, m.quantity}).second)
            fail("case_id", "'" + m.case_id + "' " + m.quantity + " is given twice");
        out.push_back(std::move(m));
    }
    return out;
}

double predicted_value(const run_result& r, const std::string& quantity) {
    if (quantity == "X") return r.total.X.mean;
    if (quantity == "Y") return r.total.Y.mean;
    if (quantity == "N") return r.total.N.mean;
    if (quantity == "channel_width") return r.channel_width_mean;
    throw error(errc::invalid_input, "unknown quantity '" + quantity + "'");
}

comparison compare(const measured_value& m, double predicted) {
    comparison c;
    c.measured = m;
    c.predicted = predicted;
    c.error = predicted - m.value;
    c.relative_error = m.value != 0.0 ? c.error / std::abs(m.value) : 0.0;
    c.allowed = m.tolerance * std::abs(m.value) + m.uncertainty;
    c.inside = std::abs(c.error) <= c.allowed;
    return c;
}

}  // namespace ihi
