// Behaviour constraints (thesis §6.3.3): the state analysis smd-check reports — irreversible changes
// and actions or roles that can never run — on the thesis's Stand / Fall / Get Up example, a variable
// nobody sets, a joint-state case only the exact search gets right, interactions, and a track's
// initial state overriding the library's.
#include <smd/io.hpp>
#include <smd/recognition/states.hpp>

#include <test_support.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <iterator>
#include <string>
#include <vector>

using namespace smd::recognition;

namespace {

smd::Library library(const std::string& actions, const std::string& rest = "") {
    return smd::parse_library(R"({"format": "smd-library/1", "actions": [)" + actions + "]" + rest + "}",
                              "states.library.json");
}

// Stand (idle), Fall on the ground and Get Up: Fall needs standing and ends fallen, Get Up the reverse.
const std::string kStand = R"({"name": "Stand", "pattern": "T_STILL+", "requires": {"standing": true}})";
const std::string kFall =
    R"({"name": "Fall", "pattern": "T_N_Y+", "requires": {"standing": true}, "sets": {"standing": false}})";
const std::string kGetUp =
    R"({"name": "Get Up", "pattern": "T_Y+", "requires": {"standing": false}, "sets": {"standing": true}})";
const std::string kCrawl = R"({"name": "Crawl", "pattern": "T_Z+", "requires": {"standing": false}})";
const std::string kStanding = R"(, "initial_state": {"standing": true})";

std::vector<StateFinding> of_kind(const StateAnalysis& a, StateFinding::Kind kind) {
    std::vector<StateFinding> out;
    std::copy_if(a.findings.begin(), a.findings.end(), std::back_inserter(out),
                 [&](const StateFinding& f) { return f.kind == kind; });
    return out;
}

bool unreachable(const StateAnalysis& a, const std::string& name) {
    return std::any_of(a.findings.begin(), a.findings.end(), [&](const StateFinding& f) {
        return f.kind == StateFinding::Kind::unreachable && f.name == name;
    });
}

} // namespace

TEST_CASE("states: Stand, Fall and Get Up: every change invertible, every action reachable", "[states]") {
    const StateAnalysis a = check_states(library(kStand + "," + kFall + "," + kGetUp + "," + kCrawl, kStanding));
    CHECK(a.findings.empty());
    CHECK(a.exact);
    CHECK(a.variables == std::vector<std::string>{"standing"});
    CHECK(a.reachable_states == 2);
    CHECK(format_state_report(a) == "States: 1 variable (exact search, 2 reachable states), no problems.\n");
}

TEST_CASE("states: without Get Up, Fall's change is irreversible and Crawl still reachable", "[states]") {
    const StateAnalysis a = check_states(library(kStand + "," + kFall + "," + kCrawl, kStanding));
    const auto irreversible = of_kind(a, StateFinding::Kind::irreversible);
    REQUIRE(irreversible.size() == 1);
    CHECK(irreversible[0].name == "Fall");
    CHECK(irreversible[0].variable == "standing");
    CHECK(irreversible[0].value == false);
    CHECK(of_kind(a, StateFinding::Kind::unreachable).empty()); // Crawl runs after Fall
    CHECK(format_state_report(a).find(
              "irreversible: 'Fall' sets standing=false and no action or role sets it back to true") !=
          std::string::npos);
}

TEST_CASE("states: a change that never happens is not reported as irreversible", "[states]") {
    // Fall starts fallen: it never runs (unreachable), so its change is not also reported.
    const StateAnalysis a = check_states(library(kFall, R"(, "initial_state": {"standing": false})"));
    CHECK(of_kind(a, StateFinding::Kind::irreversible).empty());
    CHECK(unreachable(a, "Fall"));
    // Setting a variable to the value it is required to have already changes nothing.
    const StateAnalysis b = check_states(
        library(R"({"name": "Brace", "pattern": "T_Y", "requires": {"standing": true}, "sets": {"standing": true}})",
                kStanding));
    CHECK(b.findings.empty());
}

