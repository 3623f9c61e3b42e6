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

} // namespace smd::test
