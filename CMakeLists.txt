# tileshade: a tile-based CPU rasteriser reimplementing a Direct3D 11 shader pipeline.
cmake_minimum_required(VERSION 3.25)
project(tileshade VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TILESHADE_NATIVE "Compile for this machine's instruction set (-march=native)" ON)
option(TILESHADE_BUILD_TESTS "Build the Catch2 tests" ON)
option(TILESHADE_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(TILESHADE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

include(GNUInstallDirs)

find_package(TBB REQUIRED)
find_package(glm REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tinyexr REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

# Warning and numeric policy for every target of ours. -ffp-contract=off keeps the
# scalar and SIMD builds of a shader bit-identical (no fused multiply-add). -O3 rather
# than -O2 stays exact (GCC reorders float arithmetic only under -ffast-math's flags;
# the bit-for-bit tests pass either way) and is faster on every benchmark scene but
# the blur's: 2 threads, alternated, B1 2.65 -> 2.52 ms, B2 F=16 0.79 -> 0.68, F=64
# 1.87 -> 1.67, B4 18.1 -> 17.1, B5 32.2 -> 31.7 (B3 0.56 -> 0.59). At -O3 GCC 12 reports
# false -Wrestrict overlaps in some "literal" + std::string expressions; those are
# written as append() chains.
# -fno-math-errno: sqrt and the other math builtins need not set errno, which nothing
# of ours reads; the values are the same. Without it GCC guards each scalar sqrt with
# a test and a libm call for negative inputs: B2's domain shader (one normalisation
# per vertex) at 2 threads 0.110 -> 0.061 ms, B2 F=64 1.67 -> 1.59 ms.
add_library(tileshade_policy INTERFACE)
set_target_properties(tileshade_policy PROPERTIES EXPORT_NAME policy)
target_compile_options(tileshade_policy INTERFACE
  -Wall -Wextra -ffp-contract=off -fno-math-errno
  $<$<CONFIG:Debug>:-O0 -g3 -fno-omit-frame-pointer>
  $<$<CONFIG:Release>:-O3>)
if(TILESHADE_NATIVE)
  target_compile_options(tileshade_policy INTERFACE -march=native)
endif()
if(TILESHADE_SANITIZE)
  # -O1 (after the policy's -O3, so it wins): with ASan + UBSan, GCC 12 compiles the
  # test files at -O2 in nearly twice the time (test_tess_pipeline.cpp 95 s -> 54 s),
  # which was most of CI's sanitizer part; -O1 is what ASan's documentation suggests.
  target_compile_options(tileshade_policy INTERFACE -O1 -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(tileshade_policy INTERFACE -fsanitize=address,undefined)
endif()

add_subdirectory(raster)
add_subdirectory(stages)
add_subdirectory(scene)
add_subdirectory(app)

if(TILESHADE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TILESHADE_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  else()
    message(STATUS "Google Benchmark not found: bench/ is skipped")
  endif()
endif()

# The installable library: raster/ and stages/ headers, the raster library and a
# CMake package, so another program can find_package(tileshade).
include(CMakePackageConfigHelpers)
install(TARGETS tileshade_raster tileshade_stages tileshade_policy EXPORT tileshadeTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY raster stages DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/tileshade
        FILES_MATCHING PATTERN "*.hpp")
install(EXPORT tileshadeTargets NAMESPACE tileshade:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tileshade)
configure_package_config_file(cmake/tileshadeConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/tileshadeConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tileshade)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/tileshadeConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/tileshadeConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/tileshadeConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tileshade)

# ThreadSanitizer build (.ci/sanitize.sh runs the parallel raster tests with it);
# not combinable with TILESHADE_SANITIZE.
option(TILESHADE_TSAN "Build with ThreadSanitizer" OFF)
if(TILESHADE_TSAN)
  target_compile_options(tileshade_policy INTERFACE -fsanitize=thread -fno-omit-frame-pointer -g)
  target_link_options(tileshade_policy INTERFACE -fsanitize=thread)
endif()
