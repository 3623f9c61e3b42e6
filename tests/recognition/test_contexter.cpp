// The Contexter (thesis §6.2.1, §6.3): interactions found across tracks, their constraints on and off
// their thresholds, role assignment against brute force, behaviour states, priority over single
// actions, streaming = batch. Tracks are built by hand here (a token stream per track, each token 3
// samples, the prop standing where the test puts it) so that each rule is tested alone; whole
// synthesized scenes are tested in test_synth_interactions.cpp and tests/tools.
#include <smd/recognition/contexter.hpp>
#include <smd/recognition/pattern.hpp>
#include <smd/recognition/recognize.hpp>

#include <catch2/catch.hpp>

#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <set>
#include <sstream>

using namespace smd::recognition;

namespace {

constexpr double kRate = 30.0;
constexpr std::size_t kSamplesPerToken = 3;

// A prop standing at `p` (ground x, z), facing `yaw` (0 = +Z), performing `tokens` one after another.
struct Performer {
    smd::Track track;
    std::vector<TokenEvent> events;
};

Performer perform(const std::string& id, glm::dvec2 p, double yaw, const std::vector<std::string>& tokens) {
    Performer out;
    out.track.id = id;
    const glm::dquat q = glm::angleAxis(yaw, glm::dvec3(0.0, 1.0, 0.0));
    for (std::size_t k = 0; k < tokens.size(); ++k) {
        TokenEvent e;
        e.token = *token_from_name(tokens[k]);
        e.first = k * kSamplesPerToken;
        e.last = e.first + kSamplesPerToken - 1;
        e.t0 = double(e.first) / kRate;
        e.t1 = double(e.last) / kRate;
        out.events.push_back(e);
        for (std::size_t s = 0; s < kSamplesPerToken; ++s)
            out.track.samples.push_back({double(e.first + s) / kRate, glm::dvec3(p.x, 1.0, p.y), q});
    }
    return out;
}

std::vector<std::string> repeat(const std::string& token, std::size_t n) { return std::vector<std::string>(n, token); }

std::vector<std::string> join(std::initializer_list<std::vector<std::string>> parts) {
    std::vector<std::string> out;
    for (const auto& p : parts)
        out.insert(out.end(), p.begin(), p.end());
    return out;
}

// The thesis's Kiss gesture (§6.5): back, forward, back, forward, each stroke three tokens.
std::vector<std::string> kiss() {
    return join({repeat("T_N_Z", 3), repeat("T_Z", 3), repeat("T_N_Z", 3), repeat("T_Z", 3)});
}
std::vector<std::string> slap() { return join({repeat("T_N_Z", 3), repeat("T_Z", 3)}); }
std::vector<std::string> still(std::size_t n) { return repeat("T_STILL", n); }

smd::ActionSpec action(const std::string& name, const std::string& pattern, bool cyclic = false) {
    smd::ActionSpec a;
    a.name = name;
    a.pattern = pattern;
    a.cyclic = cyclic;
    return a;
}

smd::Constraint distance(int a, int b, smd::Zone zone) {
    smd::Constraint c;
    c.type = smd::Constraint::Type::distance;
    c.a = a;
    c.b = b;
    c.zone = zone;
    return c;
}
smd::Constraint view(int from, int to, double min_dot) {
    smd::Constraint c;
    c.type = smd::Constraint::Type::view;
    c.a = from;
    c.b = to;
    c.min_dot = min_dot;
    return c;
}

// Idle, Punch (which reads the Kiss's first three strokes) and Dismiss (which reads a Kiss starting
// forward), the Kiss and Slap/Slapped interactions as §6.5 defines them.
smd::Library thesis_library() {
    smd::Library lib;
    lib.actions = {action("Idle", "(T_STILL)+", true), action("Punch", "((T_X_Z)*) (T_N_Z)+ (T_Z)+ (T_N_Z)+"),
                   action("Dismiss", "(T_Z)+ (T_N_Z)+ (T_Z)+ (T_N_Z)+ (T_Z)*"), action("Side Step", "(T_X)+")};
    smd::InteractionSpec k;
    k.name = "Kiss";
    k.roles = {{"Kiss", "(T_N_Z)+ (T_Z)+ (T_N_Z)+ (T_Z)+", {}, {}}, {"Kiss", "(T_N_Z)+ (T_Z)+ (T_N_Z)+ (T_Z)+", {}, {}}};
    k.constraints = {distance(0, 1, smd::Zone::intimate), view(0, 1, 0.5), view(1, 0, 0.5)};
    smd::InteractionSpec s;
    s.name = "Slap";
    s.roles = {{"Slap", "(T_N_Z)+ (T_Z)+", {}, {}}, {"Slapped", "(T_STILL)+", {}, {}}};
    s.constraints = {distance(0, 1, smd::Zone::personal), view(0, 1, 0.5), view(1, 0, 0.5)};
    lib.interactions = {k, s};
    return lib;
}

ContextParams params(double radius = 0.3) {
    ContextParams p;
    p.default_radius = radius;
    return p;
}

ContextOutput run(const smd::Library& lib, const std::vector<Performer>& performers, const ContextParams& p) {
    std::vector<const smd::Track*> tracks;
    std::vector<std::vector<TokenEvent>> events;
    for (const Performer& x : performers) {
        tracks.push_back(&x.track);
        events.push_back(x.events);
    }
    return recognize_scene(lib, tracks, events, p);
}

std::vector<std::string> actions_of(const std::vector<MatchedSegment>& segments) {
    std::vector<std::string> out;
    out.reserve(segments.size());
    for (const MatchedSegment& s : segments)
        out.push_back(s.segment.action);
    return out;
}

std::string describe(const ContextOutput& out) {
    std::ostringstream s;
    for (const smd::InteractionOccurrence& o : out.interactions) {
        s << o.interaction << "(";
        for (const std::string& t : o.tracks)
            s << t << " ";
        s << o.t0 << "-" << o.t1 << ") ";
    }
    for (const auto& track : out.tracks) {
        s << "|";
        for (const MatchedSegment& m : track)
            s << " " << m.segment.action << "[" << m.segment.first << "-" << m.segment.last << "]";
    }
    return s.str();
}

// What the Matcher alone reads on a performer (an interaction that fails changes nothing).
std::vector<std::string> alone(const smd::Library& lib, const Performer& p) {
    return actions_of(match(lib, p.events));
}

} // namespace

