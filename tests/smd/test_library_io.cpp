// smd-library/1 reader and writer (DESIGN §4): golden round trip, programmatic round trip, defaults,
// unknown members kept, and the bad inputs (duplicate names, missing pattern, role indices).
#include <smd/io.hpp>

#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <vector>

using Catch::Matchers::Contains;

namespace {

using smd::test::slurp;

bool same_constraint(const smd::Constraint& a, const smd::Constraint& b) {
    return a.type == b.type && a.a == b.a && a.b == b.b && a.zone == b.zone && a.max_distance == b.max_distance &&
           a.min_dot == b.min_dot && a.max_dot == b.max_dot && a.requires_state == b.requires_state &&
           a.min_speed == b.min_speed && a.max_speed == b.max_speed;
}

void require_same_library(const smd::Library& x, const smd::Library& y) {
    REQUIRE(x.extra_json == y.extra_json);
    REQUIRE(x.actions.size() == y.actions.size());
    for (std::size_t i = 0; i < x.actions.size(); ++i) {
        const smd::ActionSpec& a = x.actions[i];
        const smd::ActionSpec& b = y.actions[i];
        CHECK(a.name == b.name);
        CHECK(a.pattern == b.pattern);
        CHECK(a.cyclic == b.cyclic);
        CHECK(a.in_place == b.in_place);
        CHECK(a.jumping == b.jumping);
        CHECK(a.loop == b.loop);
        CHECK(a.full_weight_scale == b.full_weight_scale);
        CHECK(a.clip == b.clip);
        CHECK(a.requires_state == b.requires_state);
        CHECK(a.sets_state == b.sets_state);
        REQUIRE(a.constraints.size() == b.constraints.size());
        for (std::size_t k = 0; k < a.constraints.size(); ++k)
            CHECK(same_constraint(a.constraints[k], b.constraints[k]));
        CHECK(a.extra_json == b.extra_json);
    }
    CHECK(x.initial_state == y.initial_state);
    REQUIRE(x.interactions.size() == y.interactions.size());
    for (std::size_t i = 0; i < x.interactions.size(); ++i) {
        const smd::InteractionSpec& a = x.interactions[i];
        const smd::InteractionSpec& b = y.interactions[i];
        CHECK(a.name == b.name);
        CHECK(a.any_constraint == b.any_constraint);
        CHECK(a.extra_json == b.extra_json);
        REQUIRE(a.roles.size() == b.roles.size());
        for (std::size_t r = 0; r < a.roles.size(); ++r) {
            CHECK(a.roles[r].action == b.roles[r].action);
            CHECK(a.roles[r].pattern == b.roles[r].pattern);
            CHECK(a.roles[r].requires_state == b.roles[r].requires_state);
            CHECK(a.roles[r].sets_state == b.roles[r].sets_state);
        }
        REQUIRE(a.constraints.size() == b.constraints.size());
        for (std::size_t k = 0; k < a.constraints.size(); ++k)
            CHECK(same_constraint(a.constraints[k], b.constraints[k]));
        CHECK(a.contacts == b.contacts);
        CHECK(a.placement == b.placement);
        CHECK(a.method == b.method);
    }
}

std::string library_with_interaction(const std::string& constraint, const std::string& more = "") {
    return R"({"format": "smd-library/1", "interactions": [{"name": "Hug", "roles": [)"
           R"({"action": "Hug", "pattern": "T_Z"}, {"action": "Hug", "pattern": "T_Z"}], "constraints": [)" +
           constraint + "]" + more + "}]}";
}

} // namespace

