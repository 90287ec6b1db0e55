# bench/: throughput benchmarks (Google Benchmark: JSON output and repetitions built
# in, and already on the machine). Run: build/release/bench/bench_raster
# --benchmark_format=json --benchmark_repetitions=5
add_executable(bench_raster bench_raster.cpp)
target_link_libraries(bench_raster PRIVATE tileshade_scene benchmark::benchmark)
add_executable(bench_blur bench_blur.cpp)
target_link_libraries(bench_blur PRIVATE tileshade_raster tileshade_stages benchmark::benchmark)
add_executable(bench_tess bench_tess.cpp)
target_link_libraries(bench_tess PRIVATE tileshade_scene benchmark::benchmark)
add_executable(bench_shadow bench_shadow.cpp)
target_link_libraries(bench_shadow PRIVATE tileshade_scene benchmark::benchmark)
add_executable(bench_frame bench_frame.cpp)
target_link_libraries(bench_frame PRIVATE tileshade_scene benchmark::benchmark)
add_executable(bench_knobs bench_knobs.cpp)
target_link_libraries(bench_knobs PRIVATE tileshade_cli benchmark::benchmark)
add_subdirectory(peer)
