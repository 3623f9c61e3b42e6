// Scripts of several tracks performing an interaction together (thesis §6.2.1, §6.5): a track may
// start later (start.t shifts its sample times exactly and nothing else), face another track
// (start.face gives the yaw that points the prop's forward at the other's start), and perform an
// interaction's role (synthesized from the role's pattern like an action, reported with the
// interaction and role); the errors are located at the script's value; truth_actions pairs the role
// segments into occurrences; the bundled examples parse and perform.
#include "synth_fixture.hpp"
#include <smd/io.hpp>
#include <smd/recognition/pattern.hpp>
#include <smd/recognition/segmenter.hpp>
#include <smd/recognition/synth.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

using namespace smd::recognition;

namespace {

const std::string kLibraryPath = SMD_TEST_DATA_DIR "/../../data/actions/default.library.json";
const std::string kExamples = SMD_TEST_DATA_DIR "/../../data/examples/";

const smd::Library& library() {
    static const smd::Library lib = smd::read_library(kLibraryPath);
    return lib;
}

using smd::test::segment_tokens;

// The prop's horizontal forward (+Z of its rotation), normalized.
glm::dvec2 forward(const smd::Sample& s) {
    const glm::dvec3 f = s.q * glm::dvec3{0.0, 0.0, 1.0};
    return glm::normalize(glm::dvec2{f.x, f.z});
}

// "s.json: line L, column C" of the first occurrence of `needle` in `text` (one-line texts).
std::string at_column(const std::string& text, const std::string& needle) {
    const std::size_t offset = text.find(needle);
    REQUIRE(offset != std::string::npos);
    return "s.json: line 1, column " + std::to_string(offset + 1) + ":";
}

// Two tracks, one line: `a_start`, `b_start` are the start objects, `b_actions` the second's actions.
std::string two_tracks(const std::string& a_start, const std::string& b_start, const std::string& b_actions) {
    return R"({"format": "smd-script/1", "tracks": [{"id": "a", "start": )" + a_start +
           R"(, "actions": [{"action": "Idle", "duration": 1}]}, {"id": "b", "start": )" + b_start +
           R"(, "actions": [{"action": "Idle", "duration": 0.5}, )" + b_actions + "]}]}";
}

// The kiss of §6.5 on two tracks facing each other, the witch's role 0.1 s after the knight's.
const std::string kKiss = R"({"format": "smd-script/1", "rate_hz": 90, "tracks": [
    {"id": "knight", "start": {"p": [-0.3, 1.0, 0.0], "face": "witch"},
     "actions": [{"action": "Idle", "duration": 0.5}, {"interaction": "Kiss", "role": 0, "duration": 0.6},
                 {"action": "Idle", "duration": 0.5}]},
    {"id": "witch", "start": {"p": [0.3, 1.0, 0.0], "face": "knight"},
     "actions": [{"action": "Idle", "duration": 0.6}, {"interaction": "Kiss", "role": 1, "duration": 0.6},
                 {"action": "Idle", "duration": 0.4}]}]})";

} // namespace

TEST_CASE("synth interactions: start.t shifts a track's sample times exactly, and nothing else") {
    const auto script_at = [](const std::string& t) {
        return parse_script(R"({"format": "smd-script/1", "tracks": [{"id": "a", "start": {"p": [0, 1, 0], "yaw": 0.3)" + t +
                                R"(}, "actions": [{"action": "Idle", "duration": 0.5}, {"action": "Walk", "duration": 1.0},
                                {"action": "Stomp", "duration": 0.6, "effort": {"time": 1}}]}]})",
                            "t.json");
    };
    const Script plain = script_at("");
    const Script late = script_at(R"(, "t": 1.25)");
    CHECK(plain.tracks[0].start_time == 0.0);
    CHECK(late.tracks[0].start_time == 1.25);
    for (const bool human : {false, true}) {
        INFO("human " << human);
        SynthParams params;
        params.human = human;
        std::vector<SynthesizedAction> pa, pl;
        const smd::Take a = synthesize_script(plain, library(), params, &pa);
        const smd::Take b = synthesize_script(late, library(), params, &pl);
        REQUIRE(a.tracks[0].size() == b.tracks[0].size());
        const double dt = 1.0 / a.rate_hz;
        std::size_t off = 0;
        for (std::size_t i = 0; i < a.tracks[0].size(); ++i) {
            const smd::Sample& x = a.tracks[0].samples[i];
            const smd::Sample& y = b.tracks[0].samples[i];
            off += x.t == static_cast<double>(i) * dt && y.t == 1.25 + static_cast<double>(i) * dt ? 0 : 1;
            off += x.p == y.p && x.q == y.q ? 0 : 1;
        }
        CHECK(off == 0);
        REQUIRE(pa.size() == pl.size());
        for (std::size_t k = 0; k < pa.size(); ++k) {
            CHECK(pa[k].first == pl[k].first);
            CHECK(pa[k].last == pl[k].last);
            CHECK(format_tokens(pa[k].emissions) == format_tokens(pl[k].emissions));
        }
        // The late track is read as the same tokens.
        CHECK(format_tokens(segment_tokens(b.tracks[0], b.rate_hz)) == format_tokens(segment_tokens(a.tracks[0], a.rate_hz)));
    }
    // A take whose tracks start at different times is a valid take (written and read back).
    const Script two = parse_script(R"({"format": "smd-script/1", "tracks": [
        {"id": "first", "actions": [{"action": "Idle", "duration": 1}]},
        {"id": "second", "start": {"t": 0.75}, "actions": [{"action": "Idle", "duration": 1}]}]})",
                                    "two.json");
    const smd::Take take = synthesize_script(two, library(), {});
    const smd::Take back = smd::parse_take(smd::format_take(take), "two.smd.json");
    REQUIRE(back.tracks.size() == 2);
    CHECK(back.tracks[0].samples.front().t == 0.0);
    CHECK(back.tracks[1].samples.front().t == 0.75);
}