TEST_CASE("golden library: parse then format gives the file back exactly") {
    const std::string path = smd::test::data_path("golden/library.library.json");
    const std::string text = slurp(path);
    const smd::Library library = smd::parse_library(text, path);
    CHECK(smd::format_library(library) == text);

    REQUIRE(library.actions.size() == 5);
    const smd::ActionSpec* walk = library.find_action("Walk");
    REQUIRE(walk);
    CHECK(walk->pattern == "(T_Z T_X_Z T_N_X_Z)+");
    CHECK(walk->cyclic);
    CHECK(!walk->in_place);
    REQUIRE(walk->clip);
    CHECK(walk->clip->file == "characters/mannequin.glb");
    CHECK(walk->clip->animation == "Walk");
    CHECK(library.find_action("Spin")->loop);
    CHECK(!library.find_action("Spin")->clip);
    CHECK(library.find_action("SitDown")->sets_state == std::map<std::string, bool>{{"sitting", true}});
    CHECK(library.find_action("StandUp")->requires_state == std::map<std::string, bool>{{"sitting", true}});
    CHECK(library.find_action("StandUp")->extra_json == R"({"author":"thesis §4.1.2"})");

    REQUIRE(library.interactions.size() == 2);
    const smd::InteractionSpec& kiss = library.interactions[0];
    CHECK(kiss.name == "Kiss");
    CHECK(kiss.roles.size() == 2);
    CHECK(!kiss.any_constraint);
    REQUIRE(kiss.constraints.size() == 4);
    CHECK(kiss.constraints[0].type == smd::Constraint::Type::distance);
    CHECK(kiss.constraints[0].zone == smd::Zone::intimate);
    CHECK(kiss.constraints[2].type == smd::Constraint::Type::view);
    CHECK(kiss.constraints[2].a == 1);
    CHECK(kiss.constraints[2].b == 0);
    CHECK(kiss.constraints[2].min_dot == 0.5);
    CHECK(kiss.constraints[3].type == smd::Constraint::Type::mutual_view);
    CHECK(kiss.constraints[3].max_dot == -0.7);
    const smd::InteractionSpec& chase = library.interactions[1];
    CHECK(chase.any_constraint);
    CHECK(chase.constraints[0].max_distance == 3.5);
    CHECK(!chase.constraints[0].zone);
    CHECK(chase.constraints[1].type == smd::Constraint::Type::state);
    CHECK(chase.constraints[1].a == 1);
    CHECK(chase.constraints[1].requires_state == std::map<std::string, bool>{{"sitting", false}});
}

TEST_CASE("a library built in code round trips") {
    smd::Library library;
    smd::ActionSpec a;
    a.name = "Wave \"hello\"";
    a.pattern = "(R_Z R_N_Z)+";
    a.cyclic = true;
    a.loop = true;
    a.full_weight_scale = true;
    a.clip = smd::ClipRef{"clips/wave.bvh", ""};
    a.requires_state = {{"standing", true}, {"busy", false}};
    smd::Constraint slow;
    slow.type = smd::Constraint::Type::speed;
    slow.a = 0;
    slow.max_speed = 0.8;
    a.constraints = {slow};
    a.extra_json = R"({"weight":0.25,"tags":["greeting"]})";
    library.actions.push_back(a);
    smd::ActionSpec b;
    b.name = "Still";
    b.pattern = "T_STILL";
    library.actions.push_back(b);
    smd::InteractionSpec fight;
    fight.name = "Fight";
    fight.roles = {{"Punch", "T_Z", {{"standing", true}}, {{"angry", false}}},
                   {"Dodge", "T_N_Z", {}, {}},
                   {"Watch", "T_STILL", {}, {{"watching", true}}}};
    smd::Constraint d;
    d.type = smd::Constraint::Type::distance;
    d.a = 0;
    d.b = 2;
    d.zone = smd::Zone::social;
    smd::Constraint s;
    s.type = smd::Constraint::Type::state;
    s.a = 2;
    s.requires_state = {{"angry", true}};
    fight.constraints = {d, s};
    smd::ContactSpec touch;
    touch.a = {0, {"RightPalm", "RightHand"}};
    touch.b = {1, {"Head"}};
    touch.stage = "anticipation";
    touch.phase = 0.25;
    touch.target = smd::ContactSpec::Target::b;
    fight.contacts = {touch, smd::ContactSpec{{2, {"Lips"}}, {0, {"Lips"}}, "execution", 1.0,
                                              smd::ContactSpec::Target::mean}};
    fight.placement = {{2, {-0.25, 0.0, 0.5}, 3.0}, {1, {0.0, 0.1, 0.49}, -3.14159}};
    fight.method = "placement";
    fight.any_constraint = true;
    fight.extra_json = R"({"note":"§6.3"})";
    library.interactions.push_back(fight);
    library.extra_json = R"({"author":"test","version":3})";
    library.initial_state = {{"standing", true}};

    const std::string text = smd::format_library(library);
    const smd::Library back = smd::parse_library(text, "code.library.json");
    require_same_library(library, back);
    CHECK(smd::format_library(back) == text);

    const std::string dir = smd::test::scratch_dir("write_library");
    smd::write_library(library, dir + "/l.library.json");
    require_same_library(library, smd::read_library(dir + "/l.library.json"));
}

