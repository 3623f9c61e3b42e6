# Installs the smd build tree into a scratch prefix, then configures and builds the consumer project
# against it with find_package(smd) and runs it. Any failing step fails the test.
file(REMOVE_RECURSE ${SMD_SCRATCH_DIR})
file(MAKE_DIRECTORY ${SMD_SCRATCH_DIR})
set(prefix ${SMD_SCRATCH_DIR}/prefix)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
endfunction()

run(${CMAKE_COMMAND} --install ${SMD_BINARY_DIR} --prefix ${prefix})
run(${CMAKE_COMMAND} -S ${SMD_CONSUMER_DIR} -B ${SMD_SCRATCH_DIR}/build -G ${SMD_GENERATOR}
    -DCMAKE_CXX_COMPILER=${SMD_CXX_COMPILER} -DCMAKE_PREFIX_PATH=${prefix})
run(${CMAKE_COMMAND} --build ${SMD_SCRATCH_DIR}/build)
run(${SMD_SCRATCH_DIR}/build/consumer)
message(STATUS "consumer built and ran against ${prefix}")
