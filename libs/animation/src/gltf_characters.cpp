// gltf::read_characters, gltf::carriers and gltf::warn_uncarried (gltf_read.hpp): the skins of a
// loaded glTF document (glTF 2.0 §3.7.3) grouped into characters, each with its Skeleton, name and
// placement. Decisions: docs/decisions.md#gltf, and:
//  - Skins sharing a joint (RobotExpressive's two skins) are one character. The skeleton is the
//    skins' joints plus all their ancestors, in node-tree pre-order (parents first).
//  - A skin without inverseBindMatrices is an error (the spec implies identity, which is almost
//    always an authoring mistake) unless GltfReadOptions::allow_missing_inverse_bind_matrices.
//    Joints that are in no skin (ancestors) get the inverse of their rest world matrix.
//  - Node names are made unique file-wide, joints first: unnamed nodes "node_<i>", repeats "_2"...
//  - The placement node write_glb puts above each character (extras {"smd":"character"}) is not a
//    joint when read back: it gives the character's name and placement.
#include "gltf_load.hpp"
#include "gltf_read.hpp"
#include "unique_name.hpp"

#include <smd/animation/pose.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numeric>
#include <set>

namespace smd::animation::gltf {

namespace {

using Impl = GltfDocument::Impl;

// Parents from children lists; rejects bad indices, several parents and cycles.
std::vector<int> parents(const tinygltf::Model& model, const std::string& file) {
    const std::size_t n = model.nodes.size();
    std::vector<int> parent(n, -1);
    for (std::size_t i = 0; i < n; ++i)
        for (int c : model.nodes[i].children) {
            if (!valid_index(c, model.nodes))
                fail(file, node_label(model, i), "child " + std::to_string(c) + " does not exist");
            if (std::size_t(c) == i) fail(file, node_label(model, i), "is its own child");
            if (parent[std::size_t(c)] != -1)
                fail(file, node_label(model, std::size_t(c)),
                     "has two parents (nodes " + std::to_string(parent[std::size_t(c)]) + " and " + std::to_string(i) +
                         ")");
            parent[std::size_t(c)] = int(i);
        }
    std::vector<char> ok(n, 0), on_path(n, 0);
    std::vector<std::size_t> path;
    for (std::size_t i = 0; i < n; ++i) {
        path.clear();
        int j = int(i);
        while (j != -1 && !ok[std::size_t(j)]) {
            if (on_path[std::size_t(j)])
                fail(file, node_label(model, std::size_t(j)), "is part of a cycle of children");
            on_path[std::size_t(j)] = 1;
            path.push_back(std::size_t(j));
            j = parent[std::size_t(j)];
        }
        for (std::size_t k : path) {
            ok[k] = 1;
            on_path[k] = 0;
        }
    }
    return parent;
}

// All nodes in pre-order: roots in index order, children in their listed order.
std::vector<int> preorder(const tinygltf::Model& model, const std::vector<int>& parent) {
    std::vector<int> order;
    order.reserve(model.nodes.size());
    std::vector<int> stack;
    for (std::size_t r = 0; r < model.nodes.size(); ++r) {
        if (parent[r] != -1) continue;
        stack.push_back(int(r));
        while (!stack.empty()) {
            const int n = stack.back();
            stack.pop_back();
            order.push_back(n);
            const auto& children = model.nodes[std::size_t(n)].children;
            for (auto it = children.rbegin(); it != children.rend(); ++it)
                stack.push_back(*it);
        }
    }
    return order;
}

std::vector<std::string> unique_names(const tinygltf::Model& model, const std::vector<char>& is_joint) {
    const std::size_t n = model.nodes.size();
    std::vector<std::string> names(n);
    std::set<std::string> taken;
    for (int pass = 0; pass < 2; ++pass)
        for (std::size_t i = 0; i < n; ++i) {
            const bool joints_pass = pass == 0;
            if (bool(is_joint[i]) != joints_pass) continue;
            const std::string& name = model.nodes[i].name;
            if (!name.empty() && taken.insert(name).second) names[i] = name;
        }
    for (int pass = 0; pass < 2; ++pass)
        for (std::size_t i = 0; i < n; ++i) {
            const bool joints_pass = pass == 0;
            if (bool(is_joint[i]) != joints_pass || !names[i].empty()) continue;
            names[i] =
                unique_name(model.nodes[i].name.empty() ? "node_" + std::to_string(i) : model.nodes[i].name, taken);
        }
    return names;
}

// A node's rest transform: its matrix decomposed, or its TRS.
Transform rest_transform(const tinygltf::Node& node, const std::string& file, const std::string& where) {
    const NodeTransform local = node_transform(node, file, where);
    if (local.matrix) return from_matrix(*local.matrix);
    Transform t;
    if (local.translation) t.translation = *local.translation;
    if (local.rotation) t.rotation = *local.rotation;
    if (local.scale) t.scale = *local.scale;
    return t;
}

bool is_placement_node(const tinygltf::Node& node) {
    if (!node.extras.IsObject() || !node.extras.Has("smd")) return false;
    const tinygltf::Value& v = node.extras.Get("smd");
    return v.IsString() && v.Get<std::string>() == "character";
}

struct UnionFind {
    std::vector<std::size_t> up;
    explicit UnionFind(std::size_t n) : up(n) { std::iota(up.begin(), up.end(), std::size_t{0}); }
    std::size_t find(std::size_t x) {
        while (up[x] != x)
            x = up[x] = up[up[x]];
        return x;
    }
    void join(std::size_t a, std::size_t b) { up[find(a)] = find(b); }
};

std::string file_stem(const std::string& source) {
    std::string stem = std::filesystem::path(source).stem().string();
    return stem.empty() ? std::string("character") : stem;
}

struct CharacterBuilder {
    const std::string& file;
    const GltfReadOptions& options;
    Impl& doc;
    std::vector<std::string>& warnings;
    std::vector<Skeleton> skeletons;
    std::vector<Transform> placements;

