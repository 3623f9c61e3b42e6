# libs/animation — skeletons, clips, sampling and FK, glTF and BVH I/O, skeleton partition, stages,
# operators, Laban modifiers, IK, transitions, trajectory and sequence transfer. Thesis ch. 5.
# Every JSON reader goes through the reading layer (never installed, never in a public header).
# Eigen (header only): the least-squares solve of contact deformation (contact_deform.cpp
# alone); no public header includes it, so the exported package does not name it.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
smd_add_library(animation PUBLIC smd::smd
  PRIVATE $<BUILD_INTERFACE:smd::internal> $<BUILD_INTERFACE:Eigen3::Eigen> nlohmann_json::nlohmann_json)
# tinygltf stays private (DESIGN §2): only src/ includes it, through src/gltf_internal.hpp.
target_include_directories(smd_animation SYSTEM PRIVATE ${SMD_TINYGLTF_INCLUDE_DIR})
