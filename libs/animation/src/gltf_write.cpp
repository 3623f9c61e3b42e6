// glTF 2.0 binary writer for smd's output files (DESIGN §4 "Output glTF"): characters with their
// bodies carried unchanged from their source documents (or generated from SkinnedMesh), one
// animation per character plus "scene" playing all of them, LINEAR samplers on one time accessor
// per character and clip timing, optional LINE_STRIP polylines. tinygltf serializes the model we
// assemble here; every file must pass the Khronos validator with no errors.
//
// Decisions:
//  - Every character hangs under a placement node named after it (extras {"smd":"character"}),
//    holding GltfOutputCharacter::placement; gltf_read.cpp turns it back into the placement. Skinned
//    mesh nodes sit at the scene root without transform (the spec ignores their transform and the
//    validator warns otherwise); rigid attachments (non-joint children of joints, e.g. a helmet
//    mesh) keep their place under their joint.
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
#include "gltf_internal.hpp"
#include "unique_name.hpp"

#include <smd/io.hpp>

#include <smd/internal/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace smd::animation {

namespace {

using gltf::fail;
using tinygltf::Model;
using tinygltf::Value;
using Impl = GltfDocument::Impl;

constexpr double change_tolerance = 1e-9;
constexpr double weight_tolerance = 1e-6;

std::string in_quotes(const std::string& s) { return "'" + s + "'"; }

// --- JSON extras ----------------------------------------------------------------------------------

Value to_value(const json::Json& j, int depth, const std::string& where) {
    if (depth > 64) fail({}, where, "extras nest deeper than 64 levels");
    switch (j.type()) {
    case json::Json::value_t::boolean: return Value(j.get<bool>());
    case json::Json::value_t::number_integer:
    case json::Json::value_t::number_unsigned: {
        const double d = j.get<double>();
        if (d >= double(std::numeric_limits<int>::min()) && d <= double(std::numeric_limits<int>::max()))
            return Value(j.get<int>());
        return Value(d);
    }
    case json::Json::value_t::number_float: return Value(j.get<double>());
    case json::Json::value_t::string: return Value(j.get<std::string>());
    case json::Json::value_t::array: {
        Value::Array a;
        for (const auto& e : j)
            a.push_back(to_value(e, depth + 1, where));
        return Value(std::move(a));
    }
    case json::Json::value_t::object: {
        Value::Object o;
        for (const auto& [k, v] : j.items())
            o.emplace(k, to_value(v, depth + 1, where));
        return Value(std::move(o));
    }
    default: return Value();
    }
}

Value parse_extras(const std::string& text, const std::string& where) {
    if (text.empty()) return Value();
    // Through the reading layer: syntax errors, 1e999 and deep nesting come back with the line and
    // column inside the extras text.
    json::Json j;
    try {
        j = json::parse_document(text, {});
    } catch (const Error& e) {
        fail({}, where, "extras are not valid JSON: " + std::string(e.what()));
    }
    return to_value(j, 0, where);
}

Value smd_marker() {
    Value::Object o;
    o.emplace("smd", Value(std::string("character")));
    return Value(std::move(o));
}

// Adds `offset` to texture references inside extension objects: {"...Texture": {"index": n}}.
Value shift_texture_indices(const Value& v, int offset, bool in_texture_info) {
    if (v.IsArray()) {
        Value::Array a;
        for (std::size_t i = 0; i < v.ArrayLen(); ++i)
            a.push_back(shift_texture_indices(v.Get(int(i)), offset, false));
        return Value(std::move(a));
    }
    if (!v.IsObject()) return v;
    Value::Object o;
    for (const std::string& key : v.Keys()) {
        const Value& child = v.Get(key);
        if (in_texture_info && key == "index" && child.IsInt()) {
            o.emplace(key, Value(child.Get<int>() + offset));
            continue;
        }
        const bool texture = key.size() >= 7 && key.compare(key.size() - 7, 7, "Texture") == 0;
        o.emplace(key, shift_texture_indices(child, offset, texture));
    }
    return Value(std::move(o));
}

tinygltf::ExtensionMap shift_extensions(const tinygltf::ExtensionMap& map, int offset) {
    tinygltf::ExtensionMap out;
    for (const auto& [name, value] : map)
        out.emplace(name, shift_texture_indices(value, offset, false));
    return out;
}

// --- buffers and accessors ------------------------------------------------------------------------

struct Bin {
    std::vector<unsigned char> data;

