# app/: the tileshade command line (CLI11) and, when SDL2 is found, the live viewer.
# tileshade_cli holds everything but main() so tests drive the CLI in-process.
add_library(tileshade_cli STATIC cli.cpp frame_job.cpp study.cpp trace_report.cpp)
target_include_directories(tileshade_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tileshade_cli PUBLIC tileshade_scene PRIVATE CLI11::CLI11)
# What `tileshade info` reports. TARGET_EXISTS is evaluated at generate time, so it
# sees bench/ and tests/ targets defined after this directory.
target_compile_definitions(tileshade_cli PRIVATE
  TILESHADE_VERSION="${PROJECT_VERSION}"
  TILESHADE_BUILD_TYPE="$<IF:$<BOOL:${CMAKE_BUILD_TYPE}>,${CMAKE_BUILD_TYPE},multi-config>"
  TILESHADE_HAVE_BENCH=$<TARGET_EXISTS:bench_raster>
  TILESHADE_HAVE_TESTS=$<TARGET_EXISTS:tileshade_tests>)

find_package(SDL2 QUIET)
if(SDL2_FOUND)
  message(STATUS "SDL2 found: building the live viewer (tileshade view)")
  target_sources(tileshade_cli PRIVATE viewer.cpp)
  target_link_libraries(tileshade_cli PRIVATE SDL2::SDL2)
  target_compile_definitions(tileshade_cli PUBLIC TILESHADE_HAVE_VIEWER=1)
else()
  message(STATUS "SDL2 not found: the live viewer is not built (Debian: libsdl2-dev)")
  target_sources(tileshade_cli PRIVATE viewer_none.cpp)
  target_compile_definitions(tileshade_cli PUBLIC TILESHADE_HAVE_VIEWER=0)
endif()

add_executable(tileshade main.cpp)
target_link_libraries(tileshade PRIVATE tileshade_cli)

# shader_probe: one quad of the shadow shader, always -O0 -g3 (source options come
# after the policy's -O3, and the last -O wins), so gdb can stop in a shader functor
# with readable inputs in any build; tests/gdb_breaks_in_shader.sh drives it.
add_executable(shader_probe shader_probe.cpp)
target_link_libraries(shader_probe PRIVATE tileshade_stages)
set_source_files_properties(shader_probe.cpp PROPERTIES COMPILE_OPTIONS "-O0;-g3;-fno-omit-frame-pointer")
