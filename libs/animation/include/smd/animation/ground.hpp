#pragma once
// The ground a doodle is projected onto (thesis §5.2, "Projecting the curve segment"): each point
// of an action's curve is cast along gravity and the closest Möller–Trumbore hit on the ground mesh
// is its projection. The ground is either the infinite plane y = h (y is up) or a triangle mesh
// behind a bounding volume hierarchy, read from a glTF file or built procedurally.
//
// Contracts worth knowing (details in ground.cpp):
//  - rays hit both faces; barycentrics are tested with a small tolerance, so a ray through a
//    shared edge or vertex of adjacent triangles always hits one of them;
//  - degenerate (zero-area) triangles are kept in triangles() but can never be hit;
//  - queries never throw: a non-finite point, origin or direction gives nullopt;
//  - a mesh with a non-finite vertex is rejected (smd::Error naming the source and the triangle).

#include <glm/vec3.hpp>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace smd::animation {

struct Triangle {
    glm::dvec3 a{0.0};
    glm::dvec3 b{0.0};
    glm::dvec3 c{0.0};
};

struct RayHit {
    double t = 0.0;           // the hit is origin + t·direction (t in units of the direction's length)
    glm::dvec3 point{0.0};    // on the triangle's plane
    glm::dvec3 normal{0.0};   // unit geometric normal, turned to face the ray (dot(normal, direction) ≤ 0)
    std::size_t triangle = 0; // index into Ground::triangles(); Ground::no_triangle for the plane
};

// Möller & Trumbore 1997: the hit of the ray origin + t·direction, t ≥ 0, with either face of the
// triangle. nullopt when the ray is parallel to the triangle's plane, misses it, the triangle is
// degenerate, or an input is not finite. `triangle` in the result is 0.
std::optional<RayHit> intersect(const glm::dvec3& origin, const glm::dvec3& direction, const Triangle& triangle);

struct Bounds {
    glm::dvec3 min{0.0};
    glm::dvec3 max{0.0};
};

// An immutable ground: a plane or a mesh with its BVH. Cheap to move, shareable across threads.
class Ground {
public:
    static constexpr std::size_t no_triangle = std::numeric_limits<std::size_t>::max();
    static constexpr double inf = std::numeric_limits<double>::infinity();

    // The plane y = 0.
    Ground();

    // The infinite plane y = height.
    static Ground plane(double height = 0.0);
    // A mesh; `source` names it in messages (a file, "height field"...). Builds a binned-SAH BVH
    // (a flattened node array, depth-first). Throws smd::Error when a vertex is not finite.
    static Ground mesh(std::vector<Triangle> triangles, std::string source = "");

    bool is_plane() const { return m_is_plane; }
    double plane_height() const { return m_plane_height; }
    std::size_t triangle_count() const { return m_triangles.size(); }
    // In the order given to mesh() (RayHit::triangle indexes this).
    const std::vector<Triangle>& triangles() const { return m_triangles; }
    const std::string& source() const { return m_source; }
    // BVH nodes (0 for a plane or a mesh without a non-degenerate triangle).
    std::size_t node_count() const { return m_nodes.size(); }

    // The projection of p along gravity (−y): the closest hit going down; when nothing is below p
    // (the doodle dipped under the terrain), the closest hit going up; nullopt when the vertical
    // line through p meets no triangle (p outside the mesh's footprint) or p is not finite. A
    // plane always projects a finite point.
    std::optional<glm::dvec3> project(const glm::dvec3& p) const;
    // The same, with the hit's triangle and normal (normal facing the ray: up for a hit going down).
    std::optional<RayHit> project_hit(const glm::dvec3& p) const;

    // The closest hit of origin + t·direction with 0 ≤ t ≤ t_max (any direction, not necessarily
    // unit); nullopt on a miss, a zero or non-finite direction, or a non-finite origin.
    std::optional<RayHit> raycast(const glm::dvec3& origin, const glm::dvec3& direction, double t_max = inf) const;

    // Bounds of the mesh's triangles (all of them, degenerate ones too); a plane is infinite in x
    // and z and flat at its height. An empty mesh has min = +inf, max = −inf.
    Bounds bounds() const { return m_bounds; }

private:
    friend struct GroundBuilder; // ground.cpp
    struct Node {
        glm::dvec3 min{0.0};
        glm::dvec3 max{0.0};
        std::uint32_t index = 0; // leaf: first entry of m_leaf; inner node: its second child
        std::uint32_t count = 0; // leaf: entries; 0 for an inner node, whose first child follows it
    };
    struct LeafTriangle { // precomputed for Möller–Trumbore, in BVH order
        glm::dvec3 a{0.0};
        glm::dvec3 e1{0.0};
        glm::dvec3 e2{0.0};
        double det_floor = 0.0; // |det| below det_floor·|direction| counts as parallel
        std::size_t triangle = 0;
    };

    bool m_is_plane = true;
    double m_plane_height = 0.0;
    std::string m_source;
    std::vector<Triangle> m_triangles;
    std::vector<Node> m_nodes;
    std::vector<LeafTriangle> m_leaf;
    Bounds m_bounds;
};

// Every triangle of every mesh instanced by the nodes of the default scene (scene 0 when none is
// marked default, every root node when there is no scene) of a .glb / .gltf, in world space (node
// matrix or TRS hierarchy applied). TRIANGLES, TRIANGLE_STRIP and TRIANGLE_FAN primitives are read,
// indexed or not; other modes, primitives without POSITION, skins and morph targets are skipped or
// ignored with a warning. Throws smd::Error naming the file (and the node, mesh, primitive or
// accessor) when the file cannot be read or holds no triangle at all.
struct GroundFile {
    Ground ground;
    std::vector<std::string> warnings;
};
GroundFile read_ground(const std::string& path);

// A procedural terrain for tests and benchmarks: an n×n grid of quads (2n² triangles) over
// [x0, x1] × [z0, z1], vertex heights height(x, z), faces counter-clockwise seen from above. Throws
// smd::Error when n is 0, the extent is empty or not finite, or a height is not finite.
Ground height_field(std::size_t n, double x0, double x1, double z0, double z1,
                    const std::function<double(double x, double z)>& height);

} // namespace smd::animation
