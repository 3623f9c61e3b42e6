#pragma once
// A skinned triangle mesh the project generates itself (the mannequin, bone capsules for BVH
// skeletons). Meshes read from glTF files are carried through by the glTF layer unchanged.

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace smd::animation {

struct SkinnedMesh {
    std::string name;
    std::vector<glm::vec3> positions;   // bind pose, model space, metres
    std::vector<glm::vec3> normals;     // unit length
    std::vector<std::array<std::uint16_t, 4>> joints;  // skeleton joint indices
    std::vector<glm::vec4> weights;     // sum to 1
    std::vector<std::uint32_t> indices; // triangles, counter-clockwise seen from outside
    glm::vec4 color{0.8f, 0.8f, 0.8f, 1.0f};  // base colour of its material (linear RGBA)
};

} // namespace smd::animation
