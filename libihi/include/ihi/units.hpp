#pragma once
/// @file units.hpp  Conversions used only at the edges (files, flags). SI everywhere else.

namespace ihi::units {

constexpr double pi = 3.14159265358979323846;
/// Standard gravity [m/s^2].
constexpr double g = 9.80665;

constexpr double deg_to_rad(double deg) noexcept { return deg * pi / 180.0; }
constexpr double rad_to_deg(double rad) noexcept { return rad * 180.0 / pi; }
/// International knot: 1852 m per hour.
constexpr double kn_to_mps(double kn) noexcept { return kn * 1852.0 / 3600.0; }
constexpr double mps_to_kn(double mps) noexcept { return mps * 3600.0 / 1852.0; }

}  // namespace ihi::units
