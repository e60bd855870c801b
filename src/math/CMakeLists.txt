# Header-only value types: vectors, rays, intervals, matrices, quaternions, transforms.
add_library(rayterm_math INTERFACE)
target_include_directories(rayterm_math INTERFACE ${PROJECT_SOURCE_DIR}/src)
