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

# The same suite on the baseline node test (geometry/bvh.h), so both lane paths are tested
# on a CPU that would pick AVX2's.
add_test(NAME geometry_base_lanes COMMAND geometry_test)
set_tests_properties(geometry_base_lanes PROPERTIES ENVIRONMENT RAYTERM_LANES=base)
