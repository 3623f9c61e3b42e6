#pragma once
// The stages of format_glb (gltf_write.cpp runs them in this order on one WriteState): the plan of
// every character's nodes and of all names (gltf_write_nodes.cpp), per character its skins and nodes
// (gltf_write_nodes.cpp) with their meshes and materials (gltf_write_meshes.cpp) and its animations
// (gltf_write_animations.cpp), the "scene" animation, the polylines and surfaces
// (gltf_write_shapes.cpp), and the buffer, scene and .glb container (gltf_write_buffer.cpp).

#include "gltf_internal.hpp"

#include <glm/vec4.hpp>

#include <algorithm>
#include <cstddef>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace smd::animation::gltf {

// The buffer (gltf_write_buffer.cpp).

// The .glb's one buffer: every view starts 4-aligned.
struct Bin {
    std::vector<unsigned char> data;
    // Appends `size` bytes as a new buffer view of `model`; returns its index.
    int view(tinygltf::Model& model, const void* bytes, std::size_t size, int target, std::size_t stride = 0);
};

int add_accessor(tinygltf::Model& model, int view, int component_type, int type, std::size_t count, bool normalized,
                 std::vector<double> min, std::vector<double> max);

// An accessor of `components`-wide elements of T in a new view, with per-component min/max
// (computed on the stored values) when `with_bounds`.
template <class T>
int add_values(tinygltf::Model& model, Bin& bin, const std::vector<T>& values, std::size_t components,
               int component_type, int type, int target, bool normalized, bool with_bounds) {
    const std::size_t count = values.size() / components;
    std::vector<double> lo, hi;
    if (with_bounds) {
        lo.assign(components, std::numeric_limits<double>::infinity());
        hi.assign(components, -std::numeric_limits<double>::infinity());
        for (std::size_t i = 0; i < count; ++i)
            for (std::size_t c = 0; c < components; ++c) {
                lo[c] = std::min(lo[c], double(values[i * components + c]));
                hi[c] = std::max(hi[c], double(values[i * components + c]));
            }
    }
    const int view = bin.view(model, values.data(), values.size() * sizeof(T), target);
    return add_accessor(model, view, component_type, type, count, normalized, std::move(lo), std::move(hi));
}

// A FLOAT accessor with min/max.
inline int add_floats(tinygltf::Model& model, Bin& bin, const std::vector<float>& values, std::size_t components,
                      int type, int target) {
    return add_values(model, bin, values, components, TINYGLTF_COMPONENT_TYPE_FLOAT, type, target, false, true);
}

// What the stages share.

// A node to emit: planned per character before naming, so names can be settled file-wide.
struct PlannedNode {
    std::string name;
    int parent = -1; // planned index within the character, -1 for a scene root
    int source = -1; // node of the source document
    int joint = -1;  // skeleton joint
    int mesh = -1;   // generated mesh index
    bool skinned = false;
    bool placement = false;
};

struct CharacterPlan {
    std::string name;
    std::vector<PlannedNode> nodes;
    int first_node = 0; // index of nodes[0] in the output
    std::map<int, int> planned_of_source;
    std::vector<int> joint_nodes; // planned index per skeleton joint
    std::vector<std::string> animation_names;
};

// What of a source document is already in the output: offsets of its samplers, images, textures
// and materials (copied whole), and the accessors, views, meshes and weight sets copied so far.
struct DocumentCopy {
    int samplers = 0, images = 0, textures = 0, materials = 0;
    std::map<int, int> accessors, views, meshes;
    std::map<std::vector<int>, std::vector<int>> weights;
};

// What format_glb builds, stage by stage: the model and its buffer, the plans and names, what of
// each source document is copied, the scene's roots, the extensions, each character's first
// animation (for "scene").
struct WriteState {
    const GltfOutput& output;
    const GltfWriteOptions& options;
    WriteReport& report;
    tinygltf::Model model;
    Bin bin;
    std::vector<CharacterPlan> plans;
    std::vector<std::string> polyline_names;
    std::vector<std::string> surface_names;
    std::map<const GltfDocument*, DocumentCopy> copies;
    std::vector<int> scene_roots;
    std::set<std::string> extensions_used, extensions_required;
    std::vector<std::pair<std::size_t, int>> first_animation; // character, animation index
};

// Nodes and skins (gltf_write_nodes.cpp).

// Every character's nodes, then the names of characters, nodes, polylines, surfaces and animations;
// sizes model.nodes.
void plan_nodes(WriteState& w);
// Character c's skins and nodes (carried or generated meshes on them).
void emit_character(WriteState& w, std::size_t c);

// Meshes and materials (gltf_write_meshes.cpp).

// The document's samplers, images, textures and materials, copied on first use.
DocumentCopy& document_copy(WriteState& w, const GltfDocument& document);
int copy_accessor(WriteState& w, const GltfDocument& document, DocumentCopy& copy, int accessor);
// A carried mesh with its accessors (skin weights renormalized when needed), copied once.
int copy_mesh(WriteState& w, const GltfDocument& document, int mesh);
int emit_generated_mesh(WriteState& w, const SkinnedMesh& mesh, std::size_t joint_count);
int add_material(WriteState& w, const std::string& name, const glm::vec4& color, bool unlit);

// Animations (gltf_write_animations.cpp).

// An extras JSON object as a tinygltf value ("" gives none); throws smd::Error naming `where`.
tinygltf::Value parse_extras(const std::string& text, const std::string& where);
// Character c's animations: LINEAR samplers on one time accessor per (frame count, rate).
void emit_animations(WriteState& w, std::size_t c);
// "scene": every character's first animation, reusing their samplers' data.
void emit_scene_animation(WriteState& w);

// Polylines and surfaces (gltf_write_shapes.cpp).

void emit_polylines(WriteState& w);
void emit_surfaces(WriteState& w);

// The container (gltf_write_buffer.cpp).

// The scene, asset, buffer and extension lists, then the .glb bytes.
std::string finish_glb(WriteState& w);

} // namespace smd::animation::gltf
