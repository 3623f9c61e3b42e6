#pragma once
// Validation of takes (docs/decisions.md#conventions, docs/formats.md): every reader calls it; code that
// builds a Take by hand may too.

#include <smd/action_list.hpp>
#include <smd/error.hpp>
#include <smd/take.hpp>

#include <span>
#include <string>

namespace smd {

// Quaternions whose norm is within this distance of 1 are normalized silently (devices send floats,
// people round numbers by hand); beyond it the sample is rejected, since it is not a rotation.
inline constexpr double kQuaternionNormTolerance = 0.05;

struct ValidateOptions {
    double quaternion_norm_tolerance = kQuaternionNormTolerance;
    bool allow_empty_tracks = false;  // a track with no samples is an error unless allowed
};

// Checks and repairs in place. Throws Error naming `source`, the track and the sample index for:
// non-finite values, zero or far-from-unit quaternions, non-increasing time, empty tracks,
// duplicate or empty track ids, a non-positive or non-finite rate, a take without tracks.
void validate_take(Take& take, const std::string& source, const ValidateOptions& options = {});

// Checks an action list against the take it describes, for everything that plays or reads segments
// (transfer, viewer, Laban classification): every track it names is a track of the take, and each
// track's segments cover samples inside their track (first <= last < size), in order (a segment may
// start on the sample where the one before ends). Throws Error naming `source` (the list's file; ""
// = none), the track and the segment counted from 1; `take_name` names the take in the message.
void validate_actions(const ActionList& actions, const Take& take, const std::string& source,
                      const std::string& take_name = "the take");
// The per-track part of validate_actions: `segments` against `track`, errors at `at` (its `where`
// names the track) followed by ", segment k ('Action')".
void validate_segments(std::span<const ActionSegment> segments, const Track& track, const Location& at);

} // namespace smd
