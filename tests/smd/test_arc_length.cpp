// Arc length for gesture-based retiming (thesis §5.3.3): circle perimeter, constant spin, β(t).
#include <smd/arc_length.hpp>
#include <smd/error.hpp>

#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include <glm/gtc/quaternion.hpp>

TEST_CASE("translation arc length of a dense circle is 2πr") {
    for (double r : {0.05, 1.0, 3.5}) {
        const std::size_t n = 10001;
        const double dt = 1.0 / static_cast<double>(n - 1);  // one turn in 1 s
        const smd::Track track = smd::test::make_track("circle", n, dt, [r](double t) {
            const double a = 2.0 * std::numbers::pi * t;
            return smd::Sample{t, {r * std::cos(a), 1.0, r * std::sin(a)}, glm::dquat(1, 0, 0, 0)};
        });
        const std::vector<double> l = smd::arc_length_translation(track);
        REQUIRE(l.size() == n);
        CHECK(l.front() == 0.0);
        CHECK(l.back() == Approx(2.0 * std::numbers::pi * r).epsilon(1e-6));
        CHECK(l[(n - 1) / 4] == Approx(0.5 * std::numbers::pi * r).epsilon(1e-6));
        for (std::size_t i = 1; i < n; ++i) REQUIRE(l[i] > l[i - 1]);
    }
}

TEST_CASE("rotation arc length of a constant spin is ω T, past a full turn and across sign flips") {
    const double omega = 2.0;
    const glm::dvec3 axis = glm::normalize(glm::dvec3(1.0, -2.0, 0.5));
    smd::Track track = smd::test::make_track("spin", 501, 0.01, [&](double t) {
        return smd::Sample{t, glm::dvec3(0.0), glm::angleAxis(omega * t, axis)};
    });
    for (std::size_t i = 0; i < track.size(); i += 7) track.samples[i].q = -track.samples[i].q;
    const std::vector<double> angle = smd::arc_length_rotation(track);
    REQUIRE(angle.size() == track.size());
    CHECK(angle.front() == 0.0);
    CHECK(angle.back() == Approx(omega * 5.0).epsilon(1e-10));  // 10 rad > 2π
    CHECK(angle[250] == Approx(omega * 2.5).epsilon(1e-10));
    // Still positions: no translation length.
    CHECK(smd::arc_length_translation(track).back() == 0.0);
}

TEST_CASE("β(t) interpolates the cumulative values linearly and clamps") {
    smd::Track track;
    track.id = "line";
    const double times[] = {0.0, 0.5, 2.0};
    const double xs[] = {0.0, 1.0, 4.0};
    for (int i = 0; i < 3; ++i) track.samples.push_back(smd::Sample{times[i], {xs[i], 0.0, 0.0}, glm::dquat(1, 0, 0, 0)});
    const std::vector<double> l = smd::arc_length_translation(track);
    CHECK(smd::arc_length_at(track, l, 0.25) == Approx(0.5));
    CHECK(smd::arc_length_at(track, l, 0.5) == Approx(1.0));
    CHECK(smd::arc_length_at(track, l, 1.25) == Approx(2.5));
    CHECK(smd::arc_length_at(track, l, -1.0) == 0.0);
    CHECK(smd::arc_length_at(track, l, 10.0) == Approx(4.0));
    using Catch::Matchers::Contains;
    CHECK_THROWS_WITH(smd::arc_length_at(track, {0.0, 1.0}, 0.3), Contains("line"));
    CHECK_THROWS_AS(smd::arc_length_at(smd::Track{}, {}, 0.3), smd::Error);
}

TEST_CASE("arc lengths of tiny tracks") {
    CHECK(smd::arc_length_translation(smd::Track{}).empty());
    CHECK(smd::arc_length_rotation(smd::Track{}).empty());
    smd::Track one;
    one.samples.push_back(smd::Sample{1.0, {1, 2, 3}, glm::dquat(1, 0, 0, 0)});
    CHECK(smd::arc_length_translation(one) == std::vector<double>{0.0});
    CHECK(smd::arc_length_rotation(one) == std::vector<double>{0.0});
    CHECK(smd::arc_length_at(one, {0.0}, 5.0) == 0.0);
}