    void build_characters() {
        const tinygltf::Model& model = doc.model;
        const std::size_t nskins = model.skins.size();
        std::vector<char> is_joint(model.nodes.size(), 0);
        UnionFind groups(nskins);
        std::map<int, std::size_t> joint_skin;
        for (std::size_t s = 0; s < nskins; ++s)
            for (int j : model.skins[s].joints) {
                is_joint[std::size_t(j)] = 1;
                const auto [it, fresh] = joint_skin.emplace(j, s);
                if (!fresh) groups.join(s, it->second);
            }
        doc.node_names = unique_names(model, is_joint);
        const std::vector<int> order = preorder(model, doc.parent);

        std::map<std::size_t, std::size_t> group_character;
        for (std::size_t s = 0; s < nskins; ++s) {
            const auto [it, fresh] = group_character.emplace(groups.find(s), doc.characters.size());
            if (fresh) doc.characters.emplace_back();
            doc.characters[it->second].skins.push_back(int(s));
        }
        for (std::size_t n = 0; n < model.nodes.size(); ++n) {
            const int skin = model.nodes[n].skin;
            if (skin >= 0)
                doc.characters[group_character[groups.find(std::size_t(skin))]].skinned_nodes.push_back(int(n));
        }
        for (Impl::Character& ch : doc.characters)
            build_skeleton(ch, order);
        name_characters();
    }