TEST_CASE("states: an action requiring a variable nobody sets is unreachable", "[states]") {
    const StateAnalysis a = check_states(library(
        kStand + "," + kFall + "," + kGetUp + R"(, {"name": "Sit", "pattern": "T_N_Z", "requires": {"seated": true}})",
        kStanding));
    REQUIRE(a.findings.size() == 1);
    const StateFinding& f = a.findings[0];
    CHECK(f.kind == StateFinding::Kind::unreachable);
    CHECK(f.cause == StateFinding::Cause::value);
    CHECK(f.name == "Sit");
    CHECK(f.variable == "seated");
    CHECK(f.value == true);
    CHECK(f.never_set);
    CHECK(format_state_report(a).find("unreachable: 'Sit' requires seated=true, which no character ever has: "
                                      "nothing sets it to true and it starts false") != std::string::npos);

    // The same through the action's own state constraint, and a value only an unreachable action sets.
    const StateAnalysis b = check_states(library(
        R"({"name": "Sit", "pattern": "T_N_Z",
            "constraints": [{"type": "state", "role": 0, "requires": {"seated": true}}]},
           {"name": "Lean", "pattern": "T_X", "requires": {"seated": true}, "sets": {"leaning": true}},
           {"name": "Unlean", "pattern": "T_N_X", "requires": {"leaning": true}, "sets": {"leaning": false}})"));
    CHECK(unreachable(b, "Sit"));
    CHECK(unreachable(b, "Lean"));
    REQUIRE(unreachable(b, "Unlean"));
    const auto unlean =
        std::find_if(b.findings.begin(), b.findings.end(), [](const StateFinding& x) { return x.name == "Unlean"; });
    CHECK(unlean->variable == "leaning");
    CHECK_FALSE(unlean->never_set); // Lean sets it, but Lean never runs

    // Contradictory pre-conditions: its requires and its state constraint disagree.
    const StateAnalysis c = check_states(library(
        R"({"name": "Float", "pattern": "T_Y", "requires": {"standing": true},
            "constraints": [{"type": "state", "role": 0, "requires": {"standing": false}}]})",
        kStanding));
    REQUIRE(c.findings.size() == 1);
    CHECK(c.findings[0].cause == StateFinding::Cause::contradiction);
    CHECK(c.findings[0].variable == "standing");
}

TEST_CASE("states: a and b each reachable, never together: only the exact search sees it", "[states]") {
    // A sets a only while b is false, B sets b only while a is false; each has its reset.
    const std::string actions = R"(
        {"name": "A", "pattern": "T_X", "requires": {"b": false}, "sets": {"a": true}},
        {"name": "Reset A", "pattern": "T_N_X", "requires": {"a": true}, "sets": {"a": false}},
        {"name": "B", "pattern": "T_Y", "requires": {"a": false}, "sets": {"b": true}},
        {"name": "Reset B", "pattern": "T_N_Y", "requires": {"b": true}, "sets": {"b": false}},
        {"name": "Both", "pattern": "T_Z", "requires": {"a": true, "b": true}})";
    const StateAnalysis exact = check_states(library(actions));
    CHECK(exact.exact);
    CHECK(exact.reachable_states == 3);
    REQUIRE(exact.findings.size() == 1);
    CHECK(exact.findings[0].name == "Both");
    CHECK(exact.findings[0].cause == StateFinding::Cause::combination);
    CHECK(exact.findings[0].required == StateVariables{{"a", true}, {"b", true}});
    CHECK(format_state_report(exact).find("unreachable: 'Both' requires a=true, b=true: each holds in some "
                                          "reachable state, never all at once") != std::string::npos);

    // Per variable, a and b each reach true: the over-approximation cannot tell.
    StateOptions per_variable;
    per_variable.max_exact_variables = 0;
    const StateAnalysis approx = check_states(library(actions), per_variable);
    CHECK_FALSE(approx.exact);
    CHECK(approx.findings.empty());
    CHECK(format_state_report(approx).find("per-variable over-approximation") != std::string::npos);
}

TEST_CASE("states: above the exact limit, per variable, values nobody sets are still found", "[states]") {
    std::string actions;
    for (int v = 0; v < 17; ++v) // 17 invertible toggles
        actions += R"({"name": "On )" + std::to_string(v) + R"(", "pattern": "T_X", "sets": {"v)" + std::to_string(v) +
                   R"(": true}}, {"name": "Off )" + std::to_string(v) + R"(", "pattern": "T_N_X", "sets": {"v)" +
                   std::to_string(v) + R"(": false}}, )";
    actions += R"({"name": "Sit", "pattern": "T_N_Z", "requires": {"seated": true, "v3": true}})";
    const StateAnalysis a = check_states(library(actions));
    CHECK_FALSE(a.exact);
    CHECK(a.variables.size() == 18);
    REQUIRE(a.findings.size() == 1);
    CHECK(a.findings[0].name == "Sit");
    CHECK(a.findings[0].variable == "seated");
    CHECK(a.findings[0].never_set);
}

