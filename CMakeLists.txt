cmake_minimum_required(VERSION 3.22)
project(ihi VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(IHI_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(IHI_BUILD_CLI "Build the ihi command-line tool" ${PROJECT_IS_TOP_LEVEL})
option(IHI_BUILD_BENCH "Build Google Benchmark micro-benchmarks" OFF)
option(IHI_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(IHI_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

include(cmake/IhiWarnings.cmake)

if(IHI_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(libihi)
if(IHI_BUILD_CLI)
  add_subdirectory(cli)
endif()
if(IHI_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
