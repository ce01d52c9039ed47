# Fuzz targets of the input readers (issue #24): each fuzz_<name>.cpp defines LLVMFuzzerTestOneInput.
#  - with the tests: fuzz_replay_<name> links it to a plain main that feeds every file of corpus/<name>/ (the
#    seeds and each crash reproducer kept as a regression input), CTest fuzz_corpus_<name> (label "fuzz_corpus");
#    any compiler.
#  - FLING_BUILD_FUZZ=ON (clang; `make fuzz` configures build-fuzz/ for it): fuzz_<name>, the libFuzzer binary.
#    The library is then compiled with -fsanitize=fuzzer-no-link,address,undefined (CMAKE_CXX_FLAGS).
set(FLING_FUZZ_TARGETS scene_json msh tetgen urdf controls_csv c3d)

foreach(name ${FLING_FUZZ_TARGETS})
  if(FLING_BUILD_TESTS)
    add_executable(fuzz_replay_${name} fuzz_${name}.cpp replay_main.cpp)
    target_link_libraries(fuzz_replay_${name} PRIVATE fling fling_warnings)
    target_compile_definitions(fuzz_replay_${name} PRIVATE FLING_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_test(NAME fuzz_corpus_${name} COMMAND fuzz_replay_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    set_tests_properties(fuzz_corpus_${name} PROPERTIES LABELS fuzz_corpus TIMEOUT 300)
  endif()
  if(FLING_BUILD_FUZZ)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_libraries(fuzz_${name} PRIVATE fling fling_warnings)
    target_compile_definitions(fuzz_${name} PRIVATE FLING_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()
