// format_glb, write_glb and output_character (gltf.hpp): smd's output files as binary glTF 2.0
// (docs/formats.md#transferred-scene--glb-written-by-smd-transfer) — characters with their bodies
// carried unchanged from their source documents (or generated from SkinnedMesh), one animation per
// character plus "scene" playing all of them, optional polylines and surfaces — checked here, then
// assembled by the stages of gltf_write.hpp into a model that tinygltf serializes; every file must
// pass the Khronos validator with no errors. Decisions: docs/decisions.md#gltf, and:
//  - Every character hangs under a placement node named after it (extras {"smd":"character"}),
//    holding GltfOutputCharacter::placement; gltf_characters.cpp turns it back into the placement.
//    Skinned mesh nodes sit at the scene root without transform (the spec ignores their transform
//    and the validator warns otherwise); rigid attachments (non-joint children of joints, e.g. a
//    helmet mesh) keep their place under their joint.
//  - Channels are written only for joints and paths (translation / rotation / scale) whose value
//    leaves the rest pose (the node's TRS) in some frame by more than 1e-9, unless
//    GltfWriteOptions::all_channels; an animation without any change still gets the first joint's
//    rotation so that it exists with its duration. Rotations are made sign-continuous.
//  - Times are f / rate_hz as float; one time accessor per character and (frame count, rate) —
//    one per character for the usual single sequence clip. Morph weights are resampled at those
//    times (their source interpolation evaluated), so they share it too.
//  - Names: character names are made unique first ("_2"...); a node name used by two characters is
//    prefixed with the character's name ("robot_Hips") in each; what still repeats gets "_2"...
//    Animation names clashing across characters (or with "scene") are prefixed the same way.
//  - Skin weights of carried meshes are renormalized when some vertex's sum is off by more than
//    1e-6 (negative or non-finite weights become 0; all-zero vertices get weight 1 on their first
//    joint); the accessor is then rewritten in its own component type. Generated meshes too.
//  - From a source document we copy all samplers, images, textures and materials (so texture
//    indices inside material extensions stay right after offsetting), and only the meshes, skins
//    and accessors the carried nodes use. Lights, cameras and KHR_materials_variants are dropped.
#include "gltf_write.hpp"

#include <smd/io.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace smd::animation {