TEST_CASE("states: interaction roles: requires, the interaction's state constraints, sets", "[states]") {
    // Push (a role's sets) is what makes the pushed character fallen; Help Up's role 1 needs fallen.
    const std::string rest = kStanding + R"(, "interactions": [
        {"name": "Push", "roles": [{"action": "Push", "pattern": "T_Z+", "requires": {"standing": true}},
                                   {"action": "Fall", "pattern": "T_N_Z+", "sets": {"standing": false}}],
         "constraints": [{"type": "state", "role": 1, "requires": {"standing": true}}]},
        {"name": "Help Up", "roles": [{"action": "Help", "pattern": "T_Y+"},
                                      {"action": "Get Up", "pattern": "T_Y+", "requires": {"standing": false},
                                       "sets": {"standing": true}}]},
        {"name": "Dance", "roles": [{"action": "Dance", "pattern": "R_Y+", "requires": {"music": true}},
                                    {"action": "Dance", "pattern": "R_Y+"}]}])";
    const StateAnalysis a = check_states(library(kStand + "," + kCrawl, rest));
    // Crawl runs after Push; Dance's role 0 needs music nobody plays, and role 1 is blocked by it.
    REQUIRE(a.findings.size() == 1);
    CHECK(a.findings[0].name == "Dance/role 0");
    CHECK(a.findings[0].variable == "music");
    CHECK(a.findings[0].never_set);

    // Without Help Up, the push cannot be undone.
    const smd::Library lib = library(kStand + "," + kCrawl, rest);
    smd::Library without = lib;
    without.interactions.erase(without.interactions.begin() + 1);
    const auto irreversible = of_kind(check_states(without), StateFinding::Kind::irreversible);
    REQUIRE(irreversible.size() == 1);
    CHECK(irreversible[0].name == "Push/role 1");

    REQUIRE(preconditions(lib.interactions[0], 1));
    CHECK(*preconditions(lib.interactions[0], 1) == StateVariables{{"standing", true}});
    REQUIRE(preconditions(lib.interactions[0], 0));
    CHECK(*preconditions(lib.interactions[0], 0) == StateVariables{{"standing", true}});
}

TEST_CASE("states: a track's initial state overrides the library's", "[states]") {
    const smd::Library lib = library(kStand + "," + kFall, R"(, "initial_state": {"standing": true, "armed": false})");
    smd::Track plain;
    plain.id = "left";
    CHECK(initial_state(lib, plain) == StateVariables{{"standing", true}, {"armed", false}});

    const smd::Take take = smd::parse_take(R"({"format": "smd-take/1", "rate_hz": 90, "tracks": [
        {"id": "knight", "state": {"standing": false, "angry": true}, "samples": [[0, 0, 0, 0, 1, 0, 0, 0]]},
        {"id": "witch", "samples": [[0, 0, 0, 0, 1, 0, 0, 0]]}]})",
                                           "state.smd.json");
    CHECK(initial_state(lib, take.tracks[0]) == StateVariables{{"standing", false}, {"armed", false}, {"angry", true}});
    CHECK(initial_state(lib, take.tracks[1]) == lib.initial_state);
    CHECK(satisfies(initial_state(lib, take.tracks[0]), {{"angry", true}, {"standing", false}, {"calm", false}}));
    CHECK_FALSE(satisfies(initial_state(lib, take.tracks[1]), {{"standing", false}}));

    smd::Track bad;
    bad.id = "knight";
    bad.extra_json = R"({"state": {"standing": 1}})";
    const std::string message = smd::test::error_of([&] { initial_state(lib, bad); });
    CHECK(message.find("knight") != std::string::npos);
    CHECK(message.find("standing") != std::string::npos);
    bad.extra_json = R"({"state": [true]})";
    const std::string not_object = smd::test::error_of([&] { initial_state(lib, bad); });
    CHECK(not_object.find("track 'knight'") != std::string::npos);
    CHECK(not_object.find("member 'state'") != std::string::npos);
}