TEST_CASE("synth interactions: start.face turns the prop's forward towards the other track's start") {
    // b faces a, a (given first) faces b (given later); c faces a from above-left.
    const Script script = parse_script(R"({"format": "smd-script/1", "tracks": [
        {"id": "a", "start": {"p": [1.0, 1.0, 2.0], "face": "b"}, "actions": [{"action": "Idle", "duration": 0.5}]},
        {"id": "b", "start": {"p": [-0.5, 1.2, 0.5], "face": "a"}, "actions": [{"action": "Walk", "duration": 1.0}]},
        {"id": "c", "start": {"p": [3.0, 2.0, -1.0], "face": "a", "t": 0.5}, "actions": [{"action": "Idle", "duration": 0.5}]}]})",
                                       "face.json");
    const auto expected_yaw = [&](std::size_t from, std::size_t to) {
        const glm::dvec3 d = script.tracks[to].start.p - script.tracks[from].start.p;
        return std::atan2(d.x, d.z);
    };
    const std::vector<std::pair<std::size_t, std::size_t>> pairs{{0, 1}, {1, 0}, {2, 0}};
    for (const auto& [from, to] : pairs) {
        INFO(script.tracks[from].id << " faces " << script.tracks[to].id);
        const Pose want = pose_from_yaw(script.tracks[from].start.p, expected_yaw(from, to));
        CHECK(glm::length(script.tracks[from].start.q - want.q) < 1e-15);
        // The forward points horizontally at the other start, and the prop stays upright.
        const glm::dvec3 d = script.tracks[to].start.p - script.tracks[from].start.p;
        const glm::dvec2 aim = glm::normalize(glm::dvec2{d.x, d.z});
        const smd::Sample first{0.0, script.tracks[from].start.p, script.tracks[from].start.q};
        CHECK(glm::length(forward(first) - aim) < 1e-12);
        CHECK(glm::length(script.tracks[from].start.q * glm::dvec3{0.0, 1.0, 0.0} - glm::dvec3{0.0, 1.0, 0.0}) < 1e-12);
    }
    // The take's first samples carry those poses.
    const smd::Take take = synthesize_script(script, library(), {});
    for (std::size_t t = 0; t < 3; ++t) {
        CHECK(take.tracks[t].samples.front().p == script.tracks[t].start.p);
        CHECK(glm::length(take.tracks[t].samples.front().q - script.tracks[t].start.q) < 1e-15);
    }
    CHECK(take.tracks[2].samples.front().t == 0.5);
}

