// The default action library data/actions/default.library.json (thesis Appendix 2, Table 7.1, and
// Table 4.1's action types; transcription decisions in data/actions/TRANSCRIPTION.md): the 28 actions
// in table order, every pattern compiles, the flags, every action recognizable under longest match
// then library order, and the overlaps TRANSCRIPTION.md documents ("Known overlaps"), asserted so that
// an edit of the library that changes them fails here.
#include <smd/io.hpp>
#include <smd/recognition/pattern.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstddef>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <utility>
#include <vector>

using namespace smd::recognition;

namespace {

const std::string kLibraryPath = SMD_TEST_DATA_DIR "/../../data/actions/default.library.json";

const std::vector<std::string> kTableOrder{
    "Walk",           "Walk Back",     "Jump",      "Flip",      "Kick",         "Block",
    "Raise One Arm",  "Raise Arms",    "Despair",   "Get Angry", "Dodge",        "Dismiss",
    "Duck",           "Cast Fireball", "Back Flip", "Yell",      "Uppercut Jab", "Stop",
    "Stomp",          "Crescent Kick", "Pick up",   "Greet",     "Punch",        "Side Walk Right",
    "Side Walk Left", "Throw",         "Dance",     "Idle"};

struct Loaded {
    smd::Library library;
    std::vector<Pattern> patterns; // library order
};

const Loaded& loaded() {
    static const Loaded value = [] {
        Loaded l{smd::read_library(kLibraryPath), {}};
        for (const smd::ActionSpec& a : l.library.actions)
            l.patterns.push_back(Pattern::compile(a.pattern, a.name));
        return l;
    }();
    return value;
}

std::size_t index_of(const std::string& name) {
    const auto& actions = loaded().library.actions;
    for (std::size_t i = 0; i < actions.size(); ++i)
        if (actions[i].name == name) return i;
    FAIL("no action " << name);
    return 0;
}

const Dfa& dfa(const std::string& name) { return loaded().patterns[index_of(name)].dfa(); }

std::vector<Token> word(const char* text) { return parse_tokens(text); }

// The words u for which u·x is in L for some non-empty x: every state with a live successor accepts.
Dfa proper_prefixes(const Dfa& d) {
    std::vector<Dfa::State> next(d.state_count() * kTokenCount);
    std::vector<bool> accepting(d.state_count(), false);
    for (Dfa::State s = 0; s < d.state_count(); ++s)
        for (int t = 0; t < kTokenCount; ++t) {
            const Dfa::State n = d.next(s, static_cast<Token>(t));
            next[static_cast<std::size_t>(s) * kTokenCount + static_cast<std::size_t>(t)] = n;
            if (d.live(n)) accepting[s] = true;
        }
    return Dfa::from_table(std::move(next), std::move(accepting), d.start()).minimized();
}

// Reference greedy segmentation with the Matcher's policy (longest match, then library order): at each
// position the action whose language holds the longest non-empty prefix; one token is skipped when
// none does. Returns (action, length) per segment, "" for a skipped token.
std::vector<std::pair<std::string, std::size_t>> segment(const std::vector<Token>& tokens) {
    const Loaded& l = loaded();
    std::vector<std::pair<std::string, std::size_t>> out;
    std::size_t at = 0;
    while (at < tokens.size()) {
        const std::span<const Token> rest(tokens.data() + at, tokens.size() - at);
        std::size_t best_len = 0;
        std::string best;
        for (std::size_t i = 0; i < l.patterns.size(); ++i) {
            const std::optional<std::size_t> len = l.patterns[i].dfa().longest_prefix_match(rest);
            if (len && *len > best_len) { // strict: an equal length keeps the earlier action
                best_len = *len;
                best = l.library.actions[i].name;
            }
        }
        if (best_len == 0) {
            out.emplace_back("", 1);
            at += 1;
        } else {
            out.emplace_back(best, best_len);
            at += best_len;
        }
    }
    return out;
}

} // namespace

TEST_CASE("default library: the 28 actions of Table 7.1 in table order", "[default-library]") {
    const smd::Library& lib = loaded().library;
    REQUIRE(lib.actions.size() == 28);
    for (std::size_t i = 0; i < kTableOrder.size(); ++i) {
        INFO("index " << i);
        CHECK(lib.actions[i].name == kTableOrder[i]);
    }
    // §6.5's two interactions.
    REQUIRE(lib.interactions.size() == 2);
    CHECK(lib.interactions[0].name == "Kiss");
    CHECK(lib.interactions[1].name == "Slap");
    CHECK(lib.interactions[1].roles.at(1).pattern == "(T_STILL)+");
}

