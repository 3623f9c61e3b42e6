#pragma once
// Capsule geometry for skeletons: the generated mannequin's body and the bone capsules that make a
// bare BVH skeleton visible in glTF viewers; also the collision shapes of self-intersection checks.

#include <smd/animation/mesh.hpp>
#include <smd/animation/skeleton.hpp>

#include <span>
#include <vector>

namespace smd::animation {

// A capsule rigidly attached to one joint: the segment a–b (in the joint's local space at rest)
// swept by a sphere of the given radius.
struct Capsule {
    std::size_t joint = 0;
    glm::dvec3 a{0.0};
    glm::dvec3 b{0.0};
    double radius = 0.05;
};

struct CapsuleMeshOptions {
    int segments = 12;  // around the axis
    int rings = 4;      // per hemisphere
    glm::vec4 color{0.8f, 0.8f, 0.8f, 1.0f};
    std::string name = "capsules";
};

// One capsule per bone: from each joint to each of its children, radius = radius_fraction × bone
// length (bones shorter than min_length are skipped).
std::vector<Capsule> bone_capsules(const Skeleton& skeleton, double radius_fraction = 0.12,
                                   double min_length = 1e-4);

// A skinned triangle mesh of the capsules in the skeleton's bind pose, every vertex weighted 1 to
// its capsule's joint (rigid skinning; no mesh is shared between joints).
SkinnedMesh capsule_mesh(const Skeleton& skeleton, std::span<const Capsule> capsules,
                         const CapsuleMeshOptions& options = {});

// The capsules in world space for a pose (segment end points after FK), for distance tests.
struct WorldCapsule {
    std::size_t joint = 0;
    glm::dvec3 a{0.0};
    glm::dvec3 b{0.0};
    double radius = 0.0;
};
std::vector<WorldCapsule> world_capsules(std::span<const glm::dmat4> world, std::span<const Capsule> capsules);
// Shortest distance between the two segments minus both radii (negative when they overlap).
double capsule_gap(const WorldCapsule& p, const WorldCapsule& q);

} // namespace smd::animation
