# tests/fuzz/: libFuzzer targets (clang only). .ci/fuzz.sh configures its own build
# with CXX=clang++-14 -DTILESHADE_FUZZ=ON and builds just these targets:
#   fuzz_obj     ts::loadObj on arbitrary bytes
#   fuzz_image   ts::loadImageRgba8 / loadImageFloat on arbitrary bytes
#   fuzz_raster  Pipeline::drawTransformed on raw floats, against the reference
#   fuzz_lines   LineRasteriser::drawLines / drawPoints on raw floats, against the reference
#   fuzz_cli     ts::app::run (the command line) on arbitrary arguments
# Seeds live in corpus/<target without fuzz_>/.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TILESHADE_FUZZ needs clang for libFuzzer (configure with CXX=clang++-14)")
endif()
option(TILESHADE_FUZZ_THIRD_PARTY
       "Compile tinyobjloader, stb_image and tinyexr into the fuzz targets, instrumented" ON)

# Everything of ours gets coverage instrumentation and ASan+UBSan (any UB aborts).
target_compile_options(tileshade_policy INTERFACE
  -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)
target_link_options(tileshade_policy INTERFACE -fsanitize=address,undefined)

find_package(ZLIB REQUIRED)
if(TILESHADE_FUZZ_THIRD_PARTY)
  add_library(tileshade_fuzz_third_party OBJECT third_party_impl.cpp)
  target_link_libraries(tileshade_fuzz_third_party PRIVATE tileshade_policy tinyobjloader::tinyobjloader
                        PkgConfig::STB tinyexr::tinyexr)
  # Their code, their warnings: not ours to fix, and not to drown ours.
  target_compile_options(tileshade_fuzz_third_party PRIVATE -w)
  # Three faults inside Debian's copies, found by fuzzing and not ours to patch:
  # stb_image 2.27's PNM header parser overflows int on long digit strings
  # (stbi__pnm_getinteger); tinyobjloader converts any `vw` joint id to int; and
  # stb_image calls memcpy(NULL, src, 0) for a PNG whose first IDAT chunk is empty
  # (stbi__getn before any IDAT buffer exists; legal PNG, and zero bytes move). The
  # wraparounds give results our loaders check or never use (image sizes are checked
  # against the limits and the file size; skin weights are ignored), and the copy
  # copies nothing, so UBSan's two arithmetic checks and its nonnull-argument check
  # are off for this file only; ASan and the rest of UBSan stay on, and every file of
  # ours keeps them all. test_bad_input.cpp checks that such a PNG decodes exactly.
  # (A source property: it comes after the policy's -fsanitize=undefined.)
  set_source_files_properties(third_party_impl.cpp PROPERTIES COMPILE_OPTIONS
                              "-fno-sanitize=signed-integer-overflow,float-cast-overflow,nonnull-attribute")
endif()

function(tileshade_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE tileshade_scene)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  if(TILESHADE_FUZZ_THIRD_PARTY)
    target_link_libraries(${name} PRIVATE tileshade_fuzz_third_party ZLIB::ZLIB)
  endif()
endfunction()

tileshade_fuzz_target(fuzz_obj)
tileshade_fuzz_target(fuzz_image)
tileshade_fuzz_target(fuzz_raster)
tileshade_fuzz_target(fuzz_lines)
tileshade_fuzz_target(fuzz_cli)
target_link_libraries(fuzz_cli PRIVATE tileshade_cli)