TEST_CASE("default library: every pattern compiles", "[default-library]") {
    for (const smd::ActionSpec& a : smd::read_library(kLibraryPath).actions) {
        INFO(a.name << ": " << a.pattern);
        CHECK_NOTHROW(Pattern::compile(a.pattern, a.name));
    }
}

TEST_CASE("default library: every action has its mannequin clip", "[default-library]") {
    for (const smd::ActionSpec& a : loaded().library.actions) {
        INFO(a.name);
        REQUIRE(a.clip.has_value());
        CHECK(a.clip->file == "../characters/mannequin.glb");
        CHECK(a.clip->animation == a.name);
    }
}

TEST_CASE("default library: Table 4.1's action types", "[default-library]") {
    struct Flags {
        const char* name;
        bool cyclic, in_place, jumping;
    };
    // Table 4.1 as printed, except Idle's in-place: the table's ✗ contradicts §5.3 ("cyclic and
    // in-place actions such as Idle"); TRANSCRIPTION.md explains the choice.
    for (const Flags& f :
         {Flags{"Walk", true, false, false}, Flags{"Jump", false, false, true}, Flags{"Punch", false, true, false},
          Flags{"Idle", true, true, false}, Flags{"Stomp", false, true, false}}) {
        INFO(f.name);
        const smd::ActionSpec& a = loaded().library.actions[index_of(f.name)];
        CHECK(a.cyclic == f.cyclic);
        CHECK(a.in_place == f.in_place);
        CHECK(a.jumping == f.jumping);
    }
}

TEST_CASE("default library: the decided flags of the other actions", "[default-library]") {
    // TRANSCRIPTION.md "Flags": travelling cyclic walks, jumping flips, everything else in place.
    const std::set<std::string> cyclic{"Walk", "Walk Back", "Side Walk Right", "Side Walk Left", "Idle"};
    const std::set<std::string> travelling{"Walk", "Walk Back", "Side Walk Right", "Side Walk Left",
                                           "Jump", "Flip",      "Back Flip"};
    const std::set<std::string> jumping{"Jump", "Flip", "Back Flip"};
    for (const smd::ActionSpec& a : loaded().library.actions) {
        INFO(a.name);
        CHECK(a.cyclic == cyclic.contains(a.name));
        CHECK(a.in_place == !travelling.contains(a.name));
        CHECK(a.jumping == jumping.contains(a.name));
        CHECK_FALSE(a.loop);
    }
}

TEST_CASE("default library: Idle is (T_STILL)+", "[default-library]") {
    const smd::ActionSpec& idle = loaded().library.actions[index_of("Idle")];
    CHECK(idle.pattern == "(T_STILL)+");
    CHECK(dfa("Idle").equivalent(Pattern::compile("T_STILL+", "Idle").dfa()));
}

TEST_CASE("default library: reconstructed tokens", "[default-library]") {
    // Despair's garbled T_N_G read as T_N_Y; Dodge's T_N_G_B as T_N_X_N_Y (TRANSCRIPTION.md).
    CHECK(dfa("Despair").matches(word("T_X T_N_Y T_N_Y T_N_X")));
    CHECK(dfa("Dodge").matches(word("T_X_Y T_Y T_Y T_N_X_Y T_N_X T_N_X_N_Y T_N_Y")));
    // The faithful Walk of DESIGN §4.
    CHECK(dfa("Walk").equivalent(Pattern::compile("(T_Z T_X_Z T_N_X_Z)+", "Walk").dfa()));
}

TEST_CASE("default library: each action accepts its shortest word", "[default-library]") {
    const Loaded& l = loaded();
    for (const Pattern& p : l.patterns) {
        INFO(p.action() << ": " << p.text());
        const auto w = p.dfa().shortest_word();
        REQUIRE(w.has_value());
        CHECK_FALSE(w->empty()); // no pattern accepts the empty word
        CHECK(p.matches(*w));
    }
}

TEST_CASE("default library: every action is recognizable under longest match, then library order",
          "[default-library]") {
    const Loaded& l = loaded();
    Dfa earlier; // union of the languages of the actions before
    for (std::size_t j = 0; j < l.patterns.size(); ++j) {
        const Pattern& p = l.patterns[j];
        INFO(p.action());
        // A word of this action that no earlier action matches: alone, it is recognized as this action.
        const Dfa own = p.dfa().intersect(earlier.complement()).minimized();
        REQUIRE_FALSE(own.empty());
        for (std::size_t i = 0; i < j; ++i)
            CHECK_FALSE(p.dfa().subset_of(l.patterns[i].dfa()));
        // Its shortest word, segmented alone with the Matcher's policy, is one segment of this action.
        const auto w = p.dfa().shortest_word();
        REQUIRE(w.has_value());
        const auto segments = segment(*w);
        REQUIRE(segments.size() == 1);
        CHECK(segments[0].first == p.action());
        CHECK(segments[0].second == w->size());
        earlier = earlier.unite(p.dfa()).minimized();
    }
}

