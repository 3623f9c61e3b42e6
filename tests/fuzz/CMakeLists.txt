# libFuzzer targets for every parser (DESIGN §7): take, stream, library, action list, BVH, glTF.
# Built when SMD_FUZZ=ON with clang; cmake/SmdSanitize.cmake already instruments everything with
# -fsanitize=fuzzer-no-link,address,undefined, the targets add the libFuzzer main.
# Run: build/tests/fuzz/fuzz_take -max_total_time=60 tests/fuzz/corpus/take
foreach(name take stream library actions)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE smd::smd)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  smd_target_warnings(fuzz_${name})
endforeach()

# libs/animation's parsers: BVH and glTF (.glb / .gltf bytes).
foreach(name bvh gltf)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE smd::animation)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  smd_target_warnings(fuzz_${name})
endforeach()
