rayterm_add_test(render SOURCES camera_test.cpp phong_test.cpp renderer_test.cpp sampling_test.cpp
                 worker_pool_test.cpp
                 LIBS rayterm_render)
