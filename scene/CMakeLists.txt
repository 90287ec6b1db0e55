# scene/: assets, meshes, camera, lights and the frames built from them.
add_library(tileshade_scene STATIC
  bunny_scene.cpp
  floor_textures.cpp
  image_compare.cpp
  image_io.cpp
  mesh.cpp
  sphere_error.cpp)
target_link_libraries(tileshade_scene PUBLIC tileshade_stages tileshade_raster
  PRIVATE tinyobjloader::tinyobjloader PkgConfig::STB tinyexr::tinyexr)
target_compile_definitions(tileshade_scene PUBLIC TILESHADE_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")
target_sources(tileshade_scene PRIVATE magic_sphere.cpp)
target_sources(tileshade_scene PRIVATE tangents.cpp)
target_sources(tileshade_scene PRIVATE shapes.cpp)
target_sources(tileshade_scene PRIVATE floor.cpp)
target_sources(tileshade_scene PRIVATE main_scene.cpp)
target_sources(tileshade_scene PRIVATE bonus_scene.cpp)
target_sources(tileshade_scene PRIVATE adjacency.cpp normals_overlay.cpp)
target_sources(tileshade_scene PRIVATE frame.cpp)
target_sources(tileshade_scene PRIVATE controls.cpp)
