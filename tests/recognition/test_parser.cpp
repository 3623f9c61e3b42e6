// The global parse (MatchMode::global, ParseCosts): the optimum against a brute-force reference on
// short random token streams (every segmentation, every word of every action's language up to a
// length, a plain weighted edit distance written from the documented costs), the edit costs' order,
// streaming = batch, bounded buffering and memory, and the Matcher's contracts (exact stays exact,
// unknown stays unknown).
#include <smd/recognition/matcher.hpp>
#include <smd/recognition/pattern.hpp>

#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

using namespace smd::recognition;
using smd::MatchKind;

namespace {

using smd::test::act;
using smd::test::library_of;

struct RunSpec {
    Token token;
    std::size_t events;
};

// Runs of `events` token events each (4 samples an event, back to back, 90 Hz).
std::vector<TokenEvent> events_of(const std::vector<RunSpec>& runs) {
    std::vector<TokenEvent> events;
    std::size_t sample = 0;
    for (const RunSpec& r : runs)
        for (std::size_t k = 0; k < r.events; ++k) {
            TokenEvent e{r.token, sample, sample + 3, static_cast<double>(sample) / 90.0,
                         static_cast<double>(sample + 3) / 90.0};
            events.push_back(e);
            sample += 4;
        }
    return events;
}

std::vector<TokenEvent> events_of(std::string_view text) {
    std::vector<RunSpec> runs;
    for (Token t : parse_tokens(text)) runs.push_back({t, 1});
    return events_of(runs);
}

std::vector<std::string> names(const std::vector<MatchedSegment>& segments) {
    std::vector<std::string> out;
    for (const auto& s : segments) out.push_back(s.segment.action);
    return out;
}

using Names = std::vector<std::string>;

// --- The reference, from ParseCosts' documentation alone -----------------------------------------

double angle(Token a, Token b) {
    const auto sa = signs_of(a), sb = signs_of(b);
    double dot = 0, na = 0, nb = 0;
    for (int i = 0; i < 3; ++i) {
        dot += sa[static_cast<std::size_t>(i)] * sb[static_cast<std::size_t>(i)];
        na += sa[static_cast<std::size_t>(i)] * sa[static_cast<std::size_t>(i)];
        nb += sb[static_cast<std::size_t>(i)] * sb[static_cast<std::size_t>(i)];
    }
    return std::acos(std::clamp(dot / std::sqrt(na * nb), -1.0, 1.0));
}

double substitution(Token input, Token pattern, const ParseCosts& c) {
    if (kind_of(input) != kind_of(pattern)) return c.kind;
    return c.direction * (1.0 - std::cos(angle(input, pattern)));
}

double insertion(const std::vector<RunSpec>& runs, std::size_t j, const ParseCosts& c) {
    const Token t = runs[j].token;
    const Token before = j > 0 ? runs[j - 1].token : kStill;
    const Token after = j + 1 < runs.size() ? runs[j + 1].token : kStill;
    double base = c.insertion;
    if (before != kStill && after != kStill && before != after && kind_of(before) == kind_of(t) &&
        kind_of(after) == kind_of(t) &&
        angle(before, t) + angle(t, after) <= angle(before, after) + 10.0 * 3.141592653589793 / 180.0)
        base = std::min(base, c.corner);
    return base;
}

// Words of the run-collapsed language: collapsed words of length ≤ max_length of the raw words up to
// max_length + 2 (enough for the small patterns generated here).
std::set<std::vector<Token>> collapsed_words(const Dfa& dfa, std::size_t max_length, const std::vector<Token>& alphabet) {
    std::set<std::vector<Token>> out;
    std::vector<std::pair<Dfa::State, std::vector<Token>>> frontier{{dfa.start(), {}}};
    for (std::size_t length = 0; length <= max_length + 2 && !frontier.empty(); ++length) {
        std::vector<std::pair<Dfa::State, std::vector<Token>>> next;
        for (const auto& [state, word] : frontier) {
            if (dfa.accepting(state) && !word.empty()) {
                // Every way of merging adjacent equal tokens (one run read as several repeats).
                std::vector<std::size_t> joints;
                for (std::size_t i = 1; i < word.size(); ++i)
                    if (word[i] == word[i - 1]) joints.push_back(i);
                for (std::size_t mask = 0; mask < (std::size_t{1} << joints.size()); ++mask) {
                    std::vector<Token> c;
                    for (std::size_t i = 0; i < word.size(); ++i) {
                        const auto j = std::find(joints.begin(), joints.end(), i);
                        if (j != joints.end() && (mask >> static_cast<std::size_t>(j - joints.begin())) & 1U) continue;
                        c.push_back(word[i]);
                    }
                    if (c.size() <= max_length) out.insert(c);
                }
            }
            for (Token t : alphabet) {
                const Dfa::State s = dfa.next(state, t);
                if (dfa.is_dead(s)) continue;
                std::vector<Token> w = word;
                w.push_back(t);
                next.emplace_back(s, std::move(w));
            }
        }
        frontier = std::move(next);
    }
    return out;
}

// Weighted edit distance of runs [a, b) to a word; motion = the action reads motion tokens.
double edit_distance(const std::vector<RunSpec>& runs, std::size_t a, std::size_t b, const std::vector<Token>& word,
                     bool motion, const ParseCosts& c) {
    constexpr double inf = std::numeric_limits<double>::infinity();
    const std::size_t n = b - a, m = word.size();
    std::vector<std::vector<double>> d(n + 1, std::vector<double>(m + 1, inf));
    d[0][0] = 0;
    for (std::size_t i = 0; i <= n; ++i)
        for (std::size_t k = 0; k <= m; ++k) {
            if (i == 0 && k == 0) continue;
            double best = inf;
            // A segment's first run is read by the pattern; later runs may be inserted.
            if (i > 1 && motion && runs[a + i - 1].token != kStill)
                best = std::min(best, d[i - 1][k] + insertion(runs, a + i - 1, c));
            if (k > 0 && word[k - 1] != kStill) best = std::min(best, d[i][k - 1] + c.deletion);
            if (i > 0 && k > 0) {
                const Token t = runs[a + i - 1].token, u = word[k - 1];
                if (t == u)
                    best = std::min(best, d[i - 1][k - 1]);
                else if (t != kStill && u != kStill)
                    best = std::min(best, d[i - 1][k - 1] + substitution(t, u, c));
            }
            d[i][k] = best;
        }
    return d[n][m];
}

double reference_optimum(const smd::Library& library, const std::vector<RunSpec>& runs, const ParseCosts& c,
                         const std::vector<Token>& alphabet) {
    constexpr double inf = std::numeric_limits<double>::infinity();
    struct Lang {
        std::set<std::vector<Token>> words;
        bool motion = false;
    };
    std::vector<Lang> langs;
    for (const smd::ActionSpec& spec : library.actions) {
        Lang l;
        l.words = collapsed_words(Pattern::compile(spec.pattern, spec.name).dfa(), runs.size() + 3, alphabet);
        for (const auto& w : l.words)
            for (Token t : w) l.motion = l.motion || t != kStill;
        langs.push_back(std::move(l));
    }
    std::vector<double> best(runs.size() + 1, inf);
    best[0] = 0;
    for (std::size_t j = 1; j <= runs.size(); ++j)
        for (std::size_t i = 0; i < j; ++i) {
            if (best[i] == inf) continue;
            bool all_motion = true;
            double unknown = c.unknown_segment;
            for (std::size_t r = i; r < j; ++r) {
                all_motion = all_motion && runs[r].token != kStill;
                unknown += c.unknown_run;
            }
            if (all_motion) best[j] = std::min(best[j], best[i] + unknown);
            for (const Lang& l : langs)
                for (const auto& w : l.words) {
                    const double e = edit_distance(runs, i, j, w, l.motion, c);
                    if (e < inf) best[j] = std::min(best[j], best[i] + (l.motion ? c.action : 0.0) + e);
                }
        }
    return best[runs.size()];
}

// The total cost of a parse, from its segments (distance and the documented per-segment costs).
double parse_cost(const std::vector<MatchedSegment>& segments, const ParseCosts& c) {
    double total = 0;
    for (const MatchedSegment& s : segments) {
        if (s.segment.match == MatchKind::unknown) {
            total += c.unknown_segment + c.unknown_run * static_cast<double>(collapse_runs(s.tokens).size());
            continue;
        }
        bool motion = false;
        for (Token t : s.tokens) motion = motion || t != kStill;
        total += (motion ? c.action : 0.0) + s.segment.distance;
    }
    return total;
}

MatcherParams exhaustive() {
    MatcherParams p;
    p.costs.beam = 1000.0;
    p.costs.max_deletions = 8;
    p.costs.max_lag_runs = 1000000;
    p.costs.max_hypotheses = 1000000;
    p.costs.generality = 0.0;  // the reference counts edits and segments only
    return p;
}

} // namespace

