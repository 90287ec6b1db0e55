# tests/: Catch2 v2 through CTest. The scalar reference rasteriser lives here.
find_package(Catch2 2 REQUIRED)
include(Catch)

add_executable(tileshade_tests
  catch_main.cpp
  test_bad_input.cpp
  test_cli.cpp
  test_clears.cpp
  test_clip.cpp
  test_depth_planes.cpp
  test_controls.cpp
  test_extremes.cpp
  test_frame.cpp
  test_geometry.cpp
  test_knobs.cpp
  test_lighting.cpp
  test_lines.cpp
  test_mesh.cpp
  test_postprocess.cpp
  test_raster_analytic.cpp
  test_raster_extremes.cpp
  test_raster_reference.cpp
  test_rgba8_target.cpp
  test_sampler_lanes.cpp
  test_shading_knobs.cpp
  test_shadows.cpp
  test_stage_costs.cpp
  test_tess_pipeline.cpp
  test_tessellator.cpp
  test_texture.cpp
  test_threads.cpp)
target_include_directories(tileshade_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(tileshade_tests PRIVATE tileshade_scene tileshade_cli Catch2::Catch2)
catch_discover_tests(tileshade_tests)

# The README's library example, built against an installed copy of tileshade.
add_test(NAME library_example_builds
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/example_builds.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/example_scratch)
add_test(NAME gdb_breaks_in_shader_probe COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gdb_breaks_in_shader.sh $<TARGET_FILE:shader_probe> "ts::ShadowShaderPS::operator()<float>" 5 9 in.worldPosition=-0.65625,0.40625,0.5 in.normal=0,0,1 --)
add_test(NAME gdb_breaks_in_shader COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gdb_breaks_in_shader.sh --require-debug $<CONFIG> $<TARGET_FILE:tileshade> "ts::ShadowShaderPS::operator()<float>" 30 20 -- render --scalar --threads 1 --size 64x36 --out ${CMAKE_CURRENT_BINARY_DIR}/gdb_frame.png)
set_tests_properties(gdb_breaks_in_shader_probe gdb_breaks_in_shader PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
add_test(NAME viewer_xvfb COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer_xvfb.sh $<TARGET_FILE:tileshade> ${CMAKE_CURRENT_BINARY_DIR}/viewer_scratch)
set_tests_properties(viewer_xvfb PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
add_test(NAME cli_bad_input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_input.sh $<TARGET_FILE:tileshade> ${CMAKE_CURRENT_BINARY_DIR}/cli_bad_input_scratch)
option(TILESHADE_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only; see .ci/fuzz.sh)" OFF)
if(TILESHADE_FUZZ)
  add_subdirectory(fuzz)
endif()
add_executable(tileshade_soak soak.cpp)
target_link_libraries(tileshade_soak PRIVATE tileshade_scene)
# The parallel tests alone, for the TSan build of .ci/sanitize.sh (not built by default).
add_executable(tileshade_thread_tests EXCLUDE_FROM_ALL catch_main.cpp test_threads.cpp test_tess_pipeline.cpp test_postprocess.cpp test_frame.cpp)
target_include_directories(tileshade_thread_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(tileshade_thread_tests PRIVATE tileshade_scene Catch2::Catch2)
# Deliberate faults that .ci/sanitize.sh expects each sanitizer build to catch (not built by default).
add_executable(tileshade_sanitizer_canary EXCLUDE_FROM_ALL sanitize/canary.cpp)
target_link_libraries(tileshade_sanitizer_canary PRIVATE tileshade_raster)
# A short soak in every build (the full one is .ci/run's), and its memory check seen failing.
# Under ASan the quarantine holds freed memory, so RSS says nothing: leaks and determinism only.
if(TILESHADE_SANITIZE)
  add_test(NAME soak_short COMMAND tileshade_soak --frames 16 --replay 8 --size 48x27 --shadow-map 64 --growth-mb 1000000)
else()
  # 16 frames cannot settle the resident size of a loaded machine: when the second
  # worker thread first runs a pass late (it was starved in the warm-up), its malloc
  # arena and stack pages arrive in the replay (+2.6 MB seen with three busy loops
  # beside it, heap in use unchanged; +8.5 MB once beside the other tests of ctest -j2).
  # The short run checks 1 vs 2 threads bit for bit; growth is what the CI soak's 300
  # frames and soak_detects_growth check.
  add_test(NAME soak_short COMMAND tileshade_soak --frames 16 --replay 8 --size 48x27 --shadow-map 64 --growth-mb 32)
  add_test(NAME soak_detects_growth COMMAND tileshade_soak --frames 12 --replay 6 --size 16x9 --shadow-map 16
                                            --inject-growth-kb 1024)
  set_tests_properties(soak_detects_growth PROPERTIES WILL_FAIL TRUE)
endif()
