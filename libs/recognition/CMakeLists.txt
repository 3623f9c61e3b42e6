# libs/recognition — motion tokens, the Segmenter, the token regular-expression engine (parse → AST →
# Thompson NFA → DFA), the Matcher, learning and overlap checks. Thesis §4.2, §6.2–6.4.
# Every JSON reader goes through the reading layer (never installed, never in a public header).
smd_add_library(recognition PUBLIC smd::smd
  PRIVATE $<BUILD_INTERFACE:smd::internal> nlohmann_json::nlohmann_json)
