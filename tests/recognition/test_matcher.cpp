// The Matcher (thesis §4.2.3, Algorithm 1): maximal munch over all actions in parallel with ties by
// library order, resumption after the match, cyclic extension, T_STILL runs as Idle, approximate
// matching and unknown stretches, exact sample ranges and times, streaming = batch, reset, bounded
// buffering, and recovery of random action sequences built from a non-overlapping library.
#include <smd/error.hpp>
#include <smd/recognition/matcher.hpp>
#include <smd/recognition/pattern.hpp>

#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <random>
#include <string>
#include <vector>

using namespace smd::recognition;
using smd::MatchKind;

namespace {

// These tests pin down the thesis's Algorithm 1 (MatchMode::greedy); the global parse (the default)
// is tested in test_parser.cpp.
MatcherParams greedy(MatcherParams params = {}) {
    params.mode = MatchMode::greedy;
    return params;
}

std::vector<MatchedSegment> match_greedy(const smd::Library& library, std::span<const TokenEvent> events,
                                         const MatcherParams& params = {}) {
    return match(library, events, greedy(params));
}

using smd::test::act;
using smd::test::library_of;

// Token i covers 4 + i % 3 samples, back to back from sample 0, at 90 Hz.
std::vector<TokenEvent> events_of(const std::vector<Token>& tokens) {
    std::vector<TokenEvent> events;
    std::size_t sample = 0;
    for (std::size_t i = 0; i < tokens.size(); ++i) {
        const std::size_t count = 4 + i % 3;
        TokenEvent e;
        e.token = tokens[i];
        e.first = sample;
        e.last = sample + count - 1;
        e.t0 = static_cast<double>(e.first) / 90.0;
        e.t1 = static_cast<double>(e.last) / 90.0;
        events.push_back(e);
        sample += count;
    }
    return events;
}

std::vector<TokenEvent> events_of(std::string_view text) { return events_of(parse_tokens(text)); }

std::vector<std::string> names(const std::vector<MatchedSegment>& segments) {
    std::vector<std::string> out;
    for (const auto& s : segments)
        out.push_back(s.segment.action);
    return out;
}

using Names = std::vector<std::string>;

std::string repeat(const std::string& text, int times) {
    std::string out;
    for (int i = 0; i < times; ++i)
        out += text + " ";
    return out;
}

// Segments are in order, disjoint, carry the tokens of the events they cover, and together cover
// every event except dropped stills.
void check_well_formed(const std::vector<MatchedSegment>& segments, const std::vector<TokenEvent>& events,
                       bool stills_dropped) {
    std::size_t e = 0;
    for (const auto& s : segments) {
        while (e < events.size() && events[e].first != s.segment.first) {
            CHECK(events[e].token == kStill);
            CHECK(stills_dropped);
            ++e;
        }
        REQUIRE(e < events.size());
        CHECK(s.segment.t0 == events[e].t0);
        for (const Token t : s.tokens) {
            REQUIRE(e < events.size());
            CHECK(events[e].token == t);
            ++e;
        }
        CHECK(s.segment.last == events[e - 1].last);
        CHECK(s.segment.t1 == events[e - 1].t1);
        CHECK((s.segment.match == MatchKind::unknown) == !s.action_index.has_value());
        if (s.segment.match != MatchKind::approximate) CHECK(s.segment.distance == 0);
    }
    for (; e < events.size(); ++e) {
        CHECK(events[e].token == kStill);
        CHECK(stills_dropped);
    }
}

} // namespace

TEST_CASE("the longest match wins over a shorter one", "[matcher]") {
    for (const bool long_first : {false, true}) {
        std::vector<smd::ActionSpec> actions{act("Short", "T_X"), act("Long", "T_X T_Y")};
        if (long_first) std::swap(actions[0], actions[1]);
        const auto segments = match_greedy(library_of(actions), events_of("T_X T_Y"));
        REQUIRE(segments.size() == 1);
        CHECK(segments[0].segment.action == "Long");
        CHECK(segments[0].segment.match == MatchKind::exact);
        CHECK(segments[0].action_index == (long_first ? 0u : 1u));
    }
}