TEST_CASE("library defaults: flags false, combine all, no clip") {
    const smd::Library library =
        smd::parse_library(R"({"format": "smd-library/1", "actions": [{"name": "A", "pattern": "T_Z"}]})", "d.json");
    REQUIRE(library.actions.size() == 1);
    const smd::ActionSpec& a = library.actions[0];
    CHECK(!a.cyclic);
    CHECK(!a.in_place);
    CHECK(!a.jumping);
    CHECK(!a.loop);
    CHECK(!a.full_weight_scale);
    CHECK(!a.clip);
    CHECK(a.extra_json.empty());
    CHECK(library.interactions.empty());
    CHECK(smd::format_library(library) ==
          "{\n  \"format\": \"smd-library/1\",\n  \"actions\": [\n    {\"name\": \"A\", \"pattern\": \"T_Z\", "
          "\"cyclic\": false, \"in_place\": false, \"jumping\": false}\n  ]\n}\n");
    CHECK(smd::parse_library(R"({"format": "smd-library/1"})", "e.json").actions.empty());
}

TEST_CASE("bad library: role index out of range names interaction and constraint") {
    CHECK_THROWS_WITH(smd::read_library(smd::test::data_path("bad/bad_library_role.library.json")),
                      Contains("bad_library_role.library.json: interactions[0] 'Kiss', constraints[1], member 'to': "
                               "role index 2 out of range (the interaction has 2 roles)"));
    CHECK_THROWS_WITH(
        smd::parse_library(library_with_interaction(R"({"type": "state", "role": 5, "requires": {}})"), "s.json"),
        Contains("s.json: interactions[0] 'Hug', constraints[0], member 'role': role index 5 out of range"));
    CHECK_THROWS_WITH(
        smd::parse_library(library_with_interaction(R"({"type": "mutual_view", "a": -1, "b": 0, "max_dot": 0})"),
                           "m.json"),
        Contains("m.json: line 1, column 192: interactions[0] 'Hug', constraints[0], member 'a': expected a non-negative integer"));
}

TEST_CASE("bad library: duplicate and missing names, missing or empty pattern") {
    CHECK_THROWS_WITH(
        smd::read_library(smd::test::data_path("bad/duplicate_action.library.json")),
        Contains("duplicate_action.library.json: actions[2] 'Walk': duplicate action name 'Walk' (also actions[0])"));
    CHECK_THROWS_WITH(smd::read_library(smd::test::data_path("bad/missing_pattern.library.json")),
                      Contains("missing_pattern.library.json: line 5, column 5: actions[1] 'Jump': missing member 'pattern'"));
    CHECK_THROWS_WITH(
        smd::parse_library(R"({"format": "smd-library/1", "actions": [{"name": "A", "pattern": ""}]})", "p.json"),
        Contains("p.json: line 1, column 66: actions[0] 'A', member 'pattern': must not be empty"));
    CHECK_THROWS_WITH(smd::parse_library(R"({"format": "smd-library/1", "actions": [{"pattern": "T_Z"}]})", "n.json"),
                      Contains("n.json: line 1, column 41: actions[0]: missing member 'name'"));
    CHECK_THROWS_WITH(
        smd::parse_library(R"({"format": "smd-library/1", "actions": [{"name": "A", "pattern": "T_Z", "cyclic": 1}]})",
                           "b.json"),
        Contains("b.json: line 1, column 83: actions[0] 'A', member 'cyclic': expected true or false"));
    CHECK(smd::test::error_of([] {
              (void)smd::parse_library(
                  R"({"format": "smd-library/1", "actions": [{"name": "A", "pattern": "T_Z", "weight_scale": "all"}]})",
                  "w.json");
          }) == "w.json: line 1, column 89: actions[0] 'A', member 'weight_scale': is 'all'; Weight's motion scale is "
                "\"partial\" (spine and primary bones, the default) or \"full\" (every bone, §5.4.3)");
    CHECK(smd::parse_library(
              R"({"format": "smd-library/1", "actions": [{"name": "A", "pattern": "T_Z", "weight_scale": "full"}]})",
              "w.json")
              .actions[0]
              .full_weight_scale);
    const std::string twice = R"({"format": "smd-library/1", "interactions": [)"
                              R"({"name": "X", "roles": [{"action": "A", "pattern": "T_Z"}]},)"
                              R"({"name": "X", "roles": [{"action": "A", "pattern": "T_Z"}]}]})";
    CHECK_THROWS_WITH(smd::parse_library(twice, "i.json"),
                      Contains("i.json: interactions[1] 'X': duplicate interaction name 'X'"));
}

