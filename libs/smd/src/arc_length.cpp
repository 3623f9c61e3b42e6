// Arc length of a trajectory for gesture-based retiming, thesis §5.3.3: l_i = Σ_{j<i} |p_{j+1} − p_j|
// and β(t_i) = l_i, linearly interpolated between samples. The rotational variant the thesis
// mentions sums the angles of the relative rotations q_j⁻¹ q_{j+1} instead of Euler differences
// (docs/decisions.md#411-spatial-motion-doodle).
#include <smd/arc_length.hpp>
#include <smd/error.hpp>
#include <smd/rotation.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

namespace smd {
namespace {

Location where(const Track& track) { return Location{{}, {}, {}, "track '" + track.id + "'"}; }

} // namespace

std::vector<double> arc_length_translation(const Track& track) {
    std::vector<double> out(track.size(), 0.0);
    for (std::size_t i = 1; i < out.size(); ++i)
        out[i] = out[i - 1] + glm::length(track.samples[i].p - track.samples[i - 1].p);
    return out;
}

std::vector<double> arc_length_rotation(const Track& track) {
    std::vector<double> out(track.size(), 0.0);
    for (std::size_t i = 1; i < out.size(); ++i)
        out[i] = out[i - 1] + angle_between(track.samples[i - 1].q, track.samples[i].q);
    return out;
}

double arc_length_at(const Track& track, const std::vector<double>& cumulative, double t) {
    if (track.empty()) throw Error(where(track), "arc length of an empty track");
    if (cumulative.size() != track.size())
        throw Error(where(track), "arc length has " + std::to_string(cumulative.size()) + " values for " +
                                      std::to_string(track.size()) + " samples");
    if (std::isnan(t)) throw Error(where(track), "arc length at a time that is not a number");
    const auto& s = track.samples;
    if (t <= s.front().t) return cumulative.front();
    if (t >= s.back().t) return cumulative.back();
    const auto next = std::upper_bound(s.begin(), s.end(), t, [](double value, const Sample& x) { return value < x.t; });
    const auto i = static_cast<std::size_t>(next - s.begin());
    const double span = s[i].t - s[i - 1].t;
    const double w = span > 0.0 ? (t - s[i - 1].t) / span : 1.0;
    return (1.0 - w) * cumulative[i - 1] + w * cumulative[i];
}

} // namespace smd
