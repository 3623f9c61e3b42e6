#pragma once
// gltf::load / gltf::load_file: the one loader of the character reader (read_gltf) and the ground
// reader (read_ground) — a .glb's container or a .gltf's text, the JSON pre-check, tinygltf under
// the external-resource policy, its errors filtered — plus the structure checks and node transforms
// both readers apply to what it returns.

#include "gltf_internal.hpp"

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace smd::animation::gltf {

// External resources (buffers, images) of one asset are read only from files inside its folder
// (symbolic links resolved; tinygltf would also try the working directory), never written, and at
// most this many bytes of them in all (a character needs a few to a few hundred MB; images stay
// encoded). Their URIs are checked before tinygltf sees them (no "..", absolute paths, schemes).
inline constexpr std::uint64_t kMaxResourceBytes = std::uint64_t{1} << 30;

struct LoadOptions {
    // The folder external URIs resolve in; "" allows none (an error names the URI, data: URIs
    // always work). load_file sets it to the file's folder.
    std::string base_dir;
    // Characters keep the images' encoded bytes (written files embed them again); a ground needs
    // none: they are accepted, not kept.
    bool keep_images = true;
};

struct Loaded {
    tinygltf::Model model;
    std::vector<std::string> warnings; // tinygltf's, one line "<file>: ..." (or none)
};

// Detects a .glb by its magic (else the bytes are a .gltf's JSON), checks the GLB container
// (glb_json_chunk) and the JSON (syntax with line and column, asset.version 2.x, extensionsRequired
// we carry, resource URIs), then loads it with tinygltf. tinygltf's complaint about a skin without
// inverseBindMatrices is dropped (the readers decide). Throws smd::Error naming `file`.
Loaded load(std::string_view bytes, const std::string& file, const LoadOptions& options);
// The file at `path`, its external resources resolved in resource_folder(path).
Loaded load_file(const std::string& path, LoadOptions options);
// The folder beside a file: its parent, "." for a bare name.
std::string resource_folder(const std::string& path);

// Every buffer view names a buffer and lies inside it (and, with `strides`, has a byteStride of 0
// or 4..252). Throws smd::Error naming `file` and the buffer view.
void check_buffer_views(const tinygltf::Model& model, const std::string& file, bool strides);
// Every index the reader or the writer follows: buffers hold data, buffer views (with strides),
// accessors (check_accessor), images, textures, materials, primitives, skins, nodes and scenes.
void check_structure(const tinygltf::Model& model, const std::string& file);

bool all_finite(const std::vector<double>& values);
// The 16 numbers from `at` as a matrix, column-major as glTF stores them.
glm::dmat4 to_dmat4(const std::vector<double>& values, std::size_t at);

// A node's local transform as the file gives it, checked: a matrix of 16 finite numbers, or the
// parts present of translation (3), rotation (4, normalized; a zero-length one is refused) and
// scale (3). `where` names the node in messages.
struct NodeTransform {
    std::optional<glm::dmat4> matrix;
    std::optional<glm::dvec3> translation;
    std::optional<glm::dquat> rotation;
    std::optional<glm::dvec3> scale;
};
NodeTransform node_transform(const tinygltf::Node& node, const std::string& file, const std::string& where);

} // namespace smd::animation::gltf
