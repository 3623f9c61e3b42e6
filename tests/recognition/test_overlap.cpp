// Overlap checks (thesis §4.2.4: intersection by product automata, reverted to a regular expression by
// state elimination) and looping actions (§4.5: the union of a pattern's cyclic shifts). The thesis's
// example T_Z* T_Y+ T_X* ∩ T_Z* T_Y+ = T_Z* T_Y+, each kind of finding, to_regex round trips on random
// patterns and its printed text on fixed ones, state elimination's term constructors (ast.hpp),
// loop_closure against brute force, and the default library's documented overlaps
// (data/actions/TRANSCRIPTION.md, "Known overlaps") with the time for all its pairs.
#include "ast.hpp"

#include <smd/io.hpp>
#include <smd/recognition/automaton_ops.hpp>
#include <smd/recognition/overlap.hpp>
#include <smd/recognition/pattern.hpp>

#include <catch2/catch.hpp>

#include <cstddef>
#include <random>
#include <set>
#include <string>
#include <tuple>
#include <vector>

using namespace smd::recognition;

namespace {

Dfa compile(const std::string& text) { return Pattern::compile(text, "test").dfa(); }

smd::Library library_of(const std::vector<std::pair<std::string, std::string>>& actions) {
    smd::Library lib;
    for (const auto& [name, pattern] : actions) {
        smd::ActionSpec a;
        a.name = name;
        a.pattern = pattern;
        lib.actions.push_back(a);
    }
    return lib;
}

// A random pattern over a few tokens (always non-empty text).
std::string random_pattern(std::mt19937_64& rng, const std::vector<std::string>& alphabet, int depth) {
    std::uniform_int_distribution<int> pick(0, depth <= 0 ? 0 : 5);
    std::uniform_int_distribution<std::size_t> tok(0, alphabet.size() - 1);
    switch (pick(rng)) {
    case 0: return alphabet[tok(rng)];
    case 1: return random_pattern(rng, alphabet, depth - 1) + " " + random_pattern(rng, alphabet, depth - 1);
    case 2: return "(" + random_pattern(rng, alphabet, depth - 1) + "|" + random_pattern(rng, alphabet, depth - 1) + ")";
    case 3: return "(" + random_pattern(rng, alphabet, depth - 1) + ")*";
    case 4: return "(" + random_pattern(rng, alphabet, depth - 1) + ")+";
    default: return "(" + random_pattern(rng, alphabet, depth - 1) + ")?";
    }
}

// Every word over `tokens` of length ≤ max_length.
std::vector<std::vector<Token>> all_words(const std::vector<Token>& tokens, std::size_t max_length) {
    std::vector<std::vector<Token>> out{{}};
    std::size_t begin = 0;
    for (std::size_t len = 1; len <= max_length; ++len) {
        const std::size_t end = out.size();
        for (std::size_t i = begin; i < end; ++i)
            for (const Token t : tokens) {
                std::vector<Token> w = out[i];
                w.push_back(t);
                out.push_back(std::move(w));
            }
        begin = end;
    }
    return out;
}

OverlapOptions no_prefixes() {
    OverlapOptions options;
    options.prefixes = false;
    return options;
}

void check_round_trip(const Dfa& d) {
    const std::optional<std::string> regex = to_regex(d, 100000);
    REQUIRE(regex.has_value());
    if (d.empty()) {
        CHECK(*regex == "");
        return;
    }
    if (*regex == "ε") {
        CHECK(d.matches({}));
        CHECK(d.minimized().state_count() <= 2);
        return;
    }
    INFO("regex: " << *regex);
    CHECK(Pattern::compile(*regex, "round trip").dfa().equivalent(d));
}

} // namespace