TEST_CASE("equal-length matches go to the earlier action of the library", "[matcher]") {
    const auto events = events_of("T_X T_X T_X");
    CHECK(names(match_greedy(library_of({act("A", "T_X+"), act("B", "(T_X)+")}), events)) == Names{"A"});
    CHECK(names(match_greedy(library_of({act("B", "(T_X)+"), act("A", "T_X+")}), events)) == Names{"B"});
    // A longer match of a later action still beats an earlier shorter one.
    CHECK(names(match_greedy(library_of({act("A", "T_X T_X"), act("B", "T_X+")}), events)) == Names{"B"});
}

TEST_CASE("matching resumes right after the match, re-reading the lookahead", "[matcher]") {
    const auto library = library_of({act("A", "T_X T_Y (T_Z T_Z)?"), act("B", "T_Z")});
    // After "T_X T_Y" the DFA of A reads T_Z then dies on T_X: the T_Z is re-read as B.
    const auto events = events_of("T_X T_Y T_Z T_X T_Y T_Z T_Z T_Z");
    const auto segments = match_greedy(library, events);
    CHECK(names(segments) == Names{"A", "B", "A", "B"});
    CHECK(segments[0].tokens == parse_tokens("T_X T_Y"));
    CHECK(segments[2].tokens == parse_tokens("T_X T_Y T_Z T_Z"));
    check_well_formed(segments, events, false);
}

TEST_CASE("a cyclic action extends over many cycles and keeps its unfinished last cycle", "[matcher]") {
    const std::string walk = "(T_Z T_X_Z T_N_X_Z)+";
    const std::string cycles = repeat("T_Z T_X_Z T_N_X_Z", 50);
    SECTION("complete cycles") {
        const auto events = events_of(cycles);
        const auto segments = match_greedy(library_of({act("Walk", walk, true)}), events);
        REQUIRE(segments.size() == 1);
        CHECK(segments[0].segment.first == 0);
        CHECK(segments[0].segment.last == events.back().last);
        CHECK(segments[0].tokens.size() == 150);
    }
    SECTION("unfinished last cycle, then stills") {
        const auto events = events_of(cycles + "T_Z T_X_Z T_STILL T_STILL");
        const auto library = library_of({act("Walk", walk, true), act("Idle", "(T_STILL)+", true)});
        const auto segments = match_greedy(library, events);
        REQUIRE(names(segments) == Names{"Walk", "Idle"});
        CHECK(segments[0].tokens.size() == 152);
        CHECK(segments[0].segment.match == MatchKind::exact);
        CHECK(segments[1].segment.first == events[152].first);
    }
    SECTION("unfinished last cycle at the end of the take") {
        const auto events = events_of(cycles + "T_Z");
        const auto segments = match_greedy(library_of({act("Walk", walk, true)}), events);
        REQUIRE(segments.size() == 1);
        CHECK(segments[0].segment.last == events.back().last);
    }
    SECTION("a non-cyclic action does not keep the tail") {
        const auto events = events_of(cycles + "T_Z T_X_Z");
        const auto segments = match_greedy(library_of({act("Walk", walk, false)}), events);
        REQUIRE(names(segments) == Names{"Walk", "Walk"});
        CHECK(segments[0].tokens.size() == 150);
        CHECK(segments[1].segment.match == MatchKind::approximate);
        CHECK(segments[1].segment.distance == 1);
    }
    SECTION("an exact match right after the last full cycle beats the extension") {
        const auto events = events_of(cycles + "T_Z T_X_Z");
        const auto segments = match_greedy(library_of({act("Walk", walk, true), act("Step", "T_Z T_X_Z")}), events);
        REQUIRE(names(segments) == Names{"Walk", "Step"});
        CHECK(segments[0].tokens.size() == 150);
    }
}

