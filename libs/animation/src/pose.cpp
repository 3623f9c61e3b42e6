// Forward kinematics in one parents-first pass (the skeleton's ordering guarantees it).

#include <smd/animation/pose.hpp>

#include <cassert>

namespace smd::animation {

std::vector<Transform> rest_pose(const Skeleton& skeleton) {
    std::vector<Transform> out;
    out.reserve(skeleton.joints.size());
    for (const Joint& joint : skeleton.joints) out.push_back(joint.rest);
    return out;
}

void forward_kinematics(const Skeleton& skeleton, std::span<const Transform> local, std::span<glm::dmat4> world,
                        const glm::dmat4& root) {
    assert(local.size() >= skeleton.joints.size() && world.size() >= skeleton.joints.size());
    for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
        const int parent = skeleton.joints[j].parent;
        const glm::dmat4 m = to_matrix(local[j]);
        world[j] = parent < 0 ? root * m : world[static_cast<std::size_t>(parent)] * m;
    }
}

std::vector<glm::dmat4> forward_kinematics(const Skeleton& skeleton, std::span<const Transform> local) {
    std::vector<glm::dmat4> world(skeleton.joints.size());
    forward_kinematics(skeleton, local, world);
    return world;
}

std::vector<glm::dvec3> joint_positions(const Skeleton& skeleton, std::span<const Transform> local) {
    const std::vector<glm::dmat4> world = forward_kinematics(skeleton, local);
    std::vector<glm::dvec3> out;
    out.reserve(world.size());
    for (const glm::dmat4& m : world) out.emplace_back(m[3]);
    return out;
}

} // namespace smd::animation
