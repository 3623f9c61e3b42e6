// End to end: doodles synthesized from the default library (synth.hpp, thesis §6.4) are recognized
// (recognize.hpp: Segmenter §4.2.2 → Matcher §4.2.3) as the actions they were made from, in order,
// with sample ranges that agree with where the synthesizer placed them (within one token's length):
//  - every library action alone, plain and --human, at its minimal and at stretched durations;
//  - sequences with pauses (Idle between actions) and without (chains chosen to be unambiguous, checked
//    against the DFAs), and the documented prefix overlaps of data/actions/TRANSCRIPTION.md;
//  - invariance: random rigid motions (any rotation) and scaling 0.25–4× about the first sample give
//    the same action list; rate invariance: 60/90/120/250 Hz versions agree;
//  - the thesis's main example (Fig. 4.7, tests/data/scripts/story.script.json) in order.
#include "synth_fixture.hpp"
#include "test_support.hpp"

#include <smd/io.hpp>
#include <smd/recognition/pattern.hpp>
#include <smd/recognition/recognize.hpp>
#include <smd/recognition/segmenter.hpp>
#include <smd/recognition/synth.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <random>
#include <span>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

using namespace smd::recognition;

namespace {

using smd::test::per_sample_tokens;

// The thesis's longest match (MatchMode::greedy), for the tests that pin down its documented reading of
// back-to-back actions. The global parse reads the synthesizer's one-token strokes differently: a
// stroke of α + 1 samples at 45° from its neighbour costs less as a drift of that neighbour (0.29)
// than as an action of its own (0.4); human-like doodles are scored in test_doodle_set.cpp.
smd::recognition::RecognizeOptions longest_match() {
    smd::recognition::RecognizeOptions options = per_sample_tokens();
    options.matcher.mode = smd::recognition::MatchMode::greedy;
    return options;
}

const std::string kRepoRoot = SMD_TEST_DATA_DIR "/../..";
const std::string kLibraryPath = kRepoRoot + "/data/actions/default.library.json";
const std::vector<double> kRates{60.0, 90.0, 120.0, 250.0};

struct Loaded {
    smd::Library library;
    std::map<std::string, Pattern> patterns;
};

const Loaded& loaded() {
    static const Loaded value = [] {
        Loaded l{smd::read_library(kLibraryPath), {}};
        for (const smd::ActionSpec& a : l.library.actions)
            l.patterns.emplace(a.name, Pattern::compile(a.pattern, a.name));
        return l;
    }();
    return value;
}
const smd::Library& library() { return loaded().library; }
const Pattern& pattern(const std::string& name) { return loaded().patterns.at(name); }

std::size_t alpha_at(double rate) { return sensitivity_samples(rate); }

// A duration giving each token of the action's minimal word `per_token` α-windows' worth of samples:
// per_token = 1 is α + 1 samples a token (the shortest a token can be), 1.5 sits inside the window.
double duration_for(const std::string& action, double rate, double per_token) {
    const double samples = std::floor(per_token * static_cast<double>(alpha_at(rate) + 1));
    return static_cast<double>(levenshtein_word(pattern(action)).size()) * samples / rate;
}

// One track of (action, duration) steps.
Script one_track(double rate, const std::vector<std::pair<std::string, double>>& steps,
                 const Pose& start = pose_from_yaw({0.3, 1.1, -2.0}, 0.4)) {
    Script script;
    script.rate_hz = rate;
    ScriptTrack track;
    track.id = "prop";
    track.start = start;
    for (const auto& [action, duration] : steps)
        track.actions.push_back(ScriptAction{action, duration, {}, {}});
    script.tracks.push_back(track);
    return script;
}

// Steps of `names`, each at its minimal-word duration × per_token.
std::vector<std::pair<std::string, double>> steps_of(const std::vector<std::string>& names, double rate,
                                                     double per_token = 1.5) {
    std::vector<std::pair<std::string, double>> out;
    for (const std::string& n : names)
        out.emplace_back(n, duration_for(n, rate, per_token));
    return out;
}

const char* kind(smd::MatchKind k) { return smd::to_string(k); }

// "Idle | Walk | Jump" — names in order, for readable failures.
std::string names_of(const smd::TrackActions& track) {
    std::string out;
    for (const smd::ActionSegment& s : track.actions)
        out += (out.empty() ? "" : " | ") + s.action;
    return out;
}
std::string names_of(const std::vector<std::string>& names) {
    std::string out;
    for (const std::string& n : names)
        out += (out.empty() ? "" : " | ") + n;
    return out;
}
// One line per segment: name, match kind (and distance), samples, tokens; for INFO.
std::string describe(const smd::TrackActions& track) {
    std::ostringstream out;
    for (const smd::ActionSegment& s : track.actions)
        out << "\n  " << s.action << " [" << kind(s.match)
            << (s.match == smd::MatchKind::approximate ? " d=" + std::to_string(s.distance) : "") << "] samples "
            << s.first << ".." << s.last << ": " << s.tokens;
    return out.str();
}

// What recognition should report for a synthesized track: the placed actions in order, consecutive
// Idles merged (their T_STILL runs are one run, hence one Idle segment).
std::vector<SynthesizedAction> expected_of(const std::vector<SynthesizedAction>& placed, std::size_t track) {
    std::vector<SynthesizedAction> out;
    for (const SynthesizedAction& a : placed) {
        if (a.track != track) continue;
        if (!out.empty() && a.action == "Idle" && out.back().action == "Idle") {
            out.back().last = a.last;
            out.back().emissions.insert(out.back().emissions.end(), a.emissions.begin(), a.emissions.end());
        } else {
            out.push_back(a);
        }
    }
    return out;
}
std::vector<std::string> names_of_placed(const std::vector<SynthesizedAction>& expected) {
    std::vector<std::string> out;
    for (const SynthesizedAction& a : expected)
        out.push_back(a.action);
    return out;
}

// Recognized == expected: same actions in order, all exact, and each segment's samples within one
// token's length (α + 1 samples) of where the synthesizer put the action.
void check_recognized(const smd::TrackActions& got, const std::vector<SynthesizedAction>& expected, double rate) {
    INFO("recognized:" << describe(got));
    REQUIRE(names_of(got) == names_of(names_of_placed(expected)));
    const std::size_t tolerance = alpha_at(rate) + 1;
    for (std::size_t i = 0; i < expected.size(); ++i) {
        const smd::ActionSegment& s = got.actions[i];
        const SynthesizedAction& e = expected[i];
        INFO("segment " << i << " " << s.action << ": recognized " << s.first << ".." << s.last << ", placed "
                        << e.first << ".." << e.last << ", planned tokens " << format_tokens(e.emissions));
        CHECK(s.match == smd::MatchKind::exact);
        CHECK(s.distance == 0);
        CHECK(s.first + tolerance >= e.first);
        CHECK(s.first <= e.first + tolerance);
        CHECK(s.last + tolerance >= e.last);
        CHECK(s.last <= e.last + tolerance);
    }
}

// Reference longest-match segmentation of a token word over the library's DFAs (ties → library order),
// the Matcher's exact rule; "" for a token no action starts with. Used to check that a chain without
// pauses is unambiguous before synthesizing it.
std::vector<std::string> greedy(const std::vector<Token>& tokens) {
    std::vector<std::string> out;
    std::size_t at = 0;
    while (at < tokens.size()) {
        const std::span<const Token> rest(tokens.data() + at, tokens.size() - at);
        std::size_t best_len = 0;
        std::string best;
        for (const smd::ActionSpec& a : library().actions) {
            const std::optional<std::size_t> len = pattern(a.name).dfa().longest_prefix_match(rest);
            if (len && *len > best_len) {
                best_len = *len;
                best = a.name;
            }
        }
        out.push_back(best);
        at += std::max<std::size_t>(best_len, 1);
    }
    return out;
}

// Positions scaled by `s` about the first sample; orientations and times unchanged.
smd::Track scaled(const smd::Track& track, double s) {
    smd::Track out = track;
    if (out.samples.empty()) return out;
    const glm::dvec3 origin = out.samples.front().p;
    for (smd::Sample& sample : out.samples)
        sample.p = origin + s * (sample.p - origin);
    return out;
}

// (name, kind) per segment: what the invariance tests compare.
std::vector<std::pair<std::string, smd::MatchKind>> signature(const smd::TrackActions& track) {
    std::vector<std::pair<std::string, smd::MatchKind>> out;
    for (const smd::ActionSegment& s : track.actions)
        out.emplace_back(s.action, s.match);
    return out;
}

} // namespace

