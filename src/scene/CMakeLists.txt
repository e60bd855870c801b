# The scene model and its loaders. Uses geometry and math.
add_library(rayterm_scene STATIC
  scene.cpp
  scene_builder.cpp
  source_file.cpp
  held_positions.cpp
  distinct_count.cpp
  line_blocks.cpp
  token_lines.cpp
  statement.cpp
  tokenizer.cpp
  keywords.cpp
  parser.cpp
  obj_lines.cpp
  obj_loader.cpp
  mtl_loader.cpp
  stl_loader.cpp
  ply_loader.cpp
  mesh_file.cpp
  model_file.cpp
  nff_loader.cpp
  quote.cpp
)
target_link_libraries(rayterm_scene PUBLIC rayterm_geometry)
