// Approximate matching (thesis §4.2.3): edit distance from a token word to an action's language by
// dynamic programming over DFA states, checked on the thesis's Jump example (substitution, insertion,
// deletion), against the "Levenshtein expression" expansion it generalizes, and against a brute
// force over enumerated words of random short patterns.
#include "approximate.hpp"

#include <smd/recognition/matcher.hpp>
#include <smd/recognition/pattern.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <functional>
#include <random>
#include <string>
#include <vector>

using namespace smd::recognition;

namespace {

Dfa dfa_of(std::string_view text) { return Pattern::compile(text, "Test").dfa(); }

std::optional<int> dist(std::string_view pattern, std::string_view word, int max_distance = 2) {
    return language_edit_distance(dfa_of(pattern), parse_tokens(word), max_distance);
}

int levenshtein(const std::vector<Token>& a, const std::vector<Token>& b) {
    std::vector<int> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j)
        row[j] = static_cast<int>(j);
    for (std::size_t i = 1; i <= a.size(); ++i) {
        int diagonal = row[0];
        row[0] = static_cast<int>(i);
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const int up = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
            diagonal = up;
        }
    }
    return row[b.size()];
}

// Every word over `letters` of length ≤ max_length.
void enumerate(const std::vector<Token>& letters, std::size_t max_length,
               const std::function<void(const std::vector<Token>&)>& visit) {
    std::vector<Token> word;
    std::function<void()> rec = [&] {
        visit(word);
        if (word.size() == max_length) return;
        for (const Token t : letters) {
            word.push_back(t);
            rec();
            word.pop_back();
        }
    };
    rec();
}

std::string random_pattern(std::mt19937_64& rng, int depth) {
    static const char* names[] = {"T_X", "T_Y", "T_Z"};
    std::uniform_int_distribution<int> pick(0, 9);
    const int choice = depth <= 0 ? 0 : pick(rng);
    std::string base;
    if (choice <= 4) {
        base = names[std::uniform_int_distribution<int>(0, 2)(rng)];
    } else if (choice <= 7) {
        base = "(" + random_pattern(rng, depth - 1) + " " + random_pattern(rng, depth - 1) + ")";
    } else {
        base = "(" + random_pattern(rng, depth - 1) + "|" + random_pattern(rng, depth - 1) + ")";
    }
    switch (std::uniform_int_distribution<int>(0, 5)(rng)) {
    case 0: return base + "*";
    case 1: return base + "+";
    case 2: return base + "?";
    default: return base;
    }
}

} // namespace

TEST_CASE("collapse_runs merges consecutive equal tokens only", "[approximate]") {
    CHECK(collapse_runs(parse_tokens("T_X T_X T_Y T_Y T_Y T_X T_STILL T_STILL")) ==
          parse_tokens("T_X T_Y T_X T_STILL"));
    CHECK(collapse_runs(std::vector<Token>{}).empty());
}

TEST_CASE("edit distance to the Jump language: substitution, insertion, deletion", "[approximate]") {
    const std::string jump = "(T_Y|T_Y_Z)+ T_Z+ (T_N_Y|T_N_Y_Z)+";
    CHECK(dist(jump, "T_Y T_Z T_N_Y") == 0);
    CHECK(dist(jump, "T_Y_Z T_Y T_Z T_N_Y_Z T_N_Y") == 0);
    CHECK(dist(jump, "T_Y T_X T_N_Y") == 1);              // substitution of T_Z
    CHECK(dist(jump, "T_Y T_Z T_X T_N_Y") == 1);          // inserted stray T_X
    CHECK(dist(jump, "T_Y T_N_Y") == 1);                  // T_Z missing
    CHECK(dist(jump, "T_Z T_N_Y") == 1);                  // the rise missing
    CHECK(dist(jump, "T_X T_Z T_X") == 2);                // two substitutions
    CHECK(dist(jump, "T_Y T_X T_N_Y T_N_X") == 2);        // substitution + insertion
    CHECK(dist(jump, "T_Z") == 2);                        // two deletions
    CHECK_FALSE(dist(jump, "T_X T_X_Z T_X").has_value()); // three
    CHECK(dist(jump, "T_X T_X_Z T_X", 3) == 3);
    CHECK_FALSE(dist(jump, "", 2).has_value()); // three tokens at least
    CHECK(dist(jump, "", 3) == 3);
}

TEST_CASE("the DP is exact where the Levenshtein-expression expansion is not", "[approximate]") {
    // The thesis's expansion takes each + once and drops each *: "(T_X T_Y)+" becomes "T_X T_Y",
    // two edits away from two cycles, which the pattern accepts.
    CHECK(dist("(T_X T_Y)+", "T_X T_Y T_X T_Y") == 0);
    CHECK(dist("(T_X T_Y)+", "T_X T_Y T_X T_Z") == 1);
    CHECK(dist("T_X (T_Z)* T_Y", "T_X T_Z T_Z T_Y") == 0);
    CHECK(dist("T_X (T_Z)* T_Y", "T_X T_N_Z T_Y") == 1);
    // max_distance 0 is membership.
    CHECK(dist("(T_X T_Y)+", "T_X T_Y", 0) == 0);
    CHECK_FALSE(dist("(T_X T_Y)+", "T_X", 0).has_value());
    CHECK_FALSE(dist("(T_X T_Y)+", "T_X", -3).has_value());
}

TEST_CASE("edit distance agrees with a brute force over enumerated words", "[approximate]") {
    std::mt19937_64 rng(20240611);
    const std::vector<Token> letters = parse_tokens("T_X T_Y T_Z");
    const std::vector<Token> word_letters = parse_tokens("T_X T_Y T_Z T_N_X");
    int checked = 0;
    for (int p = 0; p < 40; ++p) {
        const std::string pattern = random_pattern(rng, 3);
        INFO("pattern " << pattern);
        const Dfa dfa = dfa_of(pattern);
        const detail::LevenshteinAutomaton automaton(dfa);
        detail::LevenshteinAutomaton::Scratch scratch;
        for (int w = 0; w < 12; ++w) {
            std::vector<Token> word(std::uniform_int_distribution<std::size_t>(0, 5)(rng));
            for (Token& t : word)
                t = word_letters[std::uniform_int_distribution<std::size_t>(0, word_letters.size() - 1)(rng)];
            INFO("word " << format_tokens(word));
            const int max_distance = 3;
            int naive = max_distance + 1;
            enumerate(letters, word.size() + max_distance, [&](const std::vector<Token>& u) {
                if (dfa.matches(u)) naive = std::min(naive, levenshtein(word, u));
            });
            for (int bound = 0; bound <= max_distance; ++bound) {
                const std::optional<int> got = automaton.distance(word, bound, scratch);
                if (naive <= bound) {
                    REQUIRE(got.has_value());
                    CHECK(*got == naive);
                } else {
                    CHECK_FALSE(got.has_value());
                }
            }
            ++checked;
        }
    }
    CHECK(checked == 480);
}