TEST_CASE("parse: the optimum equals a brute-force search on short random token streams", "[parser]") {
    std::mt19937_64 rng(4242);
    const std::vector<Token> alphabet = {parse_tokens("T_X")[0], parse_tokens("T_X_Y")[0], parse_tokens("T_Y")[0],
                                         parse_tokens("T_N_X")[0], parse_tokens("R_X")[0], kStill};
    const std::vector<Token> motion(alphabet.begin(), alphabet.end() - 1);
    std::uniform_int_distribution<std::size_t> pick(0, motion.size() - 1);
    const auto random_pattern = [&] {
        std::string p;
        const std::size_t groups = 1 + rng() % 3;
        for (std::size_t g = 0; g < groups; ++g) {
            const std::string a = token_name(motion[pick(rng)]), b = token_name(motion[pick(rng)]);
            switch (rng() % 4) {
            case 0: p += "(" + a + ")+ "; break;
            case 1: p += "(" + a + ")* "; break;
            case 2: p += "(" + a + " " + b + ")+ "; break;
            default: p += a + " "; break;
            }
        }
        return p;
    };
    int checked = 0;
    for (int trial = 0; trial < 60; ++trial) {
        std::vector<smd::ActionSpec> actions;
        for (int a = 0; a < 3; ++a) {
            std::string p = random_pattern();
            if (p.find(")+") == std::string::npos && p.find("T_") == std::string::npos) p = "T_X";
            actions.push_back(act("A" + std::to_string(a), p));
        }
        actions.push_back(act("Idle", "(T_STILL)+", true));
        const smd::Library library = library_of(actions);
        bool empty = false;
        for (const auto& spec : actions) empty = empty || Pattern::compile(spec.pattern, spec.name).dfa().empty();
        if (empty) continue;
        std::vector<RunSpec> runs;
        const std::size_t n = 1 + rng() % 5;
        std::uniform_int_distribution<std::size_t> any(0, alphabet.size() - 1);
        while (runs.size() < n) {
            const Token t = alphabet[any(rng)];
            if (!runs.empty() && runs.back().token == t) continue;
            runs.push_back({t, 1 + rng() % 3});
        }
        const MatcherParams params = exhaustive();
        const auto segments = match(library, events_of(runs), params);
        std::string text;
        for (const RunSpec& r : runs) text += token_name(r.token) + "x" + std::to_string(r.events) + " ";
        std::string lib;
        for (const auto& a : actions) lib += a.name + "=" + a.pattern + "; ";
        std::string got;
        for (const auto& m : segments)
            got += m.segment.action + "[" + std::to_string(m.segment.distance) + "]{" + format_tokens(m.tokens) + "} ";
        INFO("trial " << trial << ": " << text << "| " << lib << " -> " << got);
        const double want = reference_optimum(library, runs, params.costs, alphabet);
        CHECK(parse_cost(segments, params.costs) == Approx(want).margin(0.002 * static_cast<double>(segments.size() + 1)));
        // Segments cover the stream in order.
        std::size_t covered = 0;
        for (const auto& s : segments) covered += s.tokens.size();
        std::size_t events = 0;
        for (const RunSpec& r : runs) events += r.events;
        CHECK(covered == events);
        ++checked;
    }
    CHECK(checked > 40);
}

