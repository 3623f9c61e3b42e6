// Uniform resampling: linear positions, shortest-path slerp, grid spacing, kept end points, errors.
#include <smd/error.hpp>
#include <smd/resample.hpp>

#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

namespace {

glm::dvec3 linear_position(double t) { return {1.0 + 2.0 * t, -t, 3.0 * t - 0.5}; }

// A linear position signal on irregular times from 0.2 to 1.7.
smd::Track irregular_linear_track() {
    smd::Track track;
    track.id = "left";
    track.character = "fox";
    track.extra_json = R"({"colour":"red"})";
    const double times[] = {0.2, 0.23, 0.4, 0.41, 0.75, 0.9, 1.3, 1.31, 1.6, 1.7};
    for (double t : times) track.samples.push_back(smd::Sample{t, linear_position(t), glm::dquat(1, 0, 0, 0)});
    return track;
}

double rotation_angle(const glm::dquat& a, const glm::dquat& b) {
    const glm::dquat r = glm::conjugate(a) * b;
    return 2.0 * std::atan2(glm::length(glm::dvec3(r.x, r.y, r.z)), std::abs(r.w));
}

smd::Track two_samples(const glm::dquat& q0, const glm::dquat& q1) {
    smd::Track track;
    track.id = "spin";
    track.samples.push_back(smd::Sample{0.0, glm::dvec3(0.0), q0});
    track.samples.push_back(smd::Sample{1.0, glm::dvec3(2.0, 0.0, 0.0), q1});
    return track;
}

} // namespace

TEST_CASE("resample_count interpolates a linear signal exactly and keeps both ends") {
    const smd::Track track = irregular_linear_track();
    for (std::size_t n : {2u, 3u, 37u, 500u}) {
        const smd::Track out = smd::resample_count(track, n);
        REQUIRE(out.size() == n);
        CHECK(out.id == "left");
        CHECK(out.character == "fox");
        CHECK(out.extra_json == track.extra_json);
        CHECK(out.samples.front().t == track.samples.front().t);
        CHECK(out.samples.back().t == track.samples.back().t);
        CHECK(out.samples.front().p == track.samples.front().p);
        CHECK(out.samples.back().p == track.samples.back().p);
        const double step = (1.7 - 0.2) / static_cast<double>(n - 1);
        for (std::size_t k = 0; k < n; ++k) {
            const smd::Sample& s = out.samples[k];
            CHECK(s.t == Approx(0.2 + step * static_cast<double>(k)).margin(1e-12));
            CHECK(glm::length(s.p - linear_position(s.t)) < 1e-12);
        }
    }
}

TEST_CASE("sample_at interpolates and clamps to the track's span") {
    const smd::Track track = irregular_linear_track();
    for (double t : {0.2, 0.3, 0.405, 1.0, 1.69}) CHECK(glm::length(smd::sample_at(track, t).p - linear_position(t)) < 1e-12);
    CHECK(smd::sample_at(track, 0.3).t == 0.3);
    CHECK(smd::sample_at(track, -5.0).p == track.samples.front().p);
    CHECK(smd::sample_at(track, -5.0).t == track.samples.front().t);
    CHECK(smd::sample_at(track, 9.0).p == track.samples.back().p);
    CHECK(smd::sample_at(track, 1.3).p == track.samples[6].p);  // exactly on a sample
}

TEST_CASE("slerp midpoint of two rotations is the half-angle rotation") {
    std::mt19937_64 rng(42);
    for (int trial = 0; trial < 10; ++trial) {
        const glm::dquat start = smd::test::random_rotation(rng);
        const glm::dvec3 axis = glm::normalize(glm::dvec3(1.0, 2.0, 3.0 - trial));
        const double angle = 0.3 + 0.25 * trial;  // up to 2.55 rad
        const smd::Track track = two_samples(start, start * glm::angleAxis(angle, axis));
        const smd::Sample mid = smd::sample_at(track, 0.5);
        CHECK(rotation_angle(mid.q, start * glm::angleAxis(0.5 * angle, axis)) < 1e-9);
        CHECK(glm::length(mid.q) == Approx(1.0).epsilon(1e-12));
        CHECK(glm::length(mid.p - glm::dvec3(1.0, 0.0, 0.0)) < 1e-12);
        const smd::Sample quarter = smd::sample_at(track, 0.25);
        CHECK(rotation_angle(quarter.q, start * glm::angleAxis(0.25 * angle, axis)) < 1e-9);
    }
}

