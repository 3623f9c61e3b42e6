# libs/laban — Laban Effort analysis. For now: the Gaussian HMM (initialisation by equal-length
# segmentation, log-space forward/backward/Viterbi, Baum–Welch over many sequences) and its
# smd-hmm/1 file format. Thesis §4.4.2.
file(GLOB SMD_LABAN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(smd_laban STATIC ${SMD_LABAN_SOURCES})
add_library(smd::laban ALIAS smd_laban)
set_target_properties(smd_laban PROPERTIES EXPORT_NAME laban POSITION_INDEPENDENT_CODE ON)
target_include_directories(smd_laban PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# smd::internal: the one JSON reading layer (model files, smd-hmm/1, sequence data, dataset
# manifests), never installed; nlohmann_json builds what the writers write.
target_link_libraries(smd_laban PUBLIC smd::smd PRIVATE $<BUILD_INTERFACE:smd::internal> nlohmann_json::nlohmann_json)
smd_target_warnings(smd_laban)

install(TARGETS smd_laban EXPORT smdTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/smd DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
