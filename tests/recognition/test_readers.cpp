// Bad input to the recognition layer's JSON readers (smd-script/1, smd-profile/1): a number that
// overflows (1e999), a value of the wrong type, a text cut short, nesting 100000 levels deep, and
// what a script may ask for beyond its documented limits (repeat, duration, rate, samples) — each
// ends in an smd::Error naming the file and the line and column of the value, at once.

#include <smd/error.hpp>
#include <smd/recognition/calibration.hpp>
#include <smd/recognition/pattern.hpp>
#include <smd/recognition/synth.hpp>

#include <catch2/catch.hpp>

#include "test_support.hpp"

#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

using namespace smd::recognition;

using smd::test::check_error_at;
using smd::test::error_from;
using smd::test::replaced;
using smd::test::too_deep_at;

namespace {






const std::string kScript = "{\"format\": \"smd-script/1\", \"rate_hz\": 90,\n"
                            " \"tracks\": [{\"id\": \"hero\", \"start\": {\"p\": [0, 0, 0], \"yaw\": 0},\n"
                            "   \"actions\": [{\"action\": \"Walk\", \"duration\": 2.0, \"repeat\": 2},\n"
                            "               {\"action\": \"Idle\", \"duration\": 0.5, \"effort\": {\"time\": 1}}]}]}";

const std::string kProfile = "{\"format\": \"smd-profile/1\", \"rate_hz\": 90,\n"
                             " \"rho\": 0.3, \"still_floor_speed\": 0.02,\n"
                             " \"still_floor_angular\": 0.15, \"still_relative\": 0.1}";

} // namespace

TEST_CASE("smd-script/1: bad input is located at the value", "[readers]") {
    REQUIRE_NOTHROW(parse_script(kScript, "ok.script.json"));
    const std::string file = "bad.script.json";
    const auto script_error = [&](const std::string& text) { return error_from([&] { parse_script(text, file); }); };

    // 1e999 anywhere: a duration, a start position, the rate, an effort.
    const std::pair<std::string, std::string> overflows[] = {
        {"2.0", "1e999"}, {"[0, 0, 0]", "[0, -1e999, 0]"}, {"\"rate_hz\": 90", "\"rate_hz\": 1e999"},
        {"\"time\": 1", "\"time\": 1e999"}};
    for (const auto& [from, to] : overflows) {
        const std::string overflow = replaced(kScript, from, to);
        const smd::Error e = script_error(overflow);
        const std::size_t at = overflow.find("1e999");
        check_error_at(e, file, overflow, overflow[at - 1] == '-' ? at - 1 : at);
        CHECK_THAT(e.message(), Catch::Contains("non-finite number"));
    }

    const std::string wrong = replaced(kScript, "\"duration\": 0.5", "\"duration\": \"half\"");
    smd::Error e = script_error(wrong);
    check_error_at(e, file, wrong, wrong.find("\"half\""));
    CHECK_THAT(e.what(), Catch::Contains("track 1, action 2") && Catch::Contains("'duration' must be a finite number"));

    // Inside an object that more members follow ("start" before "actions"): still at the value.
    const std::string start = replaced(kScript, "[0, 0, 0]", "\"here\"");
    e = script_error(start);
    check_error_at(e, file, start, start.find("\"here\""));
    CHECK_THAT(e.what(), Catch::Contains("track 1, start") && Catch::Contains("'p' must be an array of 3 numbers"));

    const std::string effort = replaced(kScript, "\"time\": 1", "\"time\": \"sudden\"");
    e = script_error(effort);
    check_error_at(e, file, effort, effort.find("\"sudden\""));
    CHECK_THAT(e.message(), Catch::Contains("effort 'time' must be a number in [-1, 1]"));

    const std::string missing = replaced(kScript, "\"duration\": 0.5, ", "");
    e = script_error(missing);
    check_error_at(e, file, missing, missing.find("{\"action\": \"Idle\""));
    CHECK(e.message() == "missing 'duration'");

    const std::string cut = kScript.substr(0, kScript.find("\"repeat\""));
    e = script_error(cut);
    check_error_at(e, file, cut, cut.size());
    CHECK_THAT(e.message(), Catch::Contains("syntax error"));

    const std::string deep = "{\"format\": \"smd-script/1\", \"tracks\": " + std::string(100000, '[');
    e = script_error(deep);
    check_error_at(e, file, deep, too_deep_at(deep, 128));
    CHECK_THAT(e.message(), Catch::Contains("nesting deeper than"));
}

