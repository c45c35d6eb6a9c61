find_package(CLI11 CONFIG REQUIRED)
find_package(fmt CONFIG REQUIRED)
find_package(nlohmann_json 3.11 CONFIG REQUIRED)
find_package(tomlplusplus CONFIG REQUIRED)
add_executable(ihi_cli main.cpp bench.cpp validate.cpp validate_figures.cpp validate_report.cpp validate_shard.cpp validate_uncertainty.cpp validate_conditions.cpp calibrate.cpp options_file.cpp svg_plot.cpp hv.cpp data_path.cpp fmu.cpp fmu_documents.cpp zip_writer.cpp sweep.cpp case_progress.cpp hull_import.cpp naval.cpp)
set_target_properties(ihi_cli PROPERTIES OUTPUT_NAME ihi)
target_link_libraries(ihi_cli PRIVATE ihi::ihi CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json
                              tomlplusplus::tomlplusplus ihi_fmu_description)
if(TARGET ihi_fmu)
  add_dependencies(ihi_cli ihi_fmu)  # `ihi fmu` packages the binary built beside it
endif()
ihi_enable_warnings(ihi_cli)

# `cmake --install` puts the CLI in bin/ and its data (hulls, scenarios, examples) in share/ihi/,
# where the CLI looks for relative paths that are not found from the current directory.
include(GNUInstallDirs)
target_compile_definitions(ihi_cli PRIVATE IHI_INSTALL_DATADIR="${CMAKE_INSTALL_DATADIR}/ihi" IHI_INSTALL_BINDIR="${CMAKE_INSTALL_BINDIR}")
# The build tree's binary also finds the data of the source tree it was built from (not installed).
target_compile_definitions(ihi_cli PRIVATE IHI_SOURCE_TREE="${PROJECT_SOURCE_DIR}" IHI_BUILD_BINDIR="${CMAKE_CURRENT_BINARY_DIR}")
install(TARGETS ihi_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/hulls ${PROJECT_SOURCE_DIR}/validation ${PROJECT_SOURCE_DIR}/examples
        DESTINATION ${CMAKE_INSTALL_DATADIR}/ihi
        PATTERN "__pycache__" EXCLUDE PATTERN "*.pyc" EXCLUDE)
