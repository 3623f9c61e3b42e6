// Euler angles ↔ quaternions against the thesis's matrices (eq. 4.3–4.5, typed out below exactly as
// printed, row by row), rotation vectors and angles between orientations.
#include <smd/io.hpp>
#include <smd/rotation.hpp>

#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

namespace {

constexpr double kPi = 3.14159265358979323846;

// Builds a GLM matrix from entries written row by row, as on paper (GLM stores m[column][row]).
glm::dmat3 from_rows(double r00, double r01, double r02, double r10, double r11, double r12, double r20, double r21,
                     double r22) {
    glm::dmat3 m;
    m[0][0] = r00, m[1][0] = r01, m[2][0] = r02;
    m[0][1] = r10, m[1][1] = r11, m[2][1] = r12;
    m[0][2] = r20, m[1][2] = r21, m[2][2] = r22;
    return m;
}

// Eq. 4.4 and 4.5, as printed.
// clang-format off
glm::dmat3 thesis_rx(double t) {
    return from_rows(1, 0,            0,
                     0, std::cos(t), -std::sin(t),
                     0, std::sin(t),  std::cos(t));
}
glm::dmat3 thesis_ry(double p) {
    return from_rows( std::cos(p), 0, std::sin(p),
                      0,           1, 0,
                     -std::sin(p), 0, std::cos(p));
}
glm::dmat3 thesis_rz(double g) {
    return from_rows(std::cos(g), -std::sin(g), 0,
                     std::sin(g),  std::cos(g), 0,
                     0,            0,           1);
}
// clang-format on

// Rz * Ry * Rx by the textbook sum over k of a[i][k] b[k][j], on row-major arrays: independent of
// GLM's operator* and of its storage order.
glm::dmat3 multiply_rows(const glm::dmat3& a, const glm::dmat3& b) {
    double out[3][3] = {};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k)
                out[i][j] += a[k][i] * b[j][k];
    return from_rows(out[0][0], out[0][1], out[0][2], out[1][0], out[1][1], out[1][2], out[2][0], out[2][1], out[2][2]);
}

double max_difference(const glm::dmat3& a, const glm::dmat3& b) {
    double worst = 0.0;
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r)
            worst = std::max(worst, std::abs(a[c][r] - b[c][r]));
    return worst;
}

} // namespace

TEST_CASE("rotation_x/y/z are the matrices of eq. 4.4-4.5") {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> angle(-kPi, kPi);
    for (int i = 0; i < 100; ++i) {
        const double a = angle(rng);
        CHECK(max_difference(smd::rotation_x(a), thesis_rx(a)) == 0.0);
        CHECK(max_difference(smd::rotation_y(a), thesis_ry(a)) == 0.0);
        CHECK(max_difference(smd::rotation_z(a), thesis_rz(a)) == 0.0);
    }
    // A quarter turn about Z takes +X to +Y (right-handed).
    const glm::dvec3 y = smd::rotation_z(kPi / 2) * glm::dvec3(1, 0, 0);
    CHECK(y.x == Approx(0.0).margin(1e-15));
    CHECK(y.y == Approx(1.0));
}

TEST_CASE("quat_from_euler_zyx is R = Rz(gamma) Ry(phi) Rx(theta) (eq. 4.3)") {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> angle(-kPi, kPi);
    for (int i = 0; i < 200; ++i) {
        const double theta = angle(rng), phi = angle(rng), gamma = angle(rng);
        const glm::dmat3 expected = multiply_rows(multiply_rows(thesis_rz(gamma), thesis_ry(phi)), thesis_rx(theta));
        const glm::dquat q = smd::quat_from_euler_zyx(theta, phi, gamma);
        CHECK(std::abs(glm::length(q) - 1.0) < 1e-15);
        CHECK(max_difference(glm::mat3_cast(q), expected) < 1e-14);
        const glm::dvec3 v(0.3, -1.2, 2.5);
        const glm::dvec3 rotated = q * v;
        const glm::dvec3 by_matrix = expected * v;
        CHECK(glm::length(rotated - by_matrix) < 1e-13);
    }
}