TEST_CASE("end to end: every library action, plain and human, is recognized as itself", "[e2e]") {
    // Alone, and between pauses. Every action's own language is disjoint from every other's
    // (TRANSCRIPTION.md, "Common words: none"), and the synthesizer only stretches a word within its
    // pattern's language, so every action must come back exactly — no approximate match is expected:
    // the documented overlaps are prefix relations between different actions, which only matter in
    // sequences without a pause (tested below).
    // At 90 Hz with the shortest tokens (1), tokens inside the α window (1.5) and long strokes whose
    // tokens repeat (4, §4.2.5); at the other rates with the shortest tokens, the tightest case.
    REQUIRE(library().actions.size() == 28);
    for (const double rate : kRates) {
        const std::vector<double> per_tokens =
            rate == 90.0 ? std::vector<double>{1.0, 1.5, 4.0} : std::vector<double>{1.0};
        for (const bool human : {false, true}) {
            for (const double per_token : per_tokens) {
                for (const smd::ActionSpec& spec : library().actions) {
                    INFO(spec.name << " at " << rate << " Hz, human " << human << ", per token " << per_token);
                    SynthParams params;
                    params.human = human;
                    params.seed = 11;
                    const double duration = duration_for(spec.name, rate, per_token);
                    if (per_token > 2.0 && spec.name == "Crescent Kick") {
                        // LIMITATION (synth.cpp plan): a non-cyclic action is stretched only by repeating single
                        // tokens where the DFA still accepts; Crescent Kick's mandatory groups are multi-token
                        // sequences, (T_Y_Z T_N_X)+ (T_N_Y_N_Z T_N_X_Y)+ (T_N_Y T_Y_Z)+, so no single token of its
                        // minimal word may repeat and it cannot last longer than 6 tokens × (2α + 1) samples,
                        // although its language has arbitrarily long words. Pinned so that a fix shows up here.
                        SynthParams p = params;
                        p.rate_hz = rate;
                        ActionRequest request;
                        request.duration = duration;
                        request.name = spec.name;
                        CHECK_THROWS_WITH(plan_action(pattern(spec.name), request, p),
                                          Catch::Contains("no token it lets repeat"));
                        continue;
                    }
                    { // alone
                        std::vector<SynthesizedAction> placed;
                        const smd::Take take =
                            synthesize_script(one_track(rate, {{spec.name, duration}}), library(), params, &placed);
                        const smd::ActionList got = recognize(take, library(), per_sample_tokens());
                        REQUIRE(got.tracks.size() == 1);
                        check_recognized(got.tracks[0], expected_of(placed, 0), rate);
                    }
                    if (spec.name != "Idle") { // between pauses
                        const double pause = 0.4;
                        std::vector<SynthesizedAction> placed;
                        const smd::Take take = synthesize_script(
                            one_track(rate, {{"Idle", pause}, {spec.name, duration}, {"Idle", pause}}), library(),
                            params, &placed);
                        const smd::ActionList got = recognize(take, library(), per_sample_tokens());
                        REQUIRE(got.tracks.size() == 1);
                        check_recognized(got.tracks[0], expected_of(placed, 0), rate);
                    }
                }
            }
        }
    }
}

