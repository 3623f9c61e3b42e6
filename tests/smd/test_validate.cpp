// validate_take (validate.hpp): every class of bad take is rejected with the source, the track and
// the sample named; near-unit quaternions are normalized, unit ones kept bit for bit.
// validate_actions: a list that does not fit its take is rejected naming the file, track and segment.
#include <smd/rotation.hpp>
#include <smd/validate.hpp>

#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

using Catch::Matchers::Contains;

namespace {

smd::Take two_track_take() {
    smd::Take take;
    take.rate_hz = 90.0;
    for (const char* id : {"left", "right"}) {
        take.tracks.push_back(smd::test::make_track(id, 20, 1.0 / 90.0, [](double t) {
            smd::Sample s;
            s.p = glm::dvec3(t, 1.0, -t);
            s.q = glm::angleAxis(t, glm::dvec3(0, 1, 0));
            return s;
        }));
    }
    return take;
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

} // namespace

TEST_CASE("a good take validates unchanged") {
    smd::Take take = two_track_take();
    const smd::Take before = take;
    REQUIRE_NOTHROW(smd::validate_take(take, "good.smd.json"));
    for (std::size_t i = 0; i < take.tracks.size(); ++i)
        for (std::size_t k = 0; k < take.tracks[i].samples.size(); ++k)
            CHECK(take.tracks[i].samples[k].q == before.tracks[i].samples[k].q);
}

TEST_CASE("non-finite values are rejected with track and sample") {
    for (int field = 0; field < 8; ++field) {
        for (double bad : {kNaN, kInf, -kInf}) {
            smd::Take take = two_track_take();
            smd::Sample& s = take.tracks[0].samples[12];
            double* fields[8] = {&s.t, &s.p.x, &s.p.y, &s.p.z, &s.q.w, &s.q.x, &s.q.y, &s.q.z};
            *fields[field] = bad;
            CHECK_THROWS_WITH(smd::validate_take(take, "x.smd.json"),
                              Contains("x.smd.json: track 'left', sample 12: non-finite value"));
        }
    }
}

TEST_CASE("a zero quaternion is rejected") {
    smd::Take take = two_track_take();
    take.tracks[1].samples[3].q = glm::dquat(0, 0, 0, 0);
    CHECK_THROWS_WITH(smd::validate_take(take, "z.smd.json"),
                      Contains("z.smd.json: track 'right', sample 3: zero quaternion"));
}

TEST_CASE("a far-from-unit quaternion is rejected, a near-unit one normalized") {
    smd::Take take = two_track_take();
    take.tracks[0].samples[5].q = glm::dquat(1.2, 0, 0, 0);
    CHECK_THROWS_WITH(smd::validate_take(take, "f.smd.json"),
                      Contains("f.smd.json: track 'left', sample 5: quaternion norm 1.2 is not within 0.05 of 1"));
    take.tracks[0].samples[5].q = glm::dquat(0.5, 0, 0, 0);
    CHECK_THROWS_WITH(smd::validate_take(take, "f.smd.json"), Contains("sample 5: quaternion norm 0.5"));

    // Within tolerance: normalized silently.
    take.tracks[0].samples[5].q = glm::dquat(1.03, 0.0, 0.2, 0.0);
    const glm::dquat direction = glm::normalize(take.tracks[0].samples[5].q);
    REQUIRE_NOTHROW(smd::validate_take(take, "f.smd.json"));
    CHECK(glm::length(take.tracks[0].samples[5].q) == Approx(1.0).epsilon(1e-15));
    CHECK(smd::angle_between(take.tracks[0].samples[5].q, direction) < 1e-12);

    // The tolerance is an option.
    take.tracks[0].samples[5].q = glm::dquat(1.2, 0, 0, 0);
    smd::ValidateOptions lenient;
    lenient.quaternion_norm_tolerance = 0.5;
    REQUIRE_NOTHROW(smd::validate_take(take, "f.smd.json", lenient));
    CHECK(take.tracks[0].samples[5].q.w == Approx(1.0));
}

TEST_CASE("time must strictly increase") {
    smd::Take take = two_track_take();
    take.tracks[1].samples[7].t = take.tracks[1].samples[6].t;
    CHECK_THROWS_WITH(smd::validate_take(take, "t.smd.json"),
                      Contains("t.smd.json: track 'right', sample 7: time does not increase") &&
                          Contains("at sample 6"));
    take = two_track_take();
    take.tracks[0].samples[2].t = 0.5;
    take.tracks[0].samples[3].t = 0.25;
    CHECK_THROWS_WITH(smd::validate_take(take, "t.smd.json"),
                      Contains("track 'left', sample 3: time does not increase (0.25 after 0.5 at sample 2)"));
}

TEST_CASE("empty tracks are rejected unless allowed") {
    smd::Take take = two_track_take();
    take.tracks[1].samples.clear();
    CHECK_THROWS_WITH(smd::validate_take(take, "e.smd.json"),
                      Contains("e.smd.json: track 'right': track has no samples"));
    smd::ValidateOptions allow;
    allow.allow_empty_tracks = true;
    CHECK_NOTHROW(smd::validate_take(take, "e.smd.json", allow));
}

TEST_CASE("track ids must be non-empty and unique") {
    smd::Take take = two_track_take();
    take.tracks.push_back(take.tracks[0]);
    CHECK_THROWS_WITH(smd::validate_take(take, "d.smd.json"),
                      Contains("d.smd.json: tracks[2]: duplicate track id 'left' (also tracks[0])"));
    take = two_track_take();
    take.tracks[1].id.clear();
    CHECK_THROWS_WITH(smd::validate_take(take, "d.smd.json"), Contains("d.smd.json: tracks[1]: empty track id"));
}

TEST_CASE("a take needs tracks and a positive finite rate") {
    smd::Take take = two_track_take();
    take.tracks.clear();
    CHECK_THROWS_WITH(smd::validate_take(take, "n.smd.json"), Contains("n.smd.json: take has no tracks"));
    for (double rate : {0.0, -90.0, kNaN, kInf}) {
        take = two_track_take();
        take.rate_hz = rate;
        CHECK_THROWS_WITH(smd::validate_take(take, "r.smd.json"),
                          Contains("r.smd.json: member 'rate_hz': rate must be a positive finite number"));
    }
}

TEST_CASE("validation errors are smd::Error with a structured location") {
    smd::Take take = two_track_take();
    take.tracks[0].samples[4].p.y = kNaN;
    try {
        smd::validate_take(take, "loc.smd.json");
        FAIL("no error");
    } catch (const smd::Error& e) {
        CHECK(e.location().file == "loc.smd.json");
        CHECK(e.location().where == "track 'left', sample 4");
        CHECK(e.message() == "non-finite value");
    }
}

namespace {

smd::ActionSegment action_segment(const char* action, std::size_t first, std::size_t last) {
    smd::ActionSegment s;
    s.action = action;
    s.first = first;
    s.last = last;
    return s;
}

} // namespace

TEST_CASE("validate_actions accepts lists that fit the take and names what does not", "[validate]") {
    const smd::Take take = two_track_take(); // 20 samples a track
    smd::ActionList list;
    list.tracks.push_back({"left", {action_segment("Idle", 0, 9), action_segment("Walk", 9, 19)}, {}});
    list.tracks.push_back({"right", {}, {}});
    CHECK_NOTHROW(smd::validate_actions(list, take, "a.actions.json"));
    CHECK_NOTHROW(smd::validate_actions(smd::ActionList{}, take, "a.actions.json"));

    smd::ActionList missing = list;
    missing.tracks[1].id = "villain";
    CHECK(smd::test::error_of([&] { smd::validate_actions(missing, take, "a.actions.json", "take.smd.json"); }) ==
          "a.actions.json: track 'villain': is not a track of take.smd.json");

    smd::ActionList outside = list;
    outside.tracks[0].actions[1].last = 20;
    CHECK(smd::test::error_of([&] { smd::validate_actions(outside, take, "a.actions.json"); }) ==
          "a.actions.json: track 'left', segment 2 ('Walk'): covers samples 9–20, outside the track's 20 samples");

    smd::ActionList reversed = list;
    reversed.tracks[0].actions[0].first = 12;
    CHECK_THAT(smd::test::error_of([&] { smd::validate_actions(reversed, take, "a.actions.json"); }),
               Contains("segment 1 ('Idle'): covers samples 12–9, which end before they start"));

    smd::ActionList overlapping = list;
    overlapping.tracks[0].actions[1].first = 5;
    CHECK_THAT(smd::test::error_of([&] { smd::validate_actions(overlapping, take, ""); }),
               Contains("track 'left', segment 2 ('Walk'): starts at sample 5, before the previous segment ends at 9"));
}
