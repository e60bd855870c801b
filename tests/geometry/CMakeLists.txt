# The geometry module's tests: one file per shape, one executable, one CTest entry.
rayterm_add_test(geometry
  SOURCES
    plane_test.cpp
    triangle_test.cpp
    sphere_test.cpp
    ellipsoid_test.cpp
    quadric_test.cpp
    cylinder_test.cpp
    cone_test.cpp
    on_surface_test.cpp
    truncated_cone_test.cpp
    polygon_test.cpp
    disc_test.cpp
    nearest_hit_test.cpp
    shape_test.cpp
    hit_t_test.cpp
    mesh_test.cpp
    bvh_test.cpp
    triangle_filter_test.cpp
    round_side_test.cpp
  LIBS rayterm_geometry
)
