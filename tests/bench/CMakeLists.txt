# Benchmarks (Google Benchmark): one binary per tests/bench/bench_*.cpp, run by scripts/bench.
file(GLOB SMD_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(source IN LISTS SMD_BENCHES)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE smd::smd smd::recognition smd::animation smd::laban benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(${name} PRIVATE SMD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
