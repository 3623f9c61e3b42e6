// gltf::document_copy, gltf::copy_accessor, gltf::copy_mesh, gltf::emit_generated_mesh and
// gltf::add_material (gltf_write.hpp): the meshes of a written file with their accessors and
// materials — carried from a source document (its samplers, images, textures and materials copied
// whole, texture indices shifted; meshes, accessors and views copied once, as used) or generated
// from a SkinnedMesh — skin weights renormalized on the way.
#include "gltf_write.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace smd::animation::gltf {

namespace {

using tinygltf::Value;

constexpr double weight_tolerance = 1e-6;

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

int copy_view(WriteState& glb, const GltfDocument& document, DocumentCopy& copy, int view) {
    const auto it = copy.views.find(view);
    if (it != copy.views.end()) return it->second;
    const tinygltf::Model& src = document.impl().model;
    const tinygltf::BufferView& bv = src.bufferViews[std::size_t(view)]; // checked at load
    const tinygltf::Buffer& buffer = src.buffers[std::size_t(bv.buffer)];
    const int out =
        glb.bin.view(glb.model, buffer.data.data() + bv.byteOffset, bv.byteLength, bv.target, bv.byteStride);
    glb.model.bufferViews[std::size_t(out)].name = bv.name;
    copy.views[view] = out;
    return out;
}

// WEIGHTS_n accessors of a primitive, renormalized when needed (else copied).
std::vector<int> copy_weights(WriteState& glb, const GltfDocument& document, DocumentCopy& copy,
                              const std::vector<int>& sets, const std::string& where) {
    const auto it = copy.weights.find(sets);
    if (it != copy.weights.end()) return it->second;
    const tinygltf::Model& src = document.impl().model;
    std::vector<AccessorData> data;
    data.reserve(sets.size());
    for (int s : sets)
        data.push_back(read_accessor(src, s, document.file(), where));
    const std::size_t count = data.front().count;
    bool same = true;
    for (const auto& d : data)
        same = same && d.count == count && d.components == 4;
    std::vector<int> out;
    if (!same) {
        glb.report.warnings.push_back(document.file() + ": " + where +
                                      ": weight sets of different sizes; copied unchanged");
        for (int s : sets)
            out.push_back(copy_accessor(glb, document, copy, s));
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
            out.push_back(copy_accessor(glb, document, copy, s));
        copy.weights[sets] = out;
        return out;
    }
    glb.report.repaired_vertices += repaired;
    for (std::size_t s = 0; s < sets.size(); ++s) {
        const tinygltf::Accessor& a = src.accessors[std::size_t(sets[s])];
        const bool bounds = !a.minValues.empty();
        if (a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT || sets.size() > 1) {
            std::vector<float> f(count * 4);
            for (std::size_t v = 0; v < count; ++v)
                for (std::size_t c = 0; c < 4; ++c)
                    f[v * 4 + c] = float(w[v * width + s * 4 + c]);
            out.push_back(add_floats(glb.model, glb.bin, f, 4, TINYGLTF_TYPE_VEC4, TINYGLTF_TARGET_ARRAY_BUFFER));
        } else if (a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) {
            std::vector<std::uint8_t> q(count * 4);
            for (std::size_t v = 0; v < count; ++v)
                quantize_weights(&w[v * width], 4, 255.0, &q[v * 4]);
            out.push_back(add_values(glb.model, glb.bin, q, 4, a.componentType, TINYGLTF_TYPE_VEC4,
                                     TINYGLTF_TARGET_ARRAY_BUFFER, true, bounds));
        } else {
            std::vector<std::uint16_t> q(count * 4);
            for (std::size_t v = 0; v < count; ++v)
                quantize_weights(&w[v * width], 4, 65535.0, &q[v * 4]);
            out.push_back(add_values(glb.model, glb.bin, q, 4, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                                     TINYGLTF_TYPE_VEC4, TINYGLTF_TARGET_ARRAY_BUFFER, true, bounds));
        }
    }
    copy.weights[sets] = out;
    return out;
}

} // namespace

DocumentCopy& document_copy(WriteState& glb, const GltfDocument& document) {
    auto [it, fresh] = glb.copies.try_emplace(&document);
    DocumentCopy& copy = it->second;
    if (!fresh) return copy;
    const tinygltf::Model& src = document.impl().model;
    copy.samplers = int(glb.model.samplers.size());
    copy.images = int(glb.model.images.size());
    copy.textures = int(glb.model.textures.size());
    copy.materials = int(glb.model.materials.size());
    for (const auto& s : src.samplers)
        glb.model.samplers.push_back(s);
    for (const tinygltf::Image& image : src.images) {
        tinygltf::Image out;
        out.name = image.name;
        out.extras = image.extras;
        out.mimeType = image.mimeType;
        if (image.bufferView >= 0) {
            out.bufferView = copy_view(glb, document, copy, image.bufferView);
        } else if (!image.image.empty() && !image.mimeType.empty()) {
            out.bufferView = glb.bin.view(glb.model, image.image.data(), image.image.size(), 0);
        } else {
            out.uri = image.uri;
            glb.report.warnings.push_back(document.file() + ": image " +
                                          in_quotes(image.name.empty() ? image.uri : image.name) +
                                          " could not be embedded; its URI is kept");
        }
        glb.model.images.push_back(std::move(out));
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
        glb.model.textures.push_back(std::move(t));
    }
    for (tinygltf::Material m : src.materials) {
        for (tinygltf::TextureInfo* info : {&m.pbrMetallicRoughness.baseColorTexture,
                                            &m.pbrMetallicRoughness.metallicRoughnessTexture, &m.emissiveTexture})
            if (info->index >= 0) info->index += copy.textures;
        if (m.normalTexture.index >= 0) m.normalTexture.index += copy.textures;
        if (m.occlusionTexture.index >= 0) m.occlusionTexture.index += copy.textures;
        m.extensions = shift_extensions(m.extensions, copy.textures);
        glb.model.materials.push_back(std::move(m));
    }
    static const std::set<std::string> dropped = {"KHR_lights_punctual", "KHR_materials_variants",
                                                  "KHR_draco_mesh_compression", "EXT_meshopt_compression"};
    for (const std::string& e : src.extensionsUsed)
        if (!dropped.count(e)) glb.extensions_used.insert(e);
    for (const std::string& e : src.extensionsRequired)
        if (!dropped.count(e)) glb.extensions_required.insert(e);
    return copy;
}