    void build_skeleton(Impl::Character& ch, const std::vector<int>& order) {
        const tinygltf::Model& model = doc.model;
        std::vector<char> in(model.nodes.size(), 0), in_skin(model.nodes.size(), 0);
        for (int s : ch.skins)
            for (int j : model.skins[std::size_t(s)].joints) {
                in_skin[std::size_t(j)] = 1;
                for (int a = j; a != -1 && !in[std::size_t(a)]; a = doc.parent[std::size_t(a)])
                    in[std::size_t(a)] = 1;
            }
        for (int n : order)
            if (in[std::size_t(n)]) ch.joints.push_back(n);
        // Our placement node: the single top node, no joint of any skin, marked in its extras.
        Transform placement;
        const int top = ch.joints.front();
        const bool single_root = std::count_if(ch.joints.begin(), ch.joints.end(),
                                               [&](int n) { return doc.parent[std::size_t(n)] == -1; }) == 1;
        if (single_root && !in_skin[std::size_t(top)] && ch.joints.size() > 1 &&
            is_placement_node(model.nodes[std::size_t(top)])) {
            ch.placement_node = top;
            placement = rest_transform(model.nodes[std::size_t(top)], file, node_label(model, std::size_t(top)));
            ch.joints.erase(ch.joints.begin());
        }
        std::map<int, std::size_t> index;
        Skeleton skeleton;
        std::vector<char> has_ibm;
        for (int n : ch.joints) {
            Joint joint;
            joint.name = doc.node_names[std::size_t(n)];
            const int p = doc.parent[std::size_t(n)];
            joint.parent = p == -1 || p == ch.placement_node ? -1 : int(index.at(p));
            joint.rest = rest_transform(model.nodes[std::size_t(n)], file, node_label(model, std::size_t(n)));
            index[n] = skeleton.joints.size();
            skeleton.joints.push_back(joint);
            has_ibm.push_back(0);
        }
        const std::vector<glm::dmat4> world = forward_kinematics(skeleton, rest_pose(skeleton));
        for (int s : ch.skins) {
            const tinygltf::Skin& skin = model.skins[std::size_t(s)];
            const std::string where =
                "skin " + std::to_string(s) + (skin.name.empty() ? "" : " (" + in_quotes(skin.name) + ")");
            if (skin.inverseBindMatrices < 0) {
                if (!options.allow_missing_inverse_bind_matrices)
                    fail(
                        file, where,
                        "has no inverseBindMatrices (glTF implies identity, which is almost always an authoring error; "
                        "allow_missing_inverse_bind_matrices accepts it)");
                warnings.push_back(file + ": " + where + ": no inverseBindMatrices, identity used");
                for (int j : skin.joints) {
                    const std::size_t k = index.at(j);
                    if (!has_ibm[k]) skeleton.joints[k].inverse_bind = glm::dmat4(1.0);
                    has_ibm[k] = 1;
                }
                continue;
            }
            const AccessorData ibm =
                read_accessor(model, skin.inverseBindMatrices, file, where + ", inverseBindMatrices");
            const tinygltf::Accessor& a = model.accessors[std::size_t(skin.inverseBindMatrices)];
            if (a.type != TINYGLTF_TYPE_MAT4 || a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT)
                fail(file, where + ", inverseBindMatrices", "must be a MAT4 FLOAT accessor");
            if (ibm.count < skin.joints.size())
                fail(file, where + ", inverseBindMatrices",
                     std::to_string(ibm.count) + " matrices for " + std::to_string(skin.joints.size()) + " joints");
            if (!all_finite(ibm.values)) fail(file, where + ", inverseBindMatrices", "not finite");
            std::size_t differing = 0;
            for (std::size_t i = 0; i < skin.joints.size(); ++i) {
                const std::size_t k = index.at(skin.joints[i]);
                const glm::dmat4 m = to_dmat4(ibm.values, i * 16);
                if (!has_ibm[k]) {
                    skeleton.joints[k].inverse_bind = m;
                    has_ibm[k] = 1;
                    continue;
                }
                double diff = 0.0;
                for (int c = 0; c < 4; ++c)
                    for (int r = 0; r < 4; ++r)
                        diff = std::max(diff, std::abs(m[c][r] - skeleton.joints[k].inverse_bind[c][r]));
                if (diff > 1e-4) ++differing;
            }
            // Legitimate (each skin binds its own mesh, FBX2glTF bakes the mesh transform in), and
            // carried unchanged on write; only the Skeleton can hold one matrix per joint.
            if (differing > 0)
                warnings.push_back(file + ": " + where + ": " + std::to_string(differing) +
                                   " joints have other inverse bind matrices than in an earlier skin of the "
                                   "character; the skeleton keeps the first");
        }
        for (std::size_t k = 0; k < skeleton.joints.size(); ++k)
            if (!has_ibm[k]) skeleton.joints[k].inverse_bind = glm::inverse(world[k]);
        try {
            skeleton.validate();
        } catch (const Error& e) {
            throw Error(Location{file, {}, {}, e.location().where}, e.message());
        }
        skeletons.push_back(std::move(skeleton));
        placements.push_back(placement);
    }