TEST_CASE("overlap: the thesis's example reverts to T_Z* T_Y+", "[overlap]") {
    const Dfa r1 = compile("T_Z* T_Y+ T_X*");
    const Dfa r2 = compile("T_Z* T_Y+");
    // §4.2.4 literally: (D1ᶜ ∪ D2ᶜ)ᶜ, then state elimination.
    const Dfa both = r1.complement().unite(r2.complement()).complement();
    CHECK(both.equivalent(r1.intersect(r2)));
    const std::optional<std::string> regex = to_regex(both);
    REQUIRE(regex.has_value());
    INFO("regex: " << *regex);
    CHECK(Pattern::compile(*regex, "R").dfa().equivalent(r2));
    CHECK(regex->size() <= 2 * std::string("T_Z* T_Y+").size());
    CHECK(*regex == "T_Z* T_Y+"); // what this implementation prints today (the thesis's own answer)
    WARN("T_Z* T_Y+ T_X* ∩ T_Z* T_Y+ = " << *regex);

    const auto findings = check_library(library_of({{"R1", "T_Z* T_Y+ T_X*"}, {"R2", "T_Z* T_Y+"}}));
    REQUIRE(!findings.empty());
    CHECK(findings[0].kind == Finding::Kind::subset);
    CHECK(findings[0].a == "R2");
    CHECK(findings[0].b == "R1");
    CHECK(format_tokens(findings[0].witness) == "T_Y");
    CHECK(Pattern::compile(findings[0].intersection_regex, "R").dfa().equivalent(r2));
}

TEST_CASE("overlap: subset, equal, intersect, prefix and disjoint pairs", "[overlap]") {
    SECTION("subset") {
        const auto f = check_library(library_of({{"Long", "T_Z+"}, {"Two", "T_Z T_Z"}}), no_prefixes());
        REQUIRE(f.size() == 1);
        CHECK(f[0].kind == Finding::Kind::subset);
        CHECK(f[0].a == "Two");
        CHECK(f[0].b == "Long");
        CHECK(format_tokens(f[0].witness) == "T_Z T_Z");
        CHECK(f[0].intersection_regex == "T_Z T_Z");
    }
    SECTION("equal") {
        const auto f = check_library(library_of({{"A", "T_Z+"}, {"B", "T_Z T_Z*"}}), no_prefixes());
        REQUIRE(f.size() == 1);
        CHECK(f[0].kind == Finding::Kind::equal);
        CHECK(format_tokens(f[0].witness) == "T_Z");
        CHECK(f[0].intersection_regex == "T_Z+");
    }
    SECTION("intersect") {
        const auto f = check_library(library_of({{"A", "T_Z T_Y?"}, {"B", "T_Z T_X?"}}), no_prefixes());
        REQUIRE(f.size() == 1);
        CHECK(f[0].kind == Finding::Kind::intersect);
        CHECK(format_tokens(f[0].witness) == "T_Z");
        CHECK(f[0].intersection_regex == "T_Z");
    }
    SECTION("prefix") {
        const auto f = check_library(library_of({{"Stomp", "T_Y T_N_Y"}, {"Jump", "T_Y T_N_Y T_Y_Z"}}));
        REQUIRE(f.size() == 1);
        CHECK(f[0].kind == Finding::Kind::prefix);
        CHECK(f[0].a == "Stomp");
        CHECK(f[0].b == "Jump");
        CHECK(format_tokens(f[0].witness) == "T_Y T_N_Y");
        CHECK(format_tokens(f[0].continuation) == "T_Y_Z");
        CHECK(f[0].intersection_regex == "T_Y T_N_Y");
        const std::string text = format_report(f);
        CHECK(text.find("prefix: a word of 'Stomp' is a proper prefix of a word of 'Jump': T_Y T_N_Y, then T_Y_Z") !=
              std::string::npos);
        const std::string json = format_report_json(f);
        CHECK(json.find("\"clean\": false") != std::string::npos);
        CHECK(json.find("\"continuation\": [\n        \"T_Y_Z\"") != std::string::npos);
    }
    SECTION("disjoint") {
        const auto f = check_library(library_of({{"A", "T_X+"}, {"B", "T_Y+"}}));
        CHECK(f.empty());
        CHECK(format_report(f) == "No overlaps.\n");
        CHECK(format_report_json(f).find("\"clean\": true") != std::string::npos);
    }
    SECTION("only the empty word in common is no overlap") {
        CHECK(check_library(library_of({{"A", "T_X*"}, {"B", "T_Y*"}})).empty());
    }
    SECTION("an over-long intersection keeps its witness") {
        OverlapOptions options;
        options.max_regex_length = 5;
        options.prefixes = false;
        const auto f = check_library(library_of({{"A", "(T_X|T_Y)+ T_Z"}, {"B", "T_X+ (T_Z|T_Y)"}}), options);
        REQUIRE(f.size() == 1);
        CHECK(f[0].regex_too_long);
        CHECK(format_tokens(f[0].witness) == "T_X T_Z");
        CHECK(format_report(f).find("(too long)") != std::string::npos);
        CHECK(format_report_json(f).find("\"intersection\": null") != std::string::npos);
    }
}

