#pragma once
// Inverse kinematics: FABRIK (Aristidou & Lasenby 2011) on a chain of joint positions, with an
// optional pole vector that chooses the plane the chain bends in (thesis Appendix 1), and the step
// that turns a solved chain back into local joint rotations of a skeleton pose (used by §5.4.2 to
// keep feet on the ground after an operator has moved them).

#include <smd/animation/skeleton.hpp>
#include <smd/animation/transform.hpp>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include <cstddef>
#include <optional>
#include <span>

namespace smd::animation {

struct FabrikOptions {
    double tolerance = 1e-6;  // metres between the end effector and the target
    int max_iterations = 100; // forward + backward passes
    // A world point the chain should bend towards: after solving, the interior joints are rotated
    // rigidly about the root–effector axis so that their bend lies in the plane (root, effector,
    // pole), on the pole's side. Ignored when it lies on that axis.
    std::optional<glm::dvec3> pole;
};

struct IkResult {
    bool converged = false; // effector within tolerance of the target
    // The target is within the chain's total length of the root (FABRIK's test; a chain with one bone
    // longer than all the others together still cannot reach points near its root).
    bool reachable = false;
    int iterations = 0; // passes run (0 for an unreachable target: it is solved in closed form)
    double error = 0.0; // final distance from the effector to the target
};

// Solves in place: chain_positions[0] is the root (never moved), the last one the end effector;
// bone lengths are those of the input. An unreachable target straightens the chain towards it (the
// effector ends at full reach, converged = false). Non-finite input leaves the chain unchanged and
// reports not converged. A two-bone chain (three positions) is solved exactly by the initial guess:
// the triangle in the plane of root, middle joint and target, or of root, target and pole. Never
// throws, never allocates.
IkResult solve_fabrik(std::span<glm::dvec3> chain_positions, const glm::dvec3& target, const FabrikOptions& options);

// Rotates the chain's joints (local_pose[chain[k]].rotation, k < last) so that forward kinematics
// places joint chain[k] at positions[k]; chain[k] must be an ancestor of chain[k + 1] (usually its
// parent; joints in between keep their local transforms). Each joint turns by the shortest arc, so
// twist is kept. With keep_end_orientation the last joint's local rotation is reset so that its world
// orientation is what it was before (a foot stays flat). Positions must keep the pose's bone lengths
// (what solve_fabrik returns); positions[0] must be where the root of the chain already is.
// Throws smd::Error for a chain that is not a path of ancestors or sizes that do not match.
// `root` places the skeleton's roots, as in forward_kinematics. Exact when the chain's ancestors
// scale uniformly (non-uniform parent scale is approximated by the parent's rotation). Allocates one
// FK buffer per call.
void apply_chain_positions(const Skeleton& skeleton, std::span<Transform> local_pose,
                           std::span<const std::size_t> chain, std::span<const glm::dvec3> positions,
                           bool keep_end_orientation, const glm::dmat4& root = glm::dmat4(1.0));

struct ChainIkOptions {
    FabrikOptions fabrik;
    bool keep_end_orientation = true;
};

// FK → solve_fabrik → apply_chain_positions: e.g. chain {UpLeg, Leg, Foot}, the foot target and
// the knee's pole in world space. Throws like apply_chain_positions.
IkResult solve_chain_ik(const Skeleton& skeleton, std::span<Transform> local_pose, std::span<const std::size_t> chain,
                        const glm::dvec3& target, const ChainIkOptions& options,
                        const glm::dmat4& root = glm::dmat4(1.0));

// The same for a chain whose end effector is not a joint but a point fixed in its last joint's frame
// (`end_offset`, in that joint's local units): e.g. {UpperLeg, LowerLeg} and the place at the shin's
// end where a game rig's root-level IK foot is attached (attachments.hpp). Every joint of the chain
// turns, the last one to aim that point. Throws like apply_chain_positions.
IkResult solve_chain_ik_to_point(const Skeleton& skeleton, std::span<Transform> local_pose,
                                 std::span<const std::size_t> chain, const glm::dvec3& end_offset,
                                 const glm::dvec3& target, const FabrikOptions& options,
                                 const glm::dmat4& root = glm::dmat4(1.0));

} // namespace smd::animation