TEST_CASE("runs of T_STILL become Idle when the library has it, else separate and vanish", "[matcher]") {
    const auto events = events_of("T_STILL T_STILL T_STILL T_X T_X T_STILL T_X T_STILL T_STILL");
    SECTION("with Idle = (T_STILL)+") {
        const auto segments =
            match_greedy(library_of({act("Side Walk Left", "(T_X)+", true), act("Idle", "(T_STILL)+", true)}), events);
        CHECK(names(segments) == Names{"Idle", "Side Walk Left", "Idle", "Side Walk Left", "Idle"});
        check_well_formed(segments, events, false);
        CHECK(segments[0].tokens.size() == 3);
        CHECK(segments[4].tokens.size() == 2);
    }
    SECTION("without Idle") {
        const auto segments = match_greedy(library_of({act("Side Walk Left", "(T_X)+", true)}), events);
        CHECK(names(segments) == Names{"Side Walk Left", "Side Walk Left"});
        check_well_formed(segments, events, true);
    }
    SECTION("with an Idle whose pattern does not cover still runs") {
        const auto segments =
            match_greedy(library_of({act("Idle", "T_STILL T_Y"), act("Side Walk Left", "(T_X)+", true)}), events);
        CHECK(names(segments) == Names{"Idle", "Side Walk Left", "Idle", "Side Walk Left", "Idle"});
        CHECK(segments[0].action_index == 0u);
        CHECK(segments[0].segment.match == MatchKind::exact);
        CHECK(segments[0].tokens.size() == 3);
    }
    SECTION("a configurable idle name") {
        MatcherParams params;
        params.idle_action = "Rest";
        const auto segments =
            match_greedy(library_of({act("Rest", "T_Y"), act("Side Walk Left", "(T_X)+", true)}), events, params);
        CHECK(names(segments) == Names{"Rest", "Side Walk Left", "Rest", "Side Walk Left", "Rest"});
    }
}

TEST_CASE("a sequence of actions yields exactly the expected segments, ranges and times", "[matcher]") {
    const auto library =
        library_of({act("Walk", "(T_Z T_X_Z T_N_X_Z)+", true), act("Idle", "(T_STILL)+", true),
                    act("Jump", "(T_Y|T_Y_Z)+ T_Z+ (T_N_Y|T_N_Y_Z)+"), act("Stomp", "((T_N_X)*)(T_Y)+(T_N_Y)+"),
                    act("Side Walk Right", "(T_N_X)+", true)});
    struct Expected {
        std::string action;
        std::size_t first_token, token_count;
    };
    auto check = [&](const std::string& text, const std::vector<Expected>& expected) {
        const auto events = events_of(text);
        const auto segments = match_greedy(library, events);
        REQUIRE(segments.size() == expected.size());
        for (std::size_t i = 0; i < expected.size(); ++i) {
            const auto& s = segments[i].segment;
            const auto& e = expected[i];
            INFO("segment " << i);
            CHECK(s.action == e.action);
            CHECK(s.match == MatchKind::exact);
            CHECK(s.first == events[e.first_token].first);
            CHECK(s.last == events[e.first_token + e.token_count - 1].last);
            CHECK(s.t0 == events[e.first_token].t0);
            CHECK(s.t1 == events[e.first_token + e.token_count - 1].t1);
            CHECK(segments[i].tokens.size() == e.token_count);
        }
    };
    // With stills between (thesis Fig. 4.7: Idle between actions).
    check("T_STILL T_STILL T_N_X T_N_X T_STILL T_Z T_X_Z T_N_X_Z T_Z T_X_Z T_N_X_Z T_STILL T_Y_Z T_Z T_Z T_N_Y "
          "T_STILL T_STILL T_N_X T_Y T_N_Y T_STILL",
          {{"Idle", 0, 2},
           {"Side Walk Right", 2, 2},
           {"Idle", 4, 1},
           {"Walk", 5, 6},
           {"Idle", 11, 1},
           {"Jump", 12, 4},
           {"Idle", 16, 2},
           {"Stomp", 18, 3},
           {"Idle", 21, 1}});
    // Without stills: maximal munch gives the T_N_X run to Stomp's optional prefix (longer than Side
    // Walk Right's match), while a T_N_X run followed by something else is Side Walk Right.
    check("T_Z T_X_Z T_N_X_Z T_Y T_Z T_N_Y T_N_X T_N_X T_Y T_N_Y T_N_X T_N_X T_N_X T_Y_Z T_Z T_N_Y_Z",
          {{"Walk", 0, 3}, {"Jump", 3, 3}, {"Stomp", 6, 4}, {"Side Walk Right", 10, 3}, {"Jump", 13, 3}});
    CHECK(events_of("T_X T_Y")[1].first == 4); // the fixture's sample ranges are not trivial
}

