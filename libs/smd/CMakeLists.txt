# libs/smd — the vocabulary of the project: trajectories, takes, libraries, action lists, their
# file formats, validation, smoothing, resampling and differential geometry.
# Threads: a large take's rows are read by two threads (take_io.cpp).
find_package(Threads REQUIRED)
smd_add_library(smd PUBLIC glm::glm PRIVATE nlohmann_json::nlohmann_json Threads::Threads)
target_include_directories(smd_smd PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/internal)
# GLM's quaternion/extension headers need this; consumers include them through our headers.
target_compile_definitions(smd_smd PUBLIC GLM_ENABLE_EXPERIMENTAL)

# smd::internal — the reading layer (json_reader.hpp, json.hpp) for the other libraries' sources:
# linked privately, never installed, so no public header exposes the parser (docs/reading.md).
add_library(smd_internal INTERFACE)
add_library(smd::internal ALIAS smd_internal)
target_include_directories(smd_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/internal)
target_link_libraries(smd_internal INTERFACE smd_smd nlohmann_json::nlohmann_json)
