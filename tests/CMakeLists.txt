find_package(GTest CONFIG REQUIRED)
find_package(CGAL CONFIG REQUIRED)
find_package(fmt CONFIG REQUIRED)
include(GoogleTest)

# Tests reach internals through libihi/src (docs/architecture.md §7: the tree mirrors libihi/src).
# Per-test timeouts: a hang is reported in minutes (unit 2 min, integration 10 min: generous for the
# sanitizer build, which runs the same tests several times slower), the soak and long tests in 30.
# Temporary files: the tests of an executable get TMPDIR = a directory of the executable's own under
# this build tree (std::filesystem::temp_directory_path() follows TMPDIR), so two build trees never
# share a file name; in it each test writes into a folder of its own, ihi::test::test_dir()
# (tests/support.hpp: the test's name and process id), so the tests of ctest -j never do either.
set(IHI_TEST_TMP_ROOT ${CMAKE_CURRENT_BINARY_DIR}/tmp)
function(ihi_add_test_executable name label)
  set(timeout 600)
  if(label STREQUAL "unit")
    set(timeout 120)
  elseif(label STREQUAL "soak" OR label STREQUAL "long")
    set(timeout 1800)
  endif()
  # Every GoogleTest executable fails a test whose simulations raise an undeclared warning
  # (warning_listener.cpp).
  add_executable(${name} ${ARGN} ${CMAKE_CURRENT_SOURCE_DIR}/warning_listener.cpp)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/libihi/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ihi::ihi GTest::gtest_main fmt::fmt)
  target_compile_definitions(${name} PRIVATE
    IHI_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    IHI_CLI_PATH="$<TARGET_FILE:ihi_cli>")
  ihi_enable_warnings(${name})
  file(MAKE_DIRECTORY ${IHI_TEST_TMP_ROOT}/${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label} TIMEOUT ${timeout}
                       ENVIRONMENT "TMPDIR=${IHI_TEST_TMP_ROOT}/${name}")
endfunction()

ihi_add_test_executable(ihi_unit_tests unit
  forces/ice_mechanics_test.cpp
  forces/breaking_test.cpp
  forces/clearing_test.cpp
  forces/buoyancy_test.cpp
  forces/lindqvist_test.cpp
  forces/modules_test.cpp
  forces/cusp_test.cpp
  geometry/contact_test.cpp
  geometry/channel_test.cpp
  motion/prescribed_test.cpp
  motion/manoeuvres_test.cpp
  hull_test.cpp
  hull_import_test.cpp
  io/input_errors_test.cpp
  io/measured_test.cpp
  io/sweep_test.cpp
  statistics_test.cpp
  dynamics/mmg_test.cpp
  dynamics/estimate_test.cpp
  calibration_test.cpp
  internal_assert_test.cpp
)
ihi_add_test_executable(ihi_integration_tests integration
  simulation_test.cpp
  scaling_test.cpp
  convergence_test.cpp
  cusp_cycle_run_test.cpp
  golden_test.cpp
  ice_field_test.cpp
  presawn_test.cpp
  dynamics/free_manoeuvre_test.cpp
  manoeuvre_runs_test.cpp
  cli_test.cpp
  faults_test.cpp
  hull_import_run_test.cpp
  io/run_directory_test.cpp
  io/options_table_test.cpp
  io/sweep_run_test.cpp
  # The C ABI compiled in, so that a test reaches the same library copy as its fault hook.
  ${PROJECT_SOURCE_DIR}/libihi/src/c_api.cpp
)
add_dependencies(ihi_integration_tests ihi_cli)
find_package(nlohmann_json 3.11 CONFIG REQUIRED)
target_link_libraries(ihi_integration_tests PRIVATE nlohmann_json::nlohmann_json)  # reads summary.json
# Peak heap of whole runs (a counting global operator new: its own executable).
ihi_add_test_executable(ihi_memory_tests integration io/run_memory_test.cpp)

# Long runs, not in the default `ctest -L 'unit|integration'`.
ihi_add_test_executable(ihi_soak_tests soak soak_test.cpp)
# Seed-averaged convergence of the cusp cycle in the R = 10 m turn (ctest -L long; ~4 min).
ihi_add_test_executable(ihi_long_tests long cusp_convergence_long_test.cpp)

