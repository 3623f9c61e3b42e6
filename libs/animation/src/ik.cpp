// FABRIK inverse kinematics (Aristidou & Lasenby 2011, "FABRIK: a fast, iterative solver for the
// inverse kinematics problem", Algorithm 1) with the pole-vector constraint the thesis mentions in
// Appendix 1 and uses in §5.4.2 to put feet back on the ground after motion scaling.
//
// Decisions: docs/decisions.md#542-animation-modifier-operators. In detail:
// The thesis gives no detail of its pole constraint; we chose the one that cannot fight the solver:
// after convergence the interior joints are rotated rigidly about the root–effector axis until their
// bend (the sum of their offsets from that axis) points at the pole. Root and effector are on the
// axis, so the reached target and every bone length are kept exactly; for a two-bone limb this puts
// the knee or elbow exactly in the plane (root, effector, pole) on the pole's side. The same rotation
// is applied to the initial guess, so that the solver starts, and stays, near that plane.
//
// The initial guess. FABRIK cannot bend a straight chain (with the target on its line every pass
// keeps the joints on it), and near full extension (a leg in its rest pose, the foot to be lifted a
// few millimetres) the bend grows only geometrically per pass: hundreds of passes for a millimetre.
// So, when the target is not yet reached, we first fold the chain at one interior joint, as two rigid
// parts, into the triangle (chord, chord, root–target): two rotations, so lengths are kept. A
// two-bone chain is always folded so, in the plane FABRIK would keep (root, middle joint, target) or
// the pole's plane, which makes the fold the exact solution and leaves FABRIK nothing to do; a longer
// chain is folded only when it is (nearly) straight and a pole says to which side, at the interior
// joint nearest half its length, and FABRIK then spreads the bend. Without a pole a straight longer
// chain has no preferred side and FABRIK runs unchanged.
//
// Bone lengths are measured from the input, one bone ahead of the joint being moved, so the solver
// needs no buffer of its own: every pass leaves each bone at its length, which is the invariant that
// lets the next pass measure it again.

#include "operators_internal.hpp"

#include <smd/animation/ik.hpp>
#include <smd/animation/pose.hpp>
#include <smd/error.hpp>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace smd::animation {

