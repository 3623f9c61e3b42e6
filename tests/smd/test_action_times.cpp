// action_times.hpp: an action list's times are its samples'. A boundary moved by hand (last / the next
// first) with stale t0 / t1 is corrected with a warning naming the file, the track, the segment and
// both values; times rounded by hand are set silently; a list that does not fit is an error.
#include <smd/action_times.hpp>

#include "test_support.hpp"

#include <catch2/catch.hpp>

using Catch::Matchers::Contains;

namespace {

smd::Take take_of(std::size_t n) {
    smd::Take take;
    take.rate_hz = 10.0;
    take.tracks.push_back(smd::test::make_track("left", n, 0.1, [](double t) {
        smd::Sample s;
        s.p = glm::dvec3(t, 1.0, 0.0);
        return s;
    }));
    return take;
}

smd::ActionSegment segment(const char* action, std::size_t first, std::size_t last, double t0, double t1) {
    smd::ActionSegment s;
    s.action = action;
    s.first = first;
    s.last = last;
    s.t0 = t0;
    s.t1 = t1;
    return s;
}

} // namespace

TEST_CASE("t0 and t1 are the times of samples first and last") {
    const smd::Take take = take_of(21); // samples at 0, 0.1, ... 2.0 s
    smd::ActionList list;
    list.tracks.push_back({"left", {segment("Idle", 0, 5, 0.0, 0.5), segment("Walk", 5, 20, 0.5, 2.0)}, {}});

    SECTION("a list that agrees is unchanged and quiet") {
        const smd::AlignedActions aligned = smd::align_action_times(list, take, "a.actions.json");
        CHECK(aligned.warnings.empty());
        CHECK(aligned.actions.tracks[0].actions[1].t0 == take.tracks[0].samples[5].t);
    }
    SECTION("a boundary moved by its samples only: the samples win, with a warning per time") {
        list.tracks[0].actions[0].last = 8;
        list.tracks[0].actions[1].first = 8;
        const smd::AlignedActions aligned = smd::align_action_times(list, take, "a.actions.json", "t.smd.json");
        REQUIRE(aligned.warnings.size() == 2);
        CHECK(aligned.warnings[0] == "a.actions.json: track 'left', segment 1 ('Idle'): t1 is 0.5 s, but its last "
                                     "sample (8) is at 0.8 s: using 0.8 s (the samples decide; edit first / last to "
                                     "move a boundary)");
        CHECK(aligned.warnings[1] == "a.actions.json: track 'left', segment 2 ('Walk'): t0 is 0.5 s, but its first "
                                     "sample (8) is at 0.8 s: using 0.8 s (the samples decide; edit first / last to "
                                     "move a boundary)");
        CHECK(aligned.actions.tracks[0].actions[0].t1 == take.tracks[0].samples[8].t);
        CHECK(aligned.actions.tracks[0].actions[1].t0 == take.tracks[0].samples[8].t);
        CHECK(aligned.actions.tracks[0].actions[1].t1 == 2.0); // untouched where it agreed
    }
    SECTION("times within half a sample interval are rounding: set silently") {
        list.tracks[0].actions[1].t0 = 0.52;
        list.tracks[0].actions[1].t1 = 1.96;
        const smd::AlignedActions aligned = smd::align_action_times(list, take, "a.actions.json");
        CHECK(aligned.warnings.empty());
        CHECK(aligned.actions.tracks[0].actions[1].t0 == take.tracks[0].samples[5].t);
        CHECK(aligned.actions.tracks[0].actions[1].t1 == take.tracks[0].samples[20].t);
    }
    SECTION("times moved without their samples are corrected back") {
        list.tracks[0].actions[1].t1 = 3.25;
        const smd::AlignedActions aligned = smd::align_action_times(list, take, "");
        REQUIRE(aligned.warnings.size() == 1);
        CHECK(aligned.warnings[0] == "track 'left', segment 2 ('Walk'): t1 is 3.25 s, but its last sample (20) is at "
                                     "2 s: using 2 s (the samples decide; edit first / last to move a boundary)");
    }
    SECTION("a list that does not fit the take is an error, as validate_actions says") {
        list.tracks[0].actions[1].last = 21;
        CHECK_THROWS_WITH(smd::align_action_times(list, take, "a.actions.json", "t.smd.json"),
                          "a.actions.json: track 'left', segment 2 ('Walk'): covers samples 5–21, outside the "
                          "track's 21 samples");
        list.tracks[0].id = "right";
        CHECK_THROWS_WITH(smd::align_action_times(list, take, "a.actions.json", "t.smd.json"),
                          Contains("track 'right': is not a track of t.smd.json"));
    }
}

TEST_CASE("a one-sample track's segment takes its one time") {
    const smd::Take take = take_of(1);
    smd::ActionList list;
    list.tracks.push_back({"left", {segment("Idle", 0, 0, 0.0, 0.5)}, {}});
    const smd::AlignedActions aligned = smd::align_action_times(list, take, "one.actions.json");
    REQUIRE(aligned.warnings.size() == 1);
    CHECK_THAT(aligned.warnings[0], Contains("segment 1 ('Idle'): t1 is 0.5 s, but its last sample (0) is at 0 s"));
    CHECK(aligned.actions.tracks[0].actions[0].t1 == 0.0);
}