# The C ABI, tested from C against the shared library.
add_executable(ihi_c_api_test c_api_test.c)
target_link_libraries(ihi_c_api_test PRIVATE ihi::ihi_c m)
target_compile_definitions(ihi_c_api_test PRIVATE IHI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(ihi_c_api_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
add_test(NAME c_api COMMAND ihi_c_api_test)
set_tests_properties(c_api PROPERTIES LABELS "integration;c_api")

# The validation report in a real browser (headless Chromium); run by .ci/run.
add_test(NAME validation_report_in_browser
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/validation/browser_test.sh $<TARGET_FILE:ihi_cli> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/validation_browser)
set_tests_properties(validation_report_in_browser PROPERTIES LABELS validation TIMEOUT 600)

# A vendor's view: build a tiny project against the installed tree (find_package) — default run —
# and with add_subdirectory (rebuilds libihi: label consumer, run by .ci/run).
add_test(NAME consumer_find_package
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh find_package ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/consumer_find_package)
set_tests_properties(consumer_find_package PROPERTIES LABELS "integration;consumer" TIMEOUT 600)
if(IHI_SANITIZE)
  # The installed libihi is instrumented: the consumer must be built with the same sanitizers.
  set_tests_properties(consumer_find_package PROPERTIES ENVIRONMENT
                       "IHI_CONSUMER_FLAGS=-fsanitize=address,undefined -fno-sanitize=vptr")
endif()
add_test(NAME consumer_add_subdirectory
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh add_subdirectory - ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/consumer_add_subdirectory)
set_tests_properties(consumer_add_subdirectory PROPERTIES LABELS consumer TIMEOUT 1800)

# examples/host_loop.c: a 50 Hz host with a rudder change mid-run, built and run by the tests;
# the check script asserts the track turns to starboard, then back to port.
add_executable(ihi_host_loop ${PROJECT_SOURCE_DIR}/examples/host_loop.c)
target_link_libraries(ihi_host_loop PRIVATE ihi::ihi_c m)
target_compile_definitions(ihi_host_loop PRIVATE IHI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(ihi_host_loop PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON)
add_test(NAME example_host_loop
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:ihi_host_loop> -P ${CMAKE_CURRENT_SOURCE_DIR}/host_loop_check.cmake)
set_tests_properties(example_host_loop PROPERTIES LABELS "integration;c_api")

# The FMI 2.0 FMUs: packaged by `ihi fmu` (with archive, XML, dependency and export checks), then
# driven from C through dlopen() by a minimal master (tests/fmu/fmu_importer.c).
if(TARGET ihi_fmu)
  find_package(Threads REQUIRED)
  set(_fmu_out ${CMAKE_CURRENT_BINARY_DIR}/fmu)
  # The FMI 2.0 XML schema is not part of the project: point this at a folder holding
  # fmi2ModelDescription.xsd and the files it includes, and fmu_package validates each
  # modelDescription.xml against it (without it, modelDescription.xml is checked for well-formedness).
  set(IHI_FMI2_SCHEMA_DIR "" CACHE PATH "Folder with the FMI 2.0 schema (fmi2ModelDescription.xsd ...) for the FMU test")
  add_test(NAME fmu_package
           COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:ihi_cli> -DBIN=$<TARGET_FILE:ihi_fmu> -DSRC=${PROJECT_SOURCE_DIR}
                   -DOUT=${_fmu_out} -DSANITIZE=${IHI_SANITIZE} -DFMI2_SCHEMA_DIR=${IHI_FMI2_SCHEMA_DIR}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/fmu/package_fmus.cmake)
  set_tests_properties(fmu_package PROPERTIES LABELS "integration;fmu" FIXTURES_SETUP fmu_files TIMEOUT 600)
  add_executable(ihi_fmu_importer fmu/fmu_importer.c)
  target_include_directories(ihi_fmu_importer PRIVATE ${PROJECT_SOURCE_DIR}/fmu)
  target_link_libraries(ihi_fmu_importer PRIVATE ihi::ihi_c m ${CMAKE_DL_LIBS} Threads::Threads)
  set_target_properties(ihi_fmu_importer PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
  add_dependencies(ihi_fmu_importer ihi_fmu ihi_cli)
  set(_zz ${PROJECT_SOURCE_DIR}/validation/kvlcc2/zigzag_10_10_stbd.toml)
  set(_fmu_tests
      "host_turn|host-turn ${_fmu_out}/host ${PROJECT_SOURCE_DIR}/validation/terry_fox/turn_r10_v030.toml"
      "free_zigzag|free-zigzag ${_fmu_out}/free ${_zz} ${_fmu_out}/zigzag_run 10 10"
      "host_state|state ${_fmu_out}/host" "free_state|state ${_fmu_out}/free" "free_ice_state|state ${_fmu_out}/free_ice"
      "host_description|description ${_fmu_out}/host" "free_description|description ${_fmu_out}/free"
      "free_ice_description|description ${_fmu_out}/free_ice"
      "host_misuse|misuse ${_fmu_out}/host ${_fmu_out}/broken_host" "free_misuse|misuse ${_fmu_out}/free ${_fmu_out}/broken_free"
      "host_threads|threads ${_fmu_out}/host" "free_threads|threads ${_fmu_out}/free")
  foreach(_t IN LISTS _fmu_tests)
    string(REPLACE "|" ";" _t "${_t}")
    list(GET _t 0 _name)
    list(GET _t 1 _args)
    separate_arguments(_args UNIX_COMMAND "${_args}")
    add_test(NAME fmu_${_name} COMMAND ihi_fmu_importer ${_args})
    set_tests_properties(fmu_${_name} PROPERTIES LABELS "integration;fmu" FIXTURES_REQUIRED fmu_files TIMEOUT 600)
  endforeach()
endif()
