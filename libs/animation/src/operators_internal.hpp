#pragma once
// Pieces of the §5.4.2 operators shared by operators.cpp, ik.cpp and laban_modifiers.cpp, so that
// the fused Laban modifiers compute exactly (bit for bit) what the public operators compute:
// the eq. 5.1 rotation scale with its angle and axis factored out, forward kinematics along one
// joint's ancestor path, foot positions, contacts and mean speeds into caller-owned buffers, and
// the sampling rule of sample() on two given frames. Not installed.

#include <smd/animation/clip.hpp>
#include <smd/animation/operators.hpp>
#include <smd/animation/skeleton.hpp>
#include <smd/animation/transform.hpp>

#include <glm/mat4x4.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <optional>
#include <vector>

namespace smd::animation::detail {

// 3x² − 2x³ of x clamped to [0, 1]: the ease in and out of fades and blends.
inline double smoothstep(double x) {
    x = std::clamp(x, 0.0, 1.0);
    return x * x * (3.0 - 2.0 * x);
}

// scale_rotation(q, s) for many s: the angle and axis of q (shorter arc) computed once.
struct ScaledRotation {
    bool identity = true;
    double angle = 0.0; // 2 atan2(|v|, w)
    glm::dvec3 axis{0.0};

    explicit ScaledRotation(const glm::dquat& q_in) {
        const glm::dquat q = q_in.w < 0.0 ? -q_in : q_in; // shorter arc
        const double sin_half = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z);
        if (sin_half < 1e-15) return;
        identity = false;
        angle = 2.0 * std::atan2(sin_half, q.w);
        axis = glm::dvec3(q.x, q.y, q.z) / sin_half;
    }
    glm::dquat at(double s) const {
        if (identity) return {1.0, 0.0, 0.0, 0.0};
        const double a = angle * s;
        return {std::cos(a / 2.0), axis * std::sin(a / 2.0)};
    }
};

// The joints from a root down to `joint`, root first (appended to `path`, which is cleared).
inline void ancestor_path(const Skeleton& skeleton, std::size_t joint, std::vector<std::size_t>& path) {
    path.clear();
    for (int j = static_cast<int>(joint); j >= 0; j = skeleton.joints[static_cast<std::size_t>(j)].parent)
        path.push_back(static_cast<std::size_t>(j));
    std::reverse(path.begin(), path.end());
}

// world[k] = FK matrix of path[k] (path from ancestor_path), entries from `from` on recomputed;
// the same products as forward_kinematics, so the same bits.
inline void path_kinematics(std::span<const std::size_t> path, std::span<const Transform> local,
                            std::span<glm::dmat4> world, const glm::dmat4& root, std::size_t from = 0) {
    for (std::size_t k = from; k < path.size(); ++k) {
        const glm::dmat4 m = to_matrix(local[path[k]]);
        world[k] = k == 0 ? root * m : world[k - 1] * m;
    }
}

// Scratch of the foot and contact helpers.
struct FootScratch {
    std::vector<std::size_t> path;
    std::vector<glm::dmat4> world;
};

// True when every leg is a path of ancestors inside the skeleton (what find_legs returns), so that
// the path helpers apply; otherwise callers take the general route, which reports the error.
bool legs_are_paths(const Skeleton& skeleton, std::span<const FootChain> legs);

// World position of each leg's foot (joints[2]) at every frame, frame-major (frame × leg).
void foot_positions(const Clip& clip, const Skeleton& skeleton, std::span<const FootChain> legs,
                    std::vector<glm::dvec3>& feet, FootScratch& scratch);

// detect_contacts' rule on positions from foot_positions: contacts[f × legs + l] is 1 when planted.
void contacts_from_feet(std::span<const glm::dvec3> feet, std::size_t frame_count, std::size_t leg_count,
                        double rate_hz, const ContactParams& params, std::vector<char>& contacts);

// preserve_contacts with the feet before the operator given as positions (foot_positions) and the
// contacts as flags (contacts_from_feet); legs must satisfy legs_are_paths.
std::size_t preserve_contacts(Clip& clip, std::span<const glm::dvec3> old_feet, const Skeleton& skeleton,
                              std::span<const FootChain> legs, std::span<const char> contacts, FootScratch& scratch);

// A world transform without its constant last row (0, 0, 0, 1).
struct Affine {
    glm::dmat3 linear{1.0};
    glm::dvec3 translation{0.0};
};
struct SpeedScratch {
    std::vector<Affine> world;
    std::vector<glm::dvec3> before, now;
    std::vector<bool> counted;
};
// mean_joint_speeds into `out` (resized). Forward kinematics drops the matrices' last row: every
// product it leaves out is a zero added to a sum (or a one times the translation), so positions,
// and with them the speeds, are those of forward_kinematics bit for bit.
// With `body` (the partition's pelvis), the mean is over the pelvis and what hangs from it: joints
// above it and helpers beside it (attachments.hpp) are left out.
void mean_joint_speeds(const Clip& clip, const Skeleton& skeleton, std::vector<double>& out, SpeedScratch& scratch,
                       std::optional<std::size_t> body = std::nullopt);

// Eq. 5.1 without cohesion scratch: motion_scale with its two saved frames in caller buffers.
void motion_scale(Clip& clip, const SkeletonPartition& partition, std::size_t first, std::size_t last, double c,
                  ScaleMode mode, std::vector<Transform>& start, std::vector<Transform>& old_end);

// sample()'s bracket for time t in a clip of `frame_count` frames at `rate_hz`: the frame, the
// fraction, and whether the pose is frame `f` itself (no interpolation).
struct SampleAt {
    std::size_t f = 0;
    double u = 0.0;
    bool copy = true;
};
inline SampleAt sample_at(std::size_t frame_count, double rate_hz, double t) {
    SampleAt s;
    const double x = std::clamp(t * rate_hz, 0.0, double(frame_count - 1));
    s.f = std::min(static_cast<std::size_t>(x), frame_count - 1);
    s.u = x - double(s.f);
    s.copy = s.f + 1 >= frame_count || s.u <= 0.0;
    return s;
}
inline void sample_frames(std::span<const Transform> a, std::span<const Transform> b, const SampleAt& at,
                          std::span<Transform> pose) {
    if (at.copy) {
        std::copy(a.begin(), a.end(), pose.begin());
        return;
    }
    for (std::size_t j = 0; j < a.size(); ++j)
        pose[j] = interpolate(a[j], b[j], at.u);
}

} // namespace smd::animation::detail
