# bench/peer: tileshade side by side with Mesa's llvmpipe on the same cores (issue [8/9]).
# Optional: built only when EGL, GL and libepoxy are found through pkg-config (Debian:
# scripts/packages/peer.txt). Run: build/release/bench/peer/bench_peer --frames 21
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(PEER_EGL QUIET IMPORTED_TARGET egl)
  pkg_check_modules(PEER_GL QUIET IMPORTED_TARGET gl)
  pkg_check_modules(PEER_EPOXY QUIET IMPORTED_TARGET epoxy)
endif()
if(NOT (PEER_EGL_FOUND AND PEER_GL_FOUND AND PEER_EPOXY_FOUND))
  message(STATUS "bench/peer skipped: pkg-config found no egl, gl or epoxy "
                 "(Debian: libegl-dev libgl-dev libepoxy-dev, see scripts/packages/peer.txt)")
  return()
endif()

add_executable(bench_peer
  peer_main.cpp
  gl_context.cpp
  gl_scenes.cpp
  ts_scenes.cpp
  images.cpp
  alloc_count.cpp)
# libepoxy resolves every EGL and GL entry point (it loads libEGL and libOpenGL itself).
target_link_libraries(bench_peer PRIVATE tileshade_scene PkgConfig::PEER_EPOXY PkgConfig::STB CLI11::CLI11)