TEST_CASE("bad library: constraints") {
    CHECK_THROWS_WITH(
        smd::parse_library(library_with_interaction(R"({"type": "distance", "a": 0, "b": 1, "zone": "cosy"})"),
                           "z.json"),
        Contains("z.json: interactions[0] 'Hug', constraints[0], member 'zone': unknown zone 'cosy'"));
    CHECK_THROWS_WITH(smd::parse_library(library_with_interaction(R"({"type": "distance", "a": 0, "b": 1})"), "z.json"),
                      Contains("z.json: interactions[0] 'Hug', constraints[0]: missing member 'zone'"));
    CHECK_THROWS_WITH(
        smd::parse_library(
            library_with_interaction(R"({"type": "distance", "a": 0, "b": 1, "zone": "public", "max": 2})"), "z.json"),
        Contains("constraints[0]: give either 'zone' or 'max', not both"));
    CHECK_THROWS_WITH(
        smd::parse_library(library_with_interaction(R"({"type": "distance", "a": 0, "b": 1, "max": -2})"), "z.json"),
        Contains("constraints[0], member 'max': distance must be positive"));
    CHECK_THROWS_WITH(smd::parse_library(library_with_interaction(R"({"type": "view", "from": 0, "to": 1})"), "v.json"),
                      Contains("v.json: line 1, column 163: interactions[0] 'Hug', constraints[0]: missing member 'min_dot'"));
    CHECK_THROWS_WITH(
        smd::parse_library(library_with_interaction(R"({"type": "view", "from": 0, "to": 1, "min-dot": 1})"), "v.json"),
        Contains("constraints[0]: unknown member 'min-dot'"));
    CHECK_THROWS_WITH(
        smd::parse_library(library_with_interaction(R"({"type": "touch"})"), "t.json"),
        Contains("t.json: interactions[0] 'Hug', constraints[0], member 'type': unknown constraint type 'touch'"));
    CHECK_THROWS_WITH(smd::parse_library(library_with_interaction("", R"(, "combine": "some")"), "c.json"),
                      Contains("c.json: interactions[0] 'Hug', member 'combine': unknown combination 'some'"));
    CHECK_THROWS_WITH(
        smd::parse_library(R"({"format": "smd-library/1", "interactions": [{"name": "X", "roles": []}]})", "r.json"),
        Contains("r.json: interactions[0] 'X', member 'roles': an interaction needs at least one role"));
    CHECK_THROWS_WITH(smd::parse_library(R"({"format": "smd-library/2"})", "v.json"),
                      Contains("v.json: line 1, column 12: unknown format version 'smd-library/2' (this build reads smd-library/1)"));
}

TEST_CASE("library placement (method 1): read, and bad placements are located") {
    const auto with = [](const std::string& members) { return library_with_interaction("", members); };
    const smd::Library ok = smd::parse_library(
        with(R"(, "placement": [{"role": 1, "offset": [0.1, 0, 0.49], "yaw": 3.1}], "method": "placement")"), "p.json");
    REQUIRE(ok.interactions[0].placement.size() == 1);
    CHECK(ok.interactions[0].placement[0] == smd::RolePlacement{1, {0.1, 0.0, 0.49}, 3.1});
    CHECK(ok.interactions[0].method == "placement");
    CHECK(smd::parse_library(with(R"(, "placement": [{"role": 1, "offset": [0, 0, 1]}])"), "p.json")
              .interactions[0].placement[0].yaw == 0.0);
    CHECK(smd::parse_library(with(""), "p.json").interactions[0].method.empty());
    CHECK_THROWS_WITH(smd::parse_library(with(R"(, "placement": [{"role": 0, "offset": [0, 0, 1]}])"), "p.json"),
                      Contains("p.json: interactions[0] 'Hug', placement[0], member 'role': role 0 is the reference"));
    CHECK_THROWS_WITH(smd::parse_library(with(R"(, "placement": [{"role": 1, "offset": [0, 1]}])"), "p.json"),
                      Contains("placement[0], member 'offset': expected [x, y, z]"));
    CHECK_THROWS_WITH(
        smd::parse_library(with(R"(, "placement": [{"role": 1, "offset": [0, 0, 1]}, {"role": 1, "offset": [0, 0, 1]}])"),
                           "p.json"),
        Contains("placement[1]: role 1 is placed twice"));
    CHECK_THROWS_WITH(smd::parse_library(with(R"(, "placement": [])"), "p.json"),
                      Contains("member 'placement': places 0 of the 1 roles after role 0"));
    CHECK_THROWS_WITH(smd::parse_library(with(R"(, "method": "placement")"), "p.json"),
                      Contains("member 'method': method 'placement' needs the interaction's 'placement'"));
    CHECK_THROWS_WITH(smd::parse_library(with(R"(, "method": "teleport")"), "p.json"),
                      Contains("member 'method': unknown method 'teleport' (expected contacts or placement)"));
}