TEST_CASE("end to end: a sequence of every action separated by pauses", "[e2e]") {
    // All 27 non-Idle actions in library order, an Idle between each two: a pause ends every match, so
    // no overlap applies and each comes back exactly, in order.
    std::vector<std::string> names;
    for (const smd::ActionSpec& spec : library().actions)
        if (spec.name != "Idle") {
            names.push_back("Idle");
            names.push_back(spec.name);
        }
    names.push_back("Idle");
    for (const bool human : {false, true}) {
        INFO("human " << human);
        const double rate = 90.0;
        SynthParams params;
        params.human = human;
        params.seed = 5;
        std::vector<SynthesizedAction> placed;
        const smd::Take take = synthesize_script(one_track(rate, steps_of(names, rate)), library(), params, &placed);
        const smd::ActionList got = recognize(take, library(), per_sample_tokens());
        REQUIRE(got.tracks.size() == 1);
        check_recognized(got.tracks[0], expected_of(placed, 0), rate);
    }
}

TEST_CASE("end to end: sequences without pauses", "[e2e]") {
    // Without a pause the Matcher reads the longest prefix any action accepts, so a chain A B comes back
    // as A, B only when A's word followed by B's is not read otherwise. TRANSCRIPTION.md's overlap table
    // lists the cases where A's word is a proper prefix of another action's word (Stomp < Raise Arms
    // < Yell, Side Walk Left < Raise One Arm, ...; tested below), but it is not the whole story: many
    // patterns end with optional tails that swallow the next action's first tokens. Checking every
    // ordered pair of minimal words against the DFAs (longest match, as greedy() below) finds 131 of the
    // 27 × 27 pairs misread (13 of them an action twice: Walk Walk is one longer Walk), e.g. Jump's tail
    // (T_Z)* takes Walk's first T_Z, Punch's (T_N_Z)+ takes Walk Back's first T_N_Z, Flip's optional
    // tails take the start of nearly every action, and Dodge's tail ((T_N_Y)* (T_Y)* ... (T_N_Y)*) takes
    // Yell's first up-down so that the rest reads as Raise Arms. The chains below use only pairs that
    // check clean, and together they contain all 27 non-Idle actions; the REQUIRE on greedy() re-checks
    // each chain's actual planned token stream (stretched words included) before it is synthesized.
    const std::vector<std::vector<std::string>> chains{
        {"Walk", "Jump", "Punch", "Walk", "Greet", "Throw"},
        {"Dance", "Walk", "Kick", "Block", "Dismiss", "Greet", "Cast Fireball"},
        {"Get Angry", "Duck", "Flip", "Block", "Walk", "Stop", "Pick up"},
        {"Back Flip", "Crescent Kick", "Dodge", "Walk Back", "Uppercut Jab", "Yell", "Walk Back", "Despair"},
        {"Raise One Arm", "Throw", "Side Walk Left", "Walk", "Side Walk Right", "Walk Back", "Raise Arms", "Walk",
         "Stomp"},
    };
    for (const bool human : {false, true}) {
        for (const double rate : {90.0, 120.0}) {
            for (const auto& chain : chains) {
                INFO(names_of(chain) << " at " << rate << " Hz, human " << human);
                SynthParams params;
                params.human = human;
                params.seed = 3;
                std::vector<SynthesizedAction> placed;
                const smd::Take take =
                    synthesize_script(one_track(rate, steps_of(chain, rate)), library(), params, &placed);
                std::vector<Token> stream;
                for (const SynthesizedAction& a : placed)
                    stream.insert(stream.end(), a.emissions.begin(), a.emissions.end());
                INFO("planned tokens " << format_tokens(stream));
                REQUIRE(names_of(greedy(stream)) == names_of(chain)); // the chain is unambiguous
                const smd::ActionList got = recognize(take, library(), longest_match());
                check_recognized(got.tracks[0], expected_of(placed, 0), rate);
            }
        }
    }
}

