find_package(CGAL 5.5 CONFIG REQUIRED)
find_package(tomlplusplus CONFIG REQUIRED)
find_package(nlohmann_json 3.11 CONFIG REQUIRED)
find_package(fmt CONFIG REQUIRED)
find_package(Threads REQUIRED)
# Eigen (header-only): the dynamics' mass-matrix solve and the calibration's least squares; only in
# .cpp files, never in a public header.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

configure_file(include/ihi/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/ihi/version.hpp @ONLY)

# CGAL is confined to two translation units (src/geometry/channel.cpp and, for the hull import,
# src/geometry/mesh_import.cpp); each is compiled as its own object library so that edits
# elsewhere never recompile them.
add_library(ihi_geometry OBJECT src/geometry/channel.cpp)
target_include_directories(ihi_geometry PRIVATE src include ${CMAKE_CURRENT_BINARY_DIR}/include)
target_link_libraries(ihi_geometry PRIVATE CGAL::CGAL)
target_compile_definitions(ihi_geometry PRIVATE CGAL_DISABLE_ROUNDING_MATH_CHECK)
ihi_enable_warnings(ihi_geometry)
# The hull import's CGAL part (mesh reading, manifold and self-intersection tests), likewise alone.
add_library(ihi_mesh_import OBJECT src/geometry/mesh_import.cpp)
target_include_directories(ihi_mesh_import PRIVATE src include ${CMAKE_CURRENT_BINARY_DIR}/include)
target_link_libraries(ihi_mesh_import PRIVATE CGAL::CGAL)
target_compile_definitions(ihi_mesh_import PRIVATE CGAL_DISABLE_ROUNDING_MATH_CHECK)
ihi_enable_warnings(ihi_mesh_import)

add_library(ihi STATIC
  $<TARGET_OBJECTS:ihi_geometry>
  $<TARGET_OBJECTS:ihi_mesh_import>
  src/error.cpp
  src/hull.cpp
  src/hull_generator.cpp
  src/hull_import.cpp
  src/hull_surface.cpp
  src/ice.cpp
  src/ice_drift.cpp
  src/ice_field.cpp
  src/model.cpp
  src/options.cpp
  src/simulation.cpp
  src/sim/channel_update.cpp
  src/sim/contacts.cpp
  src/sim/force_stages.cpp
  src/sim/integrator.cpp
  src/sim/simulation_state.cpp
  src/sim/warnings.cpp
  src/statistics.cpp
  src/series_statistics.cpp
  src/spectrum.cpp
  src/signal.cpp
  src/geometry/channel_index.cpp
  src/geometry/contact.cpp
  src/geometry/fast_union.cpp
  src/forces/ice_mechanics.cpp
  src/forces/contact_set.cpp
  src/forces/breaking.cpp
  src/forces/cusp.cpp
  src/forces/clearing.cpp
  src/forces/buoyancy.cpp
  src/forces/lindqvist.cpp
  src/motion/prescribed.cpp
  src/dynamics/mmg.cpp
  src/dynamics/control.cpp
  src/dynamics/indices.cpp
  src/dynamics/estimate.cpp
  src/calibration.cpp
  src/io/dynamics_io.cpp
  src/io/numeric_csv.cpp
  src/io/table_io.cpp
  src/io/toml_reader.cpp
  src/io/scenario.cpp
  src/io/hull_io.cpp
  src/io/run.cpp
  src/io/run_driver.cpp
  src/io/run_writers.cpp
  src/io/output_directory.cpp
  src/io/spill.cpp
  src/io/sweep.cpp
  src/io/validation.cpp
  src/io/mesh_io.cpp
  src/io/offsets_io.cpp
)
# Boost.Geometry's inlined code trips GCC's maybe-uninitialized analysis (false positives).
set_source_files_properties(src/geometry/fast_union.cpp PROPERTIES COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>")
add_library(ihi::ihi ALIAS ihi)
target_include_directories(ihi
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  PRIVATE src)
target_link_libraries(ihi PRIVATE CGAL::CGAL tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
                              fmt::fmt Threads::Threads Eigen3::Eigen)
target_compile_features(ihi PUBLIC cxx_std_17)
ihi_enable_warnings(ihi)

# The C ABI for simulators: a shared library exporting only the ihi_* functions.
add_library(ihi_c SHARED src/c_api.cpp)
add_library(ihi::ihi_c ALIAS ihi_c)
target_include_directories(ihi_c PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(ihi_c PRIVATE ihi)
set_target_properties(ihi_c PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
                                       VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
# Only ihi_* is exported: hidden visibility, static dependencies' symbols excluded, and a version
# script for what visibility cannot hide (e.g. libstdc++'s unique template objects).
target_link_options(ihi_c PRIVATE -Wl,--exclude-libs,ALL -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/src/ihi_c.map)
set_target_properties(ihi_c PROPERTIES LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/ihi_c.map)
ihi_enable_warnings(ihi_c)

# --- Installation: headers, libihi (static), libihi_c (shared) and a CMake package config, so a
# vendor can `find_package(ihi)` against the installed tree (tests/consumer).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
target_include_directories(ihi PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(ihi_c PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(ihi_c PROPERTIES INSTALL_RPATH "$ORIGIN")
# Two export sets: ihi::ihi_c (component `c`) needs nothing at build time but its header and the
# shared library (CGAL, toml++, fmt... are linked into it privately), so a pure C consumer needs
# no C++ development package; ihi::ihi (component `cxx`, static) needs its dependencies found.
install(TARGETS ihi EXPORT ihiTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS ihi_c EXPORT ihi_cTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT ihi_cTargets NAMESPACE ihi:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ihi)
install(DIRECTORY include/ihi DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/ihi/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ihi)
install(EXPORT ihiTargets NAMESPACE ihi:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ihi)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/ihiConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/ihiConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ihi)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/ihiConfigVersion.cmake VERSION ${PROJECT_VERSION}
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/ihiConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/ihiConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ihi)