TEST_CASE("Contexter: the thesis's Kiss is found when close and facing, with its roles' samples", "[contexter]") {
    const smd::Library lib = thesis_library();
    const std::vector<std::string> tokens = join({still(6), kiss(), still(6)});
    const std::vector<Performer> scene = {perform("knight", {0.0, 0.0}, 0.0, tokens),
                                          perform("witch", {0.0, 0.5}, std::numbers::pi, tokens)};
    const ContextOutput out = run(lib, scene, params());
    INFO(describe(out));
    REQUIRE(out.interactions.size() == 1);
    CHECK(out.interactions[0].interaction == "Kiss");
    CHECK(out.interactions[0].tracks == std::vector<std::string>{"knight", "witch"});
    CHECK(out.interactions[0].t0 == Approx(18.0 / kRate));
    CHECK(out.interactions[0].t1 == Approx((18.0 + 36.0 - 1.0) / kRate));
    for (const auto& track : out.tracks) {
        CHECK(actions_of(track) == std::vector<std::string>{"Idle", "Kiss", "Idle"});
        CHECK(track[1].segment.first == 18);
        CHECK(track[1].segment.last == 18 + 36 - 1);
        CHECK(!track[1].action_index);
    }
}

TEST_CASE("Contexter: no Kiss when far apart, turned away or out of sync; the tracks read alone", "[contexter]") {
    smd::Library lib = thesis_library();
    lib.interactions.pop_back(); // the Kiss alone (Slap/Slapped: below)
    const std::vector<std::string> tokens = join({still(6), kiss(), still(6)});
    const std::vector<std::string> alone_reading = alone(lib, perform("x", {0, 0}, 0.0, tokens));
    REQUIRE(alone_reading != std::vector<std::string>{"Idle", "Kiss", "Idle"});
    auto none = [&](const std::vector<Performer>& scene) {
        const ContextOutput out = run(lib, scene, params());
        INFO(describe(out));
        CHECK(out.interactions.empty());
        for (std::size_t i = 0; i < scene.size(); ++i)
            CHECK(actions_of(out.tracks[i]) == alone(lib, scene[i]));
    };
    SECTION("far apart: 5 m") {
        none({perform("a", {0, 0}, 0.0, tokens), perform("b", {0, 5}, std::numbers::pi, tokens)});
    }
    SECTION("turned away: b shows a its back") {
        none({perform("a", {0, 0}, 0.0, tokens), perform("b", {0, 0.5}, 0.0, tokens)});
    }
    SECTION("out of sync: b performs its part after a's") {
        none({perform("a", {0, 0}, 0.0, join({still(6), kiss(), still(40)})),
              perform("b", {0, 0.5}, std::numbers::pi, join({still(6 + 12 + 20), kiss(), still(6)}))});
    }
}