// Templates are written rounded to 5 decimals (a learned library stays readable and diffable), so
// they come back within 5e-6; a bad template is refused with its place in the file.
TEST_CASE("library contacts: defaults, and bad contacts are located") {
    const auto with = [](const std::string& contact) {
        return library_with_interaction("", R"(, "contacts": [)" + contact + "]");
    };
    const smd::Library ok =
        smd::parse_library(with(R"({"a": {"role": 0, "joint": "Lips"}, "b": {"role": 1, "joint": ["Lips", "Head"]}})"),
                           "k.json");
    REQUIRE(ok.interactions[0].contacts.size() == 1);
    const smd::ContactSpec& c = ok.interactions[0].contacts[0];
    CHECK(c.a.joints == std::vector<std::string>{"Lips"});
    CHECK(c.b.joints == std::vector<std::string>{"Lips", "Head"});
    CHECK(c.stage == "execution");
    CHECK(c.phase == 0.5);
    CHECK(c.target == smd::ContactSpec::Target::mean);
    const std::string a = R"("a": {"role": 0, "joint": "Lips"}, )";
    CHECK_THROWS_WITH(smd::parse_library(with("{" + a + R"("b": {"role": 0, "joint": "Lips"}})"), "k.json"),
                      Contains("k.json: interactions[0] 'Hug', contacts[0]: a contact joins two different roles"));
    CHECK_THROWS_WITH(smd::parse_library(with("{" + a + R"("b": {"role": 3, "joint": "Lips"}})"), "k.json"),
                      Contains("contacts[0], member 'b', member 'role': role index 3 out of range"));
    CHECK_THROWS_WITH(smd::parse_library(with("{" + a + R"("b": {"role": 1, "joint": []}})"), "k.json"),
                      Contains("contacts[0], member 'b', member 'joint': needs at least one joint name"));
    CHECK_THROWS_WITH(
        smd::parse_library(with("{" + a + R"("b": {"role": 1, "joint": "Lips"}, "stage": "climax"})"), "k.json"),
        Contains("contacts[0], member 'stage': unknown stage 'climax'"));
    CHECK_THROWS_WITH(
        smd::parse_library(with("{" + a + R"("b": {"role": 1, "joint": "Lips"}, "phase": 1.5})"), "k.json"),
        Contains("contacts[0], member 'phase': must be within [0, 1]"));
    CHECK_THROWS_WITH(
        smd::parse_library(with("{" + a + R"("b": {"role": 1, "joint": "Lips"}, "target": "both"})"), "k.json"),
        Contains("contacts[0], member 'target': unknown target 'both' (expected mean, a or b"));
    CHECK_THROWS_WITH(smd::parse_library(with("{" + a + R"("b": {"role": 1, "joint": "Lips"}, "when": 1})"), "k.json"),
                      Contains("contacts[0]: unknown member 'when'"));
}

