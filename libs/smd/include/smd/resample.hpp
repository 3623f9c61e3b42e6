#pragma once
// Uniform resampling in time: positions linearly, orientations by slerp (shortest path).

#include <smd/track.hpp>

#include <cstddef>

namespace smd {

// All three throw Error naming the track for an empty track; a one-sample track is returned as it
// is (there is no span to spread samples over). Id, character and extra_json are kept.

// Sample at time t (clamped to the track's span), interpolating its neighbours. Throws for NaN t.
Sample sample_at(const Track& track, double t);

// n ≥ 2 samples equally spaced from the first to the last time (both kept); throws for n < 2.
Track resample_count(const Track& track, std::size_t n);

// Samples at t0 + k / rate_hz for every k with that time ≤ t_end; the last sample is kept as well
// when the grid misses it by more than a tenth of a step, so no motion is lost at the end.
// Throws for a rate that is not positive and finite, or that would give more than 10⁸ samples.
Track resample_rate(const Track& track, double rate_hz);

} // namespace smd