TEST_CASE("default library: no two actions share a word (library order never breaks a tie)", "[default-library]") {
    const Loaded& l = loaded();
    for (std::size_t i = 0; i < l.patterns.size(); ++i)
        for (std::size_t j = i + 1; j < l.patterns.size(); ++j) {
            INFO(l.patterns[i].action() << " & " << l.patterns[j].action());
            const Dfa common = l.patterns[i].dfa().intersect(l.patterns[j].dfa());
            CHECK(common.empty());
        }
}

TEST_CASE("default library: the documented prefix overlaps, exactly", "[default-library]") {
    // (a, b, shortest witness): a word of a is a proper prefix of a word of b. Longest match prefers b
    // when the input goes on to complete b's word (TRANSCRIPTION.md, "Known overlaps").
    struct PrefixOverlap {
        std::string a, b, witness;
    };
    const std::vector<PrefixOverlap> expected{
        {"Raise Arms", "Yell", "T_Y T_N_Y T_Y T_N_Y"}, {"Stomp", "Jump", "T_Y T_N_Y"},
        {"Stomp", "Raise Arms", "T_Y T_N_Y"},          {"Stomp", "Yell", "T_Y T_N_Y"},
        {"Side Walk Right", "Get Angry", "T_N_X"},     {"Side Walk Right", "Stomp", "T_N_X"},
        {"Side Walk Right", "Crescent Kick", "T_N_X"}, {"Side Walk Left", "Raise One Arm", "T_X"},
        {"Side Walk Left", "Despair", "T_X"},
    };
    const Loaded& l = loaded();
    std::vector<PrefixOverlap> found;
    for (std::size_t i = 0; i < l.patterns.size(); ++i)
        for (std::size_t j = 0; j < l.patterns.size(); ++j) {
            if (i == j) continue;
            const Dfa x = l.patterns[i].dfa().intersect(proper_prefixes(l.patterns[j].dfa()));
            if (x.empty()) continue;
            found.push_back({l.patterns[i].action(), l.patterns[j].action(), format_tokens(*x.shortest_word())});
        }
    REQUIRE(found.size() == expected.size());
    for (const PrefixOverlap& e : expected) {
        INFO(e.a << " < " << e.b);
        const auto it =
            std::find_if(found.begin(), found.end(), [&](const PrefixOverlap& f) { return f.a == e.a && f.b == e.b; });
        REQUIRE(it != found.end());
        CHECK(it->witness == e.witness);
    }
}

TEST_CASE("default library: longest match on the documented overlaps", "[default-library]") {
    using Segments = std::vector<std::pair<std::string, std::size_t>>;
    // The thesis's (T_Y T_N_Y)^i family (§4.2.3): Stomp ⊂ Raise Arms ⊂ Yell by repetition count.
    CHECK(segment(word("T_Y T_N_Y")) == Segments{{"Stomp", 2}});
    CHECK(segment(word("T_Y T_Y T_N_Y T_Y T_N_Y T_N_Y")) == Segments{{"Raise Arms", 6}});
    CHECK(segment(word("T_Y T_N_Y T_Y T_N_Y T_Y T_N_Y")) == Segments{{"Yell", 6}});
    CHECK(segment(word("T_Y T_N_Y T_Y T_N_Y T_Y T_N_Y T_Y T_N_Y")) == Segments{{"Yell", 6}, {"Stomp", 2}});
    // Stomp's prefix and Jump's continuation.
    CHECK(segment(word("T_Y T_N_Y T_Y_Z")) == Segments{{"Jump", 3}});
    // A side walk followed by its opposite is one gesture action, not two walks.
    CHECK(segment(word("T_X T_X T_N_X T_N_X")) == Segments{{"Raise One Arm", 4}});
    CHECK(segment(word("T_N_X T_X T_N_X")) == Segments{{"Get Angry", 3}});
    CHECK(segment(word("T_N_X T_X")) == Segments{{"Side Walk Right", 1}, {"Side Walk Left", 1}});
    // Stomp and Despair absorb a preceding side walk through their optional prefix.
    CHECK(segment(word("T_N_X T_N_X T_Y T_N_Y")) == Segments{{"Stomp", 4}});
    CHECK(segment(word("T_X T_X T_N_Y")) == Segments{{"Despair", 3}});
    // Walk and Side Walk Left stay apart.
    CHECK(segment(word("T_Z T_X_Z T_N_X_Z T_X")) == Segments{{"Walk", 3}, {"Side Walk Left", 1}});
}