TEST_CASE("end to end: the documented prefix overlaps, with and without a pause", "[e2e]") {
    // TRANSCRIPTION.md "Known overlaps": without a pause longest match reads the longer action; a pause
    // (Idle) keeps the parts apart.
    struct Case {
        std::vector<std::string> performed;
        std::vector<std::string> read; // without pauses
    };
    const std::vector<Case> cases{
        {{"Side Walk Left", "Side Walk Right"}, {"Raise One Arm"}},
        {{"Stomp", "Stomp"}, {"Raise Arms"}},
        {{"Stomp", "Stomp", "Stomp"}, {"Yell"}},
        {{"Stomp", "Stomp", "Stomp", "Stomp"}, {"Yell", "Stomp"}},
        {{"Raise Arms", "Stomp"}, {"Yell"}},
        {{"Side Walk Right", "Side Walk Left", "Side Walk Right"}, {"Get Angry"}},
        {{"Side Walk Right", "Side Walk Left"}, {"Side Walk Right", "Side Walk Left"}},
        {{"Side Walk Right", "Stomp"}, {"Stomp"}},
        {{"Side Walk Left", "Despair"}, {"Despair"}},
    };
    const double rate = 90.0;
    for (const bool human : {false, true}) {
        for (const Case& c : cases) {
            INFO(names_of(c.performed) << ", human " << human);
            SynthParams params;
            params.human = human;
            params.seed = 9;
            { // without pauses: read as the longer action(s)
                const smd::Take take =
                    synthesize_script(one_track(rate, steps_of(c.performed, rate)), library(), params);
                const smd::ActionList got = recognize(take, library(), longest_match());
                INFO("recognized:" << describe(got.tracks[0]));
                CHECK(names_of(got.tracks[0]) == names_of(c.read));
                for (const smd::ActionSegment& s : got.tracks[0].actions)
                    CHECK(s.match == smd::MatchKind::exact);
            }
            { // with pauses: as performed
                std::vector<std::string> paused;
                for (const std::string& n : c.performed) {
                    paused.push_back("Idle");
                    paused.push_back(n);
                }
                paused.push_back("Idle");
                std::vector<SynthesizedAction> placed;
                const smd::Take take =
                    synthesize_script(one_track(rate, steps_of(paused, rate)), library(), params, &placed);
                const smd::ActionList got = recognize(take, library(), longest_match());
                check_recognized(got.tracks[0], expected_of(placed, 0), rate);
            }
        }
    }
}

