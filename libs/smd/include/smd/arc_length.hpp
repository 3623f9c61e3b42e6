#pragma once
// Arc length of a trajectory, translation and rotation, as used for gesture-based retiming
// (thesis §5.3.3: l_i = Σ_{j<i} |p_{j+1} − p_j|, β(t_i) = l_i).

#include <smd/track.hpp>

#include <vector>

namespace smd {

// Cumulative length in metres, one value per sample, starting at 0.
std::vector<double> arc_length_translation(const Track& track);
// Cumulative rotation angle in radians (angle of q_{j}⁻¹ q_{j+1}), one value per sample, from 0.
std::vector<double> arc_length_rotation(const Track& track);

// β(t): the cumulative values linearly interpolated at time t (clamped to the track's span).
double arc_length_at(const Track& track, const std::vector<double>& cumulative, double t);

} // namespace smd
