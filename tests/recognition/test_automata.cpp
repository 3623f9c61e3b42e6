// DFA operations (thesis §4.2.4): complement, product intersection and union, emptiness with the
// shortest witness, inclusion, Hopcroft minimization with known minimal sizes, the state budget, and
// the full-match / longest-prefix runs, each checked against membership on random words.
#include <smd/error.hpp>
#include <smd/recognition/pattern.hpp>

#include <catch2/catch.hpp>

#include <random>
#include <stdexcept>
#include <string>
#include <vector>

using namespace smd::recognition;

namespace {

Token tok(const char* name) { return *token_from_name(name); }

Dfa dfa_of(std::string_view text) { return Pattern::compile(text, "Test").dfa(); }

// Random words over a few tokens (plus one no pattern here uses), fixed seed.
std::vector<std::vector<Token>> random_words(std::uint64_t seed, std::size_t count) {
    const std::vector<Token> letters{tok("T_X"), tok("T_Y"), tok("T_Z"), kStill};
    std::mt19937_64 rng(seed);
    std::uniform_int_distribution<std::size_t> length(0, 8);
    std::uniform_int_distribution<std::size_t> letter(0, letters.size() - 1);
    std::vector<std::vector<Token>> words;
    for (std::size_t i = 0; i < count; ++i) {
        std::vector<Token> word(length(rng));
        for (Token& t : word)
            t = letters[letter(rng)];
        words.push_back(std::move(word));
    }
    return words;
}

const std::vector<std::string> kPatterns{
    "T_Z* T_Y+ T_X*",
    "T_Z* T_Y+",
    "T_Z+",
    "T_X+",
    "(T_X|T_Y)* T_X (T_X|T_Y)",
    "(T_Z T_X T_Y)+",
    "T_X? T_Y? T_Z?",
    "(T_X T_Y|T_Y T_X)*",
    "T_STILL+",
    "(T_X+ T_Y)* T_Z",
    "T_Y (T_X|T_Z)* T_Y",
};

// (x|y)* x (x|y){n-1}: the language whose DFA must remember the last n tokens, 2^n states + dead.
std::string exponential_pattern(int n) {
    std::string text = "(T_X|T_Y)* T_X";
    for (int i = 1; i < n; ++i)
        text += " (T_X|T_Y)";
    return text;
}

} // namespace

TEST_CASE("complement accepts exactly the words the DFA rejects") {
    const auto words = random_words(11, 300);
    for (const auto& text : kPatterns) {
        const Dfa d = dfa_of(text);
        const Dfa c = d.complement();
        CHECK(c.state_count() == d.state_count());
        for (const auto& w : words)
            CHECK(d.matches(w) != c.matches(w));
        CHECK(c.complement() == d);
    }
}

TEST_CASE("intersect and unite follow membership in both") {
    const auto words = random_words(12, 150);
    for (const auto& a_text : kPatterns)
        for (const auto& b_text : kPatterns) {
            const Dfa a = dfa_of(a_text);
            const Dfa b = dfa_of(b_text);
            const Dfa both = a.intersect(b);
            const Dfa either = a.unite(b);
            INFO(a_text << "  vs  " << b_text);
            for (const auto& w : words) {
                CHECK(both.matches(w) == (a.matches(w) && b.matches(w)));
                CHECK(either.matches(w) == (a.matches(w) || b.matches(w)));
            }
            // De Morgan, the thesis's formulation of the overlap: (¬A ∪ ¬B)ᶜ = A ∩ B.
            CHECK(a.complement().unite(b.complement()).complement().equivalent(both));
            CHECK(both.subset_of(a));
            CHECK(a.subset_of(either));
        }
}

TEST_CASE("the thesis's overlap example: T_Z* T_Y+ T_X* and T_Z* T_Y+ intersect, witness T_Y") {
    const Dfa r1 = dfa_of("T_Z* T_Y+ T_X*");
    const Dfa r2 = dfa_of("T_Z* T_Y+");
    const Dfa overlap = r1.intersect(r2);
    CHECK_FALSE(overlap.empty());
    const auto witness = overlap.shortest_word();
    REQUIRE(witness);
    CHECK(*witness == std::vector<Token>{tok("T_Y")});
    // As the thesis finds, the overlap is R2 itself.
    CHECK(overlap.equivalent(r2));
    CHECK(overlap.minimized() == r2);
    CHECK(r2.subset_of(r1));
    CHECK_FALSE(r1.subset_of(r2));
}

TEST_CASE("disjoint patterns have an empty intersection and no witness") {
    const Dfa z = dfa_of("T_Z+");
    const Dfa x = dfa_of("T_X+");
    const Dfa overlap = z.intersect(x);
    CHECK(overlap.empty());
    CHECK_FALSE(overlap.shortest_word());
    CHECK(overlap.minimized().state_count() == 1);
    CHECK(overlap.is_dead(overlap.start()));
    CHECK(Dfa().empty());
    CHECK(Dfa().state_count() == 1);
    CHECK(overlap.minimized() == Dfa());
}