TEST_CASE("Contexter: a gesture that is one role whole is not read as pieces of another", "[contexter]") {
    // Kiss out of sync with a still partner: the Kiss gesture holds two Slap gestures, and the
    // partner stands still as Slapped asks. The whole gesture is the Kiss role's: no Slap.
    const smd::Library lib = thesis_library();
    const std::vector<Performer> scene = {
        perform("a", {0, 0}, 0.0, join({still(6), kiss(), still(40)})),
        perform("b", {0, 0.5}, std::numbers::pi, join({still(6 + 12 + 20), kiss(), still(6)}))};
    const ContextOutput out = run(lib, scene, params());
    INFO(describe(out));
    CHECK(out.interactions.empty());
    // A slap alone, with the partner still, is one.
    const ContextOutput slapped = run(lib, {perform("a", {0, 0}, 0.0, join({still(6), slap(), still(6)})),
                                            perform("b", {0, 0.8}, std::numbers::pi, still(24))},
                                      params());
    INFO(describe(slapped));
    REQUIRE(slapped.interactions.size() == 1);
    CHECK(slapped.interactions[0].interaction == "Slap");
    CHECK(actions_of(slapped.tracks[1]) == std::vector<std::string>{"Idle", "Slapped", "Idle"});
    CHECK(slapped.tracks[1][1].segment.first == slapped.tracks[0][1].segment.first); // cut to the slap
    CHECK(slapped.tracks[1][1].segment.last == slapped.tracks[0][1].segment.last);
}

TEST_CASE("Contexter: an action that begins with a role's gesture is not the role", "[contexter]") {
    // Stop is (T_N_Z)+ (T_Z)+ (T_Y)+ (T_N_Y)+: it begins with Slap's gesture. Performed close to a
    // still, facing partner it stays a Stop; a Slap performed straight after a walk (whose last
    // strokes run into it) is still a Slap.
    smd::Library lib = thesis_library();
    lib.actions.push_back(action("Stop", "(T_N_Z)+ (T_Z)+ (T_Y)+ (T_N_Y)+"));
    lib.actions.push_back(action("Walk", "(T_Z T_X_Z T_N_X_Z)+", true));
    const std::vector<std::string> stop = join({still(6), repeat("T_N_Z", 3), repeat("T_Z", 3), repeat("T_Y", 3),
                                                repeat("T_N_Y", 3), still(6)});
    const Performer partner = perform("b", {0, 0.8}, std::numbers::pi, still(stop.size()));
    const ContextOutput out = run(lib, {perform("a", {0, 0}, 0.0, stop), partner}, params());
    INFO(describe(out));
    CHECK(out.interactions.empty());
    CHECK(actions_of(out.tracks[0]) == std::vector<std::string>{"Idle", "Stop", "Idle"});

    std::vector<std::string> walk_slap = still(6);
    for (int cycle = 0; cycle < 3; ++cycle)
        for (const char* t : {"T_Z", "T_X_Z", "T_N_X_Z"})
            walk_slap.emplace_back(t);
    for (const char* t : {"T_Z", "T_X_Z"}) // an unfinished step
        walk_slap.emplace_back(t);
    const std::vector<std::string> rest = join({slap(), still(6)});
    walk_slap.insert(walk_slap.end(), rest.begin(), rest.end());
    const ContextOutput walked = run(
        lib, {perform("a", {0, 0}, 0.0, walk_slap), perform("b", {0, 0.8}, std::numbers::pi, still(walk_slap.size()))},
        params());
    INFO(describe(walked));
    REQUIRE(walked.interactions.size() == 1);
    CHECK(walked.interactions[0].interaction == "Slap");
}