TEST_CASE("end to end: rigid motions and scaling 0.25-4x do not change the action list", "[e2e]") {
    // The Segmenter works on local (moving-frame) velocities, so a rigid motion of the whole doodle —
    // any rotation, not only about up — gives the same tokens; its still threshold is relative to the
    // take's own speed, so a doodle drawn smaller or larger is cut the same way (segmenter.hpp).
    //
    // Human doodles scaled up used to need a narrowing here: before a take's first motion the
    // reference speed S_v is 0, and the leading pause's tremor scaled 4× exceeds the absolute floor.
    // The Segmenter's warm-up now holds the first samples until the take shows its speed, so the
    // doodles are scaled as they are (with warmup_seconds = 0 this test fails on 3 tracks).
    const Script story = parse_script(smd::read_text(SMD_TEST_DATA_DIR "/scripts/story.script.json"), "story");
    std::vector<std::string> paused;
    for (const char* n : {"Walk", "Jump", "Greet", "Dodge", "Walk Back", "Stomp"}) {
        paused.push_back("Idle");
        paused.push_back(n);
    }
    paused.push_back("Idle");
    const Script sequence = one_track(90.0, steps_of(paused, 90.0));
    std::mt19937_64 rng(20240611);
    std::uniform_real_distribution<double> log_scale(std::log(0.25), std::log(4.0));
    std::vector<double> scales{0.25, 0.5, 2.0, 4.0};
    for (int k = 0; k < 3; ++k)
        scales.push_back(std::exp(log_scale(rng)));
    for (const bool human : {false, true}) {
        for (const std::uint64_t seed : {2u, 6u}) {
            for (const Script* script : {&story, &sequence}) {
                SynthParams params;
                params.human = human;
                params.seed = seed;
                const smd::Take take = synthesize_script(*script, library(), params);
                const smd::ActionList reference = recognize(take, library(), per_sample_tokens());
                for (std::size_t t = 0; t < take.tracks.size(); ++t) {
                    const smd::Track& track = take.tracks[t];
                    INFO("track " << track.id << ", human " << human << ", seed " << seed
                                  << "; reference:" << describe(reference.tracks[t]));
                    REQUIRE(!reference.tracks[t].actions.empty());
                    for (std::size_t k = 0; k < 4; ++k) {
                        const smd::test::Rigid rigid = smd::test::random_rigid(rng);
                        const smd::TrackActions moved =
                            recognize_track(smd::test::transformed(track, rigid), take.rate_hz, library(), per_sample_tokens());
                        INFO("rigid q = (" << rigid.rotation.w << ", " << rigid.rotation.x << ", " << rigid.rotation.y
                                           << ", " << rigid.rotation.z << ")" << describe(moved));
                        CHECK(signature(moved) == signature(reference.tracks[t]));
                        // Local velocities are unchanged up to rounding: the very same samples.
                        if (signature(moved) == signature(reference.tracks[t]))
                            for (std::size_t i = 0; i < moved.actions.size(); ++i) {
                                CHECK(moved.actions[i].first == reference.tracks[t].actions[i].first);
                                CHECK(moved.actions[i].last == reference.tracks[t].actions[i].last);
                            }
                    }
                }
                for (const double s : scales) {
                    const smd::Take& base = take;
                    const smd::ActionList expected = recognize(base, library(), per_sample_tokens());
                    for (std::size_t t = 0; t < base.tracks.size(); ++t) {
                        // A random rigid motion too, so scale and rotation are tested together.
                        const smd::test::Rigid rigid = smd::test::random_rigid(rng);
                        const smd::TrackActions got = recognize_track(
                            smd::test::transformed(scaled(base.tracks[t], s), rigid), base.rate_hz, library(), per_sample_tokens());
                        INFO("track " << base.tracks[t].id << ", human " << human << ", seed " << seed << ", scale "
                                      << s << "; unscaled:" << describe(expected.tracks[t])
                                      << "\nscaled:" << describe(got));
                        CHECK(signature(got) == signature(expected.tracks[t]));
                        CHECK(signature(expected.tracks[t]) == signature(reference.tracks[t]));
                        // Scaling may move a cut by a sample or so (the still threshold's relative part is
                        // a histogram estimate); never by more than a token.
                        const std::size_t tolerance = alpha_at(base.rate_hz) + 1;
                        if (signature(got) == signature(expected.tracks[t]))
                            for (std::size_t i = 0; i < got.actions.size(); ++i) {
                                const smd::ActionSegment& a = got.actions[i];
                                const smd::ActionSegment& b = expected.tracks[t].actions[i];
                                CHECK(a.first + tolerance >= b.first);
                                CHECK(a.first <= b.first + tolerance);
                                CHECK(a.last + tolerance >= b.last);
                                CHECK(a.last <= b.last + tolerance);
                            }
                    }
                }
            }
        }
    }
}

