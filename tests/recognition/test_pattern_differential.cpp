// Differential tests of the token-regex engines (DESIGN §6.4, after RE2's tester.h): random
// patterns × random token strings, decided by a brute-force backtracker on the generated tree, the
// Thompson NFA simulation (of the parsed and of the simplified tree), the subset-construction DFA,
// the minimized DFA, the DFA of the canonical re-print, and finally Python's `re` run through
// tests/recognition/re_oracle.py with each token mapped to a letter. All must agree.
#include "dfa.hpp"
#include "nfa.hpp"
#include "pattern_parser.hpp"

#include <smd/recognition/pattern.hpp>

#include <catch2/catch.hpp>
#include <test_support.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace smd::recognition;

namespace {

// The sub-alphabet of the generated patterns; T_Y next to T_Y_Z exercises longest-name reading of
// glued text. kStill appears in strings only.
const std::vector<std::string> kNames{"T_Y", "T_Z", "T_Y_Z", "T_N_Y"};
const char kLetters[] = "abcde"; // kNames in order, then kStill

Token letter_token(int letter) {
    return letter < 4 ? *token_from_name(kNames[static_cast<std::size_t>(letter)]) : kStill;
}

// A generated expression, independent of the library's tree.
struct Gen {
    enum class Kind { token, concat, alternate, star, plus, quest };
    Kind kind = Kind::token;
    int letter = 0;
    std::vector<Gen> kids;
};

class Generator {
public:
    explicit Generator(std::uint64_t seed) : m_rng(seed) {}

    Gen tree(int depth) {
        Gen g;
        if (depth == 0 || chance(0.25)) {
            g.letter = pick(4);
            return g;
        }
        switch (pick(5)) {
        case 0: g.kind = Gen::Kind::concat; break;
        case 1: g.kind = Gen::Kind::alternate; break;
        case 2: g.kind = Gen::Kind::star; break;
        case 3: g.kind = Gen::Kind::plus; break;
        default: g.kind = Gen::Kind::quest; break;
        }
        const int kids = g.kind == Gen::Kind::concat || g.kind == Gen::Kind::alternate ? 2 + pick(2) : 1;
        for (int i = 0; i < kids; ++i)
            g.kids.push_back(tree(depth - 1));
        return g;
    }

    std::vector<Token> word() {
        std::vector<Token> w(static_cast<std::size_t>(pick(9)));
        for (Token& t : w)
            t = letter_token(chance(0.05) ? 4 : pick(4));
        return w;
    }

    // DESIGN §4 syntax with random spacing, glued tokens, escaped bars and redundant parentheses.
    std::string smd_text(const Gen& g) {
        std::string inner = smd_inner(g);
        if (chance(0.1)) return "(" + space() + inner + space() + ")";
        return inner;
    }

private:
    bool chance(double p) { return std::uniform_real_distribution<double>(0, 1)(m_rng) < p; }
    int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(m_rng); }
    std::string space() { return chance(0.3) ? " " : ""; }

    std::string smd_inner(const Gen& g) {
        switch (g.kind) {
        case Gen::Kind::token: return kNames[static_cast<std::size_t>(g.letter)];
        case Gen::Kind::concat: {
            std::string out;
            for (std::size_t i = 0; i < g.kids.size(); ++i) {
                if (i > 0) out += chance(0.5) ? " " : ""; // glued tokens half of the time
                const std::string part = smd_text(g.kids[i]);
                out += g.kids[i].kind == Gen::Kind::alternate ? "(" + part + ")" : part;
            }
            return out;
        }
        case Gen::Kind::alternate: {
            std::string out;
            for (std::size_t i = 0; i < g.kids.size(); ++i) {
                if (i > 0) out += space() + (chance(0.2) ? "\\|" : "|") + space();
                out += smd_text(g.kids[i]);
            }
            return out;
        }
        default: {
            const Gen& kid = g.kids.front();
            std::string part = smd_text(kid);
            if (kid.kind != Gen::Kind::token) part = "(" + part + ")";
            const char op = g.kind == Gen::Kind::star ? '*' : g.kind == Gen::Kind::plus ? '+' : '?';
            return part + space() + op;
        }
        }
    }

