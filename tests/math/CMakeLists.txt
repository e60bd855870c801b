rayterm_add_test(math SOURCES quadratic_test.cpp quaternion_test.cpp transform_test.cpp vec3_test.cpp
                 LIBS rayterm_math)
