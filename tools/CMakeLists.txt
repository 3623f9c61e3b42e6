# Thin command-line tools: CLI11 wiring around one library call each (docs/tools.md).
add_library(smd_tool_support STATIC common/tool_support.cpp)
target_include_directories(smd_tool_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(smd_tool_support PUBLIC smd::smd CLI11::CLI11)
target_compile_definitions(smd_tool_support PRIVATE SMD_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
smd_target_warnings(smd_tool_support)

# The per-action Laban reading's neutral performances, for the tools that read efforts.
add_library(smd_tool_neutral STATIC common/neutral_actions.cpp)
target_include_directories(smd_tool_neutral PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(smd_tool_neutral PUBLIC smd::smd smd::recognition)
smd_target_warnings(smd_tool_neutral)

# A tool is its folder's .cpp files: main.cpp (the CLI wiring) and, where a tool has subcommands or
# a page to build, one file for each.
function(smd_add_tool name)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE smd_tool_support ${ARGN})
  target_compile_definitions(${name} PRIVATE SMD_VERSION="${PROJECT_VERSION}")
  smd_target_warnings(${name})
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

smd_add_tool(smd-info)
smd_add_tool(smd-recognize smd::recognition smd::laban smd_tool_neutral)
smd_add_tool(smd-synth smd::recognition smd::laban)
smd_add_tool(smd-check smd::recognition)
smd_add_tool(smd-learn smd::recognition)
smd_add_tool(smd-stylize smd::animation)
smd_add_tool(smd-extract smd::animation)
smd_add_tool(smd-character smd::animation)
smd_add_tool(smd-transfer smd::animation smd::recognition smd::laban smd::story)
smd_add_tool(smd-laban smd::laban smd::animation nlohmann_json::nlohmann_json)
smd_add_tool(smd-record smd::devices)
include(smd-view/assets.cmake) # three.js and the page, embedded at build time: sets SMD_VIEW_ASSETS
if(SMD_VIEW_ASSETS)
  smd_add_tool(smd-view smd::animation nlohmann_json::nlohmann_json $<BUILD_INTERFACE:smd::internal>)
  target_sources(smd-view PRIVATE ${SMD_VIEW_ASSETS})
  target_include_directories(smd-view PRIVATE smd-view)
endif()

# The bundled data the tools default to (action library, examples).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/actions ${PROJECT_SOURCE_DIR}/data/examples ${PROJECT_SOURCE_DIR}/data/characters
        DESTINATION ${CMAKE_INSTALL_DATADIR}/smd)
