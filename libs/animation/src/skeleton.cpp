// Skeleton lookups and validation; inverse bind matrices of a rest pose.

#include <smd/animation/pose.hpp>
#include <smd/animation/skeleton.hpp>
#include <smd/error.hpp>

#include <glm/gtc/matrix_inverse.hpp>

#include <cmath>
#include <unordered_set>

namespace smd::animation {

std::optional<std::size_t> Skeleton::find(std::string_view joint_name) const {
    for (std::size_t j = 0; j < joints.size(); ++j)
        if (joints[j].name == joint_name) return j;
    return std::nullopt;
}

std::vector<std::size_t> Skeleton::children(std::size_t joint) const {
    std::vector<std::size_t> out;
    for (std::size_t j = 0; j < joints.size(); ++j)
        if (joints[j].parent == static_cast<int>(joint)) out.push_back(j);
    return out;
}

namespace {
bool finite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool finite(const glm::dquat& q) {
    return std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
}
} // namespace

void Skeleton::validate() const {
    std::unordered_set<std::string> seen;
    for (std::size_t j = 0; j < joints.size(); ++j) {
        const Joint& joint = joints[j];
        const std::string where = "skeleton '" + name + "', joint " + std::to_string(j) + " '" + joint.name + "'";
        if (joint.name.empty()) throw Error(Location{{}, {}, {}, where}, "joint has no name");
        if (!seen.insert(joint.name).second) throw Error(Location{{}, {}, {}, where}, "joint name is used twice");
        if (joint.parent >= static_cast<int>(j) || joint.parent < -1)
            throw Error(Location{{}, {}, {}, where},
                        "parent index " + std::to_string(joint.parent) + " does not come before the joint");
        if (!finite(joint.rest.translation) || !finite(joint.rest.rotation) || !finite(joint.rest.scale))
            throw Error(Location{{}, {}, {}, where}, "rest transform is not finite");
    }
}

void compute_inverse_bind_matrices(Skeleton& skeleton) {
    const std::vector<Transform> rest = rest_pose(skeleton);
    const std::vector<glm::dmat4> world = forward_kinematics(skeleton, rest);
    for (std::size_t j = 0; j < skeleton.joints.size(); ++j) skeleton.joints[j].inverse_bind = glm::inverse(world[j]);
}

bool is_ancestor(const Skeleton& skeleton, std::size_t ancestor, std::size_t joint) {
    for (int up = skeleton.joints[joint].parent; up >= 0; up = skeleton.joints[static_cast<std::size_t>(up)].parent)
        if (static_cast<std::size_t>(up) == ancestor) return true;
    return false;
}

std::vector<bool> subtree_of(const Skeleton& skeleton, std::size_t root) {
    std::vector<bool> in(skeleton.size(), false);
    if (root >= skeleton.size()) return in;
    in[root] = true;
    for (std::size_t j = root + 1; j < skeleton.size(); ++j) {
        const int parent = skeleton.joints[j].parent;
        in[j] = parent >= 0 && in[static_cast<std::size_t>(parent)];
    }
    return in;
}

} // namespace smd::animation
