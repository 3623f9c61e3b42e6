// Joint transforms: TRS ↔ matrix and normalized shortest-path interpolation (glTF §3.11 asks for
// slerp; taking the shorter arc avoids the half-turn flips of sign-flipped keys).

#include <smd/animation/transform.hpp>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtx/quaternion.hpp>

#include <cmath>

namespace smd::animation {

glm::dmat4 to_matrix(const Transform& transform) {
    glm::dmat4 m = glm::mat4_cast(transform.rotation);
    m[0] *= transform.scale.x;
    m[1] *= transform.scale.y;
    m[2] *= transform.scale.z;
    m[3] = glm::dvec4(transform.translation, 1.0);
    return m;
}

Transform from_matrix(const glm::dmat4& matrix) {
    Transform out;
    out.translation = glm::dvec3(matrix[3]);
    glm::dvec3 c0(matrix[0]), c1(matrix[1]), c2(matrix[2]);
    out.scale = {glm::length(c0), glm::length(c1), glm::length(c2)};
    // A negative determinant is a mirror: put it on x so the rotation stays proper.
    if (glm::dot(glm::cross(c0, c1), c2) < 0.0) out.scale.x = -out.scale.x;
    glm::dmat3 r(out.scale.x != 0.0 ? c0 / out.scale.x : glm::dvec3(1, 0, 0),
                 out.scale.y != 0.0 ? c1 / out.scale.y : glm::dvec3(0, 1, 0),
                 out.scale.z != 0.0 ? c2 / out.scale.z : glm::dvec3(0, 0, 1));
    out.rotation = glm::normalize(glm::quat_cast(r));
    return out;
}

glm::dquat slerp_shortest(const glm::dquat& a, const glm::dquat& b_in, double u) {
    glm::dquat b = b_in;
    double d = glm::dot(a, b);
    if (d < 0.0) {
        b = -b;
        d = -d;
    }
    glm::dquat out;
    if (d > 0.9995) {
        out = a + (b - a) * u;  // nearly parallel: nlerp is exact to rounding and stable
    } else {
        const double theta = std::acos(std::min(d, 1.0));
        const double s = std::sin(theta);
        out = a * (std::sin((1.0 - u) * theta) / s) + b * (std::sin(u * theta) / s);
    }
    return glm::normalize(out);
}

Transform interpolate(const Transform& a, const Transform& b, double u) {
    return {a.translation + (b.translation - a.translation) * u, slerp_shortest(a.rotation, b.rotation, u),
            a.scale + (b.scale - a.scale) * u};
}

} // namespace smd::animation
