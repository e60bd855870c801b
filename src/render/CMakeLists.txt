# Rays from the projection window, shading, shadows, sampling, picking. Uses scene.
add_library(rayterm_render STATIC
  camera.cpp
  phong.cpp
  renderer.cpp
  views.cpp
  worker_pool.cpp
  spd_stats.cpp
)
target_link_libraries(rayterm_render PUBLIC rayterm_scene Threads::Threads)
