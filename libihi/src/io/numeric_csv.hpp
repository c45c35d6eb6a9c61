#pragma once
// Small numeric CSV tables (motion tables, control tables): one header line, then rows of
// finite numbers with strictly increasing times in the first column.
#include <functional>
#include <string>
#include <vector>

namespace ihi::io {

struct numeric_csv {
    std::string header;                     ///< the first line (without a trailing CR)
    std::vector<std::vector<double>> rows;  ///< data rows, `columns` numbers each
    std::vector<int> lines;                 ///< the file line of each row
    int last_line = 1;                      ///< number of the last line read
};

/// Throws ihi::error{invalid_input} as "FILE:LINE: what".
[[noreturn]] void csv_fail(const std::string& path, int line, const std::string& what);

/// Reads `path`. `check_header` is called with the header line before any row is read and
/// throws (csv_fail(path, 1, ...)) for a header it does not accept. Blank lines are skipped.
/// Errors name the file and line: unreadable file (io_error), empty file (`empty_hint` says what
/// the header should be), a cell that is not a finite number, a wrong column count, a time not
/// after the previous row's, fewer than `min_rows` data rows.
numeric_csv read_numeric_csv(const std::string& path, int columns, const std::string& empty_hint,
                             const std::function<void(const std::string&)>& check_header, std::size_t min_rows = 2);

}  // namespace ihi::io
