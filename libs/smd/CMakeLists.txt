# libs/smd — the vocabulary of the project: trajectories, takes, libraries, action lists, their
# file formats, validation, smoothing, resampling and differential geometry.
add_library(smd_smd STATIC
  src/error.cpp
  src/model.cpp
  src/units.cpp
  src/rotation.cpp
  src/validate.cpp
  src/json.cpp
  src/json_reader.cpp
  src/file_io.cpp
  src/take_io.cpp
  src/stream_io.cpp
  src/library_io.cpp
  src/actions_io.cpp
  src/smoothing.cpp
  src/resample.cpp
  src/arc_length.cpp
  src/moving_frame.cpp
  src/kinematics.cpp
  src/effort_profile.cpp
  src/summary.cpp
)
add_library(smd::smd ALIAS smd_smd)
set_target_properties(smd_smd PROPERTIES EXPORT_NAME smd POSITION_INDEPENDENT_CODE ON)
target_include_directories(smd_smd PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Threads: a large take's rows are read by two threads (take_io.cpp).
find_package(Threads REQUIRED)
target_link_libraries(smd_smd PUBLIC glm::glm PRIVATE nlohmann_json::nlohmann_json Threads::Threads)
target_include_directories(smd_smd PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/internal)

# smd::internal — the reading layer (json_reader.hpp, json.hpp) for the other libraries' sources:
# linked privately, never installed, so no public header exposes the parser (docs/reading.md).
add_library(smd_internal INTERFACE)
add_library(smd::internal ALIAS smd_internal)
target_include_directories(smd_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/internal)
target_link_libraries(smd_internal INTERFACE smd_smd nlohmann_json::nlohmann_json)
# GLM's quaternion/extension headers need this; consumers include them through our headers.
target_compile_definitions(smd_smd PUBLIC GLM_ENABLE_EXPERIMENTAL)
smd_target_warnings(smd_smd)

install(TARGETS smd_smd EXPORT smdTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/smd DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
