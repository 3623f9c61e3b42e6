// gltf::emit_polylines and gltf::emit_surfaces (gltf_write.hpp): the debugging polylines
// (LINE_STRIP, unlit) and the static surfaces (flat-shaded triangles facing up, double-sided) of
// a written file, each a mesh on its own node at the scene root.
#include "gltf_write.hpp"

#include <glm/geometric.hpp>

namespace smd::animation::gltf {

namespace {

// A mesh of one primitive on its own node at the scene root (surfaces, polylines).
void add_static_mesh(WriteState& glb, const std::string& name, tinygltf::Primitive prim) {
    tinygltf::Mesh mesh;
    mesh.name = name;
    mesh.primitives.push_back(std::move(prim));
    glb.model.meshes.push_back(std::move(mesh));
    tinygltf::Node node;
    node.name = name;
    node.mesh = int(glb.model.meshes.size()) - 1;
    glb.model.nodes.push_back(std::move(node));
    glb.scene_roots.push_back(int(glb.model.nodes.size()) - 1);
}

} // namespace

void emit_polylines(WriteState& glb) {
    for (std::size_t k = 0; k < glb.output.polylines.size(); ++k) {
        const GltfPolyline& line = glb.output.polylines[k];
        std::vector<float> positions;
        for (const auto& v : line.points)
            positions.insert(positions.end(), {float(v.x), float(v.y), float(v.z)});
        tinygltf::Primitive prim;
        prim.mode = TINYGLTF_MODE_LINE_STRIP;
        prim.attributes["POSITION"] =
            add_floats(glb.model, glb.bin, positions, 3, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER);
        prim.material = add_material(glb, glb.polyline_names[k], line.color, true);
        add_static_mesh(glb, glb.polyline_names[k], std::move(prim));
    }
}

void emit_surfaces(WriteState& glb) {
    for (std::size_t k = 0; k < glb.output.surfaces.size(); ++k) {
        const GltfSurface& surface = glb.output.surfaces[k];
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
            add_floats(glb.model, glb.bin, positions, 3, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER);
        prim.attributes["NORMAL"] =
            add_floats(glb.model, glb.bin, normals, 3, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER);
        prim.material = add_material(glb, glb.surface_names[k], surface.color, false);
        glb.model.materials.back().doubleSided = true;
        add_static_mesh(glb, glb.surface_names[k], std::move(prim));
    }
}

} // namespace smd::animation::gltf