TEST_CASE("smd-script/1: what a script may ask for is bounded, with located errors", "[readers]") {
    const std::string file = "big.script.json";
    const auto script_error = [&](const std::string& text) { return error_from([&] { parse_script(text, file); }); };

    // Used to allocate the word a billion times over (std::bad_alloc).
    const std::string repeat = replaced(kScript, "\"repeat\": 2", "\"repeat\": 1000000000");
    smd::Error e = script_error(repeat);
    check_error_at(e, file, repeat, repeat.find("1000000000"));
    CHECK(e.message() == "'repeat' must be at most 1000 (got 1000000000)");
    CHECK_NOTHROW(parse_script(replaced(kScript, "\"repeat\": 2", "\"repeat\": 1000"), file));
    for (const char* bad : {"0", "-3", "2.5", "\"2\"", "18446744073709551616"}) {
        const std::string text = replaced(kScript, "\"repeat\": 2", std::string("\"repeat\": ") + bad);
        const smd::Error bad_repeat = script_error(text);
        check_error_at(bad_repeat, file, text, text.find("\"repeat\"") + 10);
        CHECK_THAT(bad_repeat.message(), Catch::Contains("'repeat' must be a positive integer"));
    }

    // Used to run for more than 20 s.
    const std::string duration = replaced(kScript, "2.0", "1e12");
    e = script_error(duration);
    check_error_at(e, file, duration, duration.find("1e12"));
    CHECK_THAT(e.message(), Catch::Contains("more than 600 s"));

    // Ten minutes per track, counted over its actions: the action that goes past is named.
    const std::string track = replaced(replaced(kScript, "2.0", "590"), "0.5", "11");
    e = script_error(track);
    check_error_at(e, file, track, track.find("11"));
    CHECK_THAT(e.what(), Catch::Contains("track 1, action 2") && Catch::Contains("601 s"));
    CHECK_NOTHROW(parse_script(replaced(replaced(kScript, "2.0", "590"), "0.5", "10"), file));

    const std::string rate = replaced(kScript, "\"rate_hz\": 90", "\"rate_hz\": 1e6");
    e = script_error(rate);
    check_error_at(e, file, rate, rate.find("1e6"));
    CHECK_THAT(e.message(), Catch::Contains("at most 10000 Hz"));

    // 2^22 samples over the whole script: 8 tracks of 10 minutes at 1 kHz is 4.8 million.
    std::string tracks = "{\"format\": \"smd-script/1\", \"rate_hz\": 1000, \"tracks\": [";
    for (int t = 0; t < 8; ++t)
        tracks += std::string(t ? ", " : "") + "{\"id\": \"t" + std::to_string(t) +
                  "\", \"actions\": [{\"action\": \"Walk\", \"duration\": 600}]}";
    tracks += "]}";
    e = script_error(tracks);
    check_error_at(e, file, tracks, tracks.find("600", tracks.find("\"t6\"")));
    CHECK_THAT(e.what(), Catch::Contains("track 7, action 1") && Catch::Contains("4194304 samples"));

    // The library call refuses the same requests (no allocation, no long run).
    const Pattern walk = Pattern::compile("(T_Z T_X_Z)+", "Walk");
    ActionRequest request;
    request.cyclic = true;
    request.repeat = std::size_t{1000000000};
    CHECK_THAT(error_from([&] { (void)plan_action(walk, request, {}); }).message(), Catch::Contains("at most 1000"));
    request.repeat.reset();
    request.duration = 1e12;
    CHECK_THAT(error_from([&] { (void)plan_action(walk, request, {}); }).message(), Catch::Contains("4194304 samples"));
}

TEST_CASE("smd-profile/1: bad input is located at the value", "[readers]") {
    REQUIRE_NOTHROW(parse_profile(kProfile, "ok.profile.json"));
    const std::string file = "me.profile.json";
    const auto profile_error = [&](const std::string& text) { return error_from([&] { parse_profile(text, file); }); };

    const std::string overflow = replaced(kProfile, "0.3", "1e999");
    smd::Error e = profile_error(overflow);
    check_error_at(e, file, overflow, overflow.find("1e999"));
    CHECK_THAT(e.message(), Catch::Contains("non-finite number"));

    const std::string wrong = replaced(kProfile, "0.02", "\"slow\"");
    e = profile_error(wrong);
    check_error_at(e, file, wrong, wrong.find("\"slow\""));
    CHECK(e.location().where == "member 'still_floor_speed'");
    CHECK(e.message() == "expected a number, got string");

    const std::string range = replaced(kProfile, "0.3", "-0.3");
    check_error_at(profile_error(range), file, range, range.find("-0.3"));

    const std::string unknown = replaced(kProfile, "\"rho\"", "\"rhoo\"");
    check_error_at(profile_error(unknown), file, unknown, unknown.find("0.3"));

    const std::string cut = kProfile.substr(0, kProfile.find("0.15"));
    check_error_at(profile_error(cut), file, cut, cut.size());

    // A profile is flat: the reader stops at the fifth level.
    const std::string deep = std::string(100000, '[') + std::string(100000, ']');
    e = profile_error(deep);
    check_error_at(e, file, deep, too_deep_at(deep, 4));
    CHECK_THAT(e.message(), Catch::Contains("nesting deeper than 4"));
}

TEST_CASE("script reader: a member the format does not know is refused at its place (a typo is not dropped)") {
    const std::string file = "typo.script.json";
    struct Case {
        std::string from, to, value, message;
    };
    const Case cases[] = {
        {"\"effort\": {\"time\": 1}", "\"efort\": {\"time\": 1}", "{\"time\": 1}", "unknown member 'efort'"},
        {"\"yaw\": 0}", "\"yw\": 0}", "0}", "unknown member 'yw' (expected p, yaw, face, t)"},
        {"\"id\": \"hero\"", "\"id\": \"hero\", \"colour\": \"red\"", "\"red\"", "unknown member 'colour'"},
        {"\"rate_hz\": 90", "\"rate_hz\": 90, \"bogus\": true", "true", "unknown member 'bogus'"},
    };
    for (const Case& c : cases) {
        const std::string text = replaced(kScript, c.from, c.to);
        INFO(text);
        const smd::Error e = error_from([&] { (void)parse_script(text, file); });
        check_error_at(e, file, text, text.find(c.value, text.find(c.to)));
        CHECK_THAT(e.message(), Catch::Contains(c.message));
    }
    CHECK_NOTHROW(parse_script(kScript, file)); // the unchanged script reads
}
