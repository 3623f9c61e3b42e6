#pragma once
// An action list's times read against its take (docs/formats.md#action-list--smd-actions1-actionsjson):
// a segment is its samples, `first` to `last`; its `t0` / `t1` are what those samples' times are.
// A hand-edited list that moved a boundary (`last`, the next `first`) and left the times is
// corrected, with a warning, so that everything that plays or shows the list (smd-transfer,
// smd-laban classify, smd-info --take) uses the times the animation follows.

#include <smd/action_list.hpp>
#include <smd/take.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace smd {

struct AlignedActions {
    ActionList actions;                // every segment's t0 / t1 = the times of samples first / last
    std::vector<std::string> warnings; // one per time corrected, located
};

// Checks `actions` against `take` (validate_actions: throws Error naming `source`, the track and the
// segment when the list does not fit it), then sets each segment's `t0` / `t1` to the times of its
// samples `first` / `last`. A time more than half a sample interval from its sample's is a warning:
// "a.actions.json: track 'left', segment 2 ('Walk'): t1 is 1.2 s, but its last sample (133) is at
// 1.4778 s: using 1.4778 s (the samples decide; edit first / last to move a boundary)". Closer ones
// (rounded by hand) are set silently. Interactions keep their times (they only find their role
// segments, by overlap).
AlignedActions align_action_times(const ActionList& actions, const Take& take, const std::string& source,
                                  const std::string& take_name = "the take");

} // namespace smd