    int view(Model& model, const void* bytes, std::size_t size, int target, std::size_t stride = 0) {
        while (data.size() % 4 != 0)
            data.push_back(0);
        tinygltf::BufferView bv;
        bv.buffer = 0;
        bv.byteOffset = data.size();
        bv.byteLength = size;
        bv.byteStride = stride;
        bv.target = target;
        const auto* p = static_cast<const unsigned char*>(bytes);
        data.insert(data.end(), p, p + size);
        model.bufferViews.push_back(bv);
        return int(model.bufferViews.size()) - 1;
    }
};

int add_accessor(Model& model, int view, int component_type, int type, std::size_t count, bool normalized,
                 std::vector<double> min, std::vector<double> max) {
    tinygltf::Accessor a;
    a.bufferView = view;
    a.byteOffset = 0;
    a.componentType = component_type;
    a.type = type;
    a.count = count;
    a.normalized = normalized;
    a.minValues = std::move(min);
    a.maxValues = std::move(max);
    model.accessors.push_back(a);
    return int(model.accessors.size()) - 1;
}

// A FLOAT accessor of `components`-wide elements with min/max (computed on the stored floats).
int add_floats(Model& model, Bin& bin, const std::vector<float>& values, std::size_t components, int type, int target) {
    const std::size_t count = values.size() / components;
    std::vector<double> lo(components, std::numeric_limits<double>::infinity());
    std::vector<double> hi(components, -std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < count; ++i)
        for (std::size_t c = 0; c < components; ++c) {
            lo[c] = std::min(lo[c], double(values[i * components + c]));
            hi[c] = std::max(hi[c], double(values[i * components + c]));
        }
    const int view = bin.view(model, values.data(), values.size() * sizeof(float), target);
    return add_accessor(model, view, TINYGLTF_COMPONENT_TYPE_FLOAT, type, count, false, std::move(lo), std::move(hi));
}

template <class T>
int add_integers(Model& model, Bin& bin, const std::vector<T>& values, std::size_t components, int component_type,
                 int type, int target, bool normalized, bool with_bounds) {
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

// --- weights ----------------------------------------------------------------------------------------

// Renormalizes one vertex's weights (all sets); returns true when it had to change them.
bool normalize_weights(double* w, std::size_t n) {
    bool changed = false;
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(w[i]) || w[i] < 0.0) {
            w[i] = 0.0;
            changed = true;
        }
        sum += w[i];
    }
    if (sum <= 0.0) {
        w[0] = 1.0;
        return true;
    }
    if (std::abs(sum - 1.0) > weight_tolerance) changed = true;
    for (std::size_t i = 0; i < n; ++i)
        w[i] /= sum;
    return changed;
}

// Quantizes unit-sum weights to integers summing exactly to `scale` (largest remainder).
template <class T>
void quantize_weights(const double* w, std::size_t n, double scale, T* out) {
    std::vector<double> exact(n);
    long total = 0;
    for (std::size_t i = 0; i < n; ++i) {
        exact[i] = w[i] * scale;
        out[i] = T(std::floor(exact[i]));
        total += long(out[i]);
    }
    long missing = long(scale) - total;
    while (missing > 0) {
        std::size_t best = 0;
        double best_rest = -1.0;
        for (std::size_t i = 0; i < n; ++i) {
            const double rest = exact[i] - double(out[i]);
            if (rest > best_rest) {
                best_rest = rest;
                best = i;
            }
        }
        out[best] = T(out[best] + 1);
        exact[best] = double(out[best]);
        --missing;
    }
}

// Value of a morph weights track at t (glTF interpolation), target_count values.
void evaluate_weights(const RawWeightsTrack& w, double t, std::vector<double>& out) {
    const std::size_t n = w.target_count;
    out.assign(n, 0.0);
    if (w.times.empty() || n == 0) return;
    const bool cubic = w.interpolation == Interpolation::cubic_spline;
    auto value = [&](std::size_t k, std::size_t i) {
        return cubic ? w.values[(3 * k + 1) * n + i] : w.values[k * n + i];
    };
    const std::size_t last = w.times.size() - 1;
    std::size_t k = 0;
    if (t <= w.times.front()) {
        k = 0;
    } else if (t >= w.times.back()) {
        k = last;
    } else {
        k = std::size_t(std::upper_bound(w.times.begin(), w.times.end(), t) - w.times.begin()) - 1;
        const double dt = w.times[k + 1] - w.times[k];
        const double u = dt > 0.0 ? (t - w.times[k]) / dt : 0.0;
        if (w.interpolation == Interpolation::step) {
            for (std::size_t i = 0; i < n; ++i)
                out[i] = value(k, i);
            return;
        }
        for (std::size_t i = 0; i < n; ++i) {
            if (!cubic) {
                out[i] = value(k, i) + (value(k + 1, i) - value(k, i)) * u;
                continue;
            }
            const double u2 = u * u, u3 = u2 * u;
            const double b = w.values[(3 * k + 2) * n + i], a = w.values[(3 * (k + 1)) * n + i];
            out[i] = value(k, i) * (2 * u3 - 3 * u2 + 1) + b * dt * (u3 - 2 * u2 + u) +
                     value(k + 1, i) * (-2 * u3 + 3 * u2) + a * dt * (u3 - u2);
        }
        return;
    }
    for (std::size_t i = 0; i < n; ++i)
        out[i] = value(k, i);
}