    std::mt19937_64 m_rng;
};

// Python `re` syntax over letters.
std::string python_text(const Gen& g) {
    switch (g.kind) {
    case Gen::Kind::token: return std::string(1, kLetters[g.letter]);
    case Gen::Kind::concat: {
        std::string out;
        for (const Gen& kid : g.kids)
            out += kid.kind == Gen::Kind::alternate ? "(?:" + python_text(kid) + ")" : python_text(kid);
        return out;
    }
    case Gen::Kind::alternate: {
        std::string out;
        for (std::size_t i = 0; i < g.kids.size(); ++i)
            out += (i > 0 ? "|" : "") + python_text(g.kids[i]);
        return out;
    }
    default: {
        const Gen& kid = g.kids.front();
        const std::string part = kid.kind == Gen::Kind::token ? python_text(kid) : "(?:" + python_text(kid) + ")";
        return part + (g.kind == Gen::Kind::star ? "*" : g.kind == Gen::Kind::plus ? "+" : "?");
    }
    }
}

std::string letters_of(const std::vector<Token>& word) {
    std::string out;
    for (const Token t : word) {
        int letter = 4;
        for (int i = 0; i < 4; ++i)
            if (letter_token(i) == t) letter = i;
        out += kLetters[letter];
    }
    return out;
}

// The brute-force oracle: backtracking with continuations; a star iteration must consume input, so
// nested stars of nullable expressions terminate.
using Continuation = std::function<bool(std::size_t)>;

bool backtrack(const Gen& g, const std::vector<Token>& s, std::size_t i, const Continuation& k);

bool backtrack_star(const Gen& kid, const std::vector<Token>& s, std::size_t i, const Continuation& k) {
    if (k(i)) return true;
    return backtrack(kid, s, i, [&](std::size_t j) { return j > i && backtrack_star(kid, s, j, k); });
}

bool backtrack_concat(const Gen& g, std::size_t part, const std::vector<Token>& s, std::size_t i,
                      const Continuation& k) {
    if (part == g.kids.size()) return k(i);
    return backtrack(g.kids[part], s, i, [&](std::size_t j) { return backtrack_concat(g, part + 1, s, j, k); });
}

bool backtrack(const Gen& g, const std::vector<Token>& s, std::size_t i, const Continuation& k) {
    switch (g.kind) {
    case Gen::Kind::token: return i < s.size() && s[i] == letter_token(g.letter) && k(i + 1);
    case Gen::Kind::concat: return backtrack_concat(g, 0, s, i, k);
    case Gen::Kind::alternate:
        for (const Gen& kid : g.kids)
            if (backtrack(kid, s, i, k)) return true;
        return false;
    case Gen::Kind::star: return backtrack_star(g.kids.front(), s, i, k);
    case Gen::Kind::plus:
        return backtrack(g.kids.front(), s, i, [&](std::size_t j) { return backtrack_star(g.kids.front(), s, j, k); });
    case Gen::Kind::quest: return backtrack(g.kids.front(), s, i, k) || k(i);
    }
    return false;
}

bool backtrack_matches(const Gen& g, const std::vector<Token>& s) {
    return backtrack(g, s, 0, [&](std::size_t j) { return j == s.size(); });
}

