rayterm_add_test(text SOURCES quote_test.cpp LIBS rayterm_text)