TEST_CASE("synth interactions: a role performs its pattern like an action, reported with its interaction") {
    const Script script = parse_script(kKiss, "kiss.json");
    REQUIRE(script.tracks[0].actions[1].interaction == "Kiss");
    CHECK(script.tracks[0].actions[1].action.empty());
    CHECK(script.tracks[1].actions[1].role == 1);
    const smd::InteractionSpec* kiss = nullptr;
    for (const smd::InteractionSpec& i : library().interactions)
        if (i.name == "Kiss") kiss = &i;
    REQUIRE(kiss != nullptr);
    const Pattern role_pattern = Pattern::compile(kiss->roles[0].pattern, "Kiss/role 0");
    for (const double rate : {60.0, 90.0, 250.0}) {
        for (const bool human : {false, true}) {
            INFO(rate << " Hz, human " << human);
            Script at_rate = script;
            at_rate.rate_hz = rate;
            SynthParams params;
            params.human = human;
            std::vector<SynthesizedAction> placed;
            const smd::Take take = synthesize_script(at_rate, library(), params, &placed);
            REQUIRE(placed.size() == 6);
            for (std::size_t t = 0; t < 2; ++t) {
                const SynthesizedAction& role = placed[3 * t + 1];
                CHECK(role.track == t);
                CHECK(role.action == "Kiss");
                CHECK(role.interaction == "Kiss");
                CHECK(role.role == t);
                CHECK(placed[3 * t].interaction.empty());
                // The role's emissions are a word of its pattern, and the Segmenter reads exactly them.
                CHECK(role_pattern.matches(role.emissions));
                std::vector<Token> expected;
                for (std::size_t k = 3 * t; k < 3 * t + 3; ++k)
                    expected.insert(expected.end(), placed[k].emissions.begin(), placed[k].emissions.end());
                const auto tokens = segment_tokens(take.tracks[t], rate);
                CHECK(format_tokens(tokens) == format_tokens(expected));
                // The idles around it emit only T_STILL: the role's tokens are the non-still ones.
                std::vector<Token> moving;
                for (const Token k : tokens)
                    if (k != kStill) moving.push_back(k);
                CHECK(role_pattern.matches(moving));
                // Lean back and forth along the forward axis: the kiss ends where it started.
                CHECK(glm::length(take.tracks[t].samples[role.last].p - take.tracks[t].samples[role.first].p) < 0.06);
            }
        }
    }
    // Slapped is (T_STILL)+, the same language as Idle: between two Idles its samples stay still.
    const Script slap = parse_script(R"({"format": "smd-script/1", "tracks": [
        {"id": "pierrot", "actions": [{"action": "Idle", "duration": 1.0}, {"interaction": "Slap", "role": 1, "duration": 0.6},
                                      {"action": "Despair", "duration": 0.8}]}]})",
                                     "slap.json");
    std::vector<SynthesizedAction> placed;
    const smd::Take take = synthesize_script(slap, library(), {}, &placed);
    REQUIRE(placed.size() == 3);
    CHECK(placed[1].action == "Slapped");
    CHECK(placed[1].interaction == "Slap");
    CHECK(placed[1].role == 1);
    CHECK(format_tokens(placed[1].emissions).find_first_not_of("T_STIL ") == std::string::npos);
    CHECK(placed[1].first == placed[0].last + 1);
    std::vector<Token> expected;
    for (const SynthesizedAction& a : placed) expected.insert(expected.end(), a.emissions.begin(), a.emissions.end());
    CHECK(format_tokens(segment_tokens(take.tracks[0], take.rate_hz)) == format_tokens(expected));
}

