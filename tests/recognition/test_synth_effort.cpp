// Efforts in story scripts (synth.hpp, "Effort"): parsed and carried to the placed actions, rendered
// with smd/effort_profile.hpp's law without changing what recognition reports (the bundled
// data/examples/main.script.json and data/actions/default.library.json, plain and --human), while
// the Time features (jerk, thesis §4.3) of Sudden-marked actions differ from Sustained-marked ones.
#include "synth_fixture.hpp"
#include "test_support.hpp"

#include <smd/io.hpp>
#include <smd/kinematics.hpp>
#include <smd/recognition/recognize.hpp>
#include <smd/recognition/synth.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <regex>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

using namespace smd::recognition;

namespace {

using smd::test::per_sample_tokens;

const std::string kRepoRoot = SMD_TEST_DATA_DIR "/../..";

const smd::Library& library() {
    static const smd::Library value = smd::read_library(kRepoRoot + "/data/actions/default.library.json");
    return value;
}

// The bundled example without the efforts it is performed with (its "effort" members removed from
// the text, so the parsed script never had them).
Script main_script() {
    const std::string path = kRepoRoot + "/data/examples/main.script.json";
    const std::string text = std::regex_replace(smd::read_text(path), std::regex(R"(, "effort": \{[^}]*\})"), "");
    const Script s = parse_script(text, path);
    for (const auto& a : s.tracks.at(0).actions) REQUIRE(a.effort == smd::Effort{});
    return s;
}

using smd::test::effort;

// Every non-Idle action gets `make(k)` for its index k among them.
template <class Make>
Script with_efforts(Script script, Make make) {
    std::size_t k = 0;
    for (ScriptTrack& t : script.tracks)
        for (ScriptAction& a : t.actions)
            if (a.action != "Idle") a.effort = make(k++);
    return script;
}

struct Segment {
    std::string action;
    smd::MatchKind match;
    std::size_t first, last;
};
std::vector<Segment> segments(const smd::ActionList& list, std::size_t track) {
    std::vector<Segment> out;
    for (const smd::ActionSegment& s : list.tracks[track].actions)
        out.push_back({s.action, s.match, s.first, s.last});
    return out;
}

// Mean and early peak (first 20 % of the samples) of the linear jerk norm over an action's samples.
struct Jerk {
    double mean = 0.0;
    double early_peak = 0.0;
};
Jerk jerk_of(const smd::Kinematics& k, std::size_t first, std::size_t last) {
    Jerk j;
    const std::size_t n = last - first + 1;
    const std::size_t early = first + std::max<std::size_t>(2, n / 5);
    for (std::size_t i = first; i <= last; ++i) {
        const double v = glm::length(k.jerk[i]);
        j.mean += v / static_cast<double>(n);
        if (i <= early) j.early_peak = std::max(j.early_peak, v);
    }
    return j;
}

} // namespace

TEST_CASE("synth effort: scripts parse an action's effort, and reject bad ones", "[synth-effort]") {
    const auto script = [](const std::string& effort) {
        return R"({"format": "smd-script/1", "tracks": [{"id": "a", "actions": [
            {"action": "Idle", "duration": 0.5},
            {"action": "Walk", "duration": 1.0, "effort": )" +
               effort + "}]}]}";
    };
    const Script s = parse_script(script(R"({"time": 1, "weight": -0.5, "space": 0.25, "flow": -1})"), "s.json");
    CHECK(s.tracks[0].actions[0].effort.neutral());
    const smd::Effort& e = s.tracks[0].actions[1].effort;
    CHECK(e.time == 1.0);
    CHECK(e.weight == -0.5);
    CHECK(e.space == 0.25);
    CHECK(e.flow == -1.0);
    CHECK(parse_script(script("{}"), "s.json").tracks[0].actions[1].effort.neutral());
    CHECK(!parse_script(script(R"({"time": 0})"), "s.json").tracks[0].actions[1].effort.space);
    CHECK(smd::test::error_of([&] { parse_script(script(R"({"time": 2})"), "s.json"); }) ==
          "s.json: line 3, column 68: track 1, action 2: effort 'time' must be a number in [-1, 1] (got 2)");
    CHECK(smd::test::error_of([&] { parse_script(script(R"({"weight": "strong"})"), "s.json"); }) ==
          "s.json: line 3, column 70: track 1, action 2: effort 'weight' must be a number in [-1, 1] (got \"strong\")");
    CHECK(smd::test::error_of([&] { parse_script(script(R"({"tme": 1})"), "s.json"); }) ==
          "s.json: line 3, column 67: track 1, action 2: 'effort' has an unknown member 'tme' (space, time, weight or flow)");
    CHECK(smd::test::error_of([&] { parse_script(script("1"), "s.json"); }).find("'effort' must be an object") !=
          std::string::npos);
}