namespace {

using gltf::fail;
using gltf::in_quotes;
using gltf::parse_extras;
using Impl = GltfDocument::Impl;

bool finite3(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

std::string where_character(const GltfOutputCharacter& ch, std::size_t c) {
    return "character " + (ch.name.empty() ? std::to_string(c) : in_quotes(ch.name));
}

// A generated body: vertices, normals, joints, weights and triangles consistent, joints in the
// skeleton.
void validate_mesh(const GltfOutputCharacter& ch, const SkinnedMesh& mesh, const std::string& where) {
    const std::size_t n = mesh.positions.size();
    if (n == 0) fail({}, where, "no vertices");
    if (!mesh.normals.empty() && mesh.normals.size() != n) fail({}, where, "normals do not match the positions");
    if (mesh.joints.size() != n || mesh.weights.size() != n)
        fail({}, where, "joints and weights must have one entry per vertex");
    for (const auto& p : mesh.positions)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            fail({}, where, "a position is not finite");
    for (const auto& j : mesh.joints)
        for (std::uint16_t k : j)
            if (k >= ch.skeleton.joints.size())
                fail({}, where, "joint index " + std::to_string(k) + " outside the skeleton");
    if (mesh.indices.empty() ? n % 3 != 0 : mesh.indices.size() % 3 != 0)
        fail({}, where, "triangles need a multiple of 3 indices");
    for (std::uint32_t i : mesh.indices)
        if (i >= n) fail({}, where, "index " + std::to_string(i) + " outside the vertices");
}

// A clip the skeleton's size with finite frames; morph weights only on carried nodes with as many
// morph targets.
void validate_animation(const GltfOutputCharacter& ch, const GltfAnimation& anim, const std::string& owner) {
    const Clip& clip = anim.clip;
    const std::string where = owner + ", animation " + in_quotes(clip.name);
    if (!(clip.rate_hz > 0.0) || !std::isfinite(clip.rate_hz)) fail({}, where, "rate must be positive");
    if (clip.frame_count() == 0) fail({}, where, "no frames");
    if (clip.joint_count() != ch.skeleton.joints.size())
        fail({}, where,
             "the clip has " + std::to_string(clip.joint_count()) + " joints, the skeleton " +
                 std::to_string(ch.skeleton.joints.size()));
    if (double(clip.frame_count() - 1) / clip.rate_hz > double(std::numeric_limits<float>::max()))
        fail({}, where, "too long");
    for (std::size_t f = 0; f < clip.frame_count(); ++f)
        for (std::size_t j = 0; j < clip.joint_count(); ++j) {
            const Transform& t = clip.at(f, j);
            const glm::dquat& q = t.rotation;
            if (!finite3(t.translation) || !finite3(t.scale) ||
                !(std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z)) ||
                !(glm::length(q) > 1e-9))
                fail({}, where + ", joint " + in_quotes(ch.skeleton.joints[j].name),
                     "frame " + std::to_string(f) + " is not a finite transform");
        }
    parse_extras(anim.extras_json, where);
    for (const RawWeightsTrack& w : clip.weights) {
        const std::string wwhere = where + ", weights of node " + in_quotes(w.node);
        if (!ch.document) fail({}, wwhere, "generated characters have no morph targets");
        const Impl& doc = ch.document->impl();
        const auto it = std::find(doc.node_names.begin(), doc.node_names.end(), w.node);
        if (it == doc.node_names.end()) fail({}, wwhere, "no such node in " + in_quotes(doc.file));
        const tinygltf::Node& node = doc.model.nodes[std::size_t(it - doc.node_names.begin())];
        const std::size_t targets = gltf::morph_targets(doc.model, node);
        if (targets == 0 || targets != w.target_count)
            fail({}, wwhere,
                 std::to_string(w.target_count) + " weights per key but the node's mesh has " +
                     std::to_string(targets) + " morph targets");
        const std::size_t per_key = w.interpolation == Interpolation::cubic_spline ? 3 : 1;
        if (w.values.size() != w.times.size() * w.target_count * per_key || w.times.empty())
            fail({}, wwhere, "value count does not match key count × morph targets");
        for (std::size_t k = 1; k < w.times.size(); ++k)
            if (!(w.times[k] > w.times[k - 1])) fail({}, wwhere, "key times must increase");
        for (double v : w.values)
            if (!std::isfinite(v)) fail({}, wwhere, "a weight is not finite");
    }
}

// All that the stages take for granted, checked before any runs (a failure names the character,
// animation, joint, polyline or surface).
void validate(const GltfOutput& output) {
    for (std::size_t c = 0; c < output.characters.size(); ++c) {
        const GltfOutputCharacter& ch = output.characters[c];
        const std::string where = where_character(ch, c);
        try {
            ch.skeleton.validate();
        } catch (const Error& e) {
            fail({}, where + ", " + e.location().where, e.message());
        }
        if (ch.skeleton.joints.empty()) fail({}, where, "the skeleton has no joints");
        if (ch.document) {
            const Impl& doc = ch.document->impl();
            if (ch.document_character >= doc.characters.size())
                fail({}, where,
                     "the document " + in_quotes(doc.file) + " has no character " +
                         std::to_string(ch.document_character));
            const Impl::Character& dc = doc.characters[ch.document_character];
            if (dc.joints.size() != ch.skeleton.joints.size())
                fail({}, where,
                     "the skeleton has " + std::to_string(ch.skeleton.joints.size()) +
                         " joints, its document's character " + std::to_string(dc.joints.size()));
            for (std::size_t j = 0; j < dc.joints.size(); ++j)
                if (doc.node_names[std::size_t(dc.joints[j])] != ch.skeleton.joints[j].name)
                    fail({}, where,
                         "joint " + std::to_string(j) + " is " + in_quotes(ch.skeleton.joints[j].name) + " but " +
                             in_quotes(doc.node_names[std::size_t(dc.joints[j])]) + " in its document");
        } else {
            for (std::size_t k = 0; k < ch.meshes.size(); ++k)
                validate_mesh(ch, ch.meshes[k], where + ", mesh " + std::to_string(k));
        }
        for (std::size_t a = 0; a < ch.animations.size(); ++a)
            validate_animation(ch, ch.animations[a], where);
    }
    for (std::size_t p = 0; p < output.polylines.size(); ++p) {
        const GltfPolyline& line = output.polylines[p];
        const std::string where = "polyline " + (line.name.empty() ? std::to_string(p) : in_quotes(line.name));
        if (line.points.size() < 2) fail({}, where, "needs at least 2 points");
        for (const glm::dvec3& point : line.points)
            if (!finite3(point)) fail({}, where, "a point is not finite");
    }
    for (std::size_t k = 0; k < output.surfaces.size(); ++k) {
        const GltfSurface& surface = output.surfaces[k];
        const std::string where = "surface " + (surface.name.empty() ? std::to_string(k) : in_quotes(surface.name));
        if (surface.triangle_points.empty() || surface.triangle_points.size() % 3 != 0)
            fail({}, where,
                 "needs whole triangles (3 points each), has " + std::to_string(surface.triangle_points.size()) +
                     " points");
        for (const glm::dvec3& point : surface.triangle_points)
            if (!finite3(point)) fail({}, where, "a point is not finite");
    }
    parse_extras(output.scene_extras_json, "animation 'scene'");
}

// The stages in order (gltf_write.hpp), each on the one state.
std::string glb_bytes(const GltfOutput& output, const GltfWriteOptions& options, WriteReport& report) {
    validate(output);
    gltf::WriteState glb{output, options, report, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}};
    gltf::plan_nodes(glb);
    for (std::size_t c = 0; c < output.characters.size(); ++c) {
        gltf::emit_character(glb, c);
        gltf::emit_animations(glb, c);
    }
    gltf::emit_scene_animation(glb);
    gltf::emit_polylines(glb);
    gltf::emit_surfaces(glb);
    return gltf::finish_glb(glb);
}

} // namespace