bool finite3(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// --- the writer ---------------------------------------------------------------------------------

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

struct DocumentCopy {
    int samplers = 0, images = 0, textures = 0, materials = 0;
    std::map<int, int> accessors, views, meshes;
    std::map<std::vector<int>, std::vector<int>> weights;
};

class Writer {
public:
    Writer(const GltfOutput& output, const GltfWriteOptions& options, WriteReport& report)
        : m_output(output), m_options(options), m_report(report) {}

    std::string run() {
        validate();
        plan();
        for (std::size_t c = 0; c < m_output.characters.size(); ++c)
            emit_character(c);
        emit_scene_animation();
        emit_polylines();
        emit_surfaces();
        finish();
        tinygltf::TinyGLTF writer;
        std::ostringstream os;
        if (!writer.WriteGltfSceneToStream(&m_model, os, false, true)) fail({}, {}, "cannot serialize the glTF");
        return os.str();
    }

private:
    const GltfOutput& m_output;
    const GltfWriteOptions& m_options;
    WriteReport& m_report;
    Model m_model;
    Bin m_bin;
    std::vector<CharacterPlan> m_plans;
    std::vector<std::string> m_polyline_names;
    std::vector<std::string> m_surface_names;
    std::map<const GltfDocument*, DocumentCopy> m_copies;
    std::vector<int> m_scene_roots;
    std::set<std::string> m_extensions_used, m_extensions_required;
    std::vector<std::pair<std::size_t, int>> m_first_animation; // character, animation index

    static std::string where_character(const GltfOutputCharacter& ch, std::size_t c) {
        return "character " + (ch.name.empty() ? std::to_string(c) : in_quotes(ch.name));
    }

    // --- validation -----------------------------------------------------------------------------
    void validate() const {
        for (std::size_t c = 0; c < m_output.characters.size(); ++c) {
            const GltfOutputCharacter& ch = m_output.characters[c];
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
        for (std::size_t p = 0; p < m_output.polylines.size(); ++p) {
            const GltfPolyline& line = m_output.polylines[p];
            const std::string where = "polyline " + (line.name.empty() ? std::to_string(p) : in_quotes(line.name));
            if (line.points.size() < 2) fail({}, where, "needs at least 2 points");
            for (const glm::dvec3& point : line.points)
                if (!finite3(point)) fail({}, where, "a point is not finite");
        }
        for (std::size_t k = 0; k < m_output.surfaces.size(); ++k) {
            const GltfSurface& surface = m_output.surfaces[k];
            const std::string where =
                "surface " + (surface.name.empty() ? std::to_string(k) : in_quotes(surface.name));
            if (surface.triangle_points.empty() || surface.triangle_points.size() % 3 != 0)
                fail({}, where, "needs whole triangles (3 points each), has " +
                                    std::to_string(surface.triangle_points.size()) + " points");
            for (const glm::dvec3& point : surface.triangle_points)
                if (!finite3(point)) fail({}, where, "a point is not finite");
        }
        parse_extras(m_output.scene_extras_json, "animation 'scene'");
    }

    static void validate_mesh(const GltfOutputCharacter& ch, const SkinnedMesh& mesh, const std::string& where) {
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

    static void validate_animation(const GltfOutputCharacter& ch, const GltfAnimation& anim, const std::string& owner) {
        const Clip& clip = anim.clip;
        const std::string where = owner + ", animation " + in_quotes(clip.name);
        if (!(clip.rate_hz > 0.0) || !std::isfinite(clip.rate_hz)) fail({}, where, "rate must be positive");
        if (clip.frame_count == 0) fail({}, where, "no frames");
        if (clip.joint_count != ch.skeleton.joints.size())
            fail({}, where,
                 "the clip has " + std::to_string(clip.joint_count) + " joints, the skeleton " +
                     std::to_string(ch.skeleton.joints.size()));
        if (clip.frames.size() != clip.frame_count * clip.joint_count)
            fail({}, where, "frames do not match frame_count");
        if (double(clip.frame_count - 1) / clip.rate_hz > double(std::numeric_limits<float>::max()))
            fail({}, where, "too long");
        for (std::size_t f = 0; f < clip.frame_count; ++f)
            for (std::size_t j = 0; j < clip.joint_count; ++j) {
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
            const std::size_t targets = node.mesh >= 0 && !doc.model.meshes[std::size_t(node.mesh)].primitives.empty()
                                            ? doc.model.meshes[std::size_t(node.mesh)].primitives.front().targets.size()
                                            : 0;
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

    // --- planning and names ---------------------------------------------------------------------
    void plan() {
        std::set<std::string> character_names;
        for (std::size_t c = 0; c < m_output.characters.size(); ++c) {
            const GltfOutputCharacter& ch = m_output.characters[c];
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
            m_plans.push_back(std::move(p));
        }
        // Names used by several characters get the character's name in front, in each of them.
        std::map<std::string, std::set<std::size_t>> users;
        for (std::size_t c = 0; c < m_plans.size(); ++c)
            for (const PlannedNode& n : m_plans[c].nodes)
                users[n.name].insert(c);
        std::set<std::string> taken(character_names);
        for (std::size_t c = 0; c < m_plans.size(); ++c)
            for (PlannedNode& n : m_plans[c].nodes) {
                if (n.placement) continue;
                if (users[n.name].size() > 1) n.name = m_plans[c].name + "_" + n.name;
                n.name = unique_name(n.name, taken);
            }
        for (std::size_t p = 0; p < m_output.polylines.size(); ++p) {
            const std::string& name = m_output.polylines[p].name;
            m_polyline_names.push_back(unique_name(name.empty() ? "polyline_" + std::to_string(p + 1) : name, taken));
        }
        for (std::size_t p = 0; p < m_output.surfaces.size(); ++p) {
            const std::string& name = m_output.surfaces[p].name;
            m_surface_names.push_back(unique_name(name.empty() ? "surface_" + std::to_string(p + 1) : name, taken));
        }
        int next = 0;
        for (CharacterPlan& p : m_plans) {
            p.first_node = next;
            next += int(p.nodes.size());
        }
        m_model.nodes.resize(std::size_t(next));
        plan_animation_names();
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
        std::vector<int> starts;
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

    static void plan_generated_nodes(const GltfOutputCharacter& ch, CharacterPlan& p) {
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

    void plan_animation_names() {
        const bool scene = m_output.characters.size() > 1 || m_output.always_scene;
        std::map<std::string, std::set<std::size_t>> users;
        std::vector<std::vector<std::string>> bases(m_plans.size());
        for (std::size_t c = 0; c < m_plans.size(); ++c)
            for (const GltfAnimation& a : m_output.characters[c].animations) {
                bases[c].push_back(a.clip.name.empty() ? std::string("animation") : a.clip.name);
                users[bases[c].back()].insert(c);
            }
        std::set<std::string> taken;
        if (scene) taken.insert("scene");
        for (std::size_t c = 0; c < m_plans.size(); ++c)
            for (std::string base : bases[c]) {
                if (users[base].size() > 1 || (scene && base == "scene")) base = m_plans[c].name + "_" + base;
                m_plans[c].animation_names.push_back(unique_name(base, taken));
            }
    }

    // --- copying from a document ----------------------------------------------------------------
    DocumentCopy& document_copy(const GltfDocument& document) {
        auto [it, fresh] = m_copies.try_emplace(&document);
        DocumentCopy& copy = it->second;
        if (!fresh) return copy;
        const tinygltf::Model& src = document.impl().model;
        copy.samplers = int(m_model.samplers.size());
        copy.images = int(m_model.images.size());
        copy.textures = int(m_model.textures.size());
        copy.materials = int(m_model.materials.size());
        for (const auto& s : src.samplers)
            m_model.samplers.push_back(s);
        for (const tinygltf::Image& image : src.images) {
            tinygltf::Image out;
            out.name = image.name;
            out.extras = image.extras;
            out.mimeType = image.mimeType;
            if (image.bufferView >= 0) {
                out.bufferView = copy_view(document, copy, image.bufferView);
            } else if (!image.image.empty() && !image.mimeType.empty()) {
                out.bufferView = m_bin.view(m_model, image.image.data(), image.image.size(), 0);
            } else {
                out.uri = image.uri;
                m_report.warnings.push_back(document.file() + ": image " +
                                            in_quotes(image.name.empty() ? image.uri : image.name) +
                                            " could not be embedded; its URI is kept");
            }
            m_model.images.push_back(std::move(out));
        }
        for (tinygltf::Texture t : src.textures) {
            if (t.source >= 0) t.source += copy.images;
            if (t.sampler >= 0) t.sampler += copy.samplers;
            for (auto& [name, value] : t.extensions) {
                if (!value.IsObject() || !value.Has("source") || !value.Get("source").IsInt()) continue;
                Value::Object o;
                for (const std::string& key : value.Keys())
                    o.emplace(key, value.Get(key));
                o["source"] = Value(value.Get("source").Get<int>() + copy.images);
                value = Value(std::move(o));
            }
            m_model.textures.push_back(std::move(t));
        }
        for (tinygltf::Material m : src.materials) {
            for (tinygltf::TextureInfo* info : {&m.pbrMetallicRoughness.baseColorTexture,
                                                &m.pbrMetallicRoughness.metallicRoughnessTexture, &m.emissiveTexture})
                if (info->index >= 0) info->index += copy.textures;
            if (m.normalTexture.index >= 0) m.normalTexture.index += copy.textures;
            if (m.occlusionTexture.index >= 0) m.occlusionTexture.index += copy.textures;
            m.extensions = shift_extensions(m.extensions, copy.textures);
            m_model.materials.push_back(std::move(m));
        }
        static const std::set<std::string> dropped = {"KHR_lights_punctual", "KHR_materials_variants",
                                                      "KHR_draco_mesh_compression", "EXT_meshopt_compression"};
        for (const std::string& e : src.extensionsUsed)
            if (!dropped.count(e)) m_extensions_used.insert(e);
        for (const std::string& e : src.extensionsRequired)
            if (!dropped.count(e)) m_extensions_required.insert(e);
        return copy;
    }

    int copy_view(const GltfDocument& document, DocumentCopy& copy, int view) {
        const auto it = copy.views.find(view);
        if (it != copy.views.end()) return it->second;
        const tinygltf::Model& src = document.impl().model;
        const tinygltf::BufferView& bv = src.bufferViews[std::size_t(view)]; // checked at load
        const tinygltf::Buffer& buffer = src.buffers[std::size_t(bv.buffer)];
        const int out =
            m_bin.view(m_model, buffer.data.data() + bv.byteOffset, bv.byteLength, bv.target, bv.byteStride);
        m_model.bufferViews[std::size_t(out)].name = bv.name;
        copy.views[view] = out;
        return out;
    }

    int copy_accessor(const GltfDocument& document, DocumentCopy& copy, int accessor) {
        const auto it = copy.accessors.find(accessor);
        if (it != copy.accessors.end()) return it->second;
        tinygltf::Accessor a = document.impl().model.accessors[std::size_t(accessor)]; // checked at load
        if (a.bufferView >= 0) a.bufferView = copy_view(document, copy, a.bufferView);
        if (a.sparse.isSparse) {
            a.sparse.indices.bufferView = copy_view(document, copy, a.sparse.indices.bufferView);
            a.sparse.values.bufferView = copy_view(document, copy, a.sparse.values.bufferView);
        }
        m_model.accessors.push_back(a);
        const int out = int(m_model.accessors.size()) - 1;
        copy.accessors[accessor] = out;
        return out;
    }

    // WEIGHTS_n accessors of a primitive, renormalized when needed (else copied).
    std::vector<int> copy_weights(const GltfDocument& document, DocumentCopy& copy, const std::vector<int>& sets,
                                  const std::string& where) {
        const auto it = copy.weights.find(sets);
        if (it != copy.weights.end()) return it->second;
        const tinygltf::Model& src = document.impl().model;
        std::vector<gltf::AccessorData> data;
        data.reserve(sets.size());
        for (int s : sets)
            data.push_back(gltf::read_accessor(src, s, document.file(), where));
        const std::size_t count = data.front().count;
        bool same = true;
        for (const auto& d : data)
            same = same && d.count == count && d.components == 4;
        std::vector<int> out;
        if (!same) {
            m_report.warnings.push_back(document.file() + ": " + where +
                                        ": weight sets of different sizes; copied unchanged");
            for (int s : sets)
                out.push_back(copy_accessor(document, copy, s));
            copy.weights[sets] = out;
            return out;
        }
        const std::size_t width = 4 * sets.size();
        std::vector<double> w(count * width);
        for (std::size_t v = 0; v < count; ++v)
            for (std::size_t s = 0; s < sets.size(); ++s)
                for (std::size_t c = 0; c < 4; ++c)
                    w[v * width + s * 4 + c] = data[s].values[v * 4 + c];
        std::size_t repaired = 0;
        for (std::size_t v = 0; v < count; ++v)
            repaired += normalize_weights(&w[v * width], width) ? 1 : 0;
        if (repaired == 0) {
            for (int s : sets)
                out.push_back(copy_accessor(document, copy, s));
            copy.weights[sets] = out;
            return out;
        }
        m_report.repaired_vertices += repaired;
        for (std::size_t s = 0; s < sets.size(); ++s) {
            const tinygltf::Accessor& a = src.accessors[std::size_t(sets[s])];
            const bool bounds = !a.minValues.empty();
            if (a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT || sets.size() > 1) {
                std::vector<float> f(count * 4);
                for (std::size_t v = 0; v < count; ++v)
                    for (std::size_t c = 0; c < 4; ++c)
                        f[v * 4 + c] = float(w[v * width + s * 4 + c]);
                out.push_back(add_floats(m_model, m_bin, f, 4, TINYGLTF_TYPE_VEC4, TINYGLTF_TARGET_ARRAY_BUFFER));
            } else if (a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) {
                std::vector<std::uint8_t> q(count * 4);
                for (std::size_t v = 0; v < count; ++v)
                    quantize_weights(&w[v * width], 4, 255.0, &q[v * 4]);
                out.push_back(add_integers(m_model, m_bin, q, 4, a.componentType, TINYGLTF_TYPE_VEC4,
                                           TINYGLTF_TARGET_ARRAY_BUFFER, true, bounds));
            } else {
                std::vector<std::uint16_t> q(count * 4);
                for (std::size_t v = 0; v < count; ++v)
                    quantize_weights(&w[v * width], 4, 65535.0, &q[v * 4]);
                out.push_back(add_integers(m_model, m_bin, q, 4, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                                           TINYGLTF_TYPE_VEC4, TINYGLTF_TARGET_ARRAY_BUFFER, true, bounds));
            }
        }
        copy.weights[sets] = out;
        return out;
    }

    int copy_mesh(const GltfDocument& document, int mesh) {
        DocumentCopy& copy = document_copy(document);
        const auto it = copy.meshes.find(mesh);
        if (it != copy.meshes.end()) return it->second;
        tinygltf::Mesh out = document.impl().model.meshes[std::size_t(mesh)];
        for (std::size_t p = 0; p < out.primitives.size(); ++p) {
            tinygltf::Primitive& prim = out.primitives[p];
            const std::string where = "mesh " + std::to_string(mesh) + ", primitive " + std::to_string(p) + ", weights";
            // WEIGHTS_0, WEIGHTS_1, ... (up to a gap in the numbering) are renormalized together.
            std::vector<int> sets;
            std::map<std::string, std::size_t> set_of;
            for (std::size_t k = 0; prim.attributes.count("WEIGHTS_" + std::to_string(k)); ++k) {
                set_of["WEIGHTS_" + std::to_string(k)] = k;
                sets.push_back(prim.attributes["WEIGHTS_" + std::to_string(k)]);
            }
            const std::vector<int> repaired =
                sets.empty() ? std::vector<int>{} : copy_weights(document, copy, sets, where);
            for (auto& [name, accessor] : prim.attributes) {
                const auto set = set_of.find(name);
                accessor = set != set_of.end() ? repaired[set->second] : copy_accessor(document, copy, accessor);
            }
            if (prim.indices >= 0) prim.indices = copy_accessor(document, copy, prim.indices);
            if (prim.material >= 0) prim.material += copy.materials;
            for (auto& target : prim.targets)
                for (auto& [name, accessor] : target)
                    accessor = copy_accessor(document, copy, accessor);
            prim.extensions.erase("KHR_materials_variants");
        }
        m_model.meshes.push_back(std::move(out));
        const int index = int(m_model.meshes.size()) - 1;
        copy.meshes[mesh] = index;
        return index;
    }

    // --- characters -------------------------------------------------------------------------------
    static void set_trs(tinygltf::Node& node, const Transform& t) {
        if (t.translation != glm::dvec3(0.0)) node.translation = {t.translation.x, t.translation.y, t.translation.z};
        const glm::dquat q = glm::normalize(t.rotation);
        if (q != glm::dquat(1, 0, 0, 0)) node.rotation = {q.x, q.y, q.z, q.w};
        if (t.scale != glm::dvec3(1.0)) node.scale = {t.scale.x, t.scale.y, t.scale.z};
    }

    void emit_character(std::size_t c) {
        const GltfOutputCharacter& ch = m_output.characters[c];
        CharacterPlan& p = m_plans[c];
        const Impl* doc = ch.document ? &ch.document->impl() : nullptr;
        std::vector<int> skins;
        if (doc) {
            document_copy(*ch.document);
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
                        copy_accessor(*ch.document, m_copies[ch.document.get()], src.inverseBindMatrices);
                if (src.skeleton >= 0 && p.planned_of_source.count(src.skeleton))
                    skin.skeleton = p.first_node + p.planned_of_source.at(src.skeleton);
                m_model.skins.push_back(std::move(skin));
                skins.push_back(int(m_model.skins.size()) - 1);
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
            const int view = m_bin.view(m_model, ibm.data(), ibm.size() * sizeof(float), 0);
            skin.inverseBindMatrices = add_accessor(m_model, view, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_MAT4,
                                                    ch.skeleton.joints.size(), false, {}, {});
            m_model.skins.push_back(std::move(skin));
            skins.push_back(int(m_model.skins.size()) - 1);
        }

        for (std::size_t k = 0; k < p.nodes.size(); ++k) {
            const PlannedNode& planned = p.nodes[k];
            tinygltf::Node& node = m_model.nodes[std::size_t(p.first_node) + k];
            node.name = planned.name;
            if (planned.parent >= 0)
                m_model.nodes[std::size_t(p.first_node) + std::size_t(planned.parent)].children.push_back(p.first_node +
                                                                                                          int(k));
            else
                m_scene_roots.push_back(p.first_node + int(k));
            if (planned.placement) {
                set_trs(node, ch.placement);
                node.extras = smd_marker();
                continue;
            }
            if (planned.joint >= 0) set_trs(node, ch.skeleton.joints[std::size_t(planned.joint)].rest);
            if (planned.mesh >= 0) {
                node.mesh = emit_generated_mesh(ch.meshes[std::size_t(planned.mesh)], ch.skeleton.joints.size());
                node.skin = skins.front();
            }
            if (planned.source >= 0) {
                const tinygltf::Node& src = doc->model.nodes[std::size_t(planned.source)];
                node.extras = src.extras;
                if (planned.joint < 0 && !planned.skinned) {
                    node.translation = src.translation;
                    node.rotation = src.rotation;
                    node.scale = src.scale;
                    node.matrix = src.matrix;
                }
                if (src.mesh >= 0) {
                    node.mesh = copy_mesh(*ch.document, src.mesh);
                    node.weights = src.weights;
                    if (planned.skinned && src.skin >= 0) {
                        const auto& dskins = doc->characters[ch.document_character].skins;
                        const auto pos = std::find(dskins.begin(), dskins.end(), src.skin);
                        node.skin = skins[std::size_t(pos - dskins.begin())];
                    }
                }
            }
        }
        emit_animations(c);
    }

    int emit_generated_mesh(const SkinnedMesh& mesh, std::size_t joint_count) {
        const std::size_t n = mesh.positions.size();
        tinygltf::Primitive prim;
        prim.mode = TINYGLTF_MODE_TRIANGLES;
        std::vector<float> positions;
        for (const auto& v : mesh.positions)
            positions.insert(positions.end(), {v.x, v.y, v.z});
        prim.attributes["POSITION"] =
            add_floats(m_model, m_bin, positions, 3, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER);
        if (!mesh.normals.empty()) {
            std::vector<float> normals;
            for (const auto& v : mesh.normals) {
                const float len = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
                if (len > 1e-12f && std::isfinite(len))
                    normals.insert(normals.end(), {v.x / len, v.y / len, v.z / len});
                else
                    normals.insert(normals.end(), {0.0f, 1.0f, 0.0f});
            }
            prim.attributes["NORMAL"] =
                add_floats(m_model, m_bin, normals, 3, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER);
        }
        std::vector<float> weights(n * 4);
        std::vector<std::uint16_t> joints16(n * 4);
        for (std::size_t v = 0; v < n; ++v) {
            double w[4] = {mesh.weights[v].x, mesh.weights[v].y, mesh.weights[v].z, mesh.weights[v].w};
            if (normalize_weights(w, 4)) ++m_report.repaired_vertices;
            for (std::size_t c = 0; c < 4; ++c) {
                weights[v * 4 + c] = float(w[c]);
                joints16[v * 4 + c] = w[c] > 0.0 ? mesh.joints[v][c] : std::uint16_t{0};
            }
        }
        if (joint_count <= 256) {
            std::vector<std::uint8_t> joints8(joints16.begin(), joints16.end());
            prim.attributes["JOINTS_0"] =
                add_integers(m_model, m_bin, joints8, 4, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_TYPE_VEC4,
                             TINYGLTF_TARGET_ARRAY_BUFFER, false, false);
        } else {
            prim.attributes["JOINTS_0"] =
                add_integers(m_model, m_bin, joints16, 4, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_VEC4,
                             TINYGLTF_TARGET_ARRAY_BUFFER, false, false);
        }
        prim.attributes["WEIGHTS_0"] =
            add_floats(m_model, m_bin, weights, 4, TINYGLTF_TYPE_VEC4, TINYGLTF_TARGET_ARRAY_BUFFER);
        if (!mesh.indices.empty()) {
            if (n <= 65535) {
                std::vector<std::uint16_t> idx(mesh.indices.begin(), mesh.indices.end());
                prim.indices = add_integers(m_model, m_bin, idx, 1, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                                            TINYGLTF_TYPE_SCALAR, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER, false, true);
            } else {
                prim.indices = add_integers(m_model, m_bin, mesh.indices, 1, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                                            TINYGLTF_TYPE_SCALAR, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER, false, true);
            }
        }
        prim.material = add_material(mesh.name, mesh.color, false);
        tinygltf::Mesh out;
        out.name = mesh.name;
        out.primitives.push_back(std::move(prim));
        m_model.meshes.push_back(std::move(out));
        return int(m_model.meshes.size()) - 1;
    }

    int add_material(const std::string& name, const glm::vec4& color, bool unlit) {
        tinygltf::Material m;
        m.name = name;
        m.pbrMetallicRoughness.baseColorFactor = {
            std::clamp(double(color.r), 0.0, 1.0), std::clamp(double(color.g), 0.0, 1.0),
            std::clamp(double(color.b), 0.0, 1.0), std::clamp(double(color.a), 0.0, 1.0)};
        m.pbrMetallicRoughness.metallicFactor = 0.0;
        m.pbrMetallicRoughness.roughnessFactor = 0.8;
        if (color.a < 1.0f) m.alphaMode = "BLEND";
        if (unlit) {
            m.extensions["KHR_materials_unlit"] = Value(Value::Object());
            m_extensions_used.insert("KHR_materials_unlit");
        }
        m_model.materials.push_back(std::move(m));
        return int(m_model.materials.size()) - 1;
    }

    // --- animations -------------------------------------------------------------------------------
    static bool moved(const glm::dvec3& a, const glm::dvec3& b) {
        return std::abs(a.x - b.x) > change_tolerance || std::abs(a.y - b.y) > change_tolerance ||
               std::abs(a.z - b.z) > change_tolerance;
    }
    static bool turned(const glm::dquat& a, const glm::dquat& b) {
        const glm::dquat d = glm::dot(a, b) < 0.0 ? -a - b : a - b;
        return std::abs(d.w) > change_tolerance || std::abs(d.x) > change_tolerance ||
               std::abs(d.y) > change_tolerance || std::abs(d.z) > change_tolerance;
    }

    void emit_animations(std::size_t c) {
        const GltfOutputCharacter& ch = m_output.characters[c];
        const CharacterPlan& p = m_plans[c];
        std::map<std::pair<std::size_t, double>, int> times;
        for (std::size_t a = 0; a < ch.animations.size(); ++a) {
            const GltfAnimation& ga = ch.animations[a];
            const Clip& clip = ga.clip;
            int& time = times[{clip.frame_count, clip.rate_hz}];
            if (time == 0) {
                std::vector<float> t(clip.frame_count);
                for (std::size_t f = 0; f < clip.frame_count; ++f)
                    t[f] = float(double(f) / clip.rate_hz);
                time = add_floats(m_model, m_bin, t, 1, TINYGLTF_TYPE_SCALAR, 0) + 1; // +1: 0 means unset
            }
            const int input = time - 1;
            tinygltf::Animation anim;
            anim.name = p.animation_names[a];
            anim.extras = parse_extras(ga.extras_json, "animation " + in_quotes(anim.name));
            auto channel = [&](int node, const char* path, int output) {
                tinygltf::AnimationSampler s;
                s.input = input;
                s.output = output;
                s.interpolation = "LINEAR";
                anim.samplers.push_back(s);
                tinygltf::AnimationChannel chn;
                chn.sampler = int(anim.samplers.size()) - 1;
                chn.target_node = node;
                chn.target_path = path;
                anim.channels.push_back(chn);
            };
            for (std::size_t j = 0; j < clip.joint_count; ++j) {
                const Transform& rest = ch.skeleton.joints[j].rest;
                bool t_moves = m_options.all_channels, r_moves = m_options.all_channels,
                     s_moves = m_options.all_channels;
                for (std::size_t f = 0; f < clip.frame_count; ++f) {
                    const Transform& x = clip.at(f, j);
                    t_moves = t_moves || moved(x.translation, rest.translation);
                    r_moves = r_moves || turned(x.rotation, rest.rotation);
                    s_moves = s_moves || moved(x.scale, rest.scale);
                }
                const int node = p.first_node + p.joint_nodes[j];
                if (t_moves) channel(node, "translation", vec3_track(clip, j, false));
                if (r_moves) channel(node, "rotation", rotation_track(clip, j));
                if (s_moves) channel(node, "scale", vec3_track(clip, j, true));
            }
            if (anim.channels.empty()) channel(p.first_node + p.joint_nodes[0], "rotation", rotation_track(clip, 0));
            for (const RawWeightsTrack& w : clip.weights) {
                const Impl& doc = ch.document->impl();
                const auto it = std::find(doc.node_names.begin(), doc.node_names.end(), w.node);
                const int source = int(it - doc.node_names.begin());
                const auto planned = p.planned_of_source.find(source);
                if (planned == p.planned_of_source.end()) {
                    m_report.warnings.push_back("animation " + in_quotes(anim.name) + ": node " + in_quotes(w.node) +
                                                " is not carried; its weights are dropped");
                    continue;
                }
                std::vector<float> values;
                std::vector<double> frame;
                for (std::size_t f = 0; f < clip.frame_count; ++f) {
                    evaluate_weights(w, double(f) / clip.rate_hz, frame);
                    for (double v : frame)
                        values.push_back(float(v));
                }
                channel(p.first_node + planned->second, "weights",
                        add_floats(m_model, m_bin, values, 1, TINYGLTF_TYPE_SCALAR, 0));
            }
            m_report.channels += anim.channels.size();
            m_model.animations.push_back(std::move(anim));
            if (a == 0) m_first_animation.emplace_back(c, int(m_model.animations.size()) - 1);
        }
    }

    int vec3_track(const Clip& clip, std::size_t j, bool scale) {
        std::vector<float> v;
        v.reserve(clip.frame_count * 3);
        for (std::size_t f = 0; f < clip.frame_count; ++f) {
            const glm::dvec3& x = scale ? clip.at(f, j).scale : clip.at(f, j).translation;
            v.insert(v.end(), {float(x.x), float(x.y), float(x.z)});
        }
        return add_floats(m_model, m_bin, v, 3, TINYGLTF_TYPE_VEC3, 0);
    }

    int rotation_track(const Clip& clip, std::size_t j) {
        std::vector<float> v;
        v.reserve(clip.frame_count * 4);
        glm::dquat previous(1, 0, 0, 0);
        for (std::size_t f = 0; f < clip.frame_count; ++f) {
            glm::dquat q = glm::normalize(clip.at(f, j).rotation);
            if (f > 0 && glm::dot(q, previous) < 0.0) q = -q;
            previous = q;
            v.insert(v.end(), {float(q.x), float(q.y), float(q.z), float(q.w)});
        }
        return add_floats(m_model, m_bin, v, 4, TINYGLTF_TYPE_VEC4, 0);
    }

    void emit_scene_animation() {
        if ((m_output.characters.size() < 2 && !m_output.always_scene) || m_first_animation.empty()) return;
        tinygltf::Animation scene;
        scene.name = "scene";
        scene.extras = parse_extras(m_output.scene_extras_json, "animation 'scene'");
        for (const auto& [c, index] : m_first_animation) {
            const tinygltf::Animation& a = m_model.animations[std::size_t(index)];
            const int offset = int(scene.samplers.size());
            scene.samplers.insert(scene.samplers.end(), a.samplers.begin(), a.samplers.end());
            for (tinygltf::AnimationChannel chn : a.channels) {
                chn.sampler += offset;
                scene.channels.push_back(chn);
            }
        }
        m_report.channels += scene.channels.size();
        m_model.animations.push_back(std::move(scene));
    }

    void emit_surfaces() {
        for (std::size_t k = 0; k < m_output.surfaces.size(); ++k) {
            const GltfSurface& surface = m_output.surfaces[k];
            std::vector<float> positions, normals;
            positions.reserve(surface.triangle_points.size() * 3);
            normals.reserve(surface.triangle_points.size() * 3);
            for (std::size_t t = 0; t + 2 < surface.triangle_points.size(); t += 3) {
                const glm::dvec3& a = surface.triangle_points[t];
                const glm::dvec3& b = surface.triangle_points[t + 1];
                const glm::dvec3& c = surface.triangle_points[t + 2];
                glm::dvec3 n = glm::cross(b - a, c - a);
                const double length = glm::length(n);
                n = length > 0.0 ? n / length : glm::dvec3(0.0, 1.0, 0.0);
                if (n.y < 0.0) n = -n; // a ground faces up, whichever way it was wound
                for (const glm::dvec3* v : {&a, &b, &c}) {
                    positions.insert(positions.end(), {float(v->x), float(v->y), float(v->z)});
                    normals.insert(normals.end(), {float(n.x), float(n.y), float(n.z)});
                }
            }
            tinygltf::Primitive prim;
            prim.mode = TINYGLTF_MODE_TRIANGLES;
            prim.attributes["POSITION"] =
                add_floats(m_model, m_bin, positions, 3, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER);
            prim.attributes["NORMAL"] =
                add_floats(m_model, m_bin, normals, 3, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER);
            prim.material = add_material(m_surface_names[k], surface.color, false);
            m_model.materials.back().doubleSided = true;
            add_static_mesh(m_surface_names[k], std::move(prim));
        }
    }

    // A mesh of one primitive on its own node at the scene root (surfaces, polylines).
    void add_static_mesh(const std::string& name, tinygltf::Primitive prim) {
        tinygltf::Mesh mesh;
        mesh.name = name;
        mesh.primitives.push_back(std::move(prim));
        m_model.meshes.push_back(std::move(mesh));
        tinygltf::Node node;
        node.name = name;
        node.mesh = int(m_model.meshes.size()) - 1;
        m_model.nodes.push_back(std::move(node));
        m_scene_roots.push_back(int(m_model.nodes.size()) - 1);
    }

    void emit_polylines() {
        for (std::size_t k = 0; k < m_output.polylines.size(); ++k) {
            const GltfPolyline& line = m_output.polylines[k];
            std::vector<float> positions;
            for (const auto& v : line.points)
                positions.insert(positions.end(), {float(v.x), float(v.y), float(v.z)});
            tinygltf::Primitive prim;
            prim.mode = TINYGLTF_MODE_LINE_STRIP;
            prim.attributes["POSITION"] =
                add_floats(m_model, m_bin, positions, 3, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER);
            prim.material = add_material(m_polyline_names[k], line.color, true);
            add_static_mesh(m_polyline_names[k], std::move(prim));
        }
    }

    void finish() {
        tinygltf::Scene scene;
        scene.name = "scene";
        scene.nodes = m_scene_roots;
        m_model.scenes.push_back(std::move(scene));
        m_model.defaultScene = 0;
        m_model.asset.version = "2.0";
        m_model.asset.generator = m_output.generator;
        if (!m_bin.data.empty()) {
            while (m_bin.data.size() % 4 != 0)
                m_bin.data.push_back(0);
            tinygltf::Buffer buffer;
            buffer.data = std::move(m_bin.data);
            m_model.buffers.push_back(std::move(buffer));
        }
        m_model.extensionsUsed.assign(m_extensions_used.begin(), m_extensions_used.end());
        m_model.extensionsRequired.assign(m_extensions_required.begin(), m_extensions_required.end());
    }
};

} // namespace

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
        bytes = Writer(output, options, r).run();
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