TEST_CASE("end to end: 60, 90, 120 and 250 Hz versions of a doodle agree", "[e2e]") {
    // The synthesizer's speeds and α are physical (DESIGN §3), so the same script at another device
    // rate is the same doodle sampled differently: same actions, at the same times (within a token).
    const Script story = parse_script(smd::read_text(SMD_TEST_DATA_DIR "/scripts/story.script.json"), "story");
    std::vector<std::string> names;
    for (const char* n : {"Idle", "Dance", "Idle", "Kick", "Idle", "Raise Arms", "Idle", "Punch", "Walk", "Idle"})
        names.push_back(n);
    std::vector<std::pair<std::string, double>> steps;
    for (const std::string& n : names)
        steps.emplace_back(n, duration_for(n, 60.0, 2.0)); // fits every rate
    const Script sequence = one_track(90.0, steps);
    for (const bool human : {false, true}) {
        for (const Script* base : {&story, &sequence}) {
            std::vector<smd::ActionList> lists;
            for (const double rate : kRates) {
                Script script = *base;
                script.rate_hz = rate;
                SynthParams params;
                params.human = human;
                params.seed = 4;
                std::vector<SynthesizedAction> placed;
                const smd::Take take = synthesize_script(script, library(), params, &placed);
                lists.push_back(recognize(take, library(), per_sample_tokens()));
                for (std::size_t t = 0; t < take.tracks.size(); ++t) {
                    INFO("track " << t << " at " << rate << " Hz, human " << human);
                    check_recognized(lists.back().tracks[t], expected_of(placed, t), rate);
                }
            }
            for (std::size_t r = 1; r < kRates.size(); ++r)
                for (std::size_t t = 0; t < lists[0].tracks.size(); ++t) {
                    const smd::TrackActions& a = lists[0].tracks[t];
                    const smd::TrackActions& b = lists[r].tracks[t];
                    INFO("track " << t << ": 60 Hz vs " << kRates[r] << " Hz, human " << human << describe(a)
                                  << describe(b));
                    REQUIRE(signature(a) == signature(b));
                    // One token lasts (α + 1) / rate ≈ 1/15 s at 60 Hz; allow the longer of the two.
                    const double tolerance = std::max(static_cast<double>(alpha_at(kRates[0]) + 1) / kRates[0],
                                                      static_cast<double>(alpha_at(kRates[r]) + 1) / kRates[r]);
                    for (std::size_t i = 0; i < a.actions.size(); ++i) {
                        INFO("segment " << i << " " << a.actions[i].action);
                        CHECK(std::abs(a.actions[i].t0 - b.actions[i].t0) <= tolerance);
                        CHECK(std::abs(a.actions[i].t1 - b.actions[i].t1) <= tolerance);
                    }
                }
        }
    }
}

