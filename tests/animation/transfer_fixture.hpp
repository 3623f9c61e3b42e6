#pragma once
// What the transfer tests animate: the bundled default library played by the bundled mannequin
// (loaded once per test binary), and action segments over a track's samples.

#include <smd/action_list.hpp>
#include <smd/animation/action_clips.hpp>
#include <smd/io.hpp>
#include <smd/track.hpp>

#include <cstddef>
#include <filesystem>
#include <string>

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

} // namespace smd::test