TEST_CASE("approximate matching within the edit distance, exact first, otherwise unknown", "[matcher]") {
    const auto library =
        library_of({act("Idle", "(T_STILL)+", true), act("Jump", "(T_Y|T_Y_Z)+ T_Z+ (T_N_Y|T_N_Y_Z)+"),
                    act("Punch", "((T_X_Z)*)(T_N_Z)+(T_Z)+(T_N_Z)+"), act("Side Walk Left", "(T_X)+", true)});
    auto one = [&](const std::string& text, const MatcherParams& params = {}) {
        auto segments = match_greedy(library, events_of("T_STILL " + text + " T_STILL"), params);
        REQUIRE(segments.size() == 3);
        CHECK(segments[0].segment.action == "Idle");
        CHECK(segments[2].segment.action == "Idle");
        return segments[1];
    };
    SECTION("distance 1: substitution, insertion, deletion") {
        for (const char* text : {"T_Y T_Y T_N_X T_N_Y T_N_Y", "T_Y T_Z T_N_X T_N_Y", "T_Y T_Y T_N_Y T_N_Y",
                                 "T_Y T_Y T_Z T_Z T_X_Z T_N_Y"}) {
            INFO(text);
            const auto s = one(text);
            CHECK(s.segment.action == "Jump");
            CHECK(s.segment.match == MatchKind::approximate);
            CHECK(s.segment.distance == 1);
            CHECK(s.tokens == parse_tokens(text));
        }
    }
    SECTION("distance 2") {
        const auto s = one("T_Y T_N_X T_X_Z T_N_Y T_N_Y"); // T_Z → T_N_X, T_X_Z inserted
        CHECK(s.segment.action == "Jump");
        CHECK(s.segment.match == MatchKind::approximate);
        CHECK(s.segment.distance == 2);
    }
    SECTION("runs are collapsed before comparing") {
        const auto s = one("T_Y T_Y T_N_X T_N_X T_N_X T_N_X T_N_Y T_N_Y");
        CHECK(s.segment.action == "Jump");
        CHECK(s.segment.distance == 1);
    }
    SECTION("a pattern without + loops matches runs only after collapsing: distance 0") {
        const auto segments =
            match_greedy(library_of({act("Walk", "(T_Z T_X_Z T_N_X_Z)+", true)}), events_of("T_Z T_Z T_X_Z T_N_X_Z T_N_X_Z"));
        REQUIRE(segments.size() == 1);
        CHECK(segments[0].segment.match == MatchKind::approximate);
        CHECK(segments[0].segment.distance == 0);
        CHECK(segments[0].tokens.size() == 5);
        MatcherParams zero;
        zero.max_distance = 0;
        CHECK(
            match_greedy(library_of({act("Walk", "(T_Z T_X_Z T_N_X_Z)+", true)}), events_of("T_Z T_Z T_X_Z T_N_X_Z"), zero)[0]
                .segment.distance == 0);
    }
    SECTION("beyond the distance: unknown") {
        const auto s = one("T_Y T_N_X T_X_Z T_N_Z T_N_Y");
        CHECK(s.segment.action == "unknown");
        CHECK(s.segment.match == MatchKind::unknown);
        CHECK_FALSE(s.action_index.has_value());
        MatcherParams wide;
        wide.max_distance = 3;
        CHECK(one("T_Y T_N_X T_X_Z T_N_Z T_N_Y", wide).segment.action == "Jump");
        MatcherParams none;
        none.max_distance = -1;
        CHECK(one("T_Y T_Y T_N_X T_N_Y", none).segment.match == MatchKind::unknown);
    }
    SECTION("exact beats approximate") {
        // One substitution from Jump (earlier in the library), exactly Punch.
        const auto s = one("T_N_Z T_Z T_N_Z");
        CHECK(s.segment.action == "Punch");
        CHECK(s.segment.match == MatchKind::exact);
        // Stray tokens before an exact match stay unknown rather than bend the match.
        const auto segments = match_greedy(library, events_of("T_N_Y_Z T_N_Z T_Z T_N_Z"));
        CHECK(names(segments) == Names{"unknown", "Punch"});
        CHECK(segments[1].segment.match == MatchKind::exact);
    }
    SECTION("a lone stray token is not approximately anything") {
        CHECK(one("T_N_Y_Z").segment.match == MatchKind::unknown);
        CHECK(one("T_Y").segment.match == MatchKind::unknown);
    }
    SECTION("an erroneous action directly followed by an exact one") {
        const auto segments = match_greedy(library, events_of("T_Y T_N_X T_N_Y T_N_Z T_Z T_N_Z"));
        REQUIRE(names(segments) == Names{"Jump", "Punch"});
        CHECK(segments[0].segment.match == MatchKind::approximate);
        CHECK(segments[0].segment.distance == 1);
        CHECK(segments[1].segment.match == MatchKind::exact);
    }
}