TEST_CASE("parse: a neighbouring direction costs less than a perpendicular one, which costs less than the opposite",
          "[parser]") {
    // One action, three readings of its only stroke: the distance is the substitution alone.
    const auto library = library_of({act("Left", "(T_X)+ (T_STILL)+")});
    const auto cost_of = [&](const char* stroke) {
        const auto segments = match(library, events_of(std::string(stroke) + " T_STILL"));
        REQUIRE(segments.size() == 1);
        CHECK(segments[0].segment.match == MatchKind::approximate);
        return segments[0].segment.distance;
    };
    const double neighbour = cost_of("T_X_Y");   // 45°
    const double corner = cost_of("T_X_Y_Z");    // 54.7°
    const double perpendicular = cost_of("T_Y"); // 90°
    CHECK(neighbour == Approx(1.0 - std::cos(3.141592653589793 / 4)).margin(1e-3));
    CHECK(neighbour < corner);
    CHECK(corner < perpendicular);
    CHECK(perpendicular == Approx(1.0).margin(1e-3));
    // The opposite would cost 2 (as much as deleting T_X and inserting T_N_X): more than calling the
    // stroke unknown (1.5 + 0.5), so it is not read as the action.
    const auto opposite = match(library, events_of("T_N_X T_STILL"));
    REQUIRE(opposite.size() == 1);
    CHECK(opposite[0].segment.match == MatchKind::unknown);
}