TEST_CASE("library templates: round trip to 5 decimals, and bad templates are located") {
    std::mt19937_64 rng(41);
    std::uniform_real_distribution<double> u(-3.0, 3.0);
    smd::Library library;
    smd::ActionSpec learned;
    learned.name = "Circle";
    learned.pattern = "T_X+ T_Y+";
    for (const std::size_t points : {std::size_t{2}, std::size_t{5}, std::size_t{32}}) {
        std::vector<std::array<double, 6>> path(points);
        for (auto& p : path)
            for (double& c : p) c = u(rng);
        learned.templates.push_back(path);
    }
    learned.templates[0][0] = {0.123456789, -0.987654321, 1e-7, -2.5, 0.0, 1.0};
    library.actions.push_back(learned);
    smd::ActionSpec written;
    written.name = "Wave";
    written.pattern = "(R_Z R_N_Z)+";
    library.actions.push_back(written);

    const std::string text = smd::format_library(library);
    CHECK_THAT(text, Contains("0.12346") && Contains("-0.98765"));
    CHECK_THAT(text, !Contains("0.123456789"));
    const smd::Library back = smd::parse_library(text, "t.library.json");
    require_same_library(library, back);
    REQUIRE(back.actions[0].templates.size() == 3);
    for (std::size_t t = 0; t < 3; ++t) {
        REQUIRE(back.actions[0].templates[t].size() == learned.templates[t].size());
        for (std::size_t k = 0; k < learned.templates[t].size(); ++k)
            for (std::size_t c = 0; c < 6; ++c)
                CHECK(std::abs(back.actions[0].templates[t][k][c] - learned.templates[t][k][c]) <= 5.0001e-6);
    }
    CHECK(back.actions[0].templates[0][0][2] == 0.0);
    CHECK(back.actions[1].templates.empty());
    // The action without templates has no "templates" member, and a second round changes nothing.
    CHECK(text.find("templates") == text.rfind("templates"));
    CHECK(smd::format_library(back) == text);

    const auto with = [](const std::string& templates) {
        return R"({"format": "smd-library/1", "actions": [{"name": "A", "pattern": "T_Z", "templates": )" +
               templates + "}]}";
    };
    const std::string point = "[0, 1, 2, 3, 4, 5]";
    CHECK(smd::parse_library(with("[[" + point + ", " + point + "]]"), "ok.json").actions[0].templates.size() == 1);
    CHECK(smd::parse_library(with("[]"), "ok.json").actions[0].templates.empty());
    CHECK_THROWS_WITH(smd::parse_library(with("[[" + point + ", [0, 1, 2, 3, 4]]]"), "p.json"),
                      Contains("p.json: actions[0] 'A', member 'templates'[0][1]: a template point has 6 numbers, got 5"));
    CHECK_THROWS_WITH(smd::parse_library(with("[[" + point + ", " + point + "], [" + point + ", [0, 1, \"2\", 3, 4, 5]]]"), "s.json"),
                      Contains("s.json: line 1, column 157: actions[0] 'A', member 'templates'[1][1][2]: expected a number"));
    CHECK_THROWS_WITH(smd::parse_library(with("[[" + point + ", [0, 1, 1e999, 3, 4, 5]]]"), "f.json"),
                      Contains("f.json: line 1, column") && Contains("non-finite number '1e999'"));
    CHECK_THROWS_WITH(smd::parse_library(with("[[" + point + "]]"), "o.json"),
                      Contains("o.json: actions[0] 'A', member 'templates'[0]: a template has 2 to 1024 points, got 1"));
    CHECK_THROWS_WITH(smd::parse_library(with("[[" + point + ", " + point + "], []]"), "e.json"),
                      Contains("e.json: actions[0] 'A', member 'templates'[1]: a template has 2 to 1024 points, got 0"));
    CHECK_THROWS_WITH(smd::parse_library(with("[" + point + "]"), "n.json"),
                      Contains("n.json: line 1, column 88: actions[0] 'A', member 'templates'[0][0]"));
    CHECK_THROWS_WITH(smd::parse_library(with("{}"), "a.json"), Contains("a.json: line 1, column 86: actions[0] 'A', member 'templates'"));
    const auto templates = [&](std::size_t count) {
        std::string out = "[";
        for (std::size_t t = 0; t < count; ++t) out += (t ? ", [" : "[") + point + ", " + point + "]";
        return out + "]";
    };
    const std::string most = templates(smd::kMaxTemplates), many = templates(smd::kMaxTemplates + 1);
    CHECK(smd::parse_library(with(most), "m.json").actions[0].templates.size() == smd::kMaxTemplates);
    CHECK_THROWS_WITH(smd::parse_library(with(many), "m.json"),
                      Contains("m.json: actions[0] 'A', member 'templates': more than 64 templates (65)"));
}
