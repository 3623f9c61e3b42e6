// gltf::plan_nodes and gltf::emit_character (gltf_write.hpp): the node tree of a written file —
// each character under its placement node, joints, skinned mesh nodes at the scene root, rigid
// attachments under their joints — with every name settled file-wide before any node is emitted,
// and each character's skins (carried, or generated from its skeleton's inverse bind matrices).
#include "gltf_write.hpp"
#include "unique_name.hpp"

#include <algorithm>

namespace smd::animation::gltf {

namespace {

using tinygltf::Value;
using Impl = GltfDocument::Impl;

Value smd_marker() {
    Value::Object o;
    o.emplace("smd", Value(std::string("character")));
    return Value(std::move(o));
}

void plan_document_nodes(const GltfOutputCharacter& ch, CharacterPlan& p) {
    const Impl& doc = ch.document->impl();
    const Impl::Character& dc = doc.characters[ch.document_character];
    const tinygltf::Model& src = doc.model;
    std::set<int> joints; // of every character of the document: never attachments
    for (const Impl::Character& other : doc.characters)
        joints.insert(other.joints.begin(), other.joints.end());
    std::set<int> skinned(dc.skinned_nodes.begin(), dc.skinned_nodes.end());
    for (std::size_t j = 0; j < dc.joints.size(); ++j) {
        PlannedNode n;
        n.name = ch.skeleton.joints[j].name;
        n.parent = ch.skeleton.joints[j].parent < 0 ? 0 : p.joint_nodes[std::size_t(ch.skeleton.joints[j].parent)];
        n.source = dc.joints[j];
        n.joint = int(j);
        n.skinned = skinned.count(n.source) > 0;
        p.planned_of_source[n.source] = int(p.nodes.size());
        p.joint_nodes.push_back(int(p.nodes.size()));
        p.nodes.push_back(n);
    }
    for (int s : dc.skinned_nodes) {
        if (joints.count(s)) continue; // a joint with a mesh: emitted as that joint
        PlannedNode n;
        n.name = doc.node_names[std::size_t(s)];
        n.source = s;
        n.skinned = true;
        p.planned_of_source[s] = int(p.nodes.size());
        p.nodes.push_back(n);
    }
    // Attachments: non-joint descendants of joints and skinned nodes, skinned nodes excluded.
    std::vector<int> stack;
    for (std::size_t k = p.nodes.size(); k-- > 1;)
        stack.push_back(int(k));
    while (!stack.empty()) {
        const int planned = stack.back();
        stack.pop_back();
        const int source = p.nodes[std::size_t(planned)].source;
        const auto& children = src.nodes[std::size_t(source)].children;
        for (auto it = children.rbegin(); it != children.rend(); ++it) {
            const int child = *it;
            if (joints.count(child) || p.planned_of_source.count(child) || src.nodes[std::size_t(child)].skin >= 0)
                continue;
            PlannedNode n;
            n.name = doc.node_names[std::size_t(child)];
            n.parent = planned;
            n.source = child;
            p.planned_of_source[child] = int(p.nodes.size());
            stack.push_back(int(p.nodes.size()));
            p.nodes.push_back(n);
        }
    }
}

void plan_generated_nodes(const GltfOutputCharacter& ch, CharacterPlan& p) {
    for (std::size_t j = 0; j < ch.skeleton.joints.size(); ++j) {
        PlannedNode n;
        n.name = ch.skeleton.joints[j].name;
        n.parent = ch.skeleton.joints[j].parent < 0 ? 0 : p.joint_nodes[std::size_t(ch.skeleton.joints[j].parent)];
        n.joint = int(j);
        p.joint_nodes.push_back(int(p.nodes.size()));
        p.nodes.push_back(n);
    }
    for (std::size_t k = 0; k < ch.meshes.size(); ++k) {
        PlannedNode n;
        n.name = ch.meshes[k].name.empty() ? "mesh_" + std::to_string(k + 1) : ch.meshes[k].name;
        n.mesh = int(k);
        n.skinned = true;
        p.nodes.push_back(n);
    }
}

void plan_animation_names(WriteState& glb) {
    const bool scene = glb.output.characters.size() > 1 || glb.output.always_scene;
    std::map<std::string, std::set<std::size_t>> users;
    std::vector<std::vector<std::string>> bases(glb.plans.size());
    for (std::size_t c = 0; c < glb.plans.size(); ++c)
        for (const GltfAnimation& a : glb.output.characters[c].animations) {
            bases[c].push_back(a.clip.name.empty() ? std::string("animation") : a.clip.name);
            users[bases[c].back()].insert(c);
        }
    std::set<std::string> taken;
    if (scene) taken.insert("scene");
    for (std::size_t c = 0; c < glb.plans.size(); ++c)
        for (std::string base : bases[c]) {
            if (users[base].size() > 1 || (scene && base == "scene")) base = glb.plans[c].name + "_" + base;
            glb.plans[c].animation_names.push_back(unique_name(base, taken));
        }
}

void set_trs(tinygltf::Node& node, const Transform& t) {
    if (t.translation != glm::dvec3(0.0)) node.translation = {t.translation.x, t.translation.y, t.translation.z};
    const glm::dquat q = glm::normalize(t.rotation);
    if (q != glm::dquat(1, 0, 0, 0)) node.rotation = {q.x, q.y, q.z, q.w};
    if (t.scale != glm::dvec3(1.0)) node.scale = {t.scale.x, t.scale.y, t.scale.z};
}

// Character c's skins, in the output: its document's (joints and inverse bind matrices carried),
// after the document's samplers, images, textures and materials; or one generated from its skeleton.
std::vector<int> emit_skins(WriteState& glb, std::size_t c) {
    const GltfOutputCharacter& ch = glb.output.characters[c];
    const CharacterPlan& p = glb.plans[c];
    const Impl* doc = ch.document ? &ch.document->impl() : nullptr;
    std::vector<int> skins;
    if (doc) {
        document_copy(glb, *ch.document);
        const Impl::Character& dc = doc->characters[ch.document_character];
        for (int s : dc.skins) {
            const tinygltf::Skin& src = doc->model.skins[std::size_t(s)];
            tinygltf::Skin skin;
            skin.name = src.name;
            skin.extras = src.extras;
            for (int j : src.joints)
                skin.joints.push_back(p.first_node + p.planned_of_source.at(j));
            if (src.inverseBindMatrices >= 0)
                skin.inverseBindMatrices =
                    copy_accessor(glb, *ch.document, glb.copies[ch.document.get()], src.inverseBindMatrices);
            if (src.skeleton >= 0 && p.planned_of_source.count(src.skeleton))
                skin.skeleton = p.first_node + p.planned_of_source.at(src.skeleton);
            glb.model.skins.push_back(std::move(skin));
            skins.push_back(int(glb.model.skins.size()) - 1);
        }
    } else {
        tinygltf::Skin skin;
        skin.name = p.name;
        std::vector<float> ibm;
        for (std::size_t j = 0; j < ch.skeleton.joints.size(); ++j) {
            skin.joints.push_back(p.first_node + p.joint_nodes[j]);
            const glm::dmat4& m = ch.skeleton.joints[j].inverse_bind;
            for (int col = 0; col < 4; ++col)
                for (int row = 0; row < 4; ++row)
                    ibm.push_back(float(m[col][row]));
        }
        // Exactly representable bottom row: the validator checks it is (0, 0, 0, 1).
        for (std::size_t j = 0; j < ch.skeleton.joints.size(); ++j) {
            float* m = &ibm[j * 16];
            m[3] = m[7] = m[11] = 0.0f;
            m[15] = 1.0f;
        }
        const int view = glb.bin.view(glb.model, ibm.data(), ibm.size() * sizeof(float), 0);
        skin.inverseBindMatrices = add_accessor(glb.model, view, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_MAT4,
                                                ch.skeleton.joints.size(), false, {}, {});
        glb.model.skins.push_back(std::move(skin));
        skins.push_back(int(glb.model.skins.size()) - 1);
    }
    return skins;
}

} // namespace

void plan_nodes(WriteState& glb) {
    std::set<std::string> character_names;
    for (std::size_t c = 0; c < glb.output.characters.size(); ++c) {
        const GltfOutputCharacter& ch = glb.output.characters[c];
        CharacterPlan p;
        std::string base = ch.name;
        if (base.empty()) base = ch.skeleton.name.empty() ? "character_" + std::to_string(c + 1) : ch.skeleton.name;
        p.name = unique_name(base, character_names);
        PlannedNode root;
        root.name = p.name;
        root.placement = true;
        p.nodes.push_back(root);
        if (ch.document)
            plan_document_nodes(ch, p);
        else
            plan_generated_nodes(ch, p);
        glb.plans.push_back(std::move(p));
    }
    // Names used by several characters get the character's name in front, in each of them.
    std::map<std::string, std::set<std::size_t>> users;
    for (std::size_t c = 0; c < glb.plans.size(); ++c)
        for (const PlannedNode& n : glb.plans[c].nodes)
            users[n.name].insert(c);
    std::set<std::string> taken(character_names);
    for (std::size_t c = 0; c < glb.plans.size(); ++c)
        for (PlannedNode& n : glb.plans[c].nodes) {
            if (n.placement) continue;
            if (users[n.name].size() > 1) n.name = glb.plans[c].name + "_" + n.name;
            n.name = unique_name(n.name, taken);
        }
    for (std::size_t p = 0; p < glb.output.polylines.size(); ++p) {
        const std::string& name = glb.output.polylines[p].name;
        glb.polyline_names.push_back(unique_name(name.empty() ? "polyline_" + std::to_string(p + 1) : name, taken));
    }
    for (std::size_t p = 0; p < glb.output.surfaces.size(); ++p) {
        const std::string& name = glb.output.surfaces[p].name;
        glb.surface_names.push_back(unique_name(name.empty() ? "surface_" + std::to_string(p + 1) : name, taken));
    }
    int next = 0;
    for (CharacterPlan& p : glb.plans) {
        p.first_node = next;
        next += int(p.nodes.size());
    }
    glb.model.nodes.resize(std::size_t(next));
    plan_animation_names(glb);
}

void emit_character(WriteState& glb, std::size_t c) {
    const GltfOutputCharacter& ch = glb.output.characters[c];
    const CharacterPlan& p = glb.plans[c];
    const std::vector<int> skins = emit_skins(glb, c);
    for (std::size_t k = 0; k < p.nodes.size(); ++k) {
        const PlannedNode& planned = p.nodes[k];
        const int index = p.first_node + int(k);
        tinygltf::Node& node = glb.model.nodes[std::size_t(index)];
        node.name = planned.name;
        if (planned.parent >= 0)
            glb.model.nodes[std::size_t(p.first_node) + std::size_t(planned.parent)].children.push_back(index);
        else
            glb.scene_roots.push_back(index);
        if (planned.placement) {
            set_trs(node, ch.placement);
            node.extras = smd_marker();
            continue;
        }
        if (planned.joint >= 0) set_trs(node, ch.skeleton.joints[std::size_t(planned.joint)].rest);
        if (planned.mesh >= 0) {
            node.mesh = emit_generated_mesh(glb, ch.meshes[std::size_t(planned.mesh)], ch.skeleton.joints.size());
            node.skin = skins.front();
        }
        if (planned.source >= 0) { // a node of the character's document
            const Impl& doc = ch.document->impl();
            const tinygltf::Node& src = doc.model.nodes[std::size_t(planned.source)];
            node.extras = src.extras;
            if (planned.joint < 0 && !planned.skinned) {
                node.translation = src.translation;
                node.rotation = src.rotation;
                node.scale = src.scale;
                node.matrix = src.matrix;
            }
            if (src.mesh >= 0) {
                node.mesh = copy_mesh(glb, *ch.document, src.mesh);
                node.weights = src.weights;
                if (planned.skinned && src.skin >= 0) {
                    const auto& dskins = doc.characters[ch.document_character].skins;
                    const auto pos = std::find(dskins.begin(), dskins.end(), src.skin);
                    node.skin = skins[std::size_t(pos - dskins.begin())];
                }
            }
        }
    }
}

} // namespace smd::animation::gltf
