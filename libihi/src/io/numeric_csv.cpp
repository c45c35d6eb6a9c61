#include "io/numeric_csv.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "ihi/error.hpp"
#include "io/toml_reader.hpp"

namespace ihi::io {

void csv_fail(const std::string& path, int line, const std::string& what) {
    error_site at;
    at.file = path;
    at.line = line;
    at.problem = what;
    throw error(errc::invalid_input, fmt::format("{}:{}: {}", path, line, what), at);
}

numeric_csv read_numeric_csv(const std::string& path, int columns, const std::string& empty_hint,
                             const std::function<void(const std::string&)>& check_header, std::size_t min_rows) {
    std::ifstream in(path);
    if (!in) throw error(errc::io_error, io::cannot_open(path));
    numeric_csv out;
    std::string line;
    if (!std::getline(in, line)) csv_fail(path, 1, "empty file (allowed: a header line " + empty_hint + ")");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    out.header = line;
    check_header(line);
    int ln = 1;
    while (std::getline(in, line)) {
        ++ln;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.empty()) continue;
        std::vector<double> v;
        std::stringstream ss(line);
        std::string cell;
        while (std::getline(ss, cell, ',')) {
            if (static_cast<int>(v.size()) >= columns) csv_fail(path, ln, fmt::format("more than {} columns", columns));
            char* end = nullptr;
            const double x = std::strtod(cell.c_str(), &end);
            if (end == cell.c_str() || *end != '\0') csv_fail(path, ln, fmt::format("column {}: '{}' is not a number", v.size() + 1, cell));
            if (!std::isfinite(x)) csv_fail(path, ln, fmt::format("column {}: not a finite number", v.size() + 1));
            v.push_back(x);
        }
        if (static_cast<int>(v.size()) != columns) csv_fail(path, ln, fmt::format("{} columns (allowed: {})", v.size(), columns));
        if (!out.rows.empty() && !(v[0] > out.rows.back()[0]))
            csv_fail(path, ln, fmt::format("t_s = {:g} is not after the previous row's {:g} (allowed: strictly increasing)", v[0], out.rows.back()[0]));
        out.rows.push_back(std::move(v));
        out.lines.push_back(ln);
    }
    out.last_line = ln;
    if (out.rows.size() < min_rows) csv_fail(path, ln, min_rows == 1 ? "no data rows" : fmt::format("fewer than {} data rows", min_rows));
    return out;
}

}  // namespace ihi::io
