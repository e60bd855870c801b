# The harness tested by itself: failing cases run in-process, their report checked.
rayterm_add_test(harness SOURCES harness_test.cpp)
