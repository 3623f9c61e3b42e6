# libs/animation — skeletons, clips, sampling and FK, glTF and BVH I/O, skeleton partition, stages,
# operators, Laban modifiers, IK, transitions, trajectory and sequence transfer. Thesis ch. 5.
file(GLOB SMD_ANIMATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(smd_animation STATIC ${SMD_ANIMATION_SOURCES})
add_library(smd::animation ALIAS smd_animation)
set_target_properties(smd_animation PROPERTIES EXPORT_NAME animation POSITION_INDEPENDENT_CODE ON)
target_include_directories(smd_animation PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(smd_animation PUBLIC smd::smd PRIVATE nlohmann_json::nlohmann_json)
# Every JSON reader goes through the reading layer (never installed, never in a public header).
target_link_libraries(smd_animation PRIVATE $<BUILD_INTERFACE:smd::internal>)
# tinygltf stays private (DESIGN §2): only src/ includes it, through src/gltf_internal.hpp.
target_include_directories(smd_animation SYSTEM PRIVATE ${SMD_TINYGLTF_INCLUDE_DIR})
smd_target_warnings(smd_animation)

install(TARGETS smd_animation EXPORT smdTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/smd DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