TEST_CASE("overlap: interaction roles and looping actions", "[overlap]") {
    smd::Library lib = library_of({{"Greet", "T_X T_N_X"}, {"Wave", "T_X T_N_X T_X"}, {"Bow", "T_N_Y T_Y"}});
    smd::InteractionSpec meet;
    meet.name = "Meet";
    meet.roles = {{"Greet", "T_X T_N_X", {}, {}}, {"Greet", "T_X T_N_X", {}, {}}};
    lib.interactions.push_back(meet);
    const auto f = check_library(lib);
    // The roles are neither compared with Greet (the action they perform) nor with each other; each is a
    // prefix of Wave, like Greet.
    std::set<std::tuple<Finding::Kind, std::string, std::string>> got;
    for (const Finding& x : f) got.insert({x.kind, x.a, x.b});
    const std::set<std::tuple<Finding::Kind, std::string, std::string>> expected{
        {Finding::Kind::prefix, "Greet", "Wave"},
        {Finding::Kind::prefix, "Meet/role 0", "Wave"},
        {Finding::Kind::prefix, "Meet/role 1", "Wave"}};
    CHECK(got == expected);

    smd::Library looping = library_of({{"Circle", "T_X T_Y T_Z"}, {"Shifted", "T_Z T_X T_Y"}});
    CHECK(check_library(looping, no_prefixes()).empty());
    looping.actions[0].loop = true;
    const auto l = check_library(looping, no_prefixes());
    REQUIRE(l.size() == 1);
    CHECK(l[0].kind == Finding::Kind::subset);
    CHECK(l[0].a == "Shifted");
    CHECK(l[0].b == "Circle");
}

TEST_CASE("overlap: loop_closure accepts exactly the cyclic shifts (brute force)", "[overlap]") {
    std::mt19937_64 rng(4242);
    const std::vector<std::string> names{"T_X", "T_Y", "T_Z"};
    const std::vector<Token> tokens{*token_from_name("T_X"), *token_from_name("T_Y"), *token_from_name("T_Z"), kStill};
    const auto words = all_words(tokens, 6);
    for (int round = 0; round < 40; ++round) {
        const std::string pattern = random_pattern(rng, names, 3);
        INFO("pattern: " << pattern);
        const Dfa d = compile(pattern);
        const Dfa closed = loop_closure(d);
        CHECK(d.subset_of(closed));
        for (const auto& w : words) {
            bool expected = false;
            for (std::size_t r = 0; r <= w.size() && !expected; ++r) {
                std::vector<Token> rotated(w.begin() + static_cast<std::ptrdiff_t>(r), w.end());
                rotated.insert(rotated.end(), w.begin(), w.begin() + static_cast<std::ptrdiff_t>(r));
                expected = d.matches(rotated);
            }
            if (closed.matches(w) != expected) {
                FAIL_CHECK("word " << format_tokens(w) << ": closure " << closed.matches(w));
                break;
            }
        }
    }
    // The closure of a cycle: all three rotations and nothing else of length 3.
    const Dfa walk = loop_closure(compile("T_Z T_X_Z T_N_X_Z"));
    CHECK(walk.equivalent(compile("T_Z T_X_Z T_N_X_Z|T_X_Z T_N_X_Z T_Z|T_N_X_Z T_Z T_X_Z")));
}

TEST_CASE("overlap: to_regex round-trips random languages", "[overlap]") {
    std::mt19937_64 rng(2024);
    const std::vector<std::vector<std::string>> alphabets{
        {"T_X", "T_Y"}, {"T_X", "T_Y", "T_Z"}, {"T_Z", "T_N_Z", "R_X", "T_STILL"}};
    for (int round = 0; round < 100; ++round) {
        const auto& alphabet = alphabets[static_cast<std::size_t>(round) % alphabets.size()];
        const std::string p = random_pattern(rng, alphabet, 4);
        const std::string q = random_pattern(rng, alphabet, 4);
        INFO("patterns: " << p << " / " << q);
        const Dfa a = compile(p);
        const Dfa b = compile(q);
        check_round_trip(a);
        check_round_trip(a.intersect(b));
        check_round_trip(a.unite(b));
        check_round_trip(a.intersect(b.complement())); // may be ∅
        check_round_trip(proper_prefixes(a));
        check_round_trip(without_empty_word(a));
    }
    check_round_trip(Dfa{});
    check_round_trip(compile("T_X*").intersect(compile("T_Y*")));
    CHECK(to_regex(compile("T_X*").intersect(compile("T_Y*"))) == "ε");
    CHECK(to_regex(Dfa{}) == "");
}

