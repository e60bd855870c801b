rayterm_add_test(scene SOURCES parser_test.cpp statement_test.cpp scene_builder_test.cpp
                 keywords_test.cpp tokenizer_test.cpp source_file_test.cpp line_blocks_test.cpp
                 obj_loader_test.cpp obj_stream_test.cpp streamed_scene_test.cpp
                 model_files_test.cpp nff_loader_test.cpp streamed_text_test.cpp
                 scene_bvh_test.cpp scene_walk_test.cpp flat_walk_test.cpp
                 store_budget_test.cpp scene_budget_test.cpp
                 stand_in_positions_test.cpp distinct_count_test.cpp
                 ply_stand_in_test.cpp reader_costs_test.cpp bad_words_test.cpp quote_test.cpp
                 LIBS rayterm_scene)
target_compile_definitions(scene_test PRIVATE RAYTERM_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes")
target_compile_definitions(scene_test PRIVATE RAYTERM_FUZZ_DIR="${PROJECT_SOURCE_DIR}/tests/fuzz")
