// Take summaries: measured rate, span, bounding box, lengths and speed statistics of known motions.
#include <smd/summary.hpp>

#include "test_support.hpp"

#include <catch2/catch.hpp>


TEST_CASE("statistics of a known sample") {
    const smd::Statistics s = smd::statistics({4.0, 1.0, 3.0, 2.0, 5.0});
    CHECK(s.min == 1.0);
    CHECK(s.max == 5.0);
    CHECK(s.mean == Approx(3.0));
    CHECK(s.median == Approx(3.0));
    CHECK(s.p95 == Approx(4.8));  // rank 0.95·4 = 3.8 between 4 and 5
    const smd::Statistics none = smd::statistics({});
    CHECK(none.max == 0.0);
}

TEST_CASE("summary of a constant-velocity track at 90 Hz") {
    smd::Take take;
    // 1 m/s along +X for 1 s, spinning about Y at 2 rad/s.
    take.tracks.push_back(smd::test::make_track("prop", 91, 1.0 / 90.0, [](double t) {
        return smd::Sample{t, {t, 1.0, 0.0}, glm::angleAxis(2.0 * t, glm::dvec3(0, 1, 0))};
    }));
    const smd::TakeSummary summary = smd::summarize(take);
    REQUIRE(summary.tracks.size() == 1);
    const smd::TrackSummary& s = summary.tracks[0];
    CHECK(s.samples == 91);
    CHECK(s.duration == Approx(1.0));
    CHECK(s.measured_rate_hz == Approx(90.0));
    CHECK(s.bbox_min.x == Approx(0.0));
    CHECK(s.bbox_max.x == Approx(1.0));
    CHECK(s.bbox_max.y == Approx(1.0));
    CHECK(s.path_length == Approx(1.0));
    CHECK(s.rotation_length == Approx(2.0));
    CHECK(s.linear_speed.median == Approx(1.0));
    CHECK(s.angular_speed.max == Approx(2.0));
}

TEST_CASE("measured rate ignores a dropped frame") {
    smd::Take take;
    smd::Track track = smd::test::make_track("prop", 20, 0.01, [](double t) { return smd::Sample{t, {t, 0, 0}, {}}; });
    track.samples.erase(track.samples.begin() + 10);  // one 20 ms gap
    take.tracks.push_back(track);
    CHECK(smd::summarize(take).tracks[0].measured_rate_hz == Approx(100.0));
}