TEST_CASE("synth effort: a neutral effort changes nothing and placed actions carry the effort", "[synth-effort]") {
    const Script plain = main_script();
    const Script empty = with_efforts(plain, [](std::size_t) { return smd::Effort{}; });
    const Script marked = with_efforts(plain, [](std::size_t k) { return effort(k % 2 ? 1 : -1, 1, -1); });
    for (const bool human : {false, true}) {
        SynthParams params;
        params.human = human;
        const std::string a = smd::format_take(synthesize_script(plain, library(), params));
        CHECK(smd::format_take(synthesize_script(empty, library(), params)) == a);
        std::vector<SynthesizedAction> placed;
        const smd::Take take = synthesize_script(marked, library(), params, &placed);
        CHECK(smd::format_take(take) != a);
        REQUIRE(placed.size() == marked.tracks[0].actions.size());
        for (std::size_t i = 0; i < placed.size(); ++i)
            CHECK(placed[i].effort == marked.tracks[0].actions[i].effort);
    }
}

TEST_CASE("synth effort: efforts never change the recognized actions of the main example", "[synth-effort]") {
    // The 8 Drives and intermediate values in turn on every non-Idle action of the bundled example.
    const Script plain = main_script();
    const std::vector<smd::Effort> efforts{
        effort(1, 1, 1),   effort(1, 1, -1),  effort(1, -1, 1),   effort(1, -1, -1),   effort(-1, 1, 1),
        effort(-1, 1, -1), effort(-1, -1, 1), effort(-1, -1, -1), effort(0, 0.5, 0.3), effort(0.2, -0.7, -0.4)};
    for (std::size_t shift = 0; shift < efforts.size(); shift += 3) {
        const Script marked = with_efforts(plain, [&](std::size_t k) { return efforts[(k + shift) % efforts.size()]; });
        for (const bool human : {false, true})
            for (const std::uint64_t seed : {1u, 2u, 3u}) {
                SynthParams params;
                params.human = human;
                params.seed = seed;
                const smd::ActionList reference = recognize(synthesize_script(plain, library(), params), library(), per_sample_tokens());
                std::vector<SynthesizedAction> placed;
                const smd::Take take = synthesize_script(marked, library(), params, &placed);
                const smd::ActionList got = recognize(take, library(), per_sample_tokens());
                INFO("shift " << shift << ", human " << human << ", seed " << seed);
                const std::vector<Segment> a = segments(reference, 0), b = segments(got, 0);
                REQUIRE(a.size() == b.size());
                for (std::size_t i = 0; i < a.size(); ++i) {
                    INFO("segment " << i << " " << a[i].action);
                    CHECK(b[i].action == a[i].action);
                    CHECK(b[i].match == smd::MatchKind::exact);
                    CHECK(a[i].match == smd::MatchKind::exact);
                    // The same samples: the plan (stroke lengths) is the Effort's invariant.
                    CHECK(b[i].first == a[i].first);
                    CHECK(b[i].last == a[i].last);
                }
                // And they are the script's actions (Idles in a row are one segment).
                std::vector<std::string> names;
                for (const SynthesizedAction& p : placed)
                    if (names.empty() || !(p.action == "Idle" && names.back() == "Idle")) names.push_back(p.action);
                std::vector<std::string> recognized;
                for (const Segment& s : b)
                    recognized.push_back(s.action);
                CHECK(recognized == names);
            }
    }
}

TEST_CASE("synth effort: Sudden-marked actions have larger jerk than Sustained-marked ones", "[synth-effort]") {
    // §4.3: Time is speed, acceleration and jerk; Sudden begins with an impulse, Sustained has none.
    const Script sudden = with_efforts(main_script(), [](std::size_t) { return effort(0, 1, 0); });
    const Script sustained = with_efforts(main_script(), [](std::size_t) { return effort(0, -1, 0); });
    for (const bool human : {false, true})
        for (const std::uint64_t seed : {1u, 4u}) {
            SynthParams params;
            params.human = human;
            params.seed = seed;
            std::vector<SynthesizedAction> ps, pl;
            const smd::Take a = synthesize_script(sudden, library(), params, &ps);
            const smd::Take b = synthesize_script(sustained, library(), params, &pl);
            const smd::Kinematics ka = smd::compute_kinematics(a.tracks[0]);
            const smd::Kinematics kb = smd::compute_kinematics(b.tracks[0]);
            REQUIRE(ps.size() == pl.size());
            for (std::size_t i = 0; i < ps.size(); ++i) {
                if (ps[i].action == "Idle") continue;
                REQUIRE(ps[i].first == pl[i].first);
                REQUIRE(ps[i].last == pl[i].last);
                const Jerk ja = jerk_of(ka, ps[i].first, ps[i].last), jb = jerk_of(kb, pl[i].first, pl[i].last);
                INFO("human " << human << ", seed " << seed << ", action " << i << " " << ps[i].action << ": mean jerk "
                              << ja.mean << " vs " << jb.mean << ", early peak " << ja.early_peak << " vs "
                              << jb.early_peak);
                // Measured on the bundled example: at least 1.79× and 1.90×.
                CHECK(ja.mean > 1.5 * jb.mean);
                CHECK(ja.early_peak > 1.5 * jb.early_peak);
            }
        }
}

