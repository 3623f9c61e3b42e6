#pragma once
// One 6-DoF sample of a prop (thesis §4.1.1: p_i = (x, y, z, θ, φ, γ) at time t_i), stored with a
// unit quaternion instead of Euler angles (docs/decisions.md#conventions).

#include <glm/vec3.hpp>
#include <glm/gtc/quaternion.hpp>

namespace smd {

struct Sample {
    double t = 0.0;                          // seconds from the take's start
    glm::dvec3 p{0.0};                       // metres, world frame (+Y up)
    glm::dquat q{1.0, 0.0, 0.0, 0.0};        // prop → world rotation (glm order: w, x, y, z)
};

} // namespace smd
