#pragma once
// What the transfer tests animate: the bundled default library played by the bundled mannequin
// (loaded once per test binary), and action segments over a track's samples.

#include <smd/action_list.hpp>
#include <smd/animation/action_clips.hpp>
#include <smd/animation/pose.hpp>
#include <smd/animation/segment_extras.hpp>
#include <smd/io.hpp>
#include <smd/track.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>

namespace smd::test {

inline std::string default_library_path() {
    return (std::filesystem::path(SMD_TEST_DATA_DIR) / ".." / ".." / "data" / "actions" / "default.library.json")
        .lexically_normal()
        .string();
}

inline const smd::animation::ActionClipSet& mannequin_clips() {
    static const smd::animation::ActionClipSet set = [] {
        const smd::Library library = smd::read_library(default_library_path());
        return smd::animation::load_action_clips(library, default_library_path());
    }();
    return set;
}

// An action segment over samples [first, last] of `track`, its times the samples'.
inline smd::ActionSegment segment(const std::string& action, std::size_t first, std::size_t last,
                                  const smd::Track& track) {
    smd::ActionSegment s;
    s.action = action;
    s.first = first;
    s.last = last;
    s.t0 = track.samples[first].t;
    s.t1 = track.samples[last].t;
    return s;
}

// Joints within two hops of each other in the tree meet at a joint by construction (a limb and its
// parent, an upper arm and the chest through the clavicle, the two thighs at the pelvis): their
// capsules may touch. Everything else must keep apart.
inline bool joints_adjacent(const smd::animation::Skeleton& sk, std::size_t i, std::size_t j) {
    auto parent = [&](std::size_t k) { return sk.joints[k].parent; };
    if (i == j) return true;
    const int parent_i = parent(i), parent_j = parent(j);
    if (parent_i == static_cast<int>(j) || parent_j == static_cast<int>(i)) return true;
    if (parent_i >= 0 && parent_i == parent_j) return true;
    if (parent_i >= 0 && parent(static_cast<std::size_t>(parent_i)) == static_cast<int>(j)) return true;
    if (parent_j >= 0 && parent(static_cast<std::size_t>(parent_j)) == static_cast<int>(i)) return true;
    return false;
}

// Per frame f ≥ 1 of `clip` (played by `skeleton` placed by `placement`): the fastest turn (rad/s) of
// any joint's world rotation from frame f − 1 to f; 0 at frame 0.
inline std::vector<double> turn_speeds(const smd::animation::Skeleton& skeleton, const glm::dmat4& placement,
                                       const smd::animation::Clip& clip) {
    std::vector<double> turn(clip.frame_count(), 0.0);
    std::vector<glm::dmat4> prev(skeleton.size()), cur(skeleton.size());
    if (turn.empty()) return turn;
    smd::animation::forward_kinematics(skeleton, clip.frame(0), prev, placement);
    for (std::size_t f = 1; f < turn.size(); ++f) {
        smd::animation::forward_kinematics(skeleton, clip.frame(f), cur, placement);
        for (std::size_t j = 0; j < cur.size(); ++j) {
            const glm::dquat p = glm::normalize(glm::quat_cast(glm::dmat3(prev[j])));
            const glm::dquat c = glm::normalize(glm::quat_cast(glm::dmat3(cur[j])));
            turn[f] = std::max(turn[f], 2.0 * std::acos(std::min(1.0, std::abs(glm::dot(p, c)))) * clip.rate_hz);
        }
        std::swap(prev, cur);
    }
    return turn;
}

// The transfer's no-pop bound (test_transfer.cpp) at the boundary between segments a and b (output
// seconds): the fastest turn within the transition window about it (±0.15 s and a frame) and the
// fastest elsewhere over the two segments. No pop: inside ≤ 1.5 × around + 1 rad/s.
struct BoundaryTurn {
    double inside = 0.0, around = 0.0;
};
inline BoundaryTurn boundary_turn(const std::vector<double>& turn, double rate_hz,
                                  const smd::animation::SegmentRecord& a, const smd::animation::SegmentRecord& b) {
    BoundaryTurn out;
    for (std::size_t f = 1; f < turn.size(); ++f) {
        const double t = double(f) / rate_hz;
        if (t < a.t0 || t > b.t1) continue;
        double& m = std::abs(t - a.t1) <= 0.15 + 1.0 / rate_hz ? out.inside : out.around;
        m = std::max(m, turn[f]);
    }
    return out;
}

} // namespace smd::test
