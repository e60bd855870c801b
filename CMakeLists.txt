cmake_minimum_required(VERSION 3.20)
project(rayterm VERSION 0.1.0 LANGUAGES CXX)

# C++20, the standard library only.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Release is -O2 (CMake's default -O3 is replaced); never -ffast-math in the render path.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")

# The same floating-point results from every compiler and machine: no contraction of a·b + c
# into a fused multiply-add, which GCC does wherever the target has FMA and clang within an
# expression, so GCC and clang builds write byte-identical frames.
add_compile_options(-ffp-contract=off)

add_compile_options(-Wall -Wextra -Wpedantic)
option(RAYTERM_WERROR "Treat warnings as errors" OFF)
if(RAYTERM_WERROR)
  add_compile_options(-Werror)
endif()

find_package(Threads REQUIRED)

# Fuzzing (README, "Fuzzing"): every library instrumented for libFuzzer's coverage and built
# under ASan and UBSan, so the fuzz targets of tests/fuzz and their replays link against
# the same code; needs a compiler with -fsanitize=fuzzer (clang).
option(RAYTERM_FUZZ "Build the libFuzzer targets of tests/fuzz (clang)" OFF)
if(RAYTERM_FUZZ)
  include(CheckCXXSourceCompiles)
  set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer")
  check_cxx_source_compiles([[
    #include <cstddef>
    #include <cstdint>
    extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }
  ]] RAYTERM_HAS_LIBFUZZER)
  unset(CMAKE_REQUIRED_FLAGS)
  if(NOT RAYTERM_HAS_LIBFUZZER)
    message(FATAL_ERROR "RAYTERM_FUZZ needs a compiler with -fsanitize=fuzzer, e.g. CXX=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# A binary for servers: everything linked statically (glibc's static libc is fine here, rayterm
# needs no NSS), so copying the one file is enough.
option(RAYTERM_STATIC "Link rayterm statically: libc, libstdc++ and libgcc" OFF)
if(RAYTERM_STATIC)
  add_link_options(-static)
endif()

# One static library per folder under src/; dependencies point one way:
# math <- geometry <- scene <- render <- terminal <- app; input and platform only for app
# and bench. bench (the benchmarks) sits beside app and drives its viewer; main.cpp links both.
add_subdirectory(src/math)
add_subdirectory(src/geometry)
add_subdirectory(src/scene)
add_subdirectory(src/render)
add_subdirectory(src/terminal)
add_subdirectory(src/input)
add_subdirectory(src/platform)
add_subdirectory(src/app)
add_subdirectory(src/bench)
add_subdirectory(src/docs)

include(cmake/install.cmake)
include(cmake/package.cmake)

include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
