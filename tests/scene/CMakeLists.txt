rayterm_add_test(scene SOURCES tokenizer_test.cpp LIBS rayterm_scene)