TEST_CASE("euler_zyx_from_quat inverts quat_from_euler_zyx away from gimbal lock") {
    std::mt19937_64 rng(13);
    std::uniform_real_distribution<double> angle(-kPi + 1e-6, kPi - 1e-6);
    std::uniform_real_distribution<double> pitch(-kPi / 2 + 0.01, kPi / 2 - 0.01);
    for (int i = 0; i < 500; ++i) {
        const glm::dvec3 e(angle(rng), pitch(rng), angle(rng));
        const glm::dvec3 back = smd::euler_zyx_from_quat(smd::quat_from_euler_zyx(e.x, e.y, e.z));
        CHECK(back.x == Approx(e.x).margin(1e-10));
        CHECK(back.y == Approx(e.y).margin(1e-10));
        CHECK(back.z == Approx(e.z).margin(1e-10));
    }
    // Any quaternion (either sign) gives angles in range that rebuild the same rotation.
    for (int i = 0; i < 200; ++i) {
        const glm::dquat q = smd::test::random_rotation(rng);
        const glm::dvec3 e = smd::euler_zyx_from_quat(q);
        CHECK(std::abs(e.y) <= kPi / 2);
        CHECK(smd::angle_between(q, smd::quat_from_euler_zyx(e.x, e.y, e.z)) < 1e-9);
    }
}

TEST_CASE("euler_zyx_from_quat at gimbal lock sets theta to 0 and keeps the rotation") {
    for (double phi : {kPi / 2, -kPi / 2}) {
        const glm::dquat q = smd::quat_from_euler_zyx(0.4, phi, -1.1);
        const glm::dvec3 e = smd::euler_zyx_from_quat(q);
        CHECK(e.x == 0.0);
        CHECK(e.y == Approx(phi));
        CHECK(smd::angle_between(q, smd::quat_from_euler_zyx(e.x, e.y, e.z)) < 1e-7);
    }
}

TEST_CASE("rotation_vector is axis times angle, the shorter way") {
    const glm::dquat about_y = glm::angleAxis(0.5, glm::dvec3(0, 1, 0));
    glm::dvec3 v = smd::rotation_vector(about_y);
    CHECK(v.x == Approx(0.0).margin(1e-15));
    CHECK(v.y == Approx(0.5));
    CHECK(v.z == Approx(0.0).margin(1e-15));
    // -q is the same rotation: same vector.
    v = smd::rotation_vector(-about_y);
    CHECK(v.y == Approx(0.5));
    // 300° about +Z is -60° about +Z.
    v = smd::rotation_vector(glm::angleAxis(5.0 * kPi / 3.0, glm::dvec3(0, 0, 1)));
    CHECK(v.z == Approx(-kPi / 3.0));
    CHECK(glm::length(smd::rotation_vector(glm::dquat(1, 0, 0, 0))) == 0.0);
    // Tiny angles keep their precision.
    v = smd::rotation_vector(glm::angleAxis(1e-9, glm::dvec3(1, 0, 0)));
    CHECK(v.x == Approx(1e-9).epsilon(1e-9));
    // Half a turn has length π.
    CHECK(glm::length(smd::rotation_vector(glm::dquat(0, 0, 1, 0))) == Approx(kPi));
}

TEST_CASE("angle_between is the rotation angle from one orientation to the other") {
    std::mt19937_64 rng(17);
    for (int i = 0; i < 100; ++i) {
        const glm::dquat a = smd::test::random_rotation(rng);
        const double angle = 0.01 + 3.0 * static_cast<double>(i) / 100.0;
        const glm::dquat b = a * glm::angleAxis(angle, glm::normalize(glm::dvec3(1, 2, -0.5)));
        CHECK(smd::angle_between(a, b) == Approx(angle).epsilon(1e-9));
        CHECK(smd::angle_between(b, a) == Approx(angle).epsilon(1e-9));
        CHECK(smd::angle_between(a, -a) == Approx(0.0).margin(1e-12));
    }
}

TEST_CASE("a take with euler-zyx rows loads to the quaternions of eq. 4.3") {
    const smd::Take take = smd::read_take(smd::test::data_path("golden/take_euler.smd.json"));
    REQUIRE(take.tracks.size() == 1);
    const smd::Track& wand = take.tracks[0];
    REQUIRE(wand.samples.size() == 4);
    const double angles[4][3] = {{0, 0, 0}, {0.1, 0.2, 0.3}, {0.2, -0.4, 1.5}, {-0.3, 1.2, -2.5}};
    for (std::size_t i = 0; i < 4; ++i) {
        const glm::dquat expected = smd::quat_from_euler_zyx(angles[i][0], angles[i][1], angles[i][2]);
        CHECK(wand.samples[i].q == expected);
        const glm::dmat3 by_thesis =
            multiply_rows(multiply_rows(thesis_rz(angles[i][2]), thesis_ry(angles[i][1])), thesis_rx(angles[i][0]));
        CHECK(max_difference(glm::mat3_cast(wand.samples[i].q), by_thesis) < 1e-14);
    }
}