TEST_CASE("Contexter: each constraint kind on and off its threshold", "[contexter]") {
    // One interaction of two roles (one gesture each), one constraint at a time.
    auto library_with = [](const smd::Constraint& c, bool any = false) {
        smd::Library lib;
        lib.actions = {action("Idle", "(T_STILL)+", true)};
        smd::InteractionSpec i;
        i.name = "Meet";
        i.roles = {{"Reach", "(T_X)+", {}, {}}, {"Reach", "(T_N_X)+", {}, {}}}; // a's and b's: roles apart
        i.constraints = {c};
        if (any) {
            smd::Constraint never;
            never.type = smd::Constraint::Type::distance;
            never.a = 0;
            never.b = 1;
            never.max_distance = 1e-6;
            i.constraints.push_back(never);
            i.any_constraint = true;
        }
        lib.interactions = {i};
        return lib;
    };
    const std::vector<std::string> tokens = join({still(4), repeat("T_X", 6), still(4)});
    const std::vector<std::string> tokens_b = join({still(4), repeat("T_N_X", 6), still(4)});
    // a at the origin facing +Z; b at distance d along direction `bearing` from a, facing `yaw_b`.
    auto found = [&](const smd::Library& lib, double d, double bearing, double yaw_b, double radius = 0.3) {
        const glm::dvec2 pb(d * std::sin(bearing), d * std::cos(bearing));
        const ContextOutput out = run(lib, {perform("a", {0, 0}, 0.0, tokens), perform("b", pb, yaw_b, tokens_b)},
                                      params(radius));
        return out.interactions.size();
    };
    const double pi = std::numbers::pi;
    SECTION("distance by zone: r_a + r_b times 1, 2, 4, 8") {
        const std::pair<smd::Zone, double> zones[] = {{smd::Zone::intimate, 1.0}, {smd::Zone::personal, 2.0},
                                                      {smd::Zone::social, 4.0}, {smd::Zone::public_zone, 8.0}};
        for (const auto& [zone, factor] : zones) {
            const smd::Library lib = library_with(distance(0, 1, zone));
            INFO(smd::to_string(zone));
            CHECK(found(lib, factor * 0.6 - 0.01, 0.0, pi) == 1);
            CHECK(found(lib, factor * 0.6 + 0.01, 0.0, pi) == 0);
            CHECK(found(lib, factor * 0.8 - 0.01, 0.0, pi, 0.4) == 1); // the radii count
        }
    }
    SECTION("distance in metres") {
        smd::Constraint c;
        c.type = smd::Constraint::Type::distance;
        c.a = 0;
        c.b = 1;
        c.max_distance = 1.5;
        CHECK(found(library_with(c), 1.49, 0.0, pi) == 1);
        CHECK(found(library_with(c), 1.51, 0.0, pi) == 0);
    }
    SECTION("view V(0, 1, 0.5): b within 60 degrees of a's forward") {
        const smd::Library lib = library_with(view(0, 1, 0.5));
        CHECK(found(lib, 1.0, pi / 3 - 0.02, 0.0) == 1);
        CHECK(found(lib, 1.0, pi / 3 + 0.02, 0.0) == 0);
        CHECK(found(lib, 1.0, -(pi / 3 - 0.02), 0.0) == 1);
        CHECK(found(lib, 1.0, pi, 0.0) == 0); // behind a
        // V(1, 0): b must see a; b facing away from a fails whatever a does.
        const smd::Library back = library_with(view(1, 0, 0.5));
        CHECK(found(back, 1.0, 0.0, pi) == 1);
        CHECK(found(back, 1.0, 0.0, 0.0) == 0);
    }
    SECTION("mutual view MV(0, 1, beta): dot of the forwards at most beta") {
        smd::Constraint c;
        c.type = smd::Constraint::Type::mutual_view;
        c.a = 0;
        c.b = 1;
        c.max_dot = -0.5; // facing each other within 60 degrees
        const smd::Library lib = library_with(c);
        CHECK(found(lib, 1.0, 0.0, pi) == 1);
        CHECK(found(lib, 1.0, 0.0, pi - (pi / 3 - 0.02)) == 1);
        CHECK(found(lib, 1.0, 0.0, pi - (pi / 3 + 0.02)) == 0);
        CHECK(found(lib, 1.0, 0.0, 0.0) == 0);
    }
    SECTION("combine any: one constraint that holds is enough") {
        CHECK(found(library_with(distance(0, 1, smd::Zone::intimate), true), 0.5, 0.0, pi) == 1);
        CHECK(found(library_with(distance(0, 1, smd::Zone::intimate), true), 2.0, 0.0, pi) == 0);
        CHECK(found(library_with(distance(0, 1, smd::Zone::intimate), false), 0.5, 0.0, pi) == 1);
    }
}