TEST_CASE("overlap: to_regex prints what the overlap reports have always shown", "[overlap]") {
    const std::vector<std::pair<Dfa, std::string>> cases{
        {compile("T_X T_X*"), "T_X+"},
        {compile("(T_X T_Y)* T_X T_Y"), "(T_X T_Y)+"},
        {compile("T_X T_Y (T_X T_Y)*"), "(T_X T_Y)+"},
        {compile("T_X?"), "T_X?"},
        {compile("T_X|T_Y|T_X T_Y"), "T_Y|T_X T_Y?"},
        {compile("(T_X|T_Y?)*"), "(T_Y|T_X)*"},
        {compile("T_X* T_Y?"), "T_X* T_Y?"},
        {compile("(T_X T_Y|T_Z)* T_X"), "T_Z* T_X (T_Y T_Z* T_X)*"},
        {compile("T_X+|T_Y+"), "T_Y+|T_X+"},
        {compile("(T_X|T_Y)* T_X (T_X|T_Y)"), "T_Y* T_X ((T_Y|T_X+ T_Y) (T_X|T_Y+ T_X))* (T_X+|T_Y|T_X+ T_Y)"},
        {compile("T_X* T_Y* T_X*"), "T_X* (T_Y+ T_X*)?"},
        {compile("(T_X T_Y?)+"), "T_X (T_X|T_Y T_X)* T_Y?"},
        {compile("T_Z (T_X|T_Y)? T_Z"), "T_Z (T_Z|(T_Y|T_X) T_Z)"},
        {compile("(T_X+|T_Y+) T_Z?"), "T_Y+|T_X+|T_Y+ T_Z|T_X+ T_Z"},
        {compile("(T_X|T_Y)+ T_Z").intersect(compile("T_X+ (T_Z|T_Y)")), "T_X+ T_Z"},
        {proper_prefixes(compile("T_Y T_N_Y T_Y_Z")), "(T_Y T_N_Y?)?"},
        {proper_prefixes(compile("(T_X T_Y)+ T_Z")), "(T_X T_Y)* T_X?"},
        {without_empty_word(compile("(T_X|T_Y T_Z)*")), "(T_X|T_Y T_Z)+"},
        {loop_closure(compile("T_Z T_X_Z T_N_X_Z")), "T_N_X_Z T_Z T_X_Z|T_Z T_X_Z T_N_X_Z|T_X_Z T_N_X_Z T_Z"},
        {loop_closure(compile("T_X T_Y+")), "(T_Y+ T_X|T_X T_Y) T_Y*"},
        {compile("(T_X|T_Y)+").intersect(compile("T_X*").complement()), "T_X* T_Y (T_Y|T_X)*"},
        {compile("T_X T_Y").unite(compile("T_Y T_X")), "T_Y T_X|T_X T_Y"}};
    for (const auto& [dfa, text] : cases) CHECK(to_regex(dfa) == text);
    // The length bound counts the printed characters, ε's two bytes included.
    const Dfa only_empty = compile("T_X*").intersect(compile("T_Y*"));
    CHECK(to_regex(only_empty, 1) == std::nullopt);
    CHECK(to_regex(only_empty, 2) == "ε");
    CHECK(to_regex(compile("(T_X|T_Y)+ T_Z").intersect(compile("T_X+ (T_Z|T_Y)")), 5) == std::nullopt);
}

