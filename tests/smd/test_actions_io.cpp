// smd-actions/1 reader and writer (DESIGN §4): golden round trip, programmatic round trip with
// optional effort factors, and the checks a hand-edited file needs.
#include <smd/io.hpp>

#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <fstream>
#include <random>
#include <sstream>

using Catch::Matchers::Contains;

namespace {

using smd::test::slurp;

void require_same_actions(const smd::ActionList& x, const smd::ActionList& y) {
    REQUIRE(x.take == y.take);
    REQUIRE(x.library == y.library);
    REQUIRE(x.tracks.size() == y.tracks.size());
    for (std::size_t i = 0; i < x.tracks.size(); ++i) {
        REQUIRE(x.tracks[i].id == y.tracks[i].id);
        REQUIRE(x.tracks[i].actions.size() == y.tracks[i].actions.size());
        for (std::size_t k = 0; k < x.tracks[i].actions.size(); ++k) {
            const smd::ActionSegment& a = x.tracks[i].actions[k];
            const smd::ActionSegment& b = y.tracks[i].actions[k];
            CHECK(a.action == b.action);
            CHECK(a.first == b.first);
            CHECK(a.last == b.last);
            CHECK(a.t0 == b.t0);
            CHECK(a.t1 == b.t1);
            CHECK(a.match == b.match);
            CHECK(a.distance == b.distance);
            CHECK(a.effort == b.effort);
        }
    }
    REQUIRE(x.interactions.size() == y.interactions.size());
    for (std::size_t i = 0; i < x.interactions.size(); ++i) {
        CHECK(x.interactions[i].interaction == y.interactions[i].interaction);
        CHECK(x.interactions[i].tracks == y.interactions[i].tracks);
        CHECK(x.interactions[i].t0 == y.interactions[i].t0);
        CHECK(x.interactions[i].t1 == y.interactions[i].t1);
    }
}

std::string one_segment(const std::string& segment) {
    return R"({"format": "smd-actions/1", "tracks": [{"id": "left", "actions": [)" + segment + "]}]}";
}

} // namespace

TEST_CASE("golden action list: parse then format gives the file back exactly") {
    const std::string path = smd::test::data_path("golden/actions.actions.json");
    const std::string text = slurp(path);
    const smd::ActionList list = smd::parse_actions(text, path);
    CHECK(smd::format_actions(list) == text);
    CHECK(list.take == "take.smd.json");
    CHECK(list.library == "default.library.json");
    REQUIRE(list.tracks.size() == 2);
    const smd::TrackActions* left = list.find("left");
    REQUIRE(left);
    REQUIRE(left->actions.size() == 3);
    const smd::ActionSegment& walk = left->actions[0];
    CHECK(walk.action == "Walk");
    CHECK(walk.first == 0);
    CHECK(walk.last == 133);
    CHECK(walk.t1 == 1.48);
    CHECK(walk.match == smd::MatchKind::exact);
    REQUIRE(walk.effort);
    CHECK(walk.effort->time == 0.6);
    CHECK(walk.effort->weight == -0.4);
    CHECK(!walk.effort->space);
    CHECK(!walk.effort->flow);
    CHECK(left->actions[1].match == smd::MatchKind::approximate);
    CHECK(left->actions[1].distance == 2);
    CHECK(!left->actions[1].effort);
    CHECK(left->actions[2].match == smd::MatchKind::unknown);
    REQUIRE(list.tracks[1].actions[0].effort);
    CHECK(list.tracks[1].actions[0].effort->neutral());
    REQUIRE(list.interactions.size() == 1);
    CHECK(list.interactions[0].tracks == std::vector<std::string>{"left", "right"});
}

TEST_CASE("random action lists round trip exactly (fixed seed)") {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::uniform_int_distribution<int> coin(0, 1);
    for (int round = 0; round < 20; ++round) {
        smd::ActionList list;
        list.take = round % 2 ? "t.smd.json" : "";
        list.library = round % 3 ? "" : "lib.library.json";
        for (int i = 0; i < 3; ++i) {
            smd::TrackActions track;
            track.id = "track " + std::to_string(i);
            std::size_t first = 0;
            double t = 0.0;
            for (int k = 0; k < 5; ++k) {
                smd::ActionSegment s;
                s.action = "A" + std::to_string(k);
                s.first = first;
                s.last = first + static_cast<std::size_t>(k * 7);
                first = s.last + 1;
                s.t0 = t;
                s.t1 = t + 0.1 * (unit(rng) + 1.0);
                t = s.t1;
                s.match = static_cast<smd::MatchKind>(k % 3);
                s.distance = s.match == smd::MatchKind::approximate ? k : 0;
                if (coin(rng)) {
                    smd::Effort e;
                    if (coin(rng)) e.space = unit(rng);
                    if (coin(rng)) e.time = unit(rng);
                    if (coin(rng)) e.weight = unit(rng);
                    if (coin(rng)) e.flow = unit(rng);
                    s.effort = e;
                }
                track.actions.push_back(s);
            }
            list.tracks.push_back(track);
        }
        list.interactions.push_back({"Kiss", {"track 0", "track 1"}, 0.5, 0.75});
        const std::string text = smd::format_actions(list);
        const smd::ActionList back = smd::parse_actions(text, "random.actions.json");
        require_same_actions(list, back);
        CHECK(smd::format_actions(back) == text);
    }
}