int copy_accessor(WriteState& glb, const GltfDocument& document, DocumentCopy& copy, int accessor) {
    const auto it = copy.accessors.find(accessor);
    if (it != copy.accessors.end()) return it->second;
    tinygltf::Accessor a = document.impl().model.accessors[std::size_t(accessor)]; // checked at load
    if (a.bufferView >= 0) a.bufferView = copy_view(glb, document, copy, a.bufferView);
    if (a.sparse.isSparse) {
        a.sparse.indices.bufferView = copy_view(glb, document, copy, a.sparse.indices.bufferView);
        a.sparse.values.bufferView = copy_view(glb, document, copy, a.sparse.values.bufferView);
    }
    glb.model.accessors.push_back(a);
    const int out = int(glb.model.accessors.size()) - 1;
    copy.accessors[accessor] = out;
    return out;
}

int copy_mesh(WriteState& glb, const GltfDocument& document, int mesh) {
    DocumentCopy& copy = document_copy(glb, document);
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
            sets.empty() ? std::vector<int>{} : copy_weights(glb, document, copy, sets, where);
        for (auto& [name, accessor] : prim.attributes) {
            const auto set = set_of.find(name);
            accessor = set != set_of.end() ? repaired[set->second] : copy_accessor(glb, document, copy, accessor);
        }
        if (prim.indices >= 0) prim.indices = copy_accessor(glb, document, copy, prim.indices);
        if (prim.material >= 0) prim.material += copy.materials;
        for (auto& target : prim.targets)
            for (auto& [name, accessor] : target)
                accessor = copy_accessor(glb, document, copy, accessor);
        prim.extensions.erase("KHR_materials_variants");
    }
    glb.model.meshes.push_back(std::move(out));
    const int index = int(glb.model.meshes.size()) - 1;
    copy.meshes[mesh] = index;
    return index;
}

int emit_generated_mesh(WriteState& glb, const SkinnedMesh& mesh, std::size_t joint_count) {
    const std::size_t n = mesh.positions.size();
    tinygltf::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    std::vector<float> positions;
    for (const auto& v : mesh.positions)
        positions.insert(positions.end(), {v.x, v.y, v.z});
    prim.attributes["POSITION"] =
        add_floats(glb.model, glb.bin, positions, 3, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER);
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
            add_floats(glb.model, glb.bin, normals, 3, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER);
    }
    std::vector<float> weights(n * 4);
    std::vector<std::uint16_t> joints16(n * 4);
    for (std::size_t v = 0; v < n; ++v) {
        double w[4] = {mesh.weights[v].x, mesh.weights[v].y, mesh.weights[v].z, mesh.weights[v].w};
        if (normalize_weights(w, 4)) ++glb.report.repaired_vertices;
        for (std::size_t c = 0; c < 4; ++c) {
            weights[v * 4 + c] = float(w[c]);
            joints16[v * 4 + c] = w[c] > 0.0 ? mesh.joints[v][c] : std::uint16_t{0};
        }
    }
    if (joint_count <= 256) {
        std::vector<std::uint8_t> joints8(joints16.begin(), joints16.end());
        prim.attributes["JOINTS_0"] = add_values(glb.model, glb.bin, joints8, 4, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                                                 TINYGLTF_TYPE_VEC4, TINYGLTF_TARGET_ARRAY_BUFFER, false, false);
    } else {
        prim.attributes["JOINTS_0"] =
            add_values(glb.model, glb.bin, joints16, 4, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_VEC4,
                       TINYGLTF_TARGET_ARRAY_BUFFER, false, false);
    }
    prim.attributes["WEIGHTS_0"] =
        add_floats(glb.model, glb.bin, weights, 4, TINYGLTF_TYPE_VEC4, TINYGLTF_TARGET_ARRAY_BUFFER);
    if (!mesh.indices.empty()) {
        if (n <= 65535) {
            std::vector<std::uint16_t> idx(mesh.indices.begin(), mesh.indices.end());
            prim.indices = add_values(glb.model, glb.bin, idx, 1, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                                      TINYGLTF_TYPE_SCALAR, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER, false, true);
        } else {
            prim.indices = add_values(glb.model, glb.bin, mesh.indices, 1, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT,
                                      TINYGLTF_TYPE_SCALAR, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER, false, true);
        }
    }
    prim.material = add_material(glb, mesh.name, mesh.color, false);
    tinygltf::Mesh out;
    out.name = mesh.name;
    out.primitives.push_back(std::move(prim));
    glb.model.meshes.push_back(std::move(out));
    return int(glb.model.meshes.size()) - 1;
}

int add_material(WriteState& glb, const std::string& name, const glm::vec4& color, bool unlit) {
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
        glb.extensions_used.insert("KHR_materials_unlit");
    }
    glb.model.materials.push_back(std::move(m));
    return int(glb.model.materials.size()) - 1;
}

} // namespace smd::animation::gltf
