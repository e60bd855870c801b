rayterm_add_test(docs SOURCES docs_test.cpp LIBS rayterm_docs)
