#pragma once
// Private to the glTF reader and writer: tinygltf (always included through here, so every
// translation unit sees the same configuration macros), the document's parsed form and the
// bounds-checked accessor reader both sides use.

// No image decoding or encoding: images are carried as their encoded bytes (see gltf_read.cpp), so
// neither stb_image nor stb_image_write is needed.
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#include <tiny_gltf.h>

#include <smd/animation/gltf.hpp>
#include <smd/error.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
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

[[noreturn]] void fail(const std::string& file, const std::string& where, const std::string& message);

// JSON syntax (line and column), asset version and required extensions, before tinygltf sees it.
void precheck_json(std::string_view text, const std::string& file, const std::string& where);

// File access for tinygltf: external URIs only inside `base_dir` ("" = none; tinygltf would also try
// the working directory), never writing, and at most kMaxResourceBytes of them for one asset (the
// buffers and images a character needs are a few to a few hundred MB; images stay encoded).
inline constexpr std::uint64_t kMaxResourceBytes = std::uint64_t{1} << 30;
struct FsContext {
    std::string base_dir;
    std::uint64_t read_bytes = 0; // of external resources so far
};
tinygltf::FsCallbacks file_callbacks(FsContext& context);

} // namespace gltf
} // namespace smd::animation