TEST_CASE("q and -q neighbours interpolate the short way") {
    const glm::dvec3 axis(0.0, 1.0, 0.0);
    const glm::dquat q0 = glm::angleAxis(0.2, axis);
    const glm::dquat q1 = glm::angleAxis(0.6, axis);
    // −q1 is the same rotation; a naive slerp would sweep the remaining 2π − 0.4 rad instead.
    const smd::Track track = two_samples(q0, -q1);
    for (double t : {0.1, 0.5, 0.9}) {
        const glm::dquat q = smd::sample_at(track, t).q;
        CHECK(rotation_angle(q, glm::angleAxis(0.2 + 0.4 * t, axis)) < 1e-9);
        CHECK(rotation_angle(q, q0) <= 0.4 + 1e-12);
    }
    const smd::Track dense = smd::resample_count(track, 11);
    for (std::size_t k = 1; k < dense.size(); ++k)
        CHECK(rotation_angle(dense.samples[k - 1].q, dense.samples[k].q) == Approx(0.04).margin(1e-9));
}

TEST_CASE("resample_rate lays a grid at t0 + k / rate and keeps the end when the grid misses it") {
    smd::Track track = irregular_linear_track();  // 0.2 .. 1.7: 1.5 s
    {
        const smd::Track out = smd::resample_rate(track, 30.0);  // 1.5 s is 45 whole steps
        REQUIRE(out.size() == 46);
        for (std::size_t k = 0; k < out.size(); ++k) {
            CHECK(out.samples[k].t == Approx(0.2 + static_cast<double>(k) / 30.0).margin(1e-12));
            CHECK(glm::length(out.samples[k].p - linear_position(out.samples[k].t)) < 1e-12);
        }
        CHECK(out.samples.back().t == Approx(1.7).margin(1e-12));
    }
    {
        const smd::Track out = smd::resample_rate(track, 4.0);  // grid 0.2 .. 1.7 by 0.25: lands on 1.7
        CHECK(out.size() == 7);
    }
    {
        const smd::Track out = smd::resample_rate(track, 1.0 / 0.4);  // 0.2, 0.6, 1.0, 1.4; 1.7 is 0.75 step away
        REQUIRE(out.size() == 5);
        CHECK(out.samples[3].t == Approx(1.4));
        CHECK(out.samples.back().t == 1.7);
        CHECK(out.samples.back().p == track.samples.back().p);
    }
    {
        track.samples.back().t = 1.705;
        track.samples.back().p = linear_position(1.705);
        const smd::Track out = smd::resample_rate(track, 10.0);  // misses 1.705 by 0.05 step: dropped
        REQUIRE(out.size() == 16);
        CHECK(out.samples.back().t == Approx(1.7));
    }
}

TEST_CASE("resampling rejects bad requests and names the track") {
    using Catch::Matchers::Contains;
    smd::Track empty;
    empty.id = "tracker-3";
    CHECK_THROWS_WITH(smd::sample_at(empty, 0.0), Contains("tracker-3"));
    CHECK_THROWS_WITH(smd::resample_count(empty, 10), Contains("tracker-3"));
    CHECK_THROWS_WITH(smd::resample_rate(empty, 90.0), Contains("tracker-3"));
    const smd::Track track = irregular_linear_track();
    CHECK_THROWS_WITH(smd::resample_count(track, 1), Contains("n must be"));
    CHECK_THROWS_WITH(smd::resample_count(track, 0), Contains("n must be"));
    CHECK_THROWS_WITH(smd::resample_rate(track, 0.0), Contains("rate_hz"));
    CHECK_THROWS_WITH(smd::resample_rate(track, -90.0), Contains("rate_hz"));
    CHECK_THROWS_WITH(smd::resample_rate(track, std::nan("")), Contains("rate_hz"));
    CHECK_THROWS_WITH(smd::resample_rate(track, 1e300), Contains("rate_hz"));
    CHECK_THROWS_AS(smd::sample_at(track, std::nan("")), smd::Error);
}

TEST_CASE("a one-sample track resamples to itself") {
    smd::Track single;
    single.id = "one";
    single.samples.push_back(smd::Sample{0.5, glm::dvec3(1, 2, 3), glm::angleAxis(0.3, glm::dvec3(0, 0, 1))});
    CHECK(smd::resample_count(single, 10).size() == 1);
    CHECK(smd::resample_rate(single, 90.0).size() == 1);
    CHECK(smd::resample_rate(single, 90.0).samples[0].p == single.samples[0].p);
    CHECK(smd::sample_at(single, 7.0).q == single.samples[0].q);
}
