rayterm_add_test(render SOURCES camera_test.cpp phong_test.cpp renderer_test.cpp sampling_test.cpp
                 worker_pool_test.cpp spd_stats_test.cpp views_test.cpp
                 LIBS rayterm_render)
target_compile_definitions(render_test PRIVATE RAYTERM_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