TEST_CASE("parse: a short corner between two strokes costs little, a detour a full insertion", "[parser]") {
    const auto library = library_of({act("Hook", "(T_Y)+ (T_X)+"), act("Idle", "(T_STILL)+", true)});
    const auto segments = match(library, events_of("T_STILL T_Y T_Y T_Y T_X_Y T_X T_X T_X T_STILL"));
    REQUIRE(names(segments) == Names{"Idle", "Hook", "Idle"});
    // T_X_Y between T_Y and T_X: at most the corner's cost (here the 45° reading of the T_X_Y run as
    // more T_Y or T_X, 0.29, is cheaper still).
    CHECK(segments[1].segment.distance <= ParseCosts{}.corner + 1e-3);
    CHECK(segments[1].segment.distance > 0.0);
    const auto detour = match(library, events_of("T_STILL T_Y T_Y T_N_Z T_X T_X T_STILL"));
    REQUIRE(names(detour) == Names{"Idle", "Hook", "Idle"});
    CHECK(detour[1].segment.distance == Approx(1.0).margin(1e-3));
}

TEST_CASE("parse: one long gesture with an error beats many exact short actions", "[parser]") {
    // Issue: a Duck read as 'unknown, Side Walk Right, Despair, ...' by the greedy longest match.
    const auto library = library_of({act("Long", "(T_Y)+ (T_N_X)+ (T_N_Y)+ (T_X)+ (T_Y)+"), act("Right", "(T_N_X)+"),
                                     act("Down", "(T_N_Y)+"), act("Idle", "(T_STILL)+", true)});
    const auto events = events_of("T_STILL T_Y T_N_X T_N_X T_N_Y T_X_Y T_Y T_STILL");
    CHECK(names(match(library, events)) == Names{"Idle", "Long", "Idle"});
    MatcherParams greedy;
    greedy.mode = MatchMode::greedy;
    CHECK(names(match(library, events, greedy)) != Names{"Idle", "Long", "Idle"});
}

TEST_CASE("parse: exact matches stay exact, and what no action explains stays unknown", "[parser]") {
    const auto library = library_of({act("Walk", "(T_Z T_X_Z T_N_X_Z)+", true), act("Jump", "(T_Y)+ (T_N_Y)+"),
                                     act("Idle", "(T_STILL)+", true)});
    const auto exact = match(library, events_of("T_Z T_X_Z T_N_X_Z T_Z T_X_Z T_N_X_Z T_STILL T_Y T_N_Y T_STILL"));
    REQUIRE(names(exact) == Names{"Walk", "Idle", "Jump", "Idle"});
    for (const auto& s : exact) {
        CHECK(s.segment.match == MatchKind::exact);
        CHECK(s.segment.distance == 0.0);
    }
    const auto unknown = match(library, events_of("T_STILL R_X R_N_Y R_Z R_N_X T_STILL"));
    REQUIRE(names(unknown) == Names{"Idle", kUnknownAction, "Idle"});
    CHECK(unknown[1].segment.match == MatchKind::unknown);
    CHECK(unknown[1].action_index == std::nullopt);
}

TEST_CASE("parse: without Idle in the library stills separate segments and are not emitted", "[parser]") {
    const auto library = library_of({act("Jump", "(T_Y)+ (T_N_Y)+")});
    const auto segments = match(library, events_of("T_Y T_N_Y T_STILL T_STILL T_Y T_N_Y"));
    CHECK(names(segments) == Names{"Jump", "Jump"});
}

