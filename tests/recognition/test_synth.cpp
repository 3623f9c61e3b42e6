// Doodle synthesis (thesis §6.4): minimal words are accepted by their patterns, strokes move in the
// planned local directions with the planned sample counts, targets are reached exactly without
// changing local directions (eq. 6.8–6.9), scripts parse with located errors, human mode is seeded,
// and the Segmenter reads back exactly the planned tokens for every default-library action.
#include "synth_fixture.hpp"
#include <smd/io.hpp>
#include <smd/moving_frame.hpp>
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

glm::dvec3 unit(Token token) {
    const auto s = signs_of(token);
    return glm::normalize(glm::dvec3{static_cast<double>(s[0]), static_cast<double>(s[1]), static_cast<double>(s[2])});
}

using smd::test::segment_tokens;

// A duration giving each emission about `per` samples at `rate` (inside the α window).
double duration_for(const std::vector<Token>& word, double rate, double per) {
    return static_cast<double>(word.size()) * per / rate;
}

} // namespace

TEST_CASE("synth: the minimal word of every default-library action is accepted by its pattern") {
    const smd::Library library = smd::read_library(kLibraryPath);
    REQUIRE(library.actions.size() == 28);
    for (const smd::ActionSpec& spec : library.actions) {
        INFO(spec.name);
        const Pattern pattern = Pattern::compile(spec.pattern, spec.name);
        const auto word = levenshtein_word(pattern);
        CHECK(!word.empty());
        CHECK(pattern.matches(word));
    }
    const Pattern jump = Pattern::compile("(T_Y|T_Y_Z)+ T_Z+ (T_N_Y|T_N_Y_Z)+", "Jump");
    CHECK(format_tokens(levenshtein_word(jump)) == "T_Y T_Z T_N_Y");
}

TEST_CASE("synth: each stroke moves in its token's local direction for its planned samples") {
    const std::string text = "T_Z R_Y T_Z T_N_X_Y R_X_N_Y_Z T_STILL T_X_Y_Z T_X_Y_Z";
    const Pattern pattern = Pattern::compile(text, "word");
    SynthParams params;
    ActionRequest request;
    request.duration = 8.0 * 8.0 / 90.0;
    const ActionPlan plan = plan_action(pattern, request, params);
    REQUIRE(format_tokens(plan.emissions) == text);
    REQUIRE(plan.samples == 64);
    const smd::Track track = synthesize_action(pattern, request, params, pose_from_yaw({1.0, 1.2, -0.5}, 0.7));
    REQUIRE(track.size() == 64);
    CHECK(track.samples.front().p == glm::dvec3{1.0, 1.2, -0.5});
    CHECK(track.samples.back().t == Approx(63.0 / 90.0));

    const auto v = smd::local_linear_velocity(track);
    const auto w = smd::local_angular_velocity(track);
    const std::size_t alpha = sensitivity_samples(90.0);
    std::size_t i = 0;
    std::size_t sum = 0;
    for (const Stroke& stroke : plan.strokes) {
        INFO(token_name(stroke.token));
        CHECK(stroke.samples >= stroke.emissions * (alpha + 1));
        CHECK(stroke.samples <= stroke.emissions * (alpha + 1) + alpha);
        sum += stroke.samples;
        for (std::size_t j = 0; j < stroke.samples; ++j, ++i) {
            switch (kind_of(stroke.token)) {
            case TokenKind::translation:
                CHECK(glm::length(w[i]) < 1e-12);
                CHECK(glm::length(v[i] / glm::length(v[i]) - unit(stroke.token)) < 1e-9);
                CHECK(glm::length(v[i]) == Approx(params.speed));
                break;
            case TokenKind::rotation:
                CHECK(glm::length(v[i]) < 1e-12);
                CHECK(glm::length(w[i] / glm::length(w[i]) - unit(stroke.token)) < 1e-9);
                CHECK(glm::length(w[i]) == Approx(params.angular_speed));
                break;
            case TokenKind::still:
                CHECK(glm::length(v[i]) < 1e-12);
                CHECK(glm::length(w[i]) < 1e-12);
                break;
            }
        }
    }
    CHECK(sum == track.size());
    // After R_Y the front has turned: the second T_Z moves along the new front in the world.
    const std::size_t second_tz = plan.strokes[0].samples + plan.strokes[1].samples + 1;
    const glm::dvec3 world_step = track.samples[second_tz].p - track.samples[second_tz - 1].p;
    const glm::dvec3 front = track.samples[second_tz].q * glm::dvec3{0.0, 0.0, 1.0};
    CHECK(glm::length(glm::normalize(world_step) - front) < 1e-9);
    CHECK(glm::length(front - track.samples[0].q * glm::dvec3{0.0, 0.0, 1.0}) > 0.1);
}

