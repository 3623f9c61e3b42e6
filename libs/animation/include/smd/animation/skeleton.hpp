#pragma once
// A joint hierarchy with names, rest transforms and inverse bind matrices (glTF skins, BVH
// hierarchies and our own rigs all come in as this).

#include <smd/animation/transform.hpp>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace smd::animation {

struct Joint {
    std::string name;
    int parent = -1;                     // index into Skeleton::joints, -1 for a root
    Transform rest;                      // local rest transform relative to the parent
    glm::dmat4 inverse_bind{1.0};        // world → joint space at bind time
};

// Joints are stored parents-first (every parent index is smaller than its child's), so forward
// kinematics is one pass. Names are unique.
struct Skeleton {
    std::string name;
    std::vector<Joint> joints;

    std::size_t size() const { return joints.size(); }
    std::optional<std::size_t> find(std::string_view joint_name) const;
    std::vector<std::size_t> children(std::size_t joint) const;
    // Throws smd::Error naming the joint when parents are out of order, names repeat or are empty,
    // or a transform is not finite.
    void validate() const;
};

// Per joint: whether it is `root` or one of its descendants (false for every joint when `root` is
// not a joint). Parents come first, so one pass from `root` finds them.
std::vector<bool> subtree_of(const Skeleton& skeleton, std::size_t root);

// Whether `ancestor` is a strict ancestor of `joint` (its parent, or its parent's, …); both must
// be joints of the skeleton.
bool is_ancestor(const Skeleton& skeleton, std::size_t ancestor, std::size_t joint);

// Inverse bind matrices of the rest pose (inverse of each joint's rest world matrix).
void compute_inverse_bind_matrices(Skeleton& skeleton);

} // namespace smd::animation