TEST_CASE("Contexter: role assignment on four tracks against brute force", "[contexter]") {
    // Slap/Slapped with a distance constraint only: role 0 gestures, role 1 stands still. Random
    // scenes of four props: which track slaps when, who stands where. The expected interactions are
    // found by trying every ordered pair of tracks directly (brute force over the 2!·C(4,2) = 12).
    smd::Library lib;
    lib.actions = {action("Idle", "(T_STILL)+", true), action("Step", "(T_X)+")};
    smd::InteractionSpec s;
    s.name = "Slap";
    s.roles = {{"Slap", "(T_N_Z)+ (T_Z)+", {}, {}}, {"Slapped", "(T_STILL)+", {}, {}}};
    smd::Constraint d;
    d.type = smd::Constraint::Type::distance;
    d.a = 0;
    d.b = 1;
    d.max_distance = 1.0;
    s.constraints = {d};
    lib.interactions = {s};
    std::mt19937 rng(7);
    for (int trial = 0; trial < 40; ++trial) {
        // Each track: still, then (maybe) a slap at one of two times, or steps (moving: never Slapped).
        std::vector<Performer> scene;
        std::vector<int> kind(4);
        std::vector<glm::dvec2> where(4);
        for (int i = 0; i < 4; ++i) {
            kind[static_cast<std::size_t>(i)] = std::uniform_int_distribution<int>(0, 3)(rng); // 0 still, 1 slap, 2 step
            where[static_cast<std::size_t>(i)] = {std::uniform_real_distribution<double>(0.0, 2.0)(rng),
                                                  std::uniform_real_distribution<double>(0.0, 2.0)(rng)};
            std::vector<std::string> tokens;
            switch (kind[static_cast<std::size_t>(i)]) {
            case 1: tokens = join({still(10), slap(), still(10)}); break;
            case 2: tokens = join({still(10), repeat("T_X", 6), still(10)}); break;
            default: tokens = still(26); break;
            }
            scene.push_back(perform("t" + std::to_string(i), where[static_cast<std::size_t>(i)], 0.0, tokens));
        }
        // Brute force: slapper i (kind 1), slapped j ≠ i still during the slap (kind 0 or 3, or 1
        // whose still stretches overlap... kept simple: kind 0/3), within 1 m. The Contexter takes
        // the earliest, then longest, non-overlapping ones: every slap is at the same time here, so
        // each slapper gets the first still partner in track order that is close, and each still
        // track is slapped at most once.
        std::vector<std::pair<std::size_t, std::size_t>> expected;
        std::set<std::size_t> busy;
        for (std::size_t i = 0; i < 4; ++i) {
            if (kind[i] != 1) continue;
            for (std::size_t j = 0; j < 4; ++j) {
                if (j == i || busy.count(j) || (kind[j] != 0 && kind[j] != 3)) continue;
                if (glm::length(where[i] - where[j]) > 1.0) continue;
                expected.emplace_back(i, j);
                busy.insert(j);
                break;
            }
        }
        const ContextOutput out = run(lib, scene, params());
        std::vector<std::pair<std::size_t, std::size_t>> got;
        for (const smd::InteractionOccurrence& o : out.interactions) {
            REQUIRE(o.tracks.size() == 2);
            got.emplace_back(std::size_t(o.tracks[0][1] - '0'), std::size_t(o.tracks[1][1] - '0'));
        }
        std::sort(got.begin(), got.end());
        std::sort(expected.begin(), expected.end());
        INFO("trial " << trial << ": " << describe(out));
        CHECK(got == expected);
    }
}

