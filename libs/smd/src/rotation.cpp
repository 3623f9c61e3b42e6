// Euler angles <-> quaternions (thesis §4.2.1, eq. 4.3-4.5): R = Rz(γ) Ry(φ) Rx(θ), the convention in
// which take files may give orientations ("orientation": "euler-zyx"). Also the rotation vector and
// the angle between orientations, which the project uses instead of differencing Euler angles
// (docs/decisions.md#411-spatial-motion-doodle).
#include <smd/rotation.hpp>

#include <glm/gtc/quaternion.hpp>

#include <cmath>

namespace smd {

// GLM matrices are column-major: m[column][row]. The thesis writes rows, so every entry below is
// transposed on purpose: thesis row r, column c goes to m[c][r].
glm::dmat3 rotation_x(double theta) {
    const double c = std::cos(theta), s = std::sin(theta);
    glm::dmat3 m(1.0);
    m[1][1] = c;  // row 1, column 1
    m[2][1] = -s; // row 1, column 2
    m[1][2] = s;  // row 2, column 1
    m[2][2] = c;
    return m;
}

glm::dmat3 rotation_y(double phi) {
    const double c = std::cos(phi), s = std::sin(phi);
    glm::dmat3 m(1.0);
    m[0][0] = c;
    m[2][0] = s;  // row 0, column 2
    m[0][2] = -s; // row 2, column 0
    m[2][2] = c;
    return m;
}

glm::dmat3 rotation_z(double gamma) {
    const double c = std::cos(gamma), s = std::sin(gamma);
    glm::dmat3 m(1.0);
    m[0][0] = c;
    m[1][0] = -s; // row 0, column 1
    m[0][1] = s;  // row 1, column 0
    m[1][1] = c;
    return m;
}

glm::dquat quat_from_euler_zyx(double theta, double phi, double gamma) {
    const glm::dquat qx = glm::angleAxis(theta, glm::dvec3(1.0, 0.0, 0.0));
    const glm::dquat qy = glm::angleAxis(phi, glm::dvec3(0.0, 1.0, 0.0));
    const glm::dquat qz = glm::angleAxis(gamma, glm::dvec3(0.0, 0.0, 1.0));
    return qz * qy * qx;
}

glm::dvec3 euler_zyx_from_quat(const glm::dquat& q) {
    const glm::dmat3 m = glm::mat3_cast(glm::normalize(q));
    auto r = [&m](int row, int column) { return m[column][row]; };
    // R = Rz Ry Rx has r20 = -sin φ and r00 = cos φ cos γ, r10 = cos φ sin γ: atan2 keeps φ accurate
    // near ±π/2 where asin would lose half the digits.
    const double cos_phi = std::hypot(r(0, 0), r(1, 0));
    const double phi = std::atan2(-r(2, 0), cos_phi);
    if (cos_phi < 1e-12) {
        // Gimbal lock: only γ ∓ θ is determined; choose θ = 0, then r01 = -sin γ, r11 = cos γ.
        return {0.0, phi, std::atan2(-r(0, 1), r(1, 1))};
    }
    const double theta = std::atan2(r(2, 1), r(2, 2));
    const double gamma = std::atan2(r(1, 0), r(0, 0));
    return {theta, phi, gamma};
}

glm::dvec3 rotation_vector(const glm::dquat& q) {
    // q and -q are the same rotation; w >= 0 picks the representative with angle <= π.
    const double sign = q.w < 0.0 ? -1.0 : 1.0;
    const glm::dvec3 v = sign * glm::dvec3(q.x, q.y, q.z);
    const double w = sign * q.w;
    const double s = glm::length(v);
    if (s < 1e-300) return glm::dvec3(0.0);
    // atan2 is accurate at small and large angles alike (acos(w) is not near 0).
    const double angle = 2.0 * std::atan2(s, w);
    return v * (angle / s);
}

glm::dquat quat_from_rotation_vector(const glm::dvec3& r) {
    const double angle = glm::length(r);
    if (angle < 1e-300) return glm::dquat{1.0, 0.0, 0.0, 0.0};
    return glm::angleAxis(angle, r / angle);
}

double angle_between(const glm::dquat& a, const glm::dquat& b) {
    return glm::length(rotation_vector(glm::conjugate(a) * b));
}

} // namespace smd