    void name_characters() {
        const tinygltf::Model& model = doc.model;
        const std::string stem = file_stem(file);
        std::set<std::string> taken;
        for (std::size_t c = 0; c < doc.characters.size(); ++c) {
            Impl::Character& ch = doc.characters[c];
            std::string name;
            if (ch.placement_node >= 0)
                name = doc.node_names[std::size_t(ch.placement_node)];
            else if (doc.characters.size() == 1)
                name = stem;
            else if (!model.skins[std::size_t(ch.skins.front())].name.empty())
                name = model.skins[std::size_t(ch.skins.front())].name;
            else
                name = stem + "_" + std::to_string(c + 1);
            ch.name = unique_name(name, taken);
            skeletons[c].name = ch.name;
        }
    }
};

} // namespace

std::vector<GltfCharacter> read_characters(Impl& doc, const GltfReadOptions& options,
                                           std::vector<std::string>& warnings) {
    doc.parent = parents(doc.model, doc.file);
    CharacterBuilder builder{doc.file, options, doc, warnings, {}, {}};
    builder.build_characters();
    std::vector<GltfCharacter> characters;
    for (std::size_t c = 0; c < doc.characters.size(); ++c) {
        GltfCharacter ch;
        ch.name = doc.characters[c].name;
        ch.skeleton = std::move(builder.skeletons[c]);
        ch.placement = builder.placements[c];
        ch.document_character = c;
        characters.push_back(std::move(ch));
    }
    return characters;
}

std::vector<int> carriers(const Impl& doc) {
    const tinygltf::Model& model = doc.model;
    std::vector<int> carrier(model.nodes.size(), -1);
    std::set<int> joints;
    for (const Impl::Character& ch : doc.characters)
        joints.insert(ch.joints.begin(), ch.joints.end());
    for (std::size_t c = 0; c < doc.characters.size(); ++c) {
        const Impl::Character& ch = doc.characters[c];
        std::vector<int> stack(ch.joints.begin(), ch.joints.end());
        stack.insert(stack.end(), ch.skinned_nodes.begin(), ch.skinned_nodes.end());
        while (!stack.empty()) {
            const int n = stack.back();
            stack.pop_back();
            if (carrier[std::size_t(n)] != -1) continue;
            carrier[std::size_t(n)] = int(c);
            // Attachments: not another character's joints or skinned meshes (a shared ancestor
            // has the other armature below it).
            for (int child : model.nodes[std::size_t(n)].children)
                if (!joints.count(child) && model.nodes[std::size_t(child)].skin < 0) stack.push_back(child);
        }
    }
    return carrier;
}

void warn_uncarried(const Impl& doc, std::vector<std::string>& warnings) {
    const std::string& file = doc.file;
    const tinygltf::Model& model = doc.model;
    const std::vector<int> carrier = carriers(doc);
    for (std::size_t n = 0; n < model.nodes.size(); ++n)
        if (carrier[n] == -1 && model.nodes[n].mesh >= 0)
            warnings.push_back(file + ": " + node_label(model, n) +
                               " has a mesh but belongs to no character; it is not carried into written files");
    if (doc.characters.empty()) warnings.push_back(file + ": no skins, so no characters");
}

} // namespace smd::animation::gltf
