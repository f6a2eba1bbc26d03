# Fuzz harnesses for every reader of outside data (RELIABILITY.md, "Fuzzing"). Each
# <harness>_fuzz.cc defines LLVMFuzzerTestOneInput. With VT_FUZZ (clang) each becomes a libFuzzer
# binary, <harness>_fuzz; in every other build each is linked with replay_main.cc into
# <harness>_fuzz_replay, and the ctest fuzz_replay.<harness> runs it over the seed corpus
# (corpus/<harness>/) and the kept crashers (regressions/<harness>/), so every CI build replays
# them. scripts/fuzz builds and runs the libFuzzer binaries.
set(vt_fuzz_harnesses
    bvh:motion
    skeleton_stream_csv:motion
    daemon_config:config
    program:config
    patient_profile:config
    exercise_metadata:config
    message_catalogue:config
    oni_file_check:vision
    human_body:vision
    depth_manifest:vision
    part_forest_file:vision
    result_message:daemon_hub)

foreach(entry ${vt_fuzz_harnesses})
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 harness)
  list(GET parts 1 library)
  if(NOT TARGET ${library})
    continue()
  endif()
  if(VT_FUZZ)
    set(target ${harness}_fuzz)
    add_executable(${target} ${harness}_fuzz.cc)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    set(target ${harness}_fuzz_replay)
    add_executable(${target} ${harness}_fuzz.cc replay_main.cc)
    set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${harness})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${harness})
      list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${harness})
    endif()
    add_test(NAME fuzz_replay.${harness} COMMAND ${target} ${inputs})
    set_tests_properties(fuzz_replay.${harness} PROPERTIES LABELS fuzz TIMEOUT 600
                                                       ENVIRONMENT "${VT_TEST_ENVIRONMENT}")
  endif()
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE ${library} vt_test_paths)
  vt_warnings(${target})
endforeach()
