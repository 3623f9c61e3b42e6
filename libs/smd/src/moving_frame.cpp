// Local (moving-frame) velocities of a prop (moving_frame.hpp); both are invariant under a rigid
// motion of the whole track. Decisions: docs/decisions.md#411-spatial-motion-doodle
#include <smd/error.hpp>
#include <smd/moving_frame.hpp>
#include <smd/rotation.hpp>

#include <cmath>
#include <string>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

namespace smd {
namespace {

// Validated before the loops so they never divide by a non-positive step.
void require_increasing_time(const Track& track) {
    for (std::size_t i = 1; i < track.size(); ++i) {
        const double dt = track.samples[i].t - track.samples[i - 1].t;
        if (!(dt > 0.0) || !std::isfinite(dt))
            throw Error(Location{{}, {}, {}, "track '" + track.id + "', sample " + std::to_string(i)},
                        "time does not increase (" + std::to_string(track.samples[i].t) + " after " +
                            std::to_string(track.samples[i - 1].t) + ")");
    }
}

} // namespace

std::vector<glm::dvec3> local_linear_velocity(const Track& track) {
    require_increasing_time(track);
    const auto& s = track.samples;
    std::vector<glm::dvec3> out(s.size(), glm::dvec3(0.0));
    for (std::size_t i = 1; i < s.size(); ++i)
        out[i] = (glm::inverse(s[i].q) * (s[i].p - s[i - 1].p)) / (s[i].t - s[i - 1].t);
    if (s.size() >= 2) out[0] = out[1];
    return out;
}

std::vector<glm::dvec3> local_angular_velocity(const Track& track) {
    require_increasing_time(track);
    const auto& s = track.samples;
    std::vector<glm::dvec3> out(s.size(), glm::dvec3(0.0));
    for (std::size_t i = 1; i < s.size(); ++i)
        out[i] = rotation_vector(glm::inverse(s[i - 1].q) * s[i].q) / (s[i].t - s[i - 1].t);
    if (s.size() >= 2) out[0] = out[1];
    return out;
}

} // namespace smd