TEST_CASE("the writer omits absent optionals") {
    smd::ActionList list;
    smd::TrackActions track;
    track.id = "left";
    track.actions.push_back(smd::ActionSegment{"Walk", 0, 9, 0.0, 0.1, smd::MatchKind::exact, 0, std::nullopt, {}});
    list.tracks.push_back(track);
    CHECK(smd::format_actions(list) ==
          "{\n  \"format\": \"smd-actions/1\",\n  \"tracks\": [\n    {\n      \"id\": \"left\",\n"
          "      \"actions\": [\n        {\"action\": \"Walk\", \"first\": 0, \"last\": 9, "
          "\"t0\": 0.0, \"t1\": 0.1, \"match\": \"exact\"}\n      ]\n    }\n  ]\n}\n");
    const std::string dir = smd::test::scratch_dir("write_actions");
    smd::write_actions(list, dir + "/a.actions.json");
    require_same_actions(list, smd::read_actions(dir + "/a.actions.json"));
}

TEST_CASE("bad action list: unknown match kind names the place") {
    CHECK_THROWS_WITH(smd::read_actions(smd::test::data_path("bad/bad_actions_match.actions.json")),
                      Contains("bad_actions_match.actions.json: tracks[0] 'left', actions[1] 'Jump', member 'match': "
                               "unknown match kind 'fuzzy' (expected exact, approximate or unknown)"));
}

TEST_CASE("bad action list: ranges, effort, members") {
    CHECK_THROWS_WITH(smd::read_actions(smd::test::data_path("bad/bad_actions_range.actions.json")),
                      Contains("bad_actions_range.actions.json: tracks[1] 'right', actions[0] 'Walk': first sample 30 "
                               "is after last sample 10"));
    CHECK_THROWS_WITH(
        smd::read_actions(smd::test::data_path("bad/bad_effort.actions.json")),
        Contains("bad_effort.actions.json: tracks[0] 'left', actions[0] 'Walk', member 'effort', member 'time': "
                 "effort value 1.5 is outside [-1, 1]"));
    CHECK_THROWS_WITH(
        smd::parse_actions(one_segment(R"({"action": "W", "first": 0, "last": 1, "t0": 2, "t1": 1})"), "t.json"),
        Contains("t.json: tracks[0] 'left', actions[0] 'W': t0 2.0 is after t1 1.0"));
    CHECK_THROWS_WITH(smd::parse_actions(one_segment(R"({"action": "W", "first": 0, "last": 1, "t0": 0})"), "m.json"),
                      Contains("m.json: line 1, column 67: tracks[0] 'left', actions[0] 'W': missing member 't1'"));
    CHECK_THROWS_WITH(
        smd::parse_actions(one_segment(R"({"action": "W", "first": 0.5, "last": 1, "t0": 0, "t1": 1})"), "f.json"),
        Contains("f.json: line 1, column 92: tracks[0] 'left', actions[0] 'W', member 'first': expected a non-negative integer"));
    CHECK_THROWS_WITH(
        smd::parse_actions(one_segment(R"({"action": "W", "first": 0, "last": 1, "t0": 0, "t1": 1, "efort": {}})"),
                           "u.json"),
        Contains("u.json: line 1, column 133: tracks[0] 'left', actions[0] 'W': unknown member 'efort'"));
    CHECK_THROWS_WITH(
        smd::parse_actions(
            one_segment(R"({"action": "W", "first": 0, "last": 1, "t0": 0, "t1": 1, "effort": {"speed": 1}})"),
            "e.json"),
        Contains("e.json: line 1, column 144: tracks[0] 'left', actions[0] 'W', member 'effort': unknown member 'speed'"));
    CHECK_THROWS_WITH(
        smd::parse_actions(
            one_segment(R"({"action": "W", "first": 0, "last": 1, "t0": 0, "t1": 1, "effort": {"flow": "free"}})"),
            "e.json"),
        Contains("member 'effort', member 'flow': expected a number, got a string"));
    CHECK_THROWS_WITH(
        smd::parse_actions(one_segment(R"({"action": "W", "first": 0, "last": 1, "t0": 0, "t1": 1e999})"), "i.json"),
        Contains("i.json: line 1, column") && Contains("non-finite number '1e999'"));
    CHECK_THROWS_WITH(
        smd::parse_actions(
            R"({"format": "smd-actions/1", "tracks": [{"id": "a", "actions": []}, {"id": "a", "actions": []}]})",
            "d.json"),
        Contains("d.json: tracks[1] 'a': duplicate track id 'a' (also tracks[0])"));
    CHECK_THROWS_WITH(
        smd::parse_actions(
            R"({"format": "smd-actions/1", "tracks": [], "interactions": [{"interaction": "K", "tracks": [], "t0": 0, "t1": 1}]})",
            "k.json"),
        Contains("k.json: interactions[0] 'K', member 'tracks': an interaction involves at least one track"));
    CHECK_THROWS_WITH(
        smd::parse_actions(
            R"({"format": "smd-actions/1", "tracks": [], "interactions": [{"interaction": "K", "tracks": ["a", 3], "t0": 0, "t1": 1}]})",
            "k.json"),
        Contains("k.json: line 1, column 97: interactions[0] 'K', member 'tracks'[1]: expected a string"));
    CHECK_THROWS_WITH(smd::parse_actions(R"({"format": "smd-actions/1"})", "n.json"),
                      Contains("n.json: line 1, column 1: missing member 'tracks'"));
}
