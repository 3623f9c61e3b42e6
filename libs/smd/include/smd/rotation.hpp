#pragma once
// Euler angles ↔ quaternions, thesis eq. 4.3–4.5: R = Rz(γ) Ry(φ) Rx(θ). Files may carry these
// "euler-zyx" angles; everything inside the project uses unit quaternions (docs/decisions.md#conventions).

#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

namespace smd {

glm::dmat3 rotation_x(double theta);  // eq. 4.4
glm::dmat3 rotation_y(double phi);    // eq. 4.4
glm::dmat3 rotation_z(double gamma);  // eq. 4.5

// q such that q ⊗ v = Rz(γ) Ry(φ) Rx(θ) v.
glm::dquat quat_from_euler_zyx(double theta, double phi, double gamma);
// (θ, φ, γ) with φ in [-π/2, π/2]; at gimbal lock (|φ| = π/2) θ is set to 0.
glm::dvec3 euler_zyx_from_quat(const glm::dquat& q);

// Rotation vector (axis × angle, angle in [0, π]) of a unit quaternion, taking the shorter way.
glm::dvec3 rotation_vector(const glm::dquat& q);
// The unit quaternion of a rotation vector (the exponential map; the inverse of rotation_vector).
glm::dquat quat_from_rotation_vector(const glm::dvec3& r);
// Rotation angle in [0, π] between two orientations.
double angle_between(const glm::dquat& a, const glm::dquat& b);

} // namespace smd
