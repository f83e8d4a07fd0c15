# libFuzzer harnesses (clang only: configure with -DSAFEFALL_FUZZ=ON, as scripts/test --sanitize
# does). Each runs as a CTest test for a bounded number of executions over its seed corpus;
# longer runs: docs/testing.md.
set(SAFEFALL_FUZZ_RUNS 60000 CACHE STRING "executions per fuzzer in the CTest run")
foreach(fuzzer json_request http_front)
  add_executable(${fuzzer}_fuzzer ${fuzzer}_fuzzer.cc)
  target_include_directories(${fuzzer}_fuzzer PRIVATE ${CMAKE_SOURCE_DIR})
  target_compile_options(${fuzzer}_fuzzer PRIVATE -fsanitize=fuzzer)
  target_link_options(${fuzzer}_fuzzer PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${fuzzer}_fuzzer PRIVATE safefall_api)
endforeach()
# A scratch copy of each corpus: libFuzzer adds what it finds to the first corpus directory.
foreach(pair "json_request:json_request" "http_front:http_request")
  string(REPLACE ":" ";" parts ${pair})
  list(GET parts 0 fuzzer)
  list(GET parts 1 corpus)
  add_test(NAME fuzz_${fuzzer}
    COMMAND sh -c "rm -rf \"$1\" && mkdir -p \"$1\" && exec \"$0\" -runs=${SAFEFALL_FUZZ_RUNS} -max_len=70000 -seed=1 -print_final_stats=1 \"$1\" \"$2\""
      $<TARGET_FILE:${fuzzer}_fuzzer> ${CMAKE_CURRENT_BINARY_DIR}/corpus_${fuzzer}
      ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus})
  set_tests_properties(fuzz_${fuzzer} PROPERTIES TIMEOUT 900 LABELS fuzz)
endforeach()
