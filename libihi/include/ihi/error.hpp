#pragma once
/// @file error.hpp  The one exception type of ihi and its error codes.
#include <stdexcept>
#include <string>

namespace ihi {

/// What kind of failure an ihi::error reports.
enum class errc {
    invalid_input = 1,   ///< bad user data: file, field or argument out of range (CLI exit code 2)
    geometry_error,      ///< degenerate or invalid polygon, failed Boolean operation
    simulation_error,    ///< non-finite state or loads; the simulation refuses further steps
    io_error,            ///< a file could not be read or written
    illegal_state,       ///< a call in the wrong order (e.g. step() on a poisoned simulation)
    interrupted,         ///< the caller asked the run to stop (e.g. SIGINT); nothing was written
};

/// Name of an error code, e.g. "invalid_input".
const char* to_string(errc code) noexcept;

/// Every failure inside ihi is thrown as this type. what() is one line, meant for the user:
/// for bad files it reads `FILE:LINE:COL: KEY: problem (allowed: ...)`.
class error : public std::runtime_error {
public:
    error(errc code, const std::string& message) : std::runtime_error(message), code_(code) {}
    errc code() const noexcept { return code_; }

private:
    errc code_;
};

}  // namespace ihi
