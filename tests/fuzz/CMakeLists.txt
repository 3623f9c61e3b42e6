# libFuzzer targets for every reader (DESIGN §7, docs/reading.md): take, stream (file and live),
# library, action list, script, profile, stages, partition, rig and keyframes, Laban model, smd-hmm
# models and sequences, BVH, glTF. The list of targets and their libraries is fuzz_targets.cmake,
# shared with the corpus replay that tests/CMakeLists.txt builds in every tree.
# Built when SMD_FUZZ=ON with clang; cmake/SmdSanitize.cmake already instruments everything with
# -fsanitize=fuzzer-no-link,address,undefined, the targets add the libFuzzer main.
# Run: build/tests/fuzz/fuzz_take -max_total_time=60 tests/fuzz/corpus/take
include(${CMAKE_CURRENT_LIST_DIR}/fuzz_targets.cmake)
foreach(entry IN LISTS SMD_FUZZ_TARGETS)
  string(REPLACE "=" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 library)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${library})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  smd_target_warnings(fuzz_${name})
endforeach()