namespace {

// Smallest bend of a pre-bent chain (radians), so that the pole's side survives the passes when
// the target is too near the root for the two-segment triangle to close.
constexpr double kMinimumBend = 0.1;
// A chain is "straight" when no interior joint is farther than this fraction of the chain's length
// from the root–effector axis.
constexpr double kStraightFraction = 1e-3;

bool finite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

// The point at `length` from `anchor` in the direction of `toward`; along `fallback` (a unit
// vector) when the two coincide.
glm::dvec3 place(const glm::dvec3& anchor, const glm::dvec3& toward, double length, const glm::dvec3& fallback) {
    const glm::dvec3 d = toward - anchor;
    const double r = glm::length(d);
    if (r > 0.0 && std::isfinite(length / r)) return anchor + d * (length / r);
    return anchor + fallback * length;
}

glm::dvec3 unit_or(const glm::dvec3& v, const glm::dvec3& otherwise) {
    const double l = glm::length(v);
    return l > 0.0 && std::isfinite(1.0 / l) ? v / l : otherwise;
}

// Component of v perpendicular to the unit axis a.
glm::dvec3 perpendicular(const glm::dvec3& v, const glm::dvec3& a) { return v - glm::dot(v, a) * a; }

// Forward pass (effector → root): the effector is put on the target, each joint is pulled towards
// its successor. `fallback` gives the direction when a joint coincides with its successor.
void forward_pass(std::span<glm::dvec3> p, const glm::dvec3& target, const glm::dvec3& fallback) {
    const std::size_t n = p.size() - 1;
    double next_length = glm::length(p[n] - p[n - 1]);
    p[n] = target;
    for (std::size_t i = n; i-- > 0;) {
        const double length = next_length;
        if (i > 0) next_length = glm::length(p[i] - p[i - 1]); // both still unmoved
        p[i] = place(p[i + 1], p[i], length, fallback);
    }
}

// Backward pass (root → effector): the root goes back to its base, each joint is pulled towards its
// predecessor. With `toward` set, every joint is instead placed towards that point (the closed-form
// straightening of an unreachable target).
void backward_pass(std::span<glm::dvec3> p, const glm::dvec3& base, const glm::dvec3& fallback,
                   const glm::dvec3* toward = nullptr) {
    const std::size_t n = p.size() - 1;
    double next_length = glm::length(p[1] - p[0]);
    p[0] = base;
    for (std::size_t i = 0; i < n; ++i) {
        const double length = next_length;
        if (i + 1 < n) next_length = glm::length(p[i + 2] - p[i + 1]);
        p[i + 1] = place(p[i], toward != nullptr ? *toward : p[i + 1], length, fallback);
    }
}

// Rotates the interior joints rigidly about the root–effector axis so that their bend points at the
// pole. No-op when the axis, the bend or the pole's offset from the axis vanishes.
void rotate_towards_pole(std::span<glm::dvec3> p, const glm::dvec3& pole, double scale) {
    const std::size_t n = p.size() - 1;
    const glm::dvec3 root = p[0];
    const glm::dvec3 axis_vector = p[n] - root;
    const double tiny = 1e-12 * scale;
    if (glm::length(axis_vector) <= tiny) return;
    const glm::dvec3 a = glm::normalize(axis_vector);
    glm::dvec3 bend(0.0);
    for (std::size_t i = 1; i < n; ++i)
        bend += perpendicular(p[i] - root, a);
    const glm::dvec3 w = perpendicular(pole - root, a);
    if (glm::length(bend) <= tiny || glm::length(w) <= tiny) return;
    const double angle = std::atan2(glm::dot(a, glm::cross(bend, w)), glm::dot(bend, w));
    const glm::dquat q = glm::angleAxis(angle, a);
    for (std::size_t i = 1; i < n; ++i)
        p[i] = root + q * (p[i] - root);
}

// Rotation taking unit vector u onto unit vector v along the shorter arc.
glm::dquat shortest_arc(const glm::dvec3& u, const glm::dvec3& v) {
    const double d = glm::dot(u, v);
    if (d >= 1.0 - 1e-15) return {1.0, 0.0, 0.0, 0.0};
    if (d <= -1.0 + 1e-12) {
        // Half turn about any axis perpendicular to u.
        const glm::dvec3 other = std::abs(u.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
        const glm::dvec3 axis = glm::normalize(glm::cross(u, other));
        return {0.0, axis.x, axis.y, axis.z};
    }
    const glm::dvec3 c = glm::cross(u, v);
    return glm::normalize(glm::dquat(1.0 + d, c.x, c.y, c.z));
}

// Folds the chain at `pivot` as two rigid parts so that the chords root → pivot and pivot →
// effector form a triangle with root → target, the pivot on `side` (a unit vector perpendicular to
// `along`, the unit direction root → target). When the triangle does not close (a target nearer the
// root than the chords' difference), the pivot still leaves the line by kMinimumBend.
void fold_at(std::span<glm::dvec3> p, std::size_t pivot, const glm::dvec3& target, const glm::dvec3& along,
             const glm::dvec3& side, double distance, double tiny) {
    const std::size_t n = p.size() - 1;
    const glm::dvec3 root = p[0];
    const double a = glm::length(p[pivot] - root);
    const double b = glm::length(p[n] - p[pivot]);
    if (a <= tiny || b <= tiny) return;
    double cosine = distance > tiny ? (distance * distance + a * a - b * b) / (2.0 * distance * a) : 0.0;
    if (std::abs(cosine) > 1.0) cosine = std::copysign(std::cos(kMinimumBend), cosine);
    const double sine = std::sqrt(1.0 - cosine * cosine);
    const glm::dvec3 proximal = cosine * along + sine * side;
    const glm::dquat first = shortest_arc((p[pivot] - root) / a, proximal);
    for (std::size_t i = 1; i <= n; ++i)
        p[i] = root + first * (p[i] - root);
    const glm::dvec3 pivot_position = p[pivot];
    const glm::dvec3 distal = unit_or(target - pivot_position, -side);
    const glm::dquat second = shortest_arc((p[n] - pivot_position) / b, distal);
    for (std::size_t i = pivot + 1; i <= n; ++i)
        p[i] = pivot_position + second * (p[i] - pivot_position);
}

// The initial guess (see the comment at the top of this file): two-bone chains are folded into their
// triangle on the pole's side (else on the side the middle joint already is); longer chains only when
// they are straight and a pole gives the side, at the interior joint nearest half their length.
void initial_fold(std::span<glm::dvec3> p, const glm::dvec3& target, const glm::dvec3* pole, double total) {
    const std::size_t n = p.size() - 1;
    if (n < 2) return;
    const glm::dvec3 root = p[0];
    const double tiny = 1e-12 * total;
    const double distance = glm::length(target - root);
    const glm::dvec3 chain_axis = p[n] - root;
    const glm::dvec3 u = unit_or(chain_axis, glm::dvec3(0, 1, 0));
    const glm::dvec3 along = distance > tiny ? (target - root) / distance : u;
    const glm::dvec3 w = pole != nullptr ? perpendicular(*pole - root, along) : perpendicular(p[1] - root, along);
    if (glm::length(w) <= tiny) return;
    const glm::dvec3 side = glm::normalize(w);
    if (n == 2) {
        fold_at(p, 1, target, along, side, distance, tiny);
        return;
    }
    if (pole == nullptr || glm::length(chain_axis) <= tiny) return;
    for (std::size_t i = 1; i < n; ++i)
        if (glm::length(perpendicular(p[i] - root, u)) > kStraightFraction * total) return; // already bent
    // The chain must run forwards on both sides of the pivot (one folded back onto its line is left
    // to FABRIK).
    std::size_t pivot = 0;
    double best = total;
    for (std::size_t i = 1; i < n; ++i) {
        const double a = glm::dot(p[i] - root, u);
        const double b = glm::dot(p[n] - p[i], u);
        if (a > tiny && b > tiny && std::abs(a - 0.5 * total) < best) {
            best = std::abs(a - 0.5 * total);
            pivot = i;
        }
    }
    if (pivot != 0) fold_at(p, pivot, target, along, side, distance, tiny);
}

glm::dquat rotation_of(const glm::dmat4& m) { return from_matrix(m).rotation; }

void check_chain(const Skeleton& skeleton, std::size_t pose_size, std::span<const std::size_t> chain) {
    const Location at{{}, {}, {}, "skeleton '" + skeleton.name + "', IK chain"};
    if (pose_size < skeleton.size())
        throw Error(at, "the pose has " + std::to_string(pose_size) + " joints, the skeleton " +
                            std::to_string(skeleton.size()));
    for (std::size_t k = 0; k < chain.size(); ++k) {
        if (chain[k] >= skeleton.size())
            throw Error(at, "joint index " + std::to_string(chain[k]) + " is outside the skeleton (" +
                                std::to_string(skeleton.size()) + " joints)");
        if (k == 0) continue;
        if (!is_ancestor(skeleton, chain[k - 1], chain[k]))
            throw Error(at, "'" + skeleton.joints[chain[k - 1]].name + "' is not an ancestor of '" +
                                skeleton.joints[chain[k]].name + "'");
    }
}

} // namespace

IkResult solve_fabrik(std::span<glm::dvec3> chain_positions, const glm::dvec3& target, const FabrikOptions& options) {
    IkResult result;
    std::span<glm::dvec3> p = chain_positions;
    if (p.empty() || !finite(target) || (options.pole && !finite(*options.pole))) return result;
    for (const glm::dvec3& q : p)
        if (!finite(q)) return result;
    const std::size_t n = p.size() - 1;
    const glm::dvec3 base = p[0];
    double total = 0.0;
    for (std::size_t i = 0; i < n; ++i)
        total += glm::length(p[i + 1] - p[i]);
    const double distance = glm::length(target - base);
    const double tolerance = std::max(options.tolerance, 0.0);
    result.reachable = distance <= total;
    const auto finish = [&] {
        result.error = glm::length(p[n] - target);
        result.converged = result.error <= tolerance;
        return result;
    };
    if (n == 0) return finish();

    const glm::dvec3 towards_target = unit_or(target - base, glm::dvec3(0, 1, 0));
    if (!result.reachable) {
        backward_pass(p, base, towards_target, &target);
        return finish();
    }

    const double scale = std::max(total, 1e-300);
    if (glm::length(p[n] - target) > tolerance) initial_fold(p, target, options.pole ? &*options.pole : nullptr, total);
    if (options.pole) rotate_towards_pole(p, *options.pole, scale);
    const int max_iterations = std::max(options.max_iterations, 0);
    while (glm::length(p[n] - target) > tolerance && result.iterations < max_iterations) {
        forward_pass(p, target, -towards_target);
        backward_pass(p, base, towards_target);
        ++result.iterations;
    }
    if (options.pole) rotate_towards_pole(p, *options.pole, scale);
    return finish();
}

namespace {

// Forward kinematics along the ancestor path of the chain's end only: every joint the solver reads
// (the chain, the parents of its joints) is on it. On the stack for any ordinary skeleton.
constexpr std::size_t kStackPath = 32;

struct PathFk {
    std::span<std::size_t> path;
    std::span<glm::dmat4> world;
    std::size_t at(std::size_t joint) const {
        return static_cast<std::size_t>(std::find(path.begin(), path.end(), joint) - path.begin());
    }
};

template <class Body>
void with_path_fk(const Skeleton& skeleton, std::size_t end, Body&& body) {
    std::size_t depth = 0;
    for (int j = static_cast<int>(end); j >= 0; j = skeleton.joints[static_cast<std::size_t>(j)].parent)
        ++depth;
    const auto fill = [&](std::span<std::size_t> path) {
        std::size_t k = depth;
        for (int j = static_cast<int>(end); j >= 0; j = skeleton.joints[static_cast<std::size_t>(j)].parent)
            path[--k] = static_cast<std::size_t>(j);
    };
    if (depth <= kStackPath) {
        std::array<std::size_t, kStackPath> path;
        std::array<glm::dmat4, kStackPath> world;
        fill(std::span(path).first(depth));
        body(PathFk{std::span(path).first(depth), std::span(world).first(depth)});
    } else {
        std::vector<std::size_t> path(depth);
        std::vector<glm::dmat4> world(depth);
        fill(path);
        body(PathFk{path, world});
    }
}

} // namespace

namespace {

// Turns chain[k] (k in order) by the shortest world arc that takes the next point of the chain onto
// positions[k + 1]: the next joint's origin, or for the last joint with an end offset, that point in
// its frame. fk's path runs to the chain's last joint.
void turn_chain(std::span<Transform> local_pose, std::span<const std::size_t> chain,
                std::span<const glm::dvec3> positions, const glm::dvec3* end_offset, const PathFk& fk,
                const glm::dmat4& root) {
    const auto parent_rotation = [&](std::size_t k) {
        return k == 0 ? rotation_of(root) : rotation_of(fk.world[k - 1]);
    };
    const std::size_t turned = end_offset != nullptr ? chain.size() : chain.size() - 1;
    for (std::size_t k = 0; k < turned; ++k) {
        const std::size_t joint = chain[k];
        const std::size_t joint_at = fk.at(joint);
        const glm::dvec3 at(fk.world[joint_at][3]);
        const glm::dvec3 next = k + 1 < chain.size() ? glm::dvec3(fk.world[fk.at(chain[k + 1])][3])
                                                     : glm::dvec3(fk.world[joint_at] * glm::dvec4(*end_offset, 1.0));
        const glm::dvec3 now = next - at;
        const glm::dvec3 wanted = positions[k + 1] - at;
        const double now_length = glm::length(now);
        const double wanted_length = glm::length(wanted);
        if (!(now_length > 0.0) || !(wanted_length > 0.0) || !finite(wanted)) continue;
        const glm::dquat turn = shortest_arc(now / now_length, wanted / wanted_length);
        // The world-space turn, expressed in the parent's frame (exact for uniform parent scale).
        const glm::dquat parent = parent_rotation(joint_at);
        local_pose[joint].rotation = glm::normalize(glm::inverse(parent) * turn * parent * local_pose[joint].rotation);
        detail::path_kinematics(fk.path, local_pose, fk.world, root, joint_at); // below the turned joint
    }
}

} // namespace

void apply_chain_positions(const Skeleton& skeleton, std::span<Transform> local_pose,
                           std::span<const std::size_t> chain, std::span<const glm::dvec3> positions,
                           bool keep_end_orientation, const glm::dmat4& root) {
    check_chain(skeleton, local_pose.size(), chain);
    if (positions.size() != chain.size())
        throw Error(Location{{}, {}, {}, "skeleton '" + skeleton.name + "', IK chain"},
                    std::to_string(positions.size()) + " positions for " + std::to_string(chain.size()) + " joints");
    if (chain.empty()) return;

    const std::size_t end = chain.back();
    with_path_fk(skeleton, end, [&](const PathFk& fk) {
        detail::path_kinematics(fk.path, local_pose, fk.world, root);
        const std::size_t end_at = fk.path.size() - 1;
        const glm::dquat end_parent_before = end_at == 0 ? rotation_of(root) : rotation_of(fk.world[end_at - 1]);
        const glm::dquat end_local_before = local_pose[end].rotation;
        turn_chain(local_pose, chain, positions, nullptr, fk, root);
        if (keep_end_orientation) {
            const glm::dquat parent_after = end_at == 0 ? rotation_of(root) : rotation_of(fk.world[end_at - 1]);
            local_pose[end].rotation =
                glm::normalize(glm::inverse(parent_after) * end_parent_before * end_local_before);
        }
    });
}

IkResult solve_chain_ik_to_point(const Skeleton& skeleton, std::span<Transform> local_pose,
                                 std::span<const std::size_t> chain, const glm::dvec3& end_offset,
                                 const glm::dvec3& target, const FabrikOptions& options, const glm::dmat4& root) {
    check_chain(skeleton, local_pose.size(), chain);
    if (chain.empty()) return {};
    std::array<glm::dvec3, 9> stack_positions;
    std::vector<glm::dvec3> heap_positions;
    std::span<glm::dvec3> positions =
        std::span(stack_positions).first(std::min(chain.size() + 1, stack_positions.size()));
    if (chain.size() + 1 > stack_positions.size()) {
        heap_positions.resize(chain.size() + 1);
        positions = heap_positions;
    }
    IkResult result;
    with_path_fk(skeleton, chain.back(), [&](const PathFk& fk) {
        detail::path_kinematics(fk.path, local_pose, fk.world, root);
        for (std::size_t k = 0; k < chain.size(); ++k)
            positions[k] = glm::dvec3(fk.world[fk.at(chain[k])][3]);
        positions[chain.size()] = glm::dvec3(fk.world.back() * glm::dvec4(end_offset, 1.0));
        result = solve_fabrik(positions, target, options);
        turn_chain(local_pose, chain, positions, &end_offset, fk, root);
    });
    return result;
}

IkResult solve_chain_ik(const Skeleton& skeleton, std::span<Transform> local_pose, std::span<const std::size_t> chain,
                        const glm::dvec3& target, const ChainIkOptions& options, const glm::dmat4& root) {
    check_chain(skeleton, local_pose.size(), chain);
    std::array<glm::dvec3, 8> stack_positions;
    std::vector<glm::dvec3> heap_positions;
    std::span<glm::dvec3> positions = std::span(stack_positions).first(std::min(chain.size(), stack_positions.size()));
    if (chain.size() > stack_positions.size()) {
        heap_positions.resize(chain.size());
        positions = heap_positions;
    }
    if (!chain.empty())
        with_path_fk(skeleton, chain.back(), [&](const PathFk& fk) {
            detail::path_kinematics(fk.path, local_pose, fk.world, root);
            for (std::size_t k = 0; k < chain.size(); ++k)
                positions[k] = glm::dvec3(fk.world[fk.at(chain[k])][3]);
        });
    const IkResult result = solve_fabrik(positions, target, options.fabrik);
    apply_chain_positions(skeleton, local_pose, chain, positions, options.keep_end_orientation, root);
    return result;
}

} // namespace smd::animation
