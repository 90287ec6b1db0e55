# scene/: assets, meshes, camera, lights and the frames built from them.
add_library(tileshade_scene STATIC
  adjacency.cpp
  bonus_scene.cpp
  bunny_scene.cpp
  controls.cpp
  floor.cpp
  floor_textures.cpp
  frame.cpp
  image_compare.cpp
  image_io.cpp
  magic_sphere.cpp
  main_scene.cpp
  mesh.cpp
  normals_overlay.cpp
  shapes.cpp
  sphere_error.cpp
  tangents.cpp)
target_link_libraries(tileshade_scene PUBLIC tileshade_stages tileshade_raster
  PRIVATE tinyobjloader::tinyobjloader PkgConfig::STB tinyexr::tinyexr)
target_compile_definitions(tileshade_scene PUBLIC TILESHADE_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")
