// Local (moving-frame) velocities, thesis eq. 4.1–4.2 as DESIGN §3 reads them: invariant under rigid
// motions of the whole track, and pointing where the prop frame says (+X left, +Y up, +Z front).
#include <smd/error.hpp>
#include <smd/moving_frame.hpp>

#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

namespace {

constexpr double kHalfPi = std::numbers::pi / 2.0;

smd::Sample wiggly(double t) {
    const glm::dquat q = glm::angleAxis(1.3 * t, glm::normalize(glm::dvec3(0.2, 1.0, -0.4))) *
                         glm::angleAxis(0.5 * std::sin(3.0 * t), glm::dvec3(1.0, 0.0, 0.0));
    return smd::Sample{t, {std::sin(t), 0.3 * t + 0.1 * std::cos(5.0 * t), std::cos(2.0 * t)}, q};
}

double max_difference(const std::vector<glm::dvec3>& a, const std::vector<glm::dvec3>& b) {
    double worst = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, glm::length(a[i] - b[i]));
    return worst;
}

void check_close(const glm::dvec3& actual, const glm::dvec3& expected, double tolerance = 1e-9) {
    INFO("actual (" << actual.x << ", " << actual.y << ", " << actual.z << "), expected (" << expected.x << ", "
                    << expected.y << ", " << expected.z << ")");
    CHECK(glm::length(actual - expected) < tolerance);
}

} // namespace

TEST_CASE("moving-frame velocities do not change under a rigid motion of the track") {
    const smd::Track track = smd::test::make_track("prop", 300, 1.0 / 90.0, wiggly);
    const auto v = smd::local_linear_velocity(track);
    const auto w = smd::local_angular_velocity(track);
    REQUIRE(v.size() == track.size());
    REQUIRE(w.size() == track.size());
    for (std::uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
        std::mt19937_64 rng(seed);
        const smd::Track moved = smd::test::transformed(track, smd::test::random_rigid(rng));
        CHECK(max_difference(smd::local_linear_velocity(moved), v) < 1e-9);
        CHECK(max_difference(smd::local_angular_velocity(moved), w) < 1e-9);
    }
}

TEST_CASE("a prop turned 90° about Y and moving along world +X moves forward in its own frame") {
    // R_y(90°) takes the prop's front (+Z) to world +X and its left (+X) to world −Z.
    const glm::dquat facing_x = glm::angleAxis(kHalfPi, glm::dvec3(0, 1, 0));
    check_close(facing_x * glm::dvec3(0, 0, 1), glm::dvec3(1, 0, 0));

    const smd::Track forward = smd::test::make_track("fwd", 10, 0.1, [&](double t) {
        return smd::Sample{t, {2.0 * t, 0.0, 0.0}, facing_x};
    });
    for (const glm::dvec3& v : smd::local_linear_velocity(forward)) check_close(v, glm::dvec3(0, 0, 2));  // front

    const smd::Track sideways = smd::test::make_track("side", 10, 0.1, [&](double t) {
        return smd::Sample{t, {0.0, 0.0, 2.0 * t}, facing_x};
    });
    for (const glm::dvec3& v : smd::local_linear_velocity(sideways)) check_close(v, glm::dvec3(-2, 0, 0));  // right

    const smd::Track rising = smd::test::make_track("up", 10, 0.1, [&](double t) {
        return smd::Sample{t, {0.0, 0.5 * t, 0.0}, facing_x};
    });
    for (const glm::dvec3& v : smd::local_linear_velocity(rising)) check_close(v, glm::dvec3(0, 0.5, 0));  // up
}

TEST_CASE("local angular velocity is the spin about the prop's own axes") {
    const glm::dquat facing_x = glm::angleAxis(kHalfPi, glm::dvec3(0, 1, 0));
    // Rolling about its own front axis: in the world that is a spin about +X, locally about +Z.
    const smd::Track roll = smd::test::make_track("roll", 20, 0.05, [&](double t) {
        return smd::Sample{t, glm::dvec3(0.0), facing_x * glm::angleAxis(3.0 * t, glm::dvec3(0, 0, 1))};
    });
    for (const glm::dvec3& w : smd::local_angular_velocity(roll)) check_close(w, glm::dvec3(0, 0, 3));

    // Turning left about its up axis (front swinging towards its left, +X), from a random start.
    std::mt19937_64 rng(9);
    const glm::dquat start = smd::test::random_rotation(rng);
    smd::Track turn = smd::test::make_track("turn", 20, 0.05, [&](double t) {
        return smd::Sample{t, glm::dvec3(0.0), start * glm::angleAxis(1.5 * t, glm::dvec3(0, 1, 0))};
    });
    for (const glm::dvec3& w : smd::local_angular_velocity(turn)) check_close(w, glm::dvec3(0, 1.5, 0));
    const glm::dquat quarter_turn = start * glm::angleAxis(kHalfPi, glm::dvec3(0, 1, 0));
    check_close(glm::inverse(start) * (quarter_turn * glm::dvec3(0, 0, 1)), glm::dvec3(1, 0, 0));  // front → old left
    // q and −q are the same orientation: flipping signs changes nothing.
    for (std::size_t i = 1; i < turn.size(); i += 2) turn.samples[i].q = -turn.samples[i].q;
    for (const glm::dvec3& w : smd::local_angular_velocity(turn)) check_close(w, glm::dvec3(0, 1.5, 0));
}

TEST_CASE("moving-frame velocities use backward differences per second, sample 0 copying sample 1") {
    smd::Track track;
    track.id = "irregular";
    track.samples.push_back(smd::Sample{0.0, {0, 0, 0}, glm::dquat(1, 0, 0, 0)});
    track.samples.push_back(smd::Sample{0.5, {1, 0, 0}, glm::angleAxis(0.25, glm::dvec3(0, 0, 1))});
    track.samples.push_back(smd::Sample{0.6, {1, 0.3, 0}, glm::angleAxis(0.35, glm::dvec3(0, 0, 1))});
    const auto v = smd::local_linear_velocity(track);
    const auto w = smd::local_angular_velocity(track);
    // Sample 1: world displacement (1, 0, 0) over 0.5 s seen from a frame turned 0.25 rad about Z.
    check_close(v[1], glm::dvec3(2.0 * std::cos(0.25), -2.0 * std::sin(0.25), 0.0));
    check_close(v[0], v[1]);
    check_close(v[2], glm::inverse(track.samples[2].q) * glm::dvec3(0.0, 3.0, 0.0));
    check_close(w[1], glm::dvec3(0, 0, 0.5));
    check_close(w[2], glm::dvec3(0, 0, 1.0));
    check_close(w[0], w[1]);
}

TEST_CASE("moving-frame velocities of tiny tracks are zeros; bad times throw") {
    CHECK(smd::local_linear_velocity(smd::Track{}).empty());
    smd::Track one;
    one.samples.push_back(smd::Sample{0.0, {1, 2, 3}, glm::angleAxis(1.0, glm::dvec3(0, 1, 0))});
    REQUIRE(smd::local_linear_velocity(one).size() == 1);
    CHECK(smd::local_linear_velocity(one)[0] == glm::dvec3(0.0));
    CHECK(smd::local_angular_velocity(one)[0] == glm::dvec3(0.0));
    one.id = "stuck";
    one.samples.push_back(one.samples[0]);  // same time twice
    CHECK_THROWS_WITH(smd::local_linear_velocity(one), Catch::Matchers::Contains("stuck"));
    CHECK_THROWS_AS(smd::local_angular_velocity(one), smd::Error);
}