TEST_CASE("synth effort: Weight scales the strokes within bounds and targets are still reached",
          "[synth-effort]") {
    const Script light = with_efforts(main_script(), [](std::size_t) { return effort(0, 0, -1); });
    const Script strong = with_efforts(main_script(), [](std::size_t) { return effort(0, 0, 1); });
    std::vector<SynthesizedAction> pl, ps;
    const smd::Take a = synthesize_script(light, library(), {}, &pl);
    const smd::Take b = synthesize_script(strong, library(), {}, &ps);
    const SynthParams nominal;
    for (std::size_t i = 0; i < pl.size(); ++i) {
        if (pl[i].action == "Idle") continue;
        double path_a = 0.0, path_b = 0.0, slowest = 1e300;
        for (std::size_t j = pl[i].first + 1; j <= pl[i].last; ++j) {
            const double step = glm::length(a.tracks[0].samples[j].p - a.tracks[0].samples[j - 1].p);
            path_a += step;
            path_b += glm::length(b.tracks[0].samples[j].p - b.tracks[0].samples[j - 1].p);
            // Translation samples (not the still or rotation strokes some actions contain).
            if (step > 1e-9) slowest = std::min(slowest, step * a.rate_hz);
        }
        INFO("action " << i << " " << pl[i].action);
        const ScriptAction& sa = light.tracks[0].actions[i];
        if (!sa.target) CHECK(path_a < 0.8 * path_b);             // Light draws smaller than Strong
        CHECK(slowest >= kEffortMinSpeed * nominal.speed - 1e-9); // never near the still threshold
        if (sa.target) {
            CHECK(glm::length(a.tracks[0].samples[pl[i].last].p - *sa.target) < 1e-6);
            CHECK(glm::length(b.tracks[0].samples[ps[i].last].p - *sa.target) < 1e-6);
        }
    }
}

TEST_CASE("synth effort: Weight's uniformity is rendered on every action, targets too", "[synth-effort]") {
    // §4.3: Strong and Light differ in the uniformity of the motion as well as its amplitude. A
    // target fixes a translation's size (eq. 6.8), so on a Walk to a place only the uniformity tells
    // Light from Strong: the speed's coefficient of variation over the action.
    const Script light = with_efforts(main_script(), [](std::size_t) { return effort(0, 0, -1); });
    const Script strong = with_efforts(main_script(), [](std::size_t) { return effort(0, 0, 1); });
    const auto variation = [](const smd::Track& t, double rate, std::size_t first, std::size_t last) {
        std::vector<double> v;
        v.reserve(last - first);
        for (std::size_t j = first + 1; j <= last; ++j) {
            const double step = glm::length(t.samples[j].p - t.samples[j - 1].p);
            if (step > 1e-9) v.push_back(step * rate);
        }
        double mean = 0.0, var = 0.0;
        for (const double x : v) mean += x / static_cast<double>(v.size());
        for (const double x : v) var += (x - mean) * (x - mean) / static_cast<double>(v.size());
        return std::sqrt(var) / mean;
    };
    for (const bool human : {false, true}) {
        SynthParams params;
        params.human = human;
        std::vector<SynthesizedAction> pl, ps;
        const smd::Take a = synthesize_script(light, library(), params, &pl);
        const smd::Take b = synthesize_script(strong, library(), params, &ps);
        std::size_t targeted = 0;
        for (std::size_t i = 0; i < pl.size(); ++i) {
            if (pl[i].action == "Idle") continue;
            const double cl = variation(a.tracks[0], a.rate_hz, pl[i].first, pl[i].last);
            const double cs = variation(b.tracks[0], b.rate_hz, ps[i].first, ps[i].last);
            INFO("human " << human << ", action " << i << " " << pl[i].action << ": speed variation Light " << cl
                          << ", Strong " << cs);
            // Measured: ≤ 0.22× plain, ≤ 0.58× with --human's corners, pauses and tremor (before
            // uniformity was rendered, Light's bell was the neutral one: 0.8–0.9×).
            CHECK(cl < (human ? 0.7 : 0.3) * cs);
            if (light.tracks[0].actions[i].target) ++targeted;
        }
        CHECK(targeted == 2); // both Walks aim at a place
    }
}