TEST_CASE("shortest_word is the shortest, then smallest by token id, accepted word") {
    // T_Z < T_Y < T_X in id order.
    REQUIRE(tok("T_Z") < tok("T_Y"));
    REQUIRE(tok("T_Y") < tok("T_X"));
    CHECK(*dfa_of("T_X|T_Y T_Y|T_Y").shortest_word() == std::vector<Token>{tok("T_Y")});
    CHECK(*dfa_of("T_X T_X|T_Y T_X|T_X T_Z").shortest_word() == std::vector<Token>{tok("T_Y"), tok("T_X")});
    CHECK(dfa_of("T_X* T_Y?").shortest_word()->empty());
    CHECK(*dfa_of("(T_Z T_X T_Y)+").shortest_word() == parse_tokens("T_Z T_X T_Y"));
    // Brute force: the first accepted word in (length, lexicographic) order over the tokens used.
    const std::vector<Token> letters{tok("T_Z"), tok("T_Y"), tok("T_X"), kStill}; // id order
    for (const auto& text : kPatterns) {
        const Dfa d = dfa_of(text);
        std::optional<std::vector<Token>> expected;
        for (std::size_t length = 0; length <= 4 && !expected; ++length) {
            std::vector<std::size_t> digits(length, 0);
            while (true) {
                std::vector<Token> word;
                for (const std::size_t digit : digits)
                    word.push_back(letters[digit]);
                if (d.matches(word)) {
                    expected = word;
                    break;
                }
                std::size_t i = length;
                while (i > 0 && ++digits[i - 1] == letters.size())
                    digits[--i] = 0;
                if (i == 0) break;
            }
        }
        INFO(text);
        REQUIRE(expected);
        CHECK(d.shortest_word() == expected);
    }
}

TEST_CASE("subset_of and equivalent") {
    CHECK(dfa_of("T_Z+").subset_of(dfa_of("T_Z*")));
    CHECK_FALSE(dfa_of("T_Z*").subset_of(dfa_of("T_Z+")));
    CHECK(dfa_of("(T_X T_Y)+").subset_of(dfa_of("(T_X|T_Y)+")));
    CHECK(dfa_of("(T_X|T_Y)*").equivalent(dfa_of("(T_X* T_Y*)*")));
    CHECK(dfa_of("T_X (T_Y T_X)*").equivalent(dfa_of("(T_X T_Y)* T_X")));
    CHECK_FALSE(dfa_of("T_X (T_Y T_X)*").equivalent(dfa_of("(T_X T_Y)+ T_X")));
    CHECK(Dfa().subset_of(dfa_of("T_Z")));
    CHECK_FALSE(dfa_of("T_Z").subset_of(Dfa()));
}

TEST_CASE("minimization keeps the language and reaches the known minimal sizes") {
    // Sizes count the dead state: the DFA is complete over all 53 tokens.
    CHECK(dfa_of("T_Z+").state_count() == 3);
    CHECK(dfa_of("T_Z*").state_count() == 2);
    CHECK(dfa_of("(T_Z T_X_Z T_N_X_Z)+").state_count() == 5);
    CHECK(dfa_of("T_Z* T_Y+ T_X*").state_count() == 4);
    CHECK(dfa_of("T_X T_Y|T_X T_Z").state_count() == 4);
    CHECK(dfa_of("(T_X|T_Y)* (T_X|T_Y)").state_count() == 3);
    CHECK(dfa_of(exponential_pattern(3)).state_count() == 9);
    CHECK(dfa_of(exponential_pattern(6)).state_count() == 65);
    CHECK(dfa_of(exponential_pattern(11)).state_count() == 2049);

    // A redundant hand-made table: states 1 and 2 are equivalent accepting T_Z loops.
    const std::size_t n = 4;
    std::vector<Dfa::State> table(n * kTokenCount, 3);
    table[0 * kTokenCount + tok("T_Z")] = 1;
    table[1 * kTokenCount + tok("T_Z")] = 2;
    table[2 * kTokenCount + tok("T_Z")] = 1;
    const Dfa redundant = Dfa::from_table(table, {false, true, true, false}, 0);
    CHECK(redundant.state_count() == 4);
    const Dfa minimal = redundant.minimized();
    CHECK(minimal.state_count() == 3);
    CHECK(minimal == dfa_of("T_Z+"));
    CHECK(minimal.equivalent(redundant));

    const auto words = random_words(13, 300);
    for (const auto& text : kPatterns) {
        const Dfa d = dfa_of(text);
        const Dfa product = d.intersect(d.complement().complement()); // same language, more states
        CHECK(product.minimized() == d);
        CHECK(d.minimized() == d);
        for (const auto& w : words)
            CHECK(product.matches(w) == d.matches(w));
    }
}

TEST_CASE("unreachable states are dropped by minimization") {
    // State 2 is unreachable; state 3 is a dead state.
    std::vector<Dfa::State> table(4 * kTokenCount, 3);
    table[0 * kTokenCount + tok("T_X")] = 1;
    table[2 * kTokenCount + tok("T_X")] = 1;
    const Dfa d = Dfa::from_table(table, {false, true, true, false}, 0);
    CHECK(d.minimized().state_count() == 3);
    CHECK(d.minimized() == dfa_of("T_X"));
}

