#pragma once
// Validation of takes (DESIGN §3, §4): every reader calls it; code that builds a Take by hand may too.

#include <smd/error.hpp>
#include <smd/take.hpp>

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

} // namespace smd