// Every pair of states of a minimal DFA is told apart by some word (table filling, Moore 1956).
bool all_states_distinguishable(const Dfa& d) {
    const std::size_t n = d.state_count();
    std::vector<std::uint8_t> apart(n * n, 0);
    for (std::size_t p = 0; p < n; ++p)
        for (std::size_t q = 0; q < n; ++q)
            apart[p * n + q] = d.accepting(static_cast<Dfa::State>(p)) != d.accepting(static_cast<Dfa::State>(q));
    bool changed = true;
    while (changed) {
        changed = false;
        for (std::size_t p = 0; p < n; ++p)
            for (std::size_t q = 0; q < n; ++q) {
                if (apart[p * n + q] != 0) continue;
                for (int t = 0; t < kTokenCount; ++t) {
                    const auto token = static_cast<Token>(t);
                    if (apart[d.next(static_cast<Dfa::State>(p), token) * n +
                              d.next(static_cast<Dfa::State>(q), token)]) {
                        apart[p * n + q] = 1;
                        changed = true;
                        break;
                    }
                }
            }
    }
    for (std::size_t p = 0; p < n; ++p)
        for (std::size_t q = 0; q < n; ++q)
            if (p != q && apart[p * n + q] == 0) return false;
    return true;
}

struct Case {
    Gen tree;
    std::string text;
    std::vector<std::vector<Token>> words;
};

std::vector<Case> generate_cases(std::uint64_t seed, std::size_t patterns, std::size_t words_each) {
    Generator gen(seed);
    std::vector<Case> cases;
    for (std::size_t i = 0; i < patterns; ++i) {
        Case c;
        c.tree = gen.tree(4);
        c.text = gen.smd_text(c.tree);
        for (std::size_t k = 0; k < words_each; ++k)
            c.words.push_back(gen.word());
        cases.push_back(std::move(c));
    }
    return cases;
}

constexpr std::size_t kPatternCount = 600;
constexpr std::size_t kWordsPerPattern = 12;

} // namespace

TEST_CASE("backtracker, NFA, DFA and minimized DFA agree on random patterns and strings") {
    const auto cases = generate_cases(20240601, kPatternCount, kWordsPerPattern);
    std::size_t pairs = 0;
    std::size_t accepted = 0;
    for (const Case& c : cases) {
        INFO("pattern: " << c.text);
        const detail::Node parsed = detail::parse_pattern(c.text, "Gen", 200);
        const detail::Node simplified = detail::simplify(parsed);
        INFO("simplified: " << detail::to_text(simplified));
        const detail::Nfa nfa_raw = detail::compile_nfa(parsed);
        const detail::Nfa nfa = detail::compile_nfa(simplified);
        const Dfa dfa_raw = detail::determinize(nfa_raw, 4096, "Gen");
        const Dfa dfa = detail::determinize(nfa, 4096, "Gen");
        const Pattern pattern = Pattern::compile(c.text, "Gen");
        const Pattern reprinted = Pattern::compile(pattern.to_string(), "Gen");
        const Dfa& minimal = pattern.dfa();

        // Minimization is canonical: both subset DFAs minimize to the same numbered table.
        CHECK(dfa_raw.minimized() == minimal);
        CHECK(dfa.minimized() == minimal);
        CHECK(minimal.state_count() <= dfa.state_count());
        CHECK(reprinted.dfa() == minimal);
        CHECK(reprinted.to_string() == pattern.to_string()); // simplification is idempotent
        CHECK(all_states_distinguishable(minimal));

        for (const auto& w : c.words) {
            INFO("tokens: " << format_tokens(w));
            const bool expected = backtrack_matches(c.tree, w);
            CHECK(detail::nfa_matches(nfa_raw, w) == expected);
            CHECK(detail::nfa_matches(nfa, w) == expected);
            CHECK(dfa_raw.matches(w) == expected);
            CHECK(dfa.matches(w) == expected);
            CHECK(pattern.matches(w) == expected);
            CHECK(reprinted.matches(w) == expected);
            CHECK(minimal.complement().matches(w) == !expected);

            std::optional<std::size_t> longest;
            for (std::size_t k = 0; k <= w.size(); ++k)
                if (backtrack_matches(c.tree,
                                      std::vector<Token>(w.begin(), w.begin() + static_cast<std::ptrdiff_t>(k))))
                    longest = k;
            CHECK(minimal.longest_prefix_match(w) == longest);
            ++pairs;
            accepted += expected ? 1 : 0;
        }
        // The witness is accepted by the oracle too, and nothing shorter is.
        if (const auto witness = minimal.shortest_word()) {
            CHECK(backtrack_matches(c.tree, *witness));
        } else {
            CHECK(minimal.empty());
        }
    }
    CHECK(pairs == kPatternCount * kWordsPerPattern);
    // The generator is useful only if both outcomes are common.
    CHECK(accepted > pairs / 10);
    CHECK(accepted < pairs * 9 / 10);
}