TEST_CASE("bad patterns throw a located smd::Error", "[matcher]") {
    CHECK_THROWS_AS(Matcher(library_of({act("Walk", "(T_Z T_X_Z")})), smd::Error);
    CHECK_THROWS_WITH(Matcher(library_of({act("Walk", "(T_Z T_BOGUS)+")})), Catch::Contains("Walk"));
}

TEST_CASE("streaming one event at a time equals batch on random token streams", "[matcher]") {
    const auto library =
        library_of({act("Walk", "(T_Z T_X_Z T_N_X_Z)+", true), act("Idle", "(T_STILL)+", true),
                    act("Jump", "(T_Y|T_Y_Z)+ T_Z+ (T_N_Y|T_N_Y_Z)+"), act("Punch", "((T_X_Z)*)(T_N_Z)+(T_Z)+(T_N_Z)+"),
                    act("Side Walk Left", "(T_X)+", true), act("Dismiss", "(T_Z)+(T_N_Z)+(T_Z)+(T_N_Z)+(T_Z)*")});
    const std::vector<Token> letters =
        parse_tokens("T_Z T_X_Z T_N_X_Z T_STILL T_Y T_Y_Z T_N_Y T_N_Z T_X T_X_Z T_N_Y_Z");
    std::mt19937_64 rng(77);
    MatcherParams small; // exercise the caps too
    small.max_gap_tokens = 16;
    small.max_lookahead_tokens = 6;
    for (const MatcherParams& params : {MatcherParams{}, small})
        for (int round = 0; round < 60; ++round) {
            Matcher streaming(library, greedy(params));
            std::vector<Token> tokens(std::uniform_int_distribution<std::size_t>(0, 200)(rng));
            for (Token& t : tokens)
                t = letters[std::uniform_int_distribution<std::size_t>(0, letters.size() - 1)(rng)];
            std::vector<Token> with_runs; // runs, as the Segmenter emits them
            for (const Token t : tokens)
                with_runs.insert(with_runs.end(), std::uniform_int_distribution<std::size_t>(1, 3)(rng), t);
            const auto events = events_of(with_runs);
            const auto batch = match_greedy(library, events, params);
            check_well_formed(batch, events, false);

            if (round % 2 == 0) { // a used Matcher after reset() behaves as a new one
                for (const auto& e : events_of(parse_tokens("T_Z T_X_Z T_Y")))
                    streaming.push(e);
                streaming.reset();
            }
            std::vector<MatchedSegment> streamed;
            for (const auto& e : events) {
                streaming.push(e);
                if (rng() % 4 == 0)
                    for (auto& s : streaming.take_segments())
                        streamed.push_back(std::move(s));
            }
            streaming.finish();
            for (auto& s : streaming.take_segments())
                streamed.push_back(std::move(s));
            REQUIRE(streamed == batch);
        }
}

TEST_CASE("reset() forgets buffered events and untaken segments", "[matcher]") {
    const auto library = library_of({act("Walk", "(T_Z T_X_Z T_N_X_Z)+", true), act("Idle", "(T_STILL)+", true)});
    Matcher matcher(library, greedy());
    for (const auto& e : events_of("T_STILL T_Z T_X_Z T_N_X_Z T_Z"))
        matcher.push(e);
    CHECK(matcher.buffered_events() > 0);
    matcher.reset();
    CHECK(matcher.buffered_events() == 0);
    CHECK(matcher.take_segments().empty());
    matcher.finish();
    CHECK(matcher.take_segments().empty());
    const auto events = events_of("T_Z T_X_Z T_N_X_Z T_STILL");
    for (const auto& e : events)
        matcher.push(e);
    matcher.finish();
    CHECK(matcher.take_segments() == match_greedy(library, events));
}

