// Bone capsules: one capsule per parent→child bone, a watertight UV-sphere-like capsule mesh of them
// in the bind pose (rigidly skinned), and the segment–segment distance used by self-intersection
// checks (the closest pair of two segments is either the two lines' stationary point or involves an
// endpoint, Ericson, "Real-Time Collision Detection" §5.1.9).
//
// Decisions: a capsule's a and b are in its joint's local space, its radius is a model-space length
// (metres), and bone_capsules measures bone lengths in model space at rest, so a skeleton scaled by
// its root transform (e.g. a centimetre rig under a 0.01 root) still gets sensible radii and the
// min_length cut is in metres. The mesh has no seam (no texture coordinates), so it is closed: every
// edge belongs to exactly two triangles. capsule_gap takes the minimum over the four endpoint-to-
// segment distances and the (clamped) stationary point of the lines, which is exact for parallel and
// zero-length segments and gives the same value for (p, q) and (q, p).

#include <smd/animation/capsule_mesh.hpp>
#include <smd/animation/pose.hpp>
#include <smd/error.hpp>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>

namespace smd::animation {

namespace {

glm::dvec3 transform_point(const glm::dmat4& m, const glm::dvec3& p) { return glm::dvec3(m * glm::dvec4(p, 1.0)); }

double point_segment_distance(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b) {
    const glm::dvec3 d = b - a;
    const double dd = glm::dot(d, d);
    const double t = dd > 0.0 ? std::clamp(glm::dot(p - a, d) / dd, 0.0, 1.0) : 0.0;
    return glm::length(p - (a + d * t));
}

// Appends one capsule from A to B (model space) to the mesh.
void append_capsule(SkinnedMesh& mesh, const glm::dvec3& a, const glm::dvec3& b, double radius, std::uint16_t joint,
                    int segments, int rings) {
    const glm::dvec3 axis = b - a;
    const double length = glm::length(axis);
    const glm::dvec3 w = length > 0.0 ? axis / length : glm::dvec3(0.0, 1.0, 0.0);
    // u ⟂ w from the basis vector least aligned with w; (u, v, w) right-handed.
    const glm::dvec3 aw = glm::abs(w);
    const glm::dvec3 e = aw.x <= aw.y && aw.x <= aw.z ? glm::dvec3(1, 0, 0)
                         : aw.y <= aw.z               ? glm::dvec3(0, 1, 0)
                                                      : glm::dvec3(0, 0, 1);
    const glm::dvec3 u = glm::normalize(glm::cross(e, w));
    const glm::dvec3 v = glm::cross(w, u);

    const auto base = static_cast<std::uint32_t>(mesh.positions.size());
    auto add = [&](const glm::dvec3& centre, const glm::dvec3& dir) {
        mesh.positions.emplace_back(centre + radius * dir);
        mesh.normals.emplace_back(glm::normalize(dir));
        mesh.joints.push_back({joint, 0, 0, 0});
        mesh.weights.emplace_back(1.0f, 0.0f, 0.0f, 0.0f);
    };
    add(b, w); // top pole
    // Rows from the top (near B's pole) down to the bottom (near A's pole); the two equator rows
    // bound the cylinder.
    const int rows = 2 * rings;
    for (int r = 0; r < rows; ++r) {
        const bool top = r < rings;
        const int k = top ? rings - 1 - r : r - rings; // 0 at the equator
        const double phi = (std::numbers::pi / 2.0) * k / rings * (top ? 1.0 : -1.0);
        for (int s = 0; s < segments; ++s) {
            const double theta = 2.0 * std::numbers::pi * s / segments;
            const glm::dvec3 dir = std::cos(phi) * (std::cos(theta) * u + std::sin(theta) * v) + std::sin(phi) * w;
            add(top ? b : a, dir);
        }
    }
    add(a, -w); // bottom pole

    const auto seg = static_cast<std::uint32_t>(segments);
    auto at = [&](int row, std::uint32_t s) { return base + 1 + static_cast<std::uint32_t>(row) * seg + s % seg; };
    const std::uint32_t bottom = base + 1 + static_cast<std::uint32_t>(rows) * seg;
    auto tri = [&](std::uint32_t i, std::uint32_t j, std::uint32_t k) {
        mesh.indices.insert(mesh.indices.end(), {i, j, k});
    };
    // θ grows counter-clockwise seen from +w, so these are counter-clockwise seen from outside.
    for (std::uint32_t s = 0; s < seg; ++s) {
        tri(base, at(0, s), at(0, s + 1));
        for (int r = 0; r + 1 < rows; ++r) {
            tri(at(r, s), at(r + 1, s), at(r + 1, s + 1));
            tri(at(r, s), at(r + 1, s + 1), at(r, s + 1));
        }
        tri(bottom, at(rows - 1, s + 1), at(rows - 1, s));
    }
}

} // namespace

std::vector<Capsule> bone_capsules(const Skeleton& skeleton, double radius_fraction, double min_length) {
    if (!(radius_fraction >= 0.0) || !std::isfinite(radius_fraction))
        throw Error(Location{{}, {}, {}, "skeleton '" + skeleton.name + "'"}, "capsule radius fraction must be >= 0");
    const std::vector<glm::dmat4> world = forward_kinematics(skeleton, rest_pose(skeleton));
    std::vector<Capsule> capsules;
    for (const Joint& child : skeleton.joints) {
        if (child.parent < 0) continue;
        const auto parent = static_cast<std::size_t>(child.parent);
        const double length = glm::length(glm::dmat3(world[parent]) * child.rest.translation);
        if (!(length >= min_length) || !std::isfinite(length)) continue;
        capsules.push_back({parent, glm::dvec3(0.0), child.rest.translation, radius_fraction * length});
    }
    return capsules;
}

SkinnedMesh capsule_mesh(const Skeleton& skeleton, std::span<const Capsule> capsules,
                         const CapsuleMeshOptions& options) {
    const Location where{{}, {}, {}, "capsule mesh '" + options.name + "'"};
    if (options.segments < 3 || options.rings < 1)
        throw Error(where, "a capsule needs at least 3 segments and 1 ring (got " + std::to_string(options.segments) +
                               " and " + std::to_string(options.rings) + ")");
    const std::vector<glm::dmat4> world = forward_kinematics(skeleton, rest_pose(skeleton));
    SkinnedMesh mesh;
    mesh.name = options.name;
    mesh.color = options.color;
    const std::size_t per_capsule = 2 + 2 * static_cast<std::size_t>(options.rings * options.segments);
    if (per_capsule * capsules.size() > std::numeric_limits<std::uint32_t>::max())
        throw Error(where, "too many vertices for 32-bit indices");
    mesh.positions.reserve(per_capsule * capsules.size());
    for (std::size_t i = 0; i < capsules.size(); ++i) {
        const Capsule& c = capsules[i];
        if (c.joint >= skeleton.size() || c.joint > std::numeric_limits<std::uint16_t>::max())
            throw Error(where, "capsule " + std::to_string(i) + " names joint " + std::to_string(c.joint) +
                                   " outside the skeleton (or beyond 16-bit joint indices)");
        if (!(c.radius >= 0.0) || !std::isfinite(c.radius))
            throw Error(where, "capsule " + std::to_string(i) + " has an invalid radius");
        append_capsule(mesh, transform_point(world[c.joint], c.a), transform_point(world[c.joint], c.b), c.radius,
                       static_cast<std::uint16_t>(c.joint), options.segments, options.rings);
    }
    return mesh;
}

std::vector<WorldCapsule> world_capsules(std::span<const glm::dmat4> world, std::span<const Capsule> capsules) {
    std::vector<WorldCapsule> out;
    out.reserve(capsules.size());
    for (const Capsule& c : capsules) {
        assert(c.joint < world.size());
        out.push_back({c.joint, transform_point(world[c.joint], c.a), transform_point(world[c.joint], c.b), c.radius});
    }
    return out;
}

double capsule_gap(const WorldCapsule& p, const WorldCapsule& q) {
    double best = std::min({point_segment_distance(p.a, q.a, q.b), point_segment_distance(p.b, q.a, q.b),
                            point_segment_distance(q.a, p.a, p.b), point_segment_distance(q.b, p.a, p.b)});
    const glm::dvec3 d1 = p.b - p.a, d2 = q.b - q.a, r = p.a - q.a;
    const double a = glm::dot(d1, d1), e = glm::dot(d2, d2), b = glm::dot(d1, d2);
    const double c = glm::dot(d1, r), f = glm::dot(d2, r);
    const double denom = a * e - b * b;
    if (denom > 0.0) {
        // Stationary point of |r + s·d1 − t·d2|²; clamped, it is still a pair of points on the
        // segments, so it can only lower the bound towards the true minimum.
        const double s = std::clamp((b * f - c * e) / denom, 0.0, 1.0);
        const double t = std::clamp((a * f - b * c) / denom, 0.0, 1.0);
        best = std::min(best, glm::length((p.a + d1 * s) - (q.a + d2 * t)));
    }
    return best - (p.radius + q.radius); // one rounding, the same for (p, q) and (q, p)
}

} // namespace smd::animation
