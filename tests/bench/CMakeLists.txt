# Benchmarks (Google Benchmark): one binary per tests/bench/bench_*.cpp, run by scripts/bench.
file(GLOB SMD_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
# bench_hmm_ghmm.cpp times GHMM as well: built only when GHMM is found (below).
list(FILTER SMD_BENCHES EXCLUDE REGEX "bench_hmm_ghmm\\.cpp$")
list(FILTER SMD_BENCHES EXCLUDE REGEX "bench_devices\\.cpp$") # its own link line (below)
foreach(source IN LISTS SMD_BENCHES)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE smd::smd smd::recognition smd::animation smd::laban benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(${name} PRIVATE SMD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

# Baum–Welch against GHMM (Debian libghmm-dev), with the clapack_* shim of tests/support/ghmm_clapack.cpp
# (the same find logic as tests/CMakeLists.txt). Its own main prints the ratios after the runs.
find_path(SMD_GHMM_INCLUDE_DIR ghmm/smodel.h)
find_library(SMD_GHMM_LIBRARY ghmm)
find_library(SMD_LAPACK_LIBRARY lapack)
if(SMD_GHMM_INCLUDE_DIR AND SMD_GHMM_LIBRARY AND SMD_LAPACK_LIBRARY)
  add_executable(bench_hmm_ghmm bench_hmm_ghmm.cpp ${CMAKE_CURRENT_SOURCE_DIR}/../support/ghmm_clapack.cpp)
  target_include_directories(bench_hmm_ghmm SYSTEM PRIVATE ${SMD_GHMM_INCLUDE_DIR})
  target_link_libraries(bench_hmm_ghmm PRIVATE smd::laban benchmark::benchmark ${SMD_GHMM_LIBRARY} ${SMD_LAPACK_LIBRARY})
else()
  message(STATUS "GHMM not found (libghmm-dev): bench_hmm_ghmm is not built")
endif()

# Baum–Welch on a fit-hmm data file and an smd-hmm/1 model, timed without the reading: what
# hmmlearn_compare.py runs beside hmmlearn (not a Google Benchmark binary).
add_executable(fit_hmm_timed fit_hmm_timed.cpp)
target_link_libraries(fit_hmm_timed PRIVATE smd::laban)
smd_target_warnings(fit_hmm_timed)

# The recorder's ingestion and latency: only smd::devices (and a thread for its UDP sender).
find_package(Threads REQUIRED)
add_executable(bench_devices bench_devices.cpp)
target_link_libraries(bench_devices PRIVATE smd::devices Threads::Threads benchmark::benchmark benchmark::benchmark_main)
smd_target_warnings(bench_devices)