TEST_CASE("synth: durations are filled by repeating the pattern's repeatable tokens, or rejected") {
    SynthParams params;
    const std::size_t alpha = sensitivity_samples(params.rate_hz);
    const Pattern walk = Pattern::compile("(T_Z T_X_Z T_N_X_Z)+", "Walk");
    ActionRequest request;
    request.cyclic = true;
    request.duration = 2.0;
    const ActionPlan plan = plan_action(walk, request, params);
    CHECK(plan.samples == 180);
    CHECK(walk.matches(plan.emissions));
    CHECK(plan.emissions.size() % 3 == 0);
    CHECK(plan.emissions.size() >= 180 / (2 * alpha + 1));

    request.repeat = 1;
    CHECK_THROWS_AS(plan_action(walk, request, params), smd::Error);  // one cycle cannot last 2 s
    request.repeat.reset();
    request.duration = 0.1;
    CHECK_THROWS_WITH(plan_action(walk, request, params), Catch::Contains("too short"));

    const Pattern raise = Pattern::compile("(T_X)+ (T_N_X)+", "Raise One Arm");
    ActionRequest long_raise;
    long_raise.duration = 1.5;
    const ActionPlan raised = plan_action(raise, long_raise, params);
    CHECK(raise.matches(raised.emissions));
    CHECK(raised.samples == 135);
    const std::vector<Token> word = parse_tokens("T_X T_N_X");
    CHECK_THROWS_WITH(synthesize_word(word, 1.5, params), Catch::Contains("longer than"));
    CHECK(synthesize_word(word, 0.15, params).size() == 14);
}

TEST_CASE("synth: target reaching lands on the target and keeps local directions (eq. 6.8, 6.9)") {
    const Pattern walk = Pattern::compile("(T_Z T_X_Z T_N_X_Z)+", "Walk");
    SynthParams params;
    for (const bool smooth : {true, false}) {
        params.smooth_orientation = smooth;
        for (const glm::dvec3 target : {glm::dvec3{1.5, 0.0, 1.0}, glm::dvec3{-0.4, 0.3, 2.0}, glm::dvec3{-3.0, -0.5, 0.5}}) {
            INFO("smooth " << smooth << " target " << target.x << " " << target.y << " " << target.z);
            ActionRequest request;
            request.cyclic = true;
            request.duration = 3.0;
            request.target = target;
            const ActionPlan plan = plan_action(walk, request, params);
            const smd::Track track = synthesize_action(walk, request, params, pose_from_yaw({0.0, 0.0, 0.0}, 0.0));
            REQUIRE(track.size() == plan.samples);
            CHECK(glm::length(track.samples.back().p - target) < 1e-9);
            const auto v = smd::local_linear_velocity(track);
            std::size_t i = 0;
            for (const Stroke& stroke : plan.strokes)
                for (std::size_t j = 0; j < stroke.samples; ++j, ++i)
                    if (i > 0) CHECK(glm::length(v[i] / glm::length(v[i]) - unit(stroke.token)) < 1e-9);
            if (smooth) CHECK(segment_tokens(track, params.rate_hz) == plan.emissions);
        }
    }
    // A target close behind: the turn cannot be spread over so short a walk while staying a translation.
    params.smooth_orientation = true;
    ActionRequest behind;
    behind.cyclic = true;
    behind.duration = 3.0;
    behind.target = glm::dvec3{0.2, 0.0, -0.1};
    CHECK_THROWS_WITH(synthesize_action(walk, behind, params), Catch::Contains("too sharp"));
    ActionRequest in_place;
    in_place.duration = 0.2;
    in_place.target = glm::dvec3{1.0, 0.0, 0.0};
    const Pattern raise = Pattern::compile("(T_X)+ (T_N_X)+", "Raise One Arm");
    CHECK_THROWS_WITH(synthesize_action(raise, in_place, params), Catch::Contains("returns to its start"));
}

