#pragma once
/// @file hull_import.hpp  Hulls from real geometry: a surface mesh (STL, OBJ, OFF, PLY) or an
/// offsets table sliced at a draught and trim; the parametric hull as a closed surface mesh.
/// Frames and signs: CONVENTIONS.md ("Hull geometry import"); method: hulls/README.md.
#include <array>
#include <string>
#include <vector>

#include "ihi/hull.hpp"

namespace ihi {

/// How a hull is cut out of its source geometry. Lengths [m] of the source (before scaling),
/// angles [rad].
struct hull_import_options {
    /// Unit of the source's coordinates: "m" (default), "mm", "cm", "in" or "ft". The source is
    /// converted to metres first; every length below is then in metres.
    std::string units = "m";
    double draught = 0.0;      ///< water plane above the lowest point of the source, at x_ref [m]
    double trim = 0.0;         ///< trim angle, > 0 by the stern (bow up) [rad]
    double heel = 0.0;         ///< heel angle, > 0 starboard down [rad]
    double scale_ratio = 1.0;  ///< lambda: the hull written is the source / lambda [-]
    /// The source's own scale ratio (a tank model's mesh at model scale: its lambda, e.g. 21.8).
    /// The hull written has scale_ratio = source_scale_ratio x scale_ratio, which selects the ice
    /// and breaking-length defaults of its scale; the geometry is scaled by 1 / scale_ratio only.
    double source_scale_ratio = 1.0;
    double density = 1025.0;  ///< water density at the scale of the hull written [kg/m^3]
    int segments = 160;       ///< waterline segments per side in the hull written
    double band_height =
        0.0;  ///< half-height of the band the normals are averaged over [m of the source]; 0 = 1 % of L
    double gyration_radius_rel = 0.25;  ///< yaw radius of gyration / L for the inertia estimate [-]
    double yaw_inertia = 0.0;           ///< > 0: use this yaw inertia [kg m^2] instead of the estimate
    std::string name;                   ///< hull name; empty = the source file's stem
};

/// Metres per unit of a source's coordinates for `units` ("m" 1, "mm" 0.001, "cm" 0.01, "in"
/// 0.0254, "ft" 0.3048); throws ihi::error{errc::invalid_input} naming --units for any other.
double length_unit_m(const std::string& units);

/// Surface points and triangles (indices into points), in metres.
struct tri_surface {
    std::vector<std::array<double, 3>> points;
    std::vector<std::array<std::size_t, 3>> triangles;
};

/// One transverse section of the source at `x` (hull frame of the result): segments on the
/// starboard side (y >= 0), y starboard, z up from the keel [m at the result's scale].
struct hull_section {
    double x = 0.0;
    std::vector<std::array<double, 4>> segments;  ///< (y0, z0, y1, z1)
};

/// What an import computed besides the hull file's contents (SI, result scale; hull frame:
/// origin at the centre of buoyancy, x forward, y starboard; z up from the water plane).
struct hull_import_result {
    hull_def hull;
    double lcg = 0.0;                   ///< x of the centre of buoyancy in the source's (level) x [m]
    double volume = 0.0;                ///< submerged volume [m^3]
    double centre_of_buoyancy_y = 0.0;  ///< [m], starboard positive
    double centre_of_buoyancy_z = 0.0;  ///< [m] below the water plane is negative
    double waterplane_area = 0.0;       ///< [m^2]
    double stem_angle = 0.0;            ///< phi at the stem: slope of the stem line from the horizontal [rad]
    double entrance_angle = 0.0;        ///< alpha at the stem: waterline half-angle [rad]
    double stern_angle = 0.0;    ///< slope of the stern (transom) line at the centreline from the horizontal [rad]
    double source_length = 0.0;  ///< longitudinal extent of the whole source [m, source scale]
    double band_height = 0.0;    ///< the band half-height used [m, source scale]
    std::size_t triangles = 0;   ///< triangles of the source surface
    std::vector<std::string> warnings;   ///< e.g. units that look wrong
    std::vector<hull_section> sections;  ///< body plan (filled on request)
};

/// Reads a hull surface mesh and cuts the hull out of it. Throws ihi::error{invalid_input} naming
/// the file and the problem (not watertight below the waterline, non-manifold, self-intersecting,
/// degenerate faces, no or several waterline loops); nothing is written.
hull_import_result import_hull_mesh(const std::string& path, const hull_import_options& o, int body_plan_stations = 0);

/// Reads an offsets table (CSV: long `station_x_m,z_m,half_breadth_m` or wide, hulls/README.md),
/// builds the interpolated surface and cuts the hull out of it like import_hull_mesh.
hull_import_result import_hull_offsets(const std::string& path, const hull_import_options& o,
                                       int body_plan_stations = 0);

/// The closed surface of an offsets table (used by import_hull_offsets; exposed for tests).
tri_surface offsets_surface(const std::string& path);

/// The same cut applied to a surface built in code (tests). `where` names it in messages.
hull_import_result import_hull_surface(const tri_surface& s, const std::string& where, const hull_import_options& o,
                                       int body_plan_stations = 0);

/// A closed surface of the parametric hull (hulls/README.md, "Surface mesh of the parametric
/// hull"), at the scale `p.scale`: x forward from the transom at the waterline, y to port, z up
/// from the keel. `points_per_side` points on each level, `levels_below` levels from the keel to
/// the waterline (half as many again above it, to the deck at 1.5 T).
tri_surface parametric_hull_surface(const hull_params& p, int points_per_side = 200, int levels_below = 12);

/// Writes a surface as binary STL (complete or not at all). Throws io_error.
void write_stl(const tri_surface& s, const std::string& path, const std::string& header = "ihi");

/// SHA-256 of a file's bytes, lower-case hex. Throws io_error if unreadable.
std::string file_sha256(const std::string& path);

}  // namespace ihi