TEST_CASE("streaming buffers only the undecided segment", "[matcher]") {
    const auto library = library_of({act("Walk", "(T_Z T_X_Z T_N_X_Z)+", true), act("Idle", "(T_STILL)+", true),
                                     act("Jump", "(T_Y|T_Y_Z)+ T_Z+ (T_N_Y|T_N_Y_Z)+")});
    Matcher matcher(library, greedy());
    const auto one_round = events_of("T_Z T_X_Z T_N_X_Z T_Z T_X_Z T_N_X_Z T_STILL T_Y T_Z T_N_Y T_STILL");
    std::size_t most = 0;
    std::size_t segments = 0;
    for (int round = 0; round < 5000; ++round) {
        for (const auto& e : one_round) {
            matcher.push(e);
            most = std::max(most, matcher.buffered_events());
        }
        segments += matcher.take_segments().size();
    }
    CHECK(most <= 8);
    CHECK(segments == 5000 * 4 - 1); // the last Idle waits for the next token or finish()
}

TEST_CASE("random action sequences of a non-overlapping library are recovered", "[matcher][property]") {
    const std::vector<smd::ActionSpec> candidates{
        act("Walk", "(T_Z T_X_Z T_N_X_Z)+", true),
        act("Side Walk Left", "(T_X)+", true),
        act("Side Walk Right", "(T_N_X)+", true),
        act("Stomp", "((T_N_X)*)(T_Y)+(T_N_Y)+"),
        act("Jump", "(T_Y|T_Y_Z)+ T_Z+ (T_N_Y|T_N_Y_Z)+"),
        act("Punch", "((T_X_Z)*)(T_N_Z)+(T_Z)+(T_N_Z)+"),
        act("Raise One Arm", "(T_X)+(T_N_X)+"),
        act("Get Angry", "(T_N_X)+(T_X)+(T_N_X)+"),
        act("Stop", "(T_N_Z)+(T_Z)+(T_Y)+(T_N_Y)+"),
        act("Spin", "(R_Y)+ (R_N_Y)*"),
        act("Nod", "(R_X R_N_X)+", true),
        act("Greet", "(T_Y)+((T_N_X_Y)*)(T_N_X)+(T_X)+((T_X_N_Y)*)(T_N_Y)+"),
    };
    // Keep the actions whose languages are disjoint from every kept one.
    std::vector<smd::ActionSpec> kept;
    std::vector<Dfa> dfas;
    for (const auto& c : candidates) {
        const Dfa dfa = Pattern::compile(c.pattern, c.name).dfa();
        bool disjoint = true;
        for (const Dfa& other : dfas)
            disjoint = disjoint && dfa.intersect(other).empty();
        if (disjoint) {
            kept.push_back(c);
            dfas.push_back(dfa);
        }
    }
    REQUIRE(kept.size() >= 10);
    for (std::size_t i = 0; i < dfas.size(); ++i)
        for (std::size_t j = i + 1; j < dfas.size(); ++j)
            REQUIRE(dfas[i].intersect(dfas[j]).empty());

    std::mt19937_64 rng(4242);
    // A random word of a DFA: a random walk over live successors, stopping at acceptance by chance.
    auto random_word = [&](const Dfa& dfa) {
        for (;;) {
            std::vector<Token> word;
            Dfa::State q = dfa.start();
            while (word.size() < 24) {
                if (dfa.accepting(q) && !word.empty() && rng() % 3 == 0) return word;
                std::vector<Token> options;
                for (int t = 0; t < kTokenCount; ++t)
                    if (dfa.live(dfa.next(q, static_cast<Token>(t)))) options.push_back(static_cast<Token>(t));
                const Token t = options[std::uniform_int_distribution<std::size_t>(0, options.size() - 1)(rng)];
                word.push_back(t);
                q = dfa.next(q, t);
            }
            if (dfa.accepting(q)) return word;
        }
    };

    for (const bool with_idle : {false, true}) {
        auto actions = kept;
        if (with_idle) actions.push_back(act("Idle", "(T_STILL)+", true));
        const auto library = library_of(actions);
        Matcher matcher(library, greedy());
        for (int take = 0; take < 30; ++take) {
            std::vector<Token> tokens;
            std::vector<std::string> expected;
            const std::size_t count = std::uniform_int_distribution<std::size_t>(1, 12)(rng);
            for (std::size_t k = 0; k < count; ++k) {
                const std::size_t stills = std::uniform_int_distribution<std::size_t>(1, 3)(rng);
                tokens.insert(tokens.end(), stills, kStill);
                if (with_idle) expected.push_back("Idle");
                const std::size_t a = std::uniform_int_distribution<std::size_t>(0, kept.size() - 1)(rng);
                const auto word = random_word(dfas[a]);
                tokens.insert(tokens.end(), word.begin(), word.end());
                expected.push_back(kept[a].name);
            }
            const auto events = events_of(tokens);
            matcher.reset();
            for (const auto& e : events)
                matcher.push(e);
            matcher.finish();
            const auto segments = matcher.take_segments();
            INFO("tokens " << format_tokens(tokens));
            CHECK(names(segments) == expected);
            for (const auto& s : segments)
                CHECK(s.segment.match == MatchKind::exact);
            check_well_formed(segments, events, !with_idle);
        }
    }
}