TEST_CASE("the state budget stops exponential patterns with a clear error") {
    try {
        (void)Pattern::compile(exponential_pattern(13), "Exp");
        FAIL("no error");
    } catch (const smd::Error& error) {
        CHECK(error.location().where == "action 'Exp'");
        CHECK(std::string(error.what()) ==
              "action 'Exp': pattern needs more than 4096 DFA states (PatternLimits::max_dfa_states)");
    }
    PatternLimits tight;
    tight.max_dfa_states = 4;
    CHECK_THROWS_WITH(Pattern::compile("T_Z T_X T_Y", "Tight", tight), Catch::Contains("more than 4 DFA states"));
    tight.max_dfa_states = 5; // start, three steps, dead
    CHECK(Pattern::compile("T_Z T_X T_Y", "Tight", tight).dfa().state_count() == 5);

    const Dfa a = dfa_of("(T_X|T_Y)* T_X (T_X|T_Y)");
    CHECK_THROWS_WITH(a.intersect(dfa_of("(T_X|T_Y)* T_Y (T_X|T_Y)"), 5),
                      Catch::Contains("product automaton needs more than 5 states"));
}

TEST_CASE("live and is_dead tell a streaming matcher when to stop") {
    const Dfa d = dfa_of("T_Z T_X+");
    const auto s1 = d.next(d.start(), tok("T_Z"));
    CHECK(d.live(d.start()));
    CHECK_FALSE(d.accepting(s1));
    CHECK(d.live(s1));
    const auto s2 = d.next(s1, tok("T_X"));
    CHECK(d.accepting(s2));
    CHECK(d.next(s2, tok("T_X")) == s2);
    const auto dead = d.next(s2, tok("T_Z"));
    CHECK(d.is_dead(dead));
    CHECK_FALSE(d.live(dead));
    for (int t = 0; t < kTokenCount; ++t)
        CHECK(d.next(dead, static_cast<Token>(t)) == dead);
    // The minimal DFA has exactly one dead state.
    int dead_states = 0;
    for (Dfa::State s = 0; s < d.state_count(); ++s)
        dead_states += d.is_dead(s) ? 1 : 0;
    CHECK(dead_states == 1);
    // A DFA whose language is everything has no dead state.
    const Dfa all = Dfa().complement();
    CHECK(all.live(all.start()));
    CHECK_FALSE(all.is_dead(all.start()));
}

TEST_CASE("longest_prefix_match returns the longest accepted prefix") {
    const Dfa d = dfa_of("T_Z+");
    CHECK(d.longest_prefix_match(parse_tokens("T_Z T_Z T_X T_Z")) == 2u);
    CHECK(d.longest_prefix_match(parse_tokens("T_Z")) == 1u);
    CHECK_FALSE(d.longest_prefix_match(parse_tokens("T_X T_Z")));
    CHECK_FALSE(d.longest_prefix_match({}));
    const Dfa star = dfa_of("T_Z*");
    CHECK(star.longest_prefix_match(parse_tokens("T_X")) == 0u);
    CHECK(star.longest_prefix_match({}) == 0u);
    const Dfa walk = dfa_of("(T_Z T_X_Z T_N_X_Z)+");
    CHECK(walk.longest_prefix_match(parse_tokens("T_Z T_X_Z T_N_X_Z T_Z T_X_Z T_N_X_Z T_Z T_X_Z")) == 6u);
    CHECK_FALSE(walk.longest_prefix_match(parse_tokens("T_Z T_X_Z")));
    // Against the definition on random words.
    const auto words = random_words(14, 300);
    for (const auto& text : kPatterns) {
        const Dfa p = dfa_of(text);
        for (const auto& w : words) {
            std::optional<std::size_t> expected;
            for (std::size_t k = 0; k <= w.size(); ++k)
                if (p.matches(std::span<const Token>(w).first(k))) expected = k;
            CHECK(p.longest_prefix_match(w) == expected);
        }
    }
}

TEST_CASE("from_table rejects inconsistent tables") {
    CHECK_THROWS_AS(Dfa::from_table({}, {}, 0), std::invalid_argument);
    CHECK_THROWS_AS(Dfa::from_table(std::vector<Dfa::State>(kTokenCount, 0), {false, true}, 0), std::invalid_argument);
    CHECK_THROWS_AS(Dfa::from_table(std::vector<Dfa::State>(kTokenCount, 1), {true}, 0), std::invalid_argument);
    CHECK_THROWS_AS(Dfa::from_table(std::vector<Dfa::State>(kTokenCount, 0), {true}, 1), std::invalid_argument);
    const Dfa all = Dfa::from_table(std::vector<Dfa::State>(kTokenCount, 0), {true}, 0);
    CHECK(all.matches(parse_tokens("T_Z R_X T_STILL")));
    CHECK(all == Dfa().complement());
}
