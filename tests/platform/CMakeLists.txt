rayterm_add_test(platform SOURCES tty_test.cpp resources_test.cpp terminfo_file_test.cpp
                 LIBS rayterm_platform Threads::Threads)