TEST_CASE("Contexter: three roles among four tracks try every k!·C(n,k) assignment", "[contexter]") {
    // A three-role interaction whose roles are told apart by their gestures (X, Y, Z strokes): only
    // one of the 4·3·2 = 24 assignments reads, whatever the track order.
    smd::Library lib;
    lib.actions = {action("Idle", "(T_STILL)+", true)};
    smd::InteractionSpec trio;
    trio.name = "Trio";
    trio.roles = {{"A", "(T_X)+", {}, {}}, {"B", "(T_Y)+", {}, {}}, {"C", "(T_Z)+", {}, {}}};
    lib.interactions = {trio};
    const std::vector<std::string> gesture[] = {repeat("T_Z", 5), repeat("T_STILL", 5), repeat("T_X", 5),
                                                repeat("T_Y", 5)};
    std::vector<int> order = {0, 1, 2, 3};
    do {
        std::vector<Performer> scene;
        scene.reserve(order.size());
        for (int i : order)
            scene.push_back(perform("g" + std::to_string(i), {0, 0}, 0.0,
                                    join({still(3), gesture[static_cast<std::size_t>(i)], still(3)})));
        const ContextOutput out = run(lib, scene, params());
        REQUIRE(out.interactions.size() == 1);
        CHECK(out.interactions[0].tracks == std::vector<std::string>{"g2", "g3", "g0"});
    } while (std::next_permutation(order.begin(), order.end()));
}

TEST_CASE("Contexter: an interaction has priority over a single action on the same tokens", "[contexter]") {
    // Dismiss reads a Kiss gesture that starts forward: alone, each track is Dismiss.
    smd::Library lib = thesis_library();
    lib.interactions[0].roles[0].pattern = "(T_Z)+ (T_N_Z)+ (T_Z)+ (T_N_Z)+";
    lib.interactions[0].roles[1].pattern = "(T_Z)+ (T_N_Z)+ (T_Z)+ (T_N_Z)+";
    const std::vector<std::string> tokens =
        join({still(6), repeat("T_Z", 3), repeat("T_N_Z", 3), repeat("T_Z", 3), repeat("T_N_Z", 3), still(6)});
    const Performer a = perform("a", {0, 0}, 0.0, tokens);
    REQUIRE(alone(lib, a) == std::vector<std::string>{"Idle", "Dismiss", "Idle"});
    const ContextOutput close = run(lib, {a, perform("b", {0, 0.5}, std::numbers::pi, tokens)}, params());
    INFO(describe(close));
    REQUIRE(close.interactions.size() == 1);
    CHECK(actions_of(close.tracks[0]) == std::vector<std::string>{"Idle", "Kiss", "Idle"});
    const ContextOutput far = run(lib, {a, perform("b", {0, 4}, std::numbers::pi, tokens)}, params());
    CHECK(far.interactions.empty());
    CHECK(actions_of(far.tracks[0]) == std::vector<std::string>{"Idle", "Dismiss", "Idle"});
}