TEST_CASE("overlap: state elimination's terms simplify as they are built", "[overlap]") {
    using detail::Node;
    using detail::Term;
    const Node x = Node::literal(*token_from_name("T_X"));
    const Node y = Node::literal(*token_from_name("T_Y"));
    const Node eps = Node::epsilon();
    const auto text = [](const Term& term) { return term ? detail::to_text(*term) : std::string("∅"); };
    const Node x_star = detail::star_term(x);
    const Term x_plus = detail::concat_terms({x, x_star});

    CHECK(detail::to_text(eps) == "ε");
    CHECK(text(x_plus) == "T_X+");
    CHECK(text(detail::concat_terms({x_star, x})) == "T_X+");
    CHECK(text(detail::concat_terms({x_star, x_star})) == "T_X*");
    CHECK(text(detail::concat_terms({x_plus, x_star})) == "T_X+");
    CHECK(text(detail::concat_terms({x_star, x_plus})) == "T_X+");
    CHECK(text(detail::concat_terms({x, y, detail::star_term(detail::concat_terms({x, y}))})) == "(T_X T_Y)+");
    CHECK(text(detail::concat_terms({eps, x, eps})) == "T_X");
    CHECK(text(detail::concat_terms({eps, eps})) == "ε");
    CHECK(text(detail::concat_terms({x, std::nullopt})) == "∅");

    CHECK(text(detail::alternate_terms({x, x})) == "T_X");
    CHECK(text(detail::alternate_terms({x, x_star})) == "T_X*");
    CHECK(text(detail::alternate_terms({x_plus, x_star})) == "T_X*");
    CHECK(text(detail::alternate_terms({eps, x})) == "T_X?");
    CHECK(text(detail::alternate_terms({eps, x, detail::concat_terms({x, y})})) == "(T_X|T_X T_Y)?");
    CHECK(text(detail::alternate_terms({eps, x_plus})) == "T_X*");
    CHECK(text(detail::alternate_terms({eps, x_star, y})) == "T_X*|T_Y");
    CHECK(text(detail::alternate_terms({std::nullopt, eps})) == "ε");
    CHECK(text(detail::alternate_terms({std::nullopt, std::nullopt})) == "∅");

    CHECK(text(detail::star_term(std::nullopt)) == "ε");
    CHECK(text(detail::star_term(eps)) == "ε");
    CHECK(text(detail::star_term(x_plus)) == "T_X*");
    CHECK(text(detail::star_term(x_star)) == "T_X*");
    CHECK(text(detail::star_term(detail::alternate_terms({eps, x, y}))) == "(T_X|T_Y)*");
}

TEST_CASE("overlap: the default library has only the documented prefix relations", "[overlap]") {
    const smd::Library lib = smd::read_library(SMD_TEST_DATA_DIR "/../../data/actions/default.library.json");
    REQUIRE(lib.actions.size() == 28);
    // Its speed is measured by BM_CheckAllPairs30 (tests/bench/bench_learn.cpp), not here: a wall-clock
    // bound fails under the sanitizers and on a loaded machine.
    OverlapOptions actions_only;
    actions_only.roles = false;
    const std::vector<Finding> findings = check_library(lib, actions_only);

    std::set<std::tuple<std::string, std::string, std::string>> got;
    for (const Finding& f : findings) {
        INFO(format_report({f}));
        CHECK(f.kind == Finding::Kind::prefix);
        CHECK(!f.regex_too_long);
        got.insert({f.a, f.b, format_tokens(f.witness)});
    }
    const std::set<std::tuple<std::string, std::string, std::string>> expected{
        {"Stomp", "Raise Arms", "T_Y T_N_Y"},
        {"Stomp", "Yell", "T_Y T_N_Y"},
        {"Raise Arms", "Yell", "T_Y T_N_Y T_Y T_N_Y"},
        {"Stomp", "Jump", "T_Y T_N_Y"},
        {"Side Walk Left", "Raise One Arm", "T_X"},
        {"Side Walk Left", "Despair", "T_X"},
        {"Side Walk Right", "Get Angry", "T_N_X"},
        {"Side Walk Right", "Stomp", "T_N_X"},
        {"Side Walk Right", "Crescent Kick", "T_N_X"}};
    CHECK(findings.size() == 9);
    CHECK(got == expected);
    WARN(format_report(findings));

    // With the interactions' roles (§6.5's Kiss and Slap/Slapped): Slapped reads stillness as Idle
    // does (the Contexter gives the interaction priority), and Slap's gesture begins Punch's and
    // the Kiss's; nothing else shares words.
    const std::vector<Finding> with_roles = check_library(lib);
    std::size_t equal = 0;
    for (const Finding& f : with_roles) {
        INFO(format_report({f}));
        if (f.kind == Finding::Kind::prefix) continue;
        ++equal;
        CHECK(((f.a == "Idle" && f.b == "Slap/role 1") || (f.b == "Idle" && f.a == "Slap/role 1")));
    }
    CHECK(equal == 1);
    CHECK(with_roles.size() > findings.size());
}
