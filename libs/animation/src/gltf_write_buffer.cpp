// gltf::Bin, gltf::add_accessor and gltf::finish_glb (gltf_write.hpp): the written file's one
// buffer, its views and accessors, and last the scene, the asset and the .glb container that
// tinygltf serializes.
#include "gltf_write.hpp"

#include <sstream>

namespace smd::animation::gltf {

int Bin::view(tinygltf::Model& model, const void* bytes, std::size_t size, int target, std::size_t stride) {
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

int add_accessor(tinygltf::Model& model, int view, int component_type, int type, std::size_t count, bool normalized,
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

std::string finish_glb(WriteState& glb) {
    tinygltf::Scene scene;
    scene.name = "scene";
    scene.nodes = glb.scene_roots;
    glb.model.scenes.push_back(std::move(scene));
    glb.model.defaultScene = 0;
    glb.model.asset.version = "2.0";
    glb.model.asset.generator = glb.output.generator;
    if (!glb.bin.data.empty()) {
        while (glb.bin.data.size() % 4 != 0)
            glb.bin.data.push_back(0);
        tinygltf::Buffer buffer;
        buffer.data = std::move(glb.bin.data);
        glb.model.buffers.push_back(std::move(buffer));
    }
    glb.model.extensionsUsed.assign(glb.extensions_used.begin(), glb.extensions_used.end());
    glb.model.extensionsRequired.assign(glb.extensions_required.begin(), glb.extensions_required.end());
    tinygltf::TinyGLTF writer;
    std::ostringstream os;
    if (!writer.WriteGltfSceneToStream(&glb.model, os, false, true)) fail({}, {}, "cannot serialize the glTF");
    return os.str();
}

} // namespace smd::animation::gltf