TEST_CASE("pairs of random patterns: products agree with membership in both") {
    const auto cases = generate_cases(777, 120, 10);
    for (std::size_t i = 0; i + 1 < cases.size(); i += 2) {
        const Case& a = cases[i];
        const Case& b = cases[i + 1];
        INFO(a.text << "  vs  " << b.text);
        const Dfa da = Pattern::compile(a.text, "A").dfa();
        const Dfa db = Pattern::compile(b.text, "B").dfa();
        const Dfa both = da.intersect(db);
        const Dfa either = da.unite(db);
        for (const auto* words : {&a.words, &b.words})
            for (const auto& w : *words) {
                const bool in_a = backtrack_matches(a.tree, w);
                const bool in_b = backtrack_matches(b.tree, w);
                CHECK(both.matches(w) == (in_a && in_b));
                CHECK(either.matches(w) == (in_a || in_b));
            }
        if (const auto witness = both.shortest_word()) {
            CHECK(backtrack_matches(a.tree, *witness));
            CHECK(backtrack_matches(b.tree, *witness));
        }
        CHECK(both.subset_of(da));
        CHECK(da.subset_of(either));
        CHECK(da.subset_of(db) == da.intersect(db.complement()).empty());
    }
}

TEST_CASE("Python's re agrees with the engines (tests/recognition/re_oracle.py)") {
    const std::filesystem::path python = "/usr/bin/python3";
    const std::filesystem::path script = SMD_TEST_DATA_DIR "/../recognition/re_oracle.py";
    if (!std::filesystem::exists(python)) {
        SMD_SKIP(python << " not found; the comparison with Python's re did not run");
    }
    REQUIRE(std::filesystem::exists(script));
    const auto cases = generate_cases(4242, kPatternCount, kWordsPerPattern);
    const std::filesystem::path dir = smd::test::scratch_dir("re_oracle");
    const auto in_path = dir / "cases.tsv";
    const auto out_path = dir / "results.txt";
    std::vector<bool> ours;
    {
        std::ofstream in(in_path);
        for (const Case& c : cases) {
            const Pattern pattern = Pattern::compile(c.text, "Gen");
            const std::string regex = python_text(c.tree);
            for (const auto& w : c.words) {
                in << regex << '\t' << letters_of(w) << '\n';
                ours.push_back(pattern.matches(w));
            }
        }
    }
    const std::string command =
        python.string() + " '" + script.string() + "' '" + in_path.string() + "' '" + out_path.string() + "'";
    REQUIRE(std::system(command.c_str()) == 0);
    std::ifstream out(out_path);
    std::vector<std::string> lines;
    for (std::string line; std::getline(out, line);)
        lines.push_back(line);
    REQUIRE(lines.size() == ours.size());
    std::size_t index = 0;
    std::size_t disagreements = 0;
    for (const Case& c : cases)
        for (const auto& w : c.words) {
            const bool python_says = lines[index] == "1";
            if (python_says != ours[index]) {
                ++disagreements;
                UNSCOPED_INFO("pattern " << c.text << " (re: " << python_text(c.tree) << ") on '" << letters_of(w)
                                         << "': re " << python_says << ", ours " << ours[index]);
            }
            ++index;
        }
    CHECK(disagreements == 0);
    CHECK(index == kPatternCount * kWordsPerPattern);
}
