#pragma once
// The per-action Laban reading's neutral performances (issue 20): an action segment's action
// synthesized from its library pattern with no Effort, over the segment's duration at the track's
// rate (smd-synth's rendering), for smd::laban::ClassifyOptions::neutral, as smd-recognize
// --relative-efforts reads them.

#include <smd/action_list.hpp>
#include <smd/library.hpp>
#include <smd/track.hpp>

#include <functional>
#include <optional>

namespace smd::tools {

// nullopt for an action the library does not have, or one its pattern cannot fill over that
// duration (the segment is then read as it is, by the model alone). Holds `library` by reference:
// it must outlive the function returned. Each (action, samples, rate) is synthesized once.
std::function<std::optional<Track>(const ActionSegment&, const Track&)> neutral_performer(const Library& library);

} // namespace smd::tools
