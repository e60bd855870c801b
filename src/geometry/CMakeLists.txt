# Shapes (intersect, normal, bounds), bounding boxes and the BVH. Uses math only.
add_library(rayterm_geometry STATIC
  plane.cpp
  triangle.cpp
  sphere.cpp
  ellipsoid.cpp
  quadric.cpp
  cylinder.cpp
  cone.cpp
  truncated_cone.cpp
  polygon.cpp
  bvh.cpp
  mesh.cpp
)
target_link_libraries(rayterm_geometry PUBLIC rayterm_math)
