# Unit and property tests: one Catch2 binary per library, every TEST_CASE registered with CTest.

# Shared main and helpers (tests/support).
add_library(smd_test_main STATIC support/catch_main.cpp support/test_support.cpp)
target_link_libraries(smd_test_main PUBLIC Catch2::Catch2 smd::smd)
target_include_directories(smd_test_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(smd_test_main PUBLIC
  SMD_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  SMD_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")

file(GLOB SMD_CORE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/smd/test_*.cpp)
add_executable(smd_core_tests ${SMD_CORE_TESTS})
target_link_libraries(smd_core_tests PRIVATE smd_test_main smd::internal)
smd_target_warnings(smd_core_tests)
catch_discover_tests(smd_core_tests TEST_PREFIX "smd: " WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  PROPERTIES SKIP_REGULAR_EXPRESSION "SMD-SKIPPED: ")

# Every fuzz target's seed corpus (tests/fuzz/corpus/NAME: seeds and the inputs that once crashed)
# replayed through the target without libFuzzer, in every build — under the sanitizers in CI.
include(${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_targets.cmake)
foreach(entry IN LISTS SMD_FUZZ_TARGETS)
  string(REPLACE "=" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 library)
  add_executable(fuzz_replay_${name} fuzz/fuzz_${name}.cpp fuzz/replay_main.cpp)
  target_link_libraries(fuzz_replay_${name} PRIVATE ${library})
  smd_target_warnings(fuzz_replay_${name})
  add_test(NAME "fuzz corpus: ${name}" COMMAND fuzz_replay_${name} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${name})
endforeach()

# Tool-level tests (exit codes, messages, no partial output): tests/tools/*.sh run by CTest, when
# the tools are built (SMD_BUILD_TOOLS).
file(GLOB SMD_TOOL_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_*.sh)
if(NOT TARGET smd-info)
  set(SMD_TOOL_TESTS "")
endif()
foreach(script IN LISTS SMD_TOOL_TESTS)
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME "tools: ${name}" COMMAND bash ${script} $<TARGET_FILE_DIR:smd-info> ${CMAKE_CURRENT_SOURCE_DIR}/data)
  # 77: the script skipped (what it needs, e.g. chromium, is not installed; it says which).
  set_tests_properties("tools: ${name}" PROPERTIES SKIP_RETURN_CODE 77)
endforeach()

# The installed package works for a consumer: install into a scratch prefix, then configure and
# build tests/consumer against it with find_package(smd).
add_test(NAME "package: install and build a consumer"
  COMMAND ${CMAKE_COMMAND}
    -DSMD_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DSMD_CONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DSMD_SCRATCH_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-scratch
    -DSMD_GENERATOR=${CMAKE_GENERATOR}
    -DSMD_CXX_COMPILER=${CMAKE_CXX_COMPILER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
set_tests_properties("package: install and build a consumer" PROPERTIES TIMEOUT 300)

file(GLOB SMD_RECOGNITION_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/recognition/test_*.cpp)
add_executable(smd_recognition_tests ${SMD_RECOGNITION_TESTS})
target_link_libraries(smd_recognition_tests PRIVATE smd_test_main smd::recognition nlohmann_json::nlohmann_json)
# Tests reach a library's private headers one way: its src/ folder on their include path (the
# pattern engine's NFA, DFA and parser for the differential test, the approximate matcher).
target_include_directories(smd_recognition_tests PRIVATE ${PROJECT_SOURCE_DIR}/libs/recognition/src)
smd_target_warnings(smd_recognition_tests)
catch_discover_tests(smd_recognition_tests TEST_PREFIX "recognition: " WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  PROPERTIES SKIP_REGULAR_EXPRESSION "SMD-SKIPPED: ")

file(GLOB SMD_ANIMATION_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/animation/test_*.cpp)
add_executable(smd_animation_tests ${SMD_ANIMATION_TESTS})
target_link_libraries(smd_animation_tests PRIVATE smd_test_main smd::animation)
smd_target_warnings(smd_animation_tests)
catch_discover_tests(smd_animation_tests TEST_PREFIX "animation: " WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  PROPERTIES SKIP_REGULAR_EXPRESSION "SMD-SKIPPED: ")

file(GLOB SMD_STORY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/story/test_*.cpp)
add_executable(smd_story_tests ${SMD_STORY_TESTS})
target_link_libraries(smd_story_tests PRIVATE smd_test_main smd::story)
smd_target_warnings(smd_story_tests)
catch_discover_tests(smd_story_tests TEST_PREFIX "story: " WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  PROPERTIES SKIP_REGULAR_EXPRESSION "SMD-SKIPPED: ")

file(GLOB SMD_LABAN_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/laban/test_*.cpp)
add_executable(smd_laban_tests ${SMD_LABAN_TESTS})
target_link_libraries(smd_laban_tests PRIVATE smd_test_main smd::laban)
smd_target_warnings(smd_laban_tests)
# GHMM (Debian libghmm-dev), the independent implementation of the differential HMM test; without
# it that test warns that it was skipped.
# Debian's libghmm1 calls ATLAS's clapack_* entry points but links the generic liblapack.so.3, which
# lacks them: support/ghmm_clapack.cpp supplies them over LAPACK's Fortran routines.
find_path(SMD_GHMM_INCLUDE_DIR ghmm/smodel.h)
find_library(SMD_GHMM_LIBRARY ghmm)
find_library(SMD_LAPACK_LIBRARY lapack)
if(SMD_GHMM_INCLUDE_DIR AND SMD_GHMM_LIBRARY AND SMD_LAPACK_LIBRARY)
  target_include_directories(smd_laban_tests SYSTEM PRIVATE ${SMD_GHMM_INCLUDE_DIR})
  target_sources(smd_laban_tests PRIVATE support/ghmm_clapack.cpp)
  target_link_libraries(smd_laban_tests PRIVATE ${SMD_GHMM_LIBRARY} ${SMD_LAPACK_LIBRARY})
  target_compile_definitions(smd_laban_tests PRIVATE SMD_HAVE_GHMM=1)
else()
  message(STATUS "GHMM not found (libghmm-dev): the HMM differential test will be skipped")
endif()
# The naive Bayes and HMM classifier tests read the private naive_bayes_json.hpp and
# hmm_classifier_json.hpp (over documents of the reading layer, smd::internal), and run
# tests/laban/sklearn_gnb.py (scikit-learn's GaussianNB, Debian python3-sklearn) as the oracle of
# their differential test.
target_include_directories(smd_laban_tests PRIVATE ${PROJECT_SOURCE_DIR}/libs/laban/src)
target_link_libraries(smd_laban_tests PRIVATE smd::internal nlohmann_json::nlohmann_json)
target_compile_definitions(smd_laban_tests PRIVATE SMD_LABAN_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}/laban")
catch_discover_tests(smd_laban_tests TEST_PREFIX "laban: " WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  PROPERTIES SKIP_REGULAR_EXPRESSION "SMD-SKIPPED: ")

file(GLOB SMD_DEVICES_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/devices/test_*.cpp)
add_executable(smd_devices_tests ${SMD_DEVICES_TESTS})
target_link_libraries(smd_devices_tests PRIVATE smd_test_main smd::devices nlohmann_json::nlohmann_json)
smd_target_warnings(smd_devices_tests)
catch_discover_tests(smd_devices_tests TEST_PREFIX "devices: " WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  PROPERTIES SKIP_REGULAR_EXPRESSION "SMD-SKIPPED: ")

# The SpaceMouse through the real libusb code path, under umockdev (Debian libumockdev-dev and
# umockdev): emulated USB devices and a scripted usbfs. The tests run under umockdev-wrapper, which
# preloads the library that redirects /sys and /dev to the testbed.
find_package(PkgConfig REQUIRED)
pkg_check_modules(UMOCKDEV IMPORTED_TARGET umockdev-1.0)
find_program(SMD_UMOCKDEV_WRAPPER umockdev-wrapper)
if(UMOCKDEV_FOUND AND SMD_UMOCKDEV_WRAPPER)
  file(GLOB SMD_USB_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/devices/usb/test_*.cpp)
  add_executable(smd_spacemouse_tests ${SMD_USB_TESTS})
  target_link_libraries(smd_spacemouse_tests PRIVATE smd_test_main smd::devices PkgConfig::UMOCKDEV)
  smd_target_warnings(smd_spacemouse_tests)
  # Under AddressSanitizer its runtime must be the first library loaded, ahead of umockdev's
  # preload (otherwise ASan refuses to start): preload both, in that order, instead of the wrapper.
  set(SMD_USB_EMULATOR ${SMD_UMOCKDEV_WRAPPER})
  if(SMD_SANITIZE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                    OUTPUT_VARIABLE SMD_LIBASAN OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(IS_ABSOLUTE "${SMD_LIBASAN}" AND EXISTS "${SMD_LIBASAN}")
      set(SMD_USB_EMULATOR env "LD_PRELOAD=${SMD_LIBASAN}:libumockdev-preload.so.0")
    endif()
  endif()
  set_target_properties(smd_spacemouse_tests PROPERTIES CROSSCOMPILING_EMULATOR "${SMD_USB_EMULATOR}")
  if(TARGET smd-record) # smd-record under the same testbed, when the tools are built
    target_compile_definitions(smd_spacemouse_tests PRIVATE SMD_RECORD_EXE="$<TARGET_FILE:smd-record>")
    add_dependencies(smd_spacemouse_tests smd-record)
  endif()
  catch_discover_tests(smd_spacemouse_tests TEST_PREFIX "devices-usb: " WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  PROPERTIES SKIP_REGULAR_EXPRESSION "SMD-SKIPPED: ")
else()
  message(STATUS "umockdev not found (libumockdev-dev, umockdev): the SpaceMouse USB tests will be skipped")
endif()
