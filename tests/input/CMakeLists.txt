rayterm_add_test(input SOURCES input_decoder_test.cpp event_test.cpp terminfo_test.cpp
                 terminal_reply_test.cpp
                 LIBS rayterm_input)

# Every key capability of the common terminals' terminfo entries, when infocmp is here.
add_executable(terminfo_keys_check terminfo_keys_check.cpp)
target_link_libraries(terminfo_keys_check PRIVATE rayterm_input rayterm_platform)
add_test(NAME input_terminfo_keys
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/terminfo_keys.sh $<TARGET_FILE:terminfo_keys_check>)
set_tests_properties(input_terminfo_keys PROPERTIES SKIP_RETURN_CODE 77)