TEST_CASE("synth interactions: script errors are located at the value") {
    const std::string face_yaw = two_tracks(R"({"p": [0, 1, 0]})", R"({"p": [1, 1, 0], "yaw": 1, "face": "a"})",
                                            R"({"action": "Idle", "duration": 1})");
    CHECK_THROWS_WITH(parse_script(face_yaw, "s.json"), Catch::StartsWith(at_column(face_yaw, R"("a"})")) &&
                                                            Catch::Contains("track 2, start") &&
                                                            Catch::Contains("either 'yaw' or 'face'"));
    const std::string nobody = two_tracks(R"({"p": [0, 1, 0], "face": "nobody"})", R"({"p": [1, 1, 0]})",
                                          R"({"action": "Idle", "duration": 1})");
    CHECK_THROWS_WITH(parse_script(nobody, "s.json"), Catch::StartsWith(at_column(nobody, R"("nobody")")) &&
                                                          Catch::Contains("track 1, start") &&
                                                          Catch::Contains("'nobody'") && Catch::Contains("'b'"));
    const std::string self = two_tracks(R"({"p": [0, 1, 0], "face": "a"})", R"({"p": [1, 1, 0]})",
                                        R"({"action": "Idle", "duration": 1})");
    CHECK_THROWS_WITH(parse_script(self, "s.json"), Catch::StartsWith(at_column(self, R"("a"})")) &&
                                                        Catch::Contains("cannot face itself"));
    const std::string above = two_tracks(R"({"p": [0, 1, 0], "face": "b"})", R"({"p": [0, 2, 0]})",
                                         R"({"action": "Idle", "duration": 1})");
    CHECK_THROWS_WITH(parse_script(above, "s.json"), Catch::StartsWith(at_column(above, R"("b"})")) &&
                                                         Catch::Contains("no direction to face"));
    const std::string early = two_tracks(R"({"t": -1})", R"({})", R"({"action": "Idle", "duration": 1})");
    CHECK_THROWS_WITH(parse_script(early, "s.json"),
                      Catch::StartsWith(at_column(early, "-1")) && Catch::Contains("'t' must lie in [0, 600 s]"));

    const auto action_error = [](const std::string& action, const std::string& needle, const std::string& message) {
        const std::string text = two_tracks("{}", "{}", action);
        INFO(text);
        CHECK_THROWS_WITH(parse_script(text, "s.json"), Catch::StartsWith(at_column(text, needle)) &&
                                                            Catch::Contains("track 2, action 2") &&
                                                            Catch::Contains(message));
    };
    action_error(R"({"action": "Kiss", "interaction": "Kiss", "role": 0, "duration": 1})", R"("Kiss", "role")",
                 "either 'action' or 'interaction'");
    action_error(R"({"interaction": "Kiss", "duration": 1})", R"({"interaction")", "missing 'role'");
    action_error(R"({"interaction": "Kiss", "role": -1, "duration": 1})", "-1", "'role' must be a role index");
    action_error(R"({"interaction": "Kiss", "role": 0.5, "duration": 1})", "0.5, \"duration\": 1", "'role' must be a role index");
    action_error(R"({"action": "Idle", "role": 0, "duration": 1})", "0, \"duration\": 1}]", "'role' belongs with an 'interaction'");
    action_error(R"({"interaction": 3, "role": 0, "duration": 1})", "3, \"role\"", "'interaction' must be a string");
    action_error(R"({"duration": 1})", R"({"duration": 1})", "missing 'action'");

    // Against the library: still at the script's value (file, line, column), naming what it has.
    const std::string hug = two_tracks("{}", "{}", R"({"interaction": "Hug", "role": 0, "duration": 1})");
    CHECK_THROWS_WITH(synthesize_script(parse_script(hug, "s.json"), library(), {}),
                      Catch::StartsWith(at_column(hug, R"("Hug")")) && Catch::Contains("track 2, action 2 ('b')") &&
                          Catch::Contains("unknown interaction 'Hug' (the library has 'Kiss', 'Slap')"));
    const std::string third = two_tracks("{}", "{}", R"({"interaction": "Slap", "role": 2, "duration": 1})");
    CHECK_THROWS_WITH(synthesize_script(parse_script(third, "s.json"), library(), {}),
                      Catch::StartsWith(at_column(third, "2, \"duration\"")) &&
                          Catch::Contains("interaction 'Slap' has no role 2 (its roles: 0 (Slap), 1 (Slapped))"));
    smd::Library bare = library();
    bare.interactions.clear();
    CHECK_THROWS_WITH(synthesize_script(parse_script(hug, "s.json"), bare, {}),
                      Catch::Contains("(the library has no interactions)"));
    const std::string fly = two_tracks("{}", "{}", R"({"action": "Fly", "duration": 1})");
    CHECK_THROWS_WITH(synthesize_script(parse_script(fly, "s.json"), library(), {}),
                      Catch::StartsWith(at_column(fly, R"("Fly")")) && Catch::Contains("unknown action 'Fly'"));
    // A role's duration outside what its pattern fills names the interaction and role.
    const std::string brief = two_tracks("{}", "{}", R"({"interaction": "Kiss", "role": 1, "duration": 0.1})");
    CHECK_THROWS_WITH(synthesize_script(parse_script(brief, "s.json"), library(), {}),
                      Catch::Contains("interaction 'Kiss' role 1") && Catch::Contains("too short"));
}

