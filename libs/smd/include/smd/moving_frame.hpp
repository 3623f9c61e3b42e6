#pragma once
// Local (moving-frame) velocities of a prop: v_i = q_i⁻¹ (p_i − p_{i−1}) / Δt and
// ω_i = rotvec(q_{i−1}⁻¹ q_i) / Δt. Decisions: docs/decisions.md#411-spatial-motion-doodle

#include <smd/track.hpp>

#include <glm/vec3.hpp>
#include <vector>

namespace smd {

// One value per sample, per second. Sample 0 takes the value of sample 1 (backward differences
// have no predecessor there); a track of 0 or 1 samples gives zeros. Throws Error naming the track
// and sample when time does not strictly increase.
std::vector<glm::dvec3> local_linear_velocity(const Track& track);
std::vector<glm::dvec3> local_angular_velocity(const Track& track);

} // namespace smd
