#pragma once
// Private to the glTF reader, the ground reader and the writer: tinygltf (always included through
// here, so every translation unit sees the same configuration macros), the document's parsed form,
// the bounds-checked accessor reader (gltf_accessors.cpp) and the wording of their messages.

// No image decoding or encoding: images are carried as their encoded bytes (see gltf_load.cpp), so
// neither stb_image nor stb_image_write is needed.
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#include <tiny_gltf.h>

#include <smd/animation/gltf.hpp>
#include <smd/error.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace smd::animation {

struct GltfDocument::Impl {
    std::string file;
    tinygltf::Model model;
    std::vector<int> parent;             // per node, -1 for roots
    std::vector<std::string> node_names; // per node, unique in the file
    struct Character {
        std::string name;
        std::vector<int> skins;
        std::vector<int> joints;        // node of each skeleton joint
        std::vector<int> skinned_nodes; // nodes whose skin is one of `skins`
        int placement_node = -1;        // our placement node, stripped from the skeleton
    };
    std::vector<Character> characters;
};

namespace gltf {

// An accessor's elements as doubles (element-major, `components` per element), normalized integers
// mapped to [0, 1] / [-1, 1] as the spec says, sparse substitutions applied. Every index, size and
// offset is checked against the document: throws smd::Error naming the file and `what`.
struct AccessorData {
    std::size_t count = 0;
    std::size_t components = 0;
    std::vector<double> values;
};
AccessorData read_accessor(const tinygltf::Model& model, int accessor, const std::string& file,
                           const std::string& what);

// Checks that an accessor's elements (and sparse parts) lie inside their buffer views and buffers.
void check_accessor(const tinygltf::Model& model, int accessor, const std::string& file, const std::string& what);

// Bytes per component / components per element, 0 for unknown enums.
std::size_t component_size(int component_type);
std::size_t component_count(int type);

[[noreturn]] inline void fail(const std::string& file, const std::string& where, const std::string& message) {
    throw Error(Location{file, {}, {}, where}, message);
}

inline std::string in_quotes(const std::string& name) { return "'" + name + "'"; }

// "node 3" or "node 3 ('Hips')": how messages name a node of the file.
inline std::string node_label(const tinygltf::Model& model, std::size_t n) {
    const std::string& name = model.nodes[n].name;
    return "node " + std::to_string(n) + (name.empty() ? "" : " (" + in_quotes(name) + ")");
}

// The morph targets of a node's mesh (its first primitive's; glTF requires all to have as many),
// 0 for a node without a mesh.
inline std::size_t morph_targets(const tinygltf::Model& model, const tinygltf::Node& node) {
    if (node.mesh < 0 || model.meshes[std::size_t(node.mesh)].primitives.empty()) return 0;
    return model.meshes[std::size_t(node.mesh)].primitives.front().targets.size();
}

template <class T>
bool valid_index(int index, const std::vector<T>& items) {
    return index >= 0 && std::size_t(index) < items.size();
}

} // namespace gltf
} // namespace smd::animation