TEST_CASE("synth interactions: truth_actions lists the segments and pairs overlapping roles") {
    std::vector<SynthesizedAction> placed;
    const smd::Take take = synthesize_script(parse_script(kKiss, "kiss.json"), library(), {}, &placed);
    const smd::ActionList truth = truth_actions(take, placed, library());
    REQUIRE(truth.tracks.size() == 2);
    CHECK(truth.tracks[0].id == "knight");
    REQUIRE(truth.tracks[0].actions.size() == 3);
    const smd::ActionSegment& knight = truth.tracks[0].actions[1];
    const smd::ActionSegment& witch = truth.tracks[1].actions[1];
    CHECK(knight.action == "Kiss");
    CHECK(knight.first == placed[1].first);
    CHECK(knight.t0 == take.tracks[0].samples[knight.first].t);
    CHECK(knight.t1 == take.tracks[0].samples[knight.last].t);
    CHECK(std::abs(knight.t0 - 0.5) < 1e-9);
    CHECK(std::abs(witch.t0 - 0.6) < 1e-9);
    REQUIRE(truth.interactions.size() == 1);
    const smd::InteractionOccurrence& kiss = truth.interactions[0];
    CHECK(kiss.interaction == "Kiss");
    CHECK(kiss.tracks == std::vector<std::string>{"knight", "witch"});
    CHECK(kiss.t0 == knight.t0);  // the span of the two role segments, as the Contexter writes it
    CHECK(kiss.t1 == witch.t1);
    REQUIRE(knight.t1 < witch.t1);
    // It is a valid action list.
    CHECK_NOTHROW(smd::parse_actions(smd::format_actions(truth), "truth.json"));

    // A role performed alone, or by two tracks at different times, is no occurrence; swapped
    // roles list the tracks in role order.
    const Script apart = parse_script(R"({"format": "smd-script/1", "tracks": [
        {"id": "x", "actions": [{"interaction": "Kiss", "role": 0, "duration": 0.6}, {"action": "Idle", "duration": 2.0},
                                {"interaction": "Slap", "role": 1, "duration": 0.6}]},
        {"id": "y", "actions": [{"action": "Idle", "duration": 1.0}, {"interaction": "Kiss", "role": 1, "duration": 0.6},
                                {"action": "Idle", "duration": 1.0}, {"interaction": "Slap", "role": 0, "duration": 0.6}]}]})",
                                      "apart.json");
    placed.clear();
    const smd::Take apart_take = synthesize_script(apart, library(), {}, &placed);
    const smd::ActionList apart_truth = truth_actions(apart_take, placed, library());
    REQUIRE(apart_truth.interactions.size() == 1);
    CHECK(apart_truth.interactions[0].interaction == "Slap");
    CHECK(apart_truth.interactions[0].tracks == std::vector<std::string>{"y", "x"});
    CHECK(apart_truth.tracks[0].actions[2].action == "Slapped");
}

TEST_CASE("synth interactions: the bundled examples perform their scenes") {
    struct Example {
        const char* name;
        const char* interaction;  // "" = none
        double max_distance;      // between the role tracks during the occurrence, m
    };
    for (const Example& e : {Example{"kiss", "Kiss", 0.6}, Example{"slap", "Slap", 1.0}, Example{"donjuan", "", 0.0}}) {
        INFO(e.name);
        const std::string path = kExamples + e.name + ".script.json";
        const Script script = parse_script(smd::read_text(path), path);
        REQUIRE(script.tracks.size() == 2);
        SynthParams params;
        params.human = true;
        std::vector<SynthesizedAction> placed;
        const smd::Take take = synthesize_script(script, library(), params, &placed);
        const smd::ActionList truth = truth_actions(take, placed, library());
        if (std::string(e.interaction).empty()) {
            CHECK(truth.interactions.empty());
            // The second track starts later.
            CHECK(script.tracks[1].start_time > 0.0);
            CHECK(take.tracks[1].samples.front().t == script.tracks[1].start_time);
            continue;
        }
        REQUIRE(truth.interactions.size() == 1);
        const smd::InteractionOccurrence& o = truth.interactions[0];
        CHECK(o.interaction == e.interaction);
        CHECK(o.t0 < o.t1);
        // During the occurrence the two props are close and face each other (dot ≥ 0.5 both ways).
        const smd::Track& a = take.tracks[0];
        const smd::Track& b = take.tracks[1];
        double worst_distance = 0.0, worst_view = 1.0;
        for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
            if (a.samples[i].t < o.t0 || a.samples[i].t > o.t1) continue;
            const glm::dvec3 d3 = b.samples[i].p - a.samples[i].p;
            const glm::dvec2 d = glm::normalize(glm::dvec2{d3.x, d3.z});
            worst_distance = std::max(worst_distance, std::hypot(d3.x, d3.z));
            worst_view = std::min({worst_view, glm::dot(d, forward(a.samples[i])), glm::dot(-d, forward(b.samples[i]))});
        }
        CHECK(worst_distance < e.max_distance);
        CHECK(worst_view > 0.9);
    }
}