std::vector<std::vector<std::string>> written_joint_names(const GltfOutput& output) {
    const GltfWriteOptions options;
    WriteReport report;
    gltf::WriteState glb{output, options, report, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}};
    gltf::plan_nodes(glb);
    std::vector<std::vector<std::string>> out;
    for (const gltf::CharacterPlan& p : glb.plans) {
        std::vector<std::string> names;
        for (const int node : p.joint_nodes)
            names.push_back(p.nodes[std::size_t(node)].name);
        out.push_back(std::move(names));
    }
    return out;
}

GltfOutputCharacter output_character(const GltfCharacter& character) {
    GltfOutputCharacter out;
    out.name = character.name;
    out.document = character.document;
    out.document_character = character.document_character;
    out.skeleton = character.skeleton;
    out.placement = character.placement;
    return out;
}

GltfOutputCharacter output_character(std::string name, Skeleton skeleton, std::vector<SkinnedMesh> meshes) {
    GltfOutputCharacter out;
    out.name = std::move(name);
    out.skeleton = std::move(skeleton);
    out.meshes = std::move(meshes);
    return out;
}

std::string format_glb(const GltfOutput& output, const GltfWriteOptions& options, WriteReport* report) {
    WriteReport local;
    WriteReport& r = report ? *report : local;
    r = WriteReport{};
    std::string bytes;
    try {
        bytes = glb_bytes(output, options, r);
    } catch (const Error&) {
        throw;
    } catch (const std::exception& e) {
        throw Error(std::string("cannot write glTF: ") + e.what());
    }
    r.bytes = bytes.size();
    return bytes;
}

WriteReport write_glb(const GltfOutput& output, const std::string& path, const GltfWriteOptions& options) {
    WriteReport report;
    std::string bytes;
    try {
        bytes = format_glb(output, options, &report);
    } catch (const Error& e) {
        throw Error(Location{path, {}, {}, e.location().where}, e.message());
    }
    write_text_atomic(path, bytes);
    return report;
}

} // namespace smd::animation