TEST_CASE("the lookahead past the last accepted end is bounded, long cyclic matches are not", "[matcher]") {
    SECTION("a partial match that never accepts is cut") {
        const auto library = library_of({act("A", "(T_X)+ T_Y")});
        MatcherParams params;
        params.max_lookahead_tokens = 64;
        params.max_gap_tokens = 16;
        Matcher matcher(library, greedy(params));
        std::vector<Token> tokens(1000, parse_tokens("T_X")[0]);
        tokens.push_back(parse_tokens("T_Y")[0]);
        std::size_t most = 0;
        for (const auto& e : events_of(tokens)) {
            matcher.push(e);
            most = std::max(most, matcher.buffered_events());
        }
        matcher.finish();
        const auto segments = matcher.take_segments();
        CHECK(most <= 65);
        REQUIRE(segments.size() >= 2);
        CHECK(segments.back().segment.action == "A");
        CHECK(segments.back().segment.match == MatchKind::exact);
        for (std::size_t i = 0; i + 1 < segments.size(); ++i)
            CHECK(segments[i].segment.match == MatchKind::unknown);
    }
    SECTION("a cyclic match keeps accepting") {
        MatcherParams params;
        params.max_lookahead_tokens = 4;
        const auto events = events_of(repeat("T_Z T_X_Z T_N_X_Z", 1000));
        const auto segments = match_greedy(library_of({act("Walk", "(T_Z T_X_Z T_N_X_Z)+", true)}), events, params);
        REQUIRE(segments.size() == 1);
        CHECK(segments[0].tokens.size() == 3000);
    }
}

TEST_CASE("matcher: a looping action is recognized from any cyclic shift (4.5)", "[matcher][loop]") {
    smd::ActionSpec circle = act("Circle", "T_X T_Y T_N_X T_N_Y");
    smd::Library plain = library_of({circle, act("Idle", "(T_STILL)+", true)});
    smd::Library looping = plain;
    looping.actions[0].loop = true;
    MatcherParams exact_only = greedy();
    exact_only.max_distance = -1;
    for (const char* shifted : {"T_X T_Y T_N_X T_N_Y", "T_Y T_N_X T_N_Y T_X", "T_N_X T_N_Y T_X T_Y",
                                "T_N_Y T_X T_Y T_N_X"}) {
        INFO(shifted);
        const auto events = events_of(std::string(shifted) + " T_STILL");
        const auto with_loop = match_greedy(looping, events, exact_only);
        REQUIRE(names(with_loop) == std::vector<std::string>{"Circle", "Idle"});
        CHECK(with_loop[0].segment.match == MatchKind::exact);
        CHECK(with_loop[0].tokens.size() == 4);
    }
    // Without "loop" only the written start works.
    CHECK(names(match_greedy(plain, events_of("T_Y T_N_X T_N_Y T_X T_STILL"), exact_only)) ==
          std::vector<std::string>{"unknown", "Idle"});
    // A shift is not a reordering: a word that is no rotation stays unmatched.
    CHECK(names(match_greedy(looping, events_of("T_Y T_X T_N_X T_N_Y T_STILL"), exact_only)) ==
          std::vector<std::string>{"unknown", "Idle"});
}
