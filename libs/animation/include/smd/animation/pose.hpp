#pragma once
// Forward kinematics: local joint transforms → world (model-space) matrices, parents first.

#include <smd/animation/skeleton.hpp>
#include <smd/animation/transform.hpp>

#include <span>
#include <vector>

namespace smd::animation {

// The skeleton's rest pose as local transforms.
std::vector<Transform> rest_pose(const Skeleton& skeleton);

// world[j] = world[parent(j)] · local[j]; roots are placed by `root` (identity by default).
void forward_kinematics(const Skeleton& skeleton, std::span<const Transform> local,
                        std::span<glm::dmat4> world, const glm::dmat4& root = glm::dmat4(1.0));
std::vector<glm::dmat4> forward_kinematics(const Skeleton& skeleton, std::span<const Transform> local);

// World positions of every joint (translation column of the FK matrices).
std::vector<glm::dvec3> joint_positions(const Skeleton& skeleton, std::span<const Transform> local);

} // namespace smd::animation