TEST_CASE("Contexter: behaviour states block and enable actions and roles", "[contexter]") {
    // Fall requires standing and clears it; Get Up the reverse. Both read a T_N_Y stroke / T_Y
    // stroke; "Crouch" reads T_N_Y too and has no pre-condition, after Fall in the library.
    smd::Library lib;
    smd::ActionSpec fall = action("Fall", "(T_N_Y)+");
    fall.requires_state = {{"standing", true}};
    fall.sets_state = {{"standing", false}};
    smd::ActionSpec up = action("Get Up", "(T_Y)+");
    up.requires_state = {{"standing", false}};
    up.sets_state = {{"standing", true}};
    lib.actions = {action("Idle", "(T_STILL)+", true), fall, up, action("Crouch", "(T_N_Y)+")};
    lib.initial_state = {{"standing", true}};
    const std::vector<std::string> tokens = join({still(4), repeat("T_N_Y", 4), still(4), repeat("T_N_Y", 4),
                                                  still(4), repeat("T_Y", 4), still(4), repeat("T_N_Y", 4), still(4)});
    const ContextOutput out = run(lib, {perform("a", {0, 0}, 0.0, tokens)}, params());
    // The second fall cannot happen (already down): Crouch; Get Up then enables Fall again.
    CHECK(actions_of(out.tracks[0]) ==
          std::vector<std::string>{"Idle", "Fall", "Idle", "Crouch", "Idle", "Get Up", "Idle", "Fall", "Idle"});

    SECTION("the take's track overrides the initial state") {
        Performer lying = perform("b", {0, 0}, 0.0, join({still(4), repeat("T_N_Y", 4), still(4)}));
        lying.track.extra_json = R"({"state":{"standing":false}})";
        CHECK(actions_of(run(lib, {lying}, params()).tracks[0]) == std::vector<std::string>{"Idle", "Crouch", "Idle"});
    }
    SECTION("a role's pre-condition blocks the interaction; its post-condition applies at its end") {
        smd::Library with = thesis_library();
        with.interactions[1].roles[0].requires_state = {{"angry", true}};
        with.interactions[1].roles[0].sets_state = {{"angry", false}};
        const std::vector<std::string> twice = join({still(6), slap(), still(6), slap(), still(6)});
        const Performer colombine = perform("colombine", {0, 0}, 0.0, twice);
        const Performer pierrot = perform("pierrot", {0, 0.8}, std::numbers::pi, still(twice.size()));
        CHECK(run(with, {colombine, pierrot}, params()).interactions.empty()); // not angry
        with.initial_state = {{"angry", true}};
        const ContextOutput angry = run(with, {colombine, pierrot}, params());
        INFO(describe(angry));
        REQUIRE(angry.interactions.size() == 1); // the slap calms her: the second is not one
        CHECK(angry.interactions[0].interaction == "Slap");
        CHECK(angry.interactions[0].tracks == std::vector<std::string>{"colombine", "pierrot"});
        CHECK(actions_of(angry.tracks[1]) == std::vector<std::string>{"Idle", "Slapped", "Idle"});
    }
}

TEST_CASE("Contexter: an action's own speed constraint tells Walk from Run", "[contexter]") {
    smd::Library lib;
    smd::ActionSpec walk = action("Walk", "(T_Z)+", true);
    smd::ActionSpec run_action = action("Run", "(T_Z)+", true);
    smd::Constraint slow, fast;
    slow.type = fast.type = smd::Constraint::Type::speed;
    slow.max_speed = 1.5;
    fast.min_speed = 1.5;
    walk.constraints = {slow};
    run_action.constraints = {fast};
    lib.actions = {action("Idle", "(T_STILL)+", true), walk, run_action};
    auto moving = [](double speed) {
        Performer p = perform("a", {0, 0}, 0.0, join({still(3), repeat("T_Z", 10), still(3)}));
        for (std::size_t i = 9; i < 39; ++i)
            p.track.samples[i].p.z = speed * (p.track.samples[i].t - p.track.samples[9].t);
        for (std::size_t i = 39; i < p.track.size(); ++i)
            p.track.samples[i].p.z = p.track.samples[38].p.z;
        return p;
    };
    CHECK(actions_of(run(lib, {moving(1.0)}, params()).tracks[0]) == std::vector<std::string>{"Idle", "Walk", "Idle"});
    CHECK(actions_of(run(lib, {moving(2.5)}, params()).tracks[0]) == std::vector<std::string>{"Idle", "Run", "Idle"});
}