TEST_CASE("synth: scripts parse, and bad scripts fail at the right place") {
    const std::string good = R"({"format": "smd-script/1", "rate_hz": 120,
        "tracks": [{"id": "hero", "character": "knight", "start": {"p": [1, 0, 2], "yaw": 1.5},
                    "actions": [{"action": "Walk", "duration": 2.0, "target": [3, 0, 2]},
                                {"action": "Idle", "duration": 0.5},
                                {"action": "Walk", "duration": 1.0, "repeat": 2}]}]})";
    const Script script = parse_script(good, "good.json");
    CHECK(script.rate_hz == 120.0);
    REQUIRE(script.tracks.size() == 1);
    CHECK(script.tracks[0].id == "hero");
    CHECK(script.tracks[0].character == "knight");
    CHECK(script.tracks[0].start.p == glm::dvec3{1.0, 0.0, 2.0});
    REQUIRE(script.tracks[0].actions.size() == 3);
    CHECK(script.tracks[0].actions[0].target == glm::dvec3{3.0, 0.0, 2.0});
    CHECK(!script.tracks[0].actions[1].target);
    CHECK(script.tracks[0].actions[2].repeat == std::size_t{2});

    const auto bad = [](const std::string& actions) {
        return R"({"format": "smd-script/1", "tracks": [{"id": "a", "actions": [{"action": "Idle", "duration": 1}]},
                   {"id": "b", "actions": [{"action": "Walk", "duration": 1}, )" + actions + "]}]}";
    };
    CHECK_THROWS_WITH(parse_script(bad(R"({"action": "Walk"})"), "s.json"),
                      Catch::Contains("s.json") && Catch::Contains("track 2, action 2") && Catch::Contains("missing 'duration'"));
    CHECK_THROWS_WITH(parse_script(bad(R"({"action": "Walk", "duration": -1})"), "s.json"),
                      Catch::Contains("track 2, action 2") && Catch::Contains("positive"));
    CHECK_THROWS_WITH(parse_script(bad(R"({"action": "Walk", "duration": 1, "target": [1, 2]})"), "s.json"),
                      Catch::Contains("track 2, action 2") && Catch::Contains("target"));
    CHECK_THROWS_WITH(parse_script(R"({"format": "smd-take/1", "tracks": []})", "s.json"), Catch::Contains("smd-script/1"));
    CHECK_THROWS_WITH(parse_script("{\n  \"format\": ", "s.json"), Catch::Contains("s.json: line 2"));

    const smd::Library library = smd::read_library(kLibraryPath);
    const Script unknown = parse_script(bad(R"({"action": "Fly", "duration": 1})"), "s.json");
    CHECK_THROWS_WITH(synthesize_script(unknown, library, {}),
                      Catch::Contains("track 2, action 2") && Catch::Contains("unknown action 'Fly'"));

    // At 60 Hz (α = 3) two Idles sharing their T_STILL boundary cannot last 0.30 s each (18 samples
    // fall between the lengths the shared runs can take), though 0.35 s can: the error says so
    // rather than calling 0.30 s too short.
    const auto two_idles = [](double seconds) {
        const std::string d = std::to_string(seconds);
        return parse_script(R"({"format": "smd-script/1", "rate_hz": 60, "tracks": [{"id": "a", "actions": [
            {"action": "Idle", "duration": )" + d + R"(}, {"action": "Idle", "duration": )" + d + "}]}]}",
                            "idle.json");
    };
    CHECK_THROWS_WITH(synthesize_script(two_idles(0.30), library, {}),
                      Catch::Contains("cannot be filled exactly at 60") && !Catch::Contains("too short"));
    CHECK_NOTHROW(synthesize_script(two_idles(0.35), library, {}));
}

