#pragma once
// Local joint transforms (translation, rotation, scale) and the interpolation used everywhere in
// the animation layer: linear for vectors, normalized shortest-path slerp for rotations.

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

namespace smd::animation {

struct Transform {
    glm::dvec3 translation{0.0};
    glm::dquat rotation{1.0, 0.0, 0.0, 0.0};
    glm::dvec3 scale{1.0};
};

// M = T · R · S (glTF node order).
glm::dmat4 to_matrix(const Transform& transform);
// Inverse of to_matrix for matrices without shear (rotation is normalized, w ≥ 0 not enforced).
Transform from_matrix(const glm::dmat4& matrix);

// Slerp along the shorter arc (b is negated when a·b < 0), result normalized.
glm::dquat slerp_shortest(const glm::dquat& a, const glm::dquat& b, double u);
// Component-wise: lerp translation and scale, slerp_shortest rotation.
Transform interpolate(const Transform& a, const Transform& b, double u);

} // namespace smd::animation
