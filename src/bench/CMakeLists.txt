# `rayterm bench`: the benchmarks, which print figures and never pass or fail, and the
# generated meshes they share with tests/tools/compare_embree. It sits beside app rather than
# below it: the viewer and frame benchmarks time app's own Viewer and render_full, so it links
# app; app does not know it, and only the rayterm executable (main.cpp) joins the two.
add_library(rayterm_bench STATIC
  bench.cpp
  bench_frames.cpp
  bench_intersect.cpp
  bench_meshes.cpp
  bench_render.cpp
  bench_viewer.cpp
  plot.cpp
  plot_chart.cpp
)
target_include_directories(rayterm_bench PUBLIC ${PROJECT_SOURCE_DIR}/src)
# The peak memory figure comes from platform/resources.h.
target_link_libraries(rayterm_bench PRIVATE rayterm_app rayterm_platform)
