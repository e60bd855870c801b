# Fuzz targets (README, "Fuzzing"): one LLVMFuzzerTestOneInput per format or input path.
# Each is always built with replay_main.cpp into fuzz_NAME_replay, a ctest test that runs it
# on every file of regressions/NAME and corpus/NAME, so GCC and the sanitizer builds replay
# every input that ever failed. With RAYTERM_FUZZ (clang), each is also linked with libFuzzer
# into fuzz_NAME, over the same instrumented libraries; `fuzz_all` builds them all.
set(fuzz_dir ${CMAKE_CURRENT_SOURCE_DIR})
if(RAYTERM_FUZZ)
  add_custom_target(fuzz_all)
endif()

# rayterm_add_fuzz(NAME LIBS ...): NAME_fuzz.cpp, its replay test and its libFuzzer binary.
function(rayterm_add_fuzz name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(fuzz_${name}_replay ${name}_fuzz.cpp replay_main.cpp)
  target_link_libraries(fuzz_${name}_replay PRIVATE ${ARG_LIBS})
  target_include_directories(fuzz_${name}_replay PRIVATE ${PROJECT_SOURCE_DIR}/tests
                             ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(fuzz_${name}_replay PRIVATE RAYTERM_FUZZ_DIR="${fuzz_dir}")
  add_test(NAME fuzz_${name} COMMAND fuzz_${name}_replay ${fuzz_dir}/regressions/${name}
           ${fuzz_dir}/corpus/${name})
  if(RAYTERM_FUZZ)
    add_executable(fuzz_${name} ${name}_fuzz.cpp)
    target_link_libraries(fuzz_${name} PRIVATE ${ARG_LIBS})
    target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests
                               ${PROJECT_SOURCE_DIR}/src)
    target_compile_definitions(fuzz_${name} PRIVATE RAYTERM_FUZZ_DIR="${fuzz_dir}")
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                          ${PROJECT_BINARY_DIR}/fuzz)
    add_dependencies(fuzz_all fuzz_${name})
  endif()
endfunction()

rayterm_add_fuzz(scene LIBS rayterm_scene)
rayterm_add_fuzz(render LIBS rayterm_app)
rayterm_add_fuzz(obj LIBS rayterm_scene)
rayterm_add_fuzz(stl LIBS rayterm_scene)
rayterm_add_fuzz(ply LIBS rayterm_scene)
rayterm_add_fuzz(nff LIBS rayterm_scene)
rayterm_add_fuzz(events LIBS rayterm_app)
rayterm_add_fuzz(rays LIBS rayterm_app)
rayterm_add_fuzz(input LIBS rayterm_input)
rayterm_add_fuzz(viewer LIBS rayterm_app)
rayterm_add_fuzz(source LIBS rayterm_scene)
