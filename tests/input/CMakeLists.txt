rayterm_add_test(input SOURCES input_decoder_test.cpp event_test.cpp terminfo_test.cpp
                 LIBS rayterm_input)
