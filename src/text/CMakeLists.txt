# Text shown to the user that comes from the user's input: quoting and escaping for messages.
# Uses nothing; every library that reports an input word may link it.
add_library(rayterm_text STATIC
  quote.cpp
)
target_include_directories(rayterm_text PUBLIC ${PROJECT_SOURCE_DIR}/src)
