#pragma once
// Uniform resampling in time: positions linearly, orientations by slerp (shortest path).

#include <smd/track.hpp>

#include <cstddef>

namespace smd {

// Sample at time t (clamped to the track's span), interpolating its neighbours.
Sample sample_at(const Track& track, double t);

// n ≥ 2 samples equally spaced from the first to the last time (both kept).
Track resample_count(const Track& track, std::size_t n);

// Samples at t0 + k / rate_hz for every k with that time ≤ t_end; the last sample is kept as well
// when the grid misses it by more than a tenth of a step, so no motion is lost at the end.
Track resample_rate(const Track& track, double rate_hz);

} // namespace smd