TEST_CASE("parse: streaming equals batch, decisions come at pauses, the buffer stays bounded", "[parser]") {
    std::mt19937_64 rng(77);
    const auto library = library_of({act("Walk", "(T_Z T_X_Z T_N_X_Z)+", true), act("Jump", "(T_Y)+ (T_N_Y)+"),
                                     act("Hook", "(T_Y)+ (T_X)+ (T_N_Y)+"), act("Left", "(T_X)+", true),
                                     act("Idle", "(T_STILL)+", true)});
    const std::vector<std::string> words = {"T_Z T_X_Z T_N_X_Z T_Z T_X_Z T_N_X_Z", "T_Y T_N_Y", "T_Y T_X T_N_Y",
                                            "T_X", "T_Y T_X_Y T_X T_N_Y", "T_N_Z T_Y"};
    for (const std::size_t lag : {std::size_t{4}, std::size_t{256}}) {
        MatcherParams params;
        params.costs.max_lag_runs = lag;
        std::string text;
        for (int k = 0; k < 300; ++k) text += words[rng() % words.size()] + (rng() % 3 == 0 ? " " : " T_STILL ");
        const auto events = events_of(text);
        Matcher streaming(library, params);
        std::vector<MatchedSegment> streamed;
        std::size_t most = 0;
        for (const TokenEvent& e : events) {
            streaming.push(e);
            most = std::max(most, streaming.buffered_events());
            for (auto& s : streaming.take_segments()) streamed.push_back(std::move(s));
        }
        streaming.finish();
        for (auto& s : streaming.take_segments()) streamed.push_back(std::move(s));
        INFO("lag " << lag);
        CHECK(streamed == match(library, events, params));
        // Pauses come every few words: the undecided part never holds more than a few words.
        CHECK(most < 80);
        // reset() gives a fresh parser.
        streaming.reset();
        for (const TokenEvent& e : events) streaming.push(e);
        streaming.finish();
        CHECK(streaming.take_segments() == streamed);
    }
}

TEST_CASE("parse: without pauses the forced lag bounds the buffer", "[parser]") {
    const auto library = library_of({act("Jump", "(T_Y)+ (T_N_Y)+"), act("Hook", "(T_Y)+ (T_X)+ (T_N_Y)+")});
    std::string text;
    for (int k = 0; k < 2000; ++k) text += k % 2 ? "T_Y T_N_Y " : "T_Y T_X T_N_Y ";
    MatcherParams params;
    params.costs.max_lag_runs = 16;
    Matcher matcher(library, params);
    std::size_t most = 0, emitted = 0;
    for (const TokenEvent& e : events_of(text)) {
        matcher.push(e);
        most = std::max(most, matcher.buffered_events());
        emitted += matcher.take_segments().size();
    }
    matcher.finish();
    emitted += matcher.take_segments().size();
    CHECK(emitted == 2000);
    CHECK(most <= 2 * 16 + 4);
}

TEST_CASE("parse: bad costs are refused with the field's name", "[parser]") {
    MatcherParams params;
    params.costs.deletion = 0.0;
    CHECK_THROWS_WITH(Matcher(library_of({act("A", "T_X")}), params), Catch::Contains("deletion"));
    params = {};
    params.costs.beam = std::nan("");
    CHECK_THROWS_WITH(Matcher(library_of({act("A", "T_X")}), params), Catch::Contains("beam"));
}

TEST_CASE("parse: of two actions that read a segment equally well, the more specific one wins", "[parser]") {
    // A learned pattern of unions and optional runs accepts a word of a plain action exactly too;
    // the generality cost (log2 of the words of up to 8 runs, 0.005 edits a bit) gives the segment
    // to the plain one, whichever comes first in the library.
    const auto general = act("Loose", "(T_Y|T_X)+ (T_N_Y|T_Y)+ (T_Y|T_N_Y)* (T_X|T_N_Y)*");
    const auto plain = act("Lift", "(T_Y)+ (T_N_Y)+");
    const auto events = events_of("T_STILL T_Y T_N_Y T_STILL");
    for (const auto& library : {library_of({general, plain, act("Idle", "(T_STILL)+", true)}),
                                library_of({plain, general, act("Idle", "(T_STILL)+", true)})}) {
        const auto segments = match(library, events);
        REQUIRE(names(segments) == Names{"Idle", "Lift", "Idle"});
        CHECK(segments[1].segment.match == MatchKind::exact);
        CHECK(segments[1].segment.distance == 0.0);
    }
    // Without it the tie goes to library order.
    MatcherParams flat;
    flat.costs.generality = 0.0;
    CHECK(names(match(library_of({general, plain, act("Idle", "(T_STILL)+", true)}), events, flat)) ==
          Names{"Idle", "Loose", "Idle"});
}
