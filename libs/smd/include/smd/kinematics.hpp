#pragma once
// Per-sample kinematics and differential geometry of a trajectory (thesis §4.3): world speed,
// acceleration and jerk (linear and angular), moving-frame velocity and its two derivatives,
// curvature κ = |v × v̇| / |v|³, torsion τ = [v, v̇, v̈] / |v × v̇|², equi-affine speed
// V_a = |[v, v̇, v̈]|^(1/6) and its time derivative A_a.

#include <smd/track.hpp>

#include <glm/vec3.hpp>
#include <vector>

namespace smd {

// Below these, the quantity dividing κ or τ is treated as zero and κ or τ is 0 (a still or straight
// stretch has no curvature or torsion to speak of), never NaN.
inline constexpr double kMinSpeedForCurvature = 1e-9;    // m/s
inline constexpr double kMinCrossForTorsion = 1e-12;     // |v × v̇|², m²/s³ squared

struct Kinematics {
    std::vector<double> t;
    // World frame, per sample (metres, seconds).
    std::vector<glm::dvec3> velocity, acceleration, jerk;
    std::vector<glm::dvec3> angular_velocity, angular_acceleration, angular_jerk;  // rad/s, rad/s², rad/s³
    // Moving frame (prop frame): local_velocity_i = q_i⁻¹ velocity_i (the sample-centred form of eq. 4.1),
    // then its derivatives in that frame; local_angular_velocity_i = q_i⁻¹ angular_velocity_i.
    std::vector<glm::dvec3> local_velocity, local_acceleration, local_jerk;
    std::vector<glm::dvec3> local_angular_velocity;
    // Scalars of the world-frame curve.
    std::vector<double> curvature, torsion, equi_affine_speed, equi_affine_acceleration;

    std::size_t size() const noexcept { return t.size(); }
};

// Derivatives by finite differences on the (possibly non-uniform) sample times: central in the
// interior, one-sided at the ends (3-point formulas, second order), two samples the one difference.
// World angular velocity: interval rates rotvec(q_{k+1} q_k⁻¹) / Δt combined at each sample with the
// same weights. An empty track gives an empty result; one sample gives zeros. Throws Error naming
// the track and sample when time does not strictly increase.
Kinematics compute_kinematics(const Track& track);

// d/dt of a sampled vector signal, same rule as above. Throws Error for mismatched sizes or times that
// do not strictly increase.
std::vector<glm::dvec3> differentiate(const std::vector<double>& t, const std::vector<glm::dvec3>& values);
std::vector<double> differentiate(const std::vector<double>& t, const std::vector<double>& values);

double curvature(const glm::dvec3& v, const glm::dvec3& a) noexcept;
double torsion(const glm::dvec3& v, const glm::dvec3& a, const glm::dvec3& j) noexcept;
double equi_affine_speed(const glm::dvec3& v, const glm::dvec3& a, const glm::dvec3& j) noexcept;

} // namespace smd
