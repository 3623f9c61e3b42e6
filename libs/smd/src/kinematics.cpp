// Per-sample kinematics and differential geometry of a trajectory, thesis §4.3 (the features of the
// Laban Effort classifier): world speed, acceleration and jerk (linear and angular), the moving-frame
// velocity and its two derivatives, curvature κ = |v × v̇| / |v|³, torsion τ = [v, v̇, v̈] / |v × v̇|²,
// equi-affine speed V_a = |[v, v̇, v̈]|^(1/6) and equi-affine acceleration A_a = dV_a/dt.
// Decisions: docs/decisions.md#43-motion-quality-recognition
//
// Finite differences on non-uniform times. With D_k = (f_{k+1} − f_k) / h_k the divided difference of
// interval k (h_k = t_{k+1} − t_k), the derivative at sample i is
//   interior: (h_i D_{i−1} + h_{i−1} D_i) / (h_{i−1} + h_i)   (the 3-point non-uniform central formula)
//   ends:     the 3-point one-sided formula, e.g. ((2h_0 + h_1) D_0 − h_0 D_1) / (h_0 + h_1)
// — all second order, exact for parabolas; two samples give D_0 at both, one sample gives zero.
// Higher derivatives apply the same rule again. Angular velocity fits the same scheme: the interval
// rate is rotation_vector(q_{k+1} q_k⁻¹) / h_k (world frame), and the sample value is the
// same weighted combination of the two neighbouring interval rates, so it is centred on the sample
// like the linear velocity. The moving-frame quantities are those world vectors expressed in the prop frame
// at the sample, q_i⁻¹ v_i and q_i⁻¹ ω_i (sample-centred versions of eq. 4.1–4.2), and their time
// derivatives in that frame.
#include <smd/error.hpp>
#include <smd/kinematics.hpp>
#include <smd/rotation.hpp>

#include <cmath>
#include <string>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