TEST_CASE("Contexter: streaming gives what batch gives, however the tracks' events interleave", "[contexter]") {
    const smd::Library lib = thesis_library();
    // Two tracks with several interactions and common pauses (where the Contexter may decide).
    const std::vector<std::string> a = join({still(40), kiss(), still(40), slap(), still(12), repeat("T_X", 5),
                                             still(40), kiss(), still(10)});
    const std::vector<std::string> b = join({still(40), kiss(), still(40), still(6), still(12), still(5),
                                             still(40), repeat("T_X", 12), still(10)});
    const std::vector<Performer> scene = {perform("a", {0, 0}, 0.0, a), perform("b", {0, 0.5}, std::numbers::pi, b)};
    const ContextOutput batch = run(lib, scene, params());
    INFO(describe(batch));
    REQUIRE(batch.interactions.size() == 2); // the Kiss, the Slap; the last kiss has no partner
    CHECK(batch.interactions[0].interaction == "Kiss");
    CHECK(batch.interactions[1].interaction == "Slap");
    CHECK(actions_of(batch.tracks[1])[2] == "Idle");

    // The same events pushed by time (as devices deliver them), output taken as it comes.
    for (const int seed : {1, 2, 3}) {
        Contexter streaming(lib, {&scene[0].track, &scene[1].track}, params());
        std::mt19937 rng(static_cast<unsigned>(seed));
        std::size_t next[2] = {0, 0};
        ContextOutput got;
        got.tracks.resize(2);
        auto collect = [&](ContextOutput part) {
            for (std::size_t i = 0; i < 2; ++i)
                got.tracks[i].insert(got.tracks[i].end(), part.tracks[i].begin(), part.tracks[i].end());
            got.interactions.insert(got.interactions.end(), part.interactions.begin(), part.interactions.end());
        };
        bool decided_early = false;
        while (next[0] < scene[0].events.size() || next[1] < scene[1].events.size()) {
            std::size_t i = std::uniform_int_distribution<std::size_t>(0, 1)(rng);
            if (next[i] == scene[i].events.size()) i = 1 - i;
            streaming.push(i, scene[i].events[next[i]++]);
            ContextOutput part = streaming.take();
            decided_early = decided_early || !part.tracks[0].empty() || !part.interactions.empty();
            collect(std::move(part));
        }
        CHECK(decided_early); // something was decided before the end of the take
        streaming.finish();
        collect(streaming.take());
        REQUIRE(got.interactions.size() == batch.interactions.size());
        for (std::size_t k = 0; k < got.interactions.size(); ++k) {
            CHECK(got.interactions[k].interaction == batch.interactions[k].interaction);
            CHECK(got.interactions[k].tracks == batch.interactions[k].tracks);
            CHECK(got.interactions[k].t0 == batch.interactions[k].t0);
        }
        for (std::size_t i = 0; i < 2; ++i)
            CHECK(got.tracks[i] == batch.tracks[i]);
    }
}

TEST_CASE("Contexter: without interactions or rules, recognition reads as before", "[contexter]") {
    // A library with one interaction but a one-track take: the Contexter reads it as the Matcher.
    const smd::Library lib = thesis_library();
    const Performer p = perform("a", {0, 0}, 0.0, join({still(40), kiss(), still(40), slap(), still(50), kiss()}));
    const ContextOutput out = run(lib, {p}, params());
    CHECK(out.interactions.empty());
    CHECK(out.tracks[0] == match(lib, p.events));
}