TEST_CASE("synth: a script becomes a take whose tracks read back as the planned tokens") {
    const smd::Library library = smd::read_library(kLibraryPath);
    const std::string text = smd::read_text(SMD_TEST_DATA_DIR "/scripts/story.script.json");
    const Script script = parse_script(text, "story.script.json");
    for (const bool human : {false, true}) {
        INFO("human " << human);
        SynthParams params;
        params.human = human;
        std::vector<SynthesizedAction> placed;
        const smd::Take take = synthesize_script(script, library, params, &placed);
        REQUIRE(take.tracks.size() == script.tracks.size());
        CHECK(take.rate_hz == script.rate_hz);
        for (std::size_t t = 0; t < take.tracks.size(); ++t) {
            std::vector<Token> expected;
            std::size_t next = 0;
            for (const SynthesizedAction& a : placed)
                if (a.track == t) {
                    CHECK(a.first == next);
                    next = a.last + 1;
                    expected.insert(expected.end(), a.emissions.begin(), a.emissions.end());
                }
            CHECK(next == take.tracks[t].size());
            CHECK(format_tokens(segment_tokens(take.tracks[t], take.rate_hz)) == format_tokens(expected));
        }
        for (std::size_t i = 0; i < placed.size(); ++i) {
            const auto& a = script.tracks[placed[i].track].actions;
            std::size_t index = 0;
            for (std::size_t j = 0; j < i; ++j) index += placed[j].track == placed[i].track ? 1 : 0;
            if (a[index].target) CHECK(glm::length(take.tracks[placed[i].track].samples[placed[i].last].p - *a[index].target) < 1e-9);
        }
    }
}

TEST_CASE("synth: human mode is deterministic per seed and differs across seeds") {
    const Pattern pattern = Pattern::compile("(T_Y)+ (T_N_Y)+ (T_Y)+ (T_N_Y)+", "Raise Arms");
    ActionRequest request;
    request.duration = 1.0;
    SynthParams params;
    params.human = true;
    params.seed = 7;
    const smd::Track a = synthesize_action(pattern, request, params);
    const smd::Track b = synthesize_action(pattern, request, params);
    params.seed = 8;
    const smd::Track c = synthesize_action(pattern, request, params);
    REQUIRE(a.size() == b.size());
    REQUIRE(a.size() == c.size());
    double same = 0.0, different = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        same += glm::length(a.samples[i].p - b.samples[i].p) + glm::length(a.samples[i].q - b.samples[i].q);
        different += glm::length(a.samples[i].p - c.samples[i].p);
    }
    CHECK(same == 0.0);
    CHECK(different > 1e-3);
    params.human = false;
    const smd::Track plain = synthesize_action(pattern, request, params);
    double off_plain = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) off_plain += glm::length(a.samples[i].p - plain.samples[i].p);
    CHECK(off_plain > 1e-3);
}

TEST_CASE("synth: every default-library action, plain and human, segments into its planned tokens") {
    const smd::Library library = smd::read_library(kLibraryPath);
    for (const double rate : {60.0, 90.0, 120.0, 250.0}) {
        for (const bool human : {false, true}) {
            SynthParams params;
            params.rate_hz = rate;
            params.human = human;
            params.seed = 42;
            const double alpha = static_cast<double>(sensitivity_samples(rate));
            for (const smd::ActionSpec& spec : library.actions) {
                INFO(spec.name << " at " << rate << " Hz, human " << human);
                const Pattern pattern = Pattern::compile(spec.pattern, spec.name);
                const auto word = levenshtein_word(pattern);
                for (const double per : {alpha + 1.0, std::floor(1.5 * (alpha + 1.0)), 2.0 * alpha + 1.0}) {
                    ActionRequest request;
                    request.name = spec.name;
                    request.cyclic = spec.cyclic;
                    request.duration = duration_for(word, rate, per);
                    const ActionPlan plan = plan_action(pattern, request, params);
                    CHECK(pattern.matches(plan.emissions));
                    const smd::Track track = synthesize_action(pattern, request, params, pose_from_yaw({0.3, 1.1, -2.0}, 2.0));
                    CHECK(track.size() == plan.samples);
                    const auto tokens = segment_tokens(track, rate);
                    CHECK(format_tokens(tokens) == format_tokens(plan.emissions));
                    CHECK(pattern.matches(tokens));
                }
            }
        }
    }
}