TEST_CASE("end to end: tracks of one take at different rates each use their own measured rate", "[e2e]") {
    // Two devices in one recording (smd-record writes the mean rate for the take and each track's own
    // measured_rate_hz): each track's sensitivity α must follow its own rate, not the take's mean.
    std::vector<std::pair<std::string, double>> steps;
    for (const char* n : {"Idle", "Kick", "Idle", "Punch", "Walk", "Idle"})
        steps.emplace_back(n, duration_for(n, 60.0, 2.0));
    smd::Take take;
    std::vector<std::vector<SynthesizedAction>> placed(2);
    for (const double rate : {60.0, 250.0}) {
        const std::size_t k = take.tracks.size();
        std::vector<SynthesizedAction> where;
        smd::Take one = synthesize_script(one_track(rate, steps), library(), {}, &where);
        smd::Track track = std::move(one.tracks.front());
        track.id = "prop-" + std::to_string(k);
        track.extra_json = "{\"measured_rate_hz\":" + std::to_string(rate) + "}";
        take.tracks.push_back(std::move(track));
        for (SynthesizedAction& a : where)
            a.track = k;
        placed[k] = std::move(where);
    }
    take.rate_hz = (60.0 + 250.0) / 2.0;
    CHECK(smd::track_rate_hz(take, take.tracks[0]) == 60.0);
    CHECK(smd::track_rate_hz(take, take.tracks[1]) == 250.0);
    const smd::ActionList list = recognize(take, library(), per_sample_tokens());
    check_recognized(list.tracks[0], expected_of(placed[0], 0), 60.0);
    check_recognized(list.tracks[1], expected_of(placed[1], 1), 250.0);
    // At the take's mean rate instead, the 250 Hz track's α is too small by 0.62× and its strokes
    // split into more tokens (the global parse may still read the same actions from them).
    smd::recognition::RecognizeOptions with_tokens = per_sample_tokens();
    with_tokens.record_tokens = true;
    const std::size_t own = recognize(take, library(), with_tokens).tracks[1].token_stream.size();
    take.tracks[1].extra_json.clear();
    CHECK(recognize(take, library(), with_tokens).tracks[1].token_stream.size() > own);
}

TEST_CASE("end to end: the thesis's main example (Fig. 4.7) is recognized in order", "[e2e]") {
    // tests/data/scripts/story.script.json, track "hero": Idle, Side Walk (Left), Idle, Walk, Idle, Jump,
    // Idle, Walk, Idle, Stomp — the sequence of Fig. 4.7. Track "witch" adds two Idles in a row (one
    // Idle segment) and Walk Back directly followed by Greet.
    const Script story = parse_script(smd::read_text(SMD_TEST_DATA_DIR "/scripts/story.script.json"), "story");
    const std::vector<std::string> fig_4_7{"Idle", "Side Walk Left", "Idle", "Walk", "Idle",
                                           "Jump", "Idle",           "Walk", "Idle", "Stomp"};
    const std::vector<std::string> witch{"Idle", "Raise Arms", "Idle", "Walk Back", "Greet"};
    for (const bool human : {false, true}) {
        for (const std::uint64_t seed : {1u, 2u, 3u}) {
            INFO("human " << human << ", seed " << seed);
            SynthParams params;
            params.human = human;
            params.seed = seed;
            std::vector<SynthesizedAction> placed;
            const smd::Take take = synthesize_script(story, library(), params, &placed);
            const smd::ActionList got = recognize(take, library(), per_sample_tokens());
            REQUIRE(got.tracks.size() == 2);
            CHECK(got.tracks[0].id == "hero");
            CHECK(names_of(got.tracks[0]) == names_of(fig_4_7));
            check_recognized(got.tracks[0], expected_of(placed, 0), take.rate_hz);
            CHECK(got.tracks[1].id == "witch");
            CHECK(names_of(got.tracks[1]) == names_of(witch));
            check_recognized(got.tracks[1], expected_of(placed, 1), take.rate_hz);
        }
    }
}