namespace smd {
namespace {

void require_increasing(const std::vector<double>& t, const std::string& what) {
    for (std::size_t i = 0; i < t.size(); ++i) {
        const bool ok = std::isfinite(t[i]) && (i == 0 || t[i] > t[i - 1]);
        if (!ok)
            throw Error(Location{{}, {}, {}, what + "sample " + std::to_string(i)},
                        i == 0 || !std::isfinite(t[i]) ? "time is not finite" : "time does not increase");
    }
}

// Sample-centred derivatives from the rates of the intervals between samples (rates.size() == n − 1).
template <typename T>
std::vector<T> from_interval_rates(const std::vector<double>& t, const std::vector<T>& rates) {
    const std::size_t n = t.size();
    std::vector<T> out(n, T(0.0));
    if (n < 2) return out;
    if (n == 2) {
        out[0] = out[1] = rates[0];
        return out;
    }
    for (std::size_t i = 1; i + 1 < n; ++i) {
        const double h0 = t[i] - t[i - 1];
        const double h1 = t[i + 1] - t[i];
        out[i] = (h1 * rates[i - 1] + h0 * rates[i]) / (h0 + h1);
    }
    {
        const double h0 = t[1] - t[0];
        const double h1 = t[2] - t[1];
        out[0] = ((2.0 * h0 + h1) * rates[0] - h0 * rates[1]) / (h0 + h1);
    }
    {
        const double h0 = t[n - 2] - t[n - 3];
        const double h1 = t[n - 1] - t[n - 2];
        out[n - 1] = ((2.0 * h1 + h0) * rates[n - 2] - h1 * rates[n - 3]) / (h0 + h1);
    }
    return out;
}

// Assumes validated input (sizes equal, times increasing): the hot path.
template <typename T>
std::vector<T> derivative(const std::vector<double>& t, const std::vector<T>& values) {
    std::vector<T> rates(t.size() < 2 ? 0 : t.size() - 1);
    for (std::size_t k = 0; k < rates.size(); ++k) rates[k] = (values[k + 1] - values[k]) / (t[k + 1] - t[k]);
    return from_interval_rates(t, rates);
}

template <typename T>
std::vector<T> checked_derivative(const std::vector<double>& t, const std::vector<T>& values) {
    if (t.size() != values.size())
        throw Error("differentiate: " + std::to_string(values.size()) + " values for " + std::to_string(t.size()) +
                    " times");
    require_increasing(t, "differentiate: ");
    return derivative(t, values);
}

} // namespace

double curvature(const glm::dvec3& v, const glm::dvec3& a) noexcept {
    const double speed = glm::length(v);
    if (!(speed >= kMinSpeedForCurvature)) return 0.0;
    const double kappa = glm::length(glm::cross(v, a)) / (speed * speed * speed);
    return std::isfinite(kappa) ? kappa : 0.0;  // overflowed input (inf / inf): no meaningful value, never NaN
}

double torsion(const glm::dvec3& v, const glm::dvec3& a, const glm::dvec3& j) noexcept {
    const glm::dvec3 c = glm::cross(v, a);
    const double c2 = glm::dot(c, c);
    if (!(c2 >= kMinCrossForTorsion)) return 0.0;
    const double tau = glm::dot(c, j) / c2;
    return std::isfinite(tau) ? tau : 0.0;
}

double equi_affine_speed(const glm::dvec3& v, const glm::dvec3& a, const glm::dvec3& j) noexcept {
    const double triple = std::abs(glm::dot(glm::cross(v, a), j));
    if (!std::isfinite(triple)) return 0.0;
    return std::pow(triple, 1.0 / 6.0);
}

std::vector<glm::dvec3> differentiate(const std::vector<double>& t, const std::vector<glm::dvec3>& values) {
    return checked_derivative(t, values);
}

std::vector<double> differentiate(const std::vector<double>& t, const std::vector<double>& values) {
    return checked_derivative(t, values);
}

Kinematics compute_kinematics(const Track& track) {
    Kinematics k;
    const auto& s = track.samples;
    const std::size_t n = s.size();
    k.t.reserve(n);
    for (const Sample& sample : s) k.t.push_back(sample.t);
    require_increasing(k.t, "track '" + track.id + "', ");

    std::vector<glm::dvec3> positions(n);
    for (std::size_t i = 0; i < n; ++i) positions[i] = s[i].p;
    k.velocity = derivative(k.t, positions);
    k.acceleration = derivative(k.t, k.velocity);
    k.jerk = derivative(k.t, k.acceleration);

    std::vector<glm::dvec3> spin_rates(n < 2 ? 0 : n - 1);
    for (std::size_t i = 0; i < spin_rates.size(); ++i)
        spin_rates[i] = rotation_vector(s[i + 1].q * glm::inverse(s[i].q)) / (k.t[i + 1] - k.t[i]);
    k.angular_velocity = from_interval_rates(k.t, spin_rates);
    k.angular_acceleration = derivative(k.t, k.angular_velocity);
    k.angular_jerk = derivative(k.t, k.angular_acceleration);

    k.local_velocity.resize(n);
    k.local_angular_velocity.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const glm::dquat to_local = glm::inverse(s[i].q);
        k.local_velocity[i] = to_local * k.velocity[i];
        k.local_angular_velocity[i] = to_local * k.angular_velocity[i];
    }
    k.local_acceleration = derivative(k.t, k.local_velocity);
    k.local_jerk = derivative(k.t, k.local_acceleration);

    k.curvature.resize(n);
    k.torsion.resize(n);
    k.equi_affine_speed.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        k.curvature[i] = curvature(k.velocity[i], k.acceleration[i]);
        k.torsion[i] = torsion(k.velocity[i], k.acceleration[i], k.jerk[i]);
        k.equi_affine_speed[i] = equi_affine_speed(k.velocity[i], k.acceleration[i], k.jerk[i]);
    }
    k.equi_affine_acceleration = derivative(k.t, k.equi_affine_speed);
    return k;
}

} // namespace smd
