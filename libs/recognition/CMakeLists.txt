# libs/recognition — motion tokens, the Segmenter, the token regular-expression engine (parse → AST →
# Thompson NFA → DFA), the Matcher, learning and overlap checks. Thesis §4.2, §6.2–6.4.
add_library(smd_recognition STATIC
  src/token.cpp
  src/pattern_parser.cpp
  src/ast.cpp
  src/nfa.cpp
  src/dfa.cpp
  src/pattern.cpp
  src/segmenter.cpp
  src/calibration.cpp
  src/matcher.cpp
  src/approximate.cpp
  src/parser.cpp
  src/synth.cpp
  src/recognize.cpp
  src/templates.cpp
  src/learn.cpp
  src/overlap.cpp
  src/authoring.cpp
  src/fewshot.cpp
  src/dataset.cpp
)
add_library(smd::recognition ALIAS smd_recognition)
set_target_properties(smd_recognition PROPERTIES EXPORT_NAME recognition POSITION_INDEPENDENT_CODE ON)
target_include_directories(smd_recognition PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(smd_recognition PUBLIC smd::smd)
target_link_libraries(smd_recognition PRIVATE nlohmann_json::nlohmann_json)
# Every JSON reader goes through the reading layer (never installed, never in a public header).
target_link_libraries(smd_recognition PRIVATE $<BUILD_INTERFACE:smd::internal>)
smd_target_warnings(smd_recognition)

install(TARGETS smd_recognition EXPORT smdTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/smd DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
