# The numerical stress suite of issue 5: seeded rays against long-double references, per
# category worst errors printed, the scaled-scene acne test and the 100k-triangle mesh.
rayterm_add_test(stress
  SOURCES stress_test.cpp scaled_scene_test.cpp on_surface_test.cpp
  LIBS rayterm_app
)
