// Method 1 of thesis §6.2.2 (smd/story/placement.hpp) on random close-and-facing two-character Kiss
// and Slap scenes with a bystander, synthesized from scripts (smd-synth's law) with their truth:
//  - the mover stands within 2 cm and 5° of the library's relative placement at the interaction's
//    first frame, as the trajectory transfer places the characters;
//  - every action after the interaction starts t_off = 2δt later on every track, the interaction's
//    parts δt later, and nothing before moves;
//  - the implicit walks are read back as the walk they play by recognition (§6.4);
//  - no pops: the transfer's joint-speed bound across every transition of the placed scene (walks,
//    waits, interactions and contact-deformed clips);
//  - with PlacementTime::shorten nothing moves in time and the parts are 2δt shorter.
#include <smd/animation/pose.hpp>
#include <smd/animation/scene_transfer.hpp>
#include <smd/animation/segment_extras.hpp>
#include <smd/io.hpp>
#include <smd/recognition/recognize.hpp>
#include <smd/recognition/synth.hpp>
#include <smd/story/placement.hpp>

#include "../animation/transfer_fixture.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <glm/gtc/quaternion.hpp>

#include <cmath>
#include <numbers>
#include <random>

namespace an = smd::animation;
namespace rc = smd::recognition;
namespace st = smd::story;

namespace {

constexpr double kPi = std::numbers::pi;

double wrap(double a) { return a - 2.0 * kPi * std::round(a / (2.0 * kPi)); }

struct SceneCase {
    smd::Take take;
    smd::ActionList truth;
    bool kiss = true;
    double gap = 0.0;
};

// Two props walk up to each other (a pause or none), perform the interaction's roles together, then
// each does something else; a third walks about the whole time. As tests/tools/interaction_scenes.py.
SceneCase random_scene(std::mt19937_64& rng, bool kiss, const smd::Library& library, double part_seconds = 0.0) {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const double gap = kiss ? 0.35 + 0.25 * unit(rng) : 0.6 + 0.4 * unit(rng);
    const double theta = 2.0 * kPi * unit(rng);
    const glm::dvec3 axis(std::sin(theta), 0.0, std::cos(theta));
    const glm::dvec3 centre(4.0 * unit(rng) - 2.0, 1.0, 4.0 * unit(rng) - 2.0);
    const double approach = 0.5 + 0.4 * unit(rng);
    const double pause = unit(rng) < 0.5 ? 0.3 : 0.0;
    rc::Script script;
    script.rate_hz = unit(rng) < 0.5 ? 60.0 : 90.0;
    for (int k = 0; k < 2; ++k) {
        const double side = k == 0 ? -1.0 : 1.0;
        const glm::dvec3 end = centre + axis * (side * gap / 2.0);
        const glm::dvec3 start = end + axis * (side * approach);
        rc::ScriptTrack t;
        t.id = k == 0 ? "a" : "b";
        t.start = rc::pose_from_yaw(start, std::atan2(-side * axis.x, -side * axis.z));
        const double walk = 1.3 + 0.4 * unit(rng);
        t.actions.push_back({"Idle", 0.5 + (1.7 - walk), std::nullopt, std::nullopt, {}, "", 0, {}, {}});
        t.actions.push_back({"Walk", walk, end, std::nullopt, {}, "", 0, {}, {}});
        t.actions.push_back({"Idle", 0.3 + pause, std::nullopt, std::nullopt, {}, "", 0, {}, {}});
        rc::ScriptAction part;
        part.interaction = kiss ? "Kiss" : "Slap";
        part.role = std::size_t(k);
        part.duration = part_seconds > 0.0 ? part_seconds : kiss ? 0.7 : 0.6;
        t.actions.push_back(part);
        t.actions.push_back({"Idle", 0.6, std::nullopt, std::nullopt, {}, "", 0, {}, {}});
        t.actions.push_back({"Walk Back", 1.2, end + axis * (side * 0.6), std::nullopt, {}, "", 0, {}, {}});
        t.actions.push_back({"Idle", 0.5, std::nullopt, std::nullopt, {}, "", 0, {}, {}});
        script.tracks.push_back(t);
    }
    rc::ScriptTrack by;
    by.id = "bystander";
    const glm::dvec3 far = centre + glm::dvec3(axis.z, 0.0, -axis.x) * 3.0;
    by.start = rc::pose_from_yaw(far, theta);
    by.actions.push_back({"Idle", 1.0, std::nullopt, std::nullopt, {}, "", 0, {}, {}});
    by.actions.push_back({"Walk", 2.4, far + axis * 1.5, std::nullopt, {}, "", 0, {}, {}});
    by.actions.push_back({"Idle", 0.5, std::nullopt, std::nullopt, {}, "", 0, {}, {}});
    by.actions.push_back({"Walk", 1.5, far + axis * 2.5, std::nullopt, {}, "", 0, {}, {}});
    by.actions.push_back({"Idle", 0.7, std::nullopt, std::nullopt, {}, "", 0, {}, {}});
    script.tracks.push_back(by);
    rc::SynthParams synth;
    synth.seed = rng();
    std::vector<rc::SynthesizedAction> placed;
    SceneCase out;
    out.take = rc::synthesize_script(script, library, synth, &placed);
    out.truth = rc::truth_actions(out.take, placed, library);
    out.kiss = kiss;
    out.gap = gap;
    return out;
}

an::TransferredTrajectory stands(const smd::Track& track, const smd::TrackActions& actions) {
    const an::ActionClipSet& set = smd::test::mannequin_clips();
    an::SequenceParams sequence;
    sequence.fps = set.fps;
    return an::plan_sequence(track, actions.actions, set.clips, set.rig, an::Ground::plane(), sequence).trajectory;
}

const smd::TrackActions& list_of(const smd::ActionList& list, const std::string& id) {
    const smd::TrackActions* t = list.find(id);
    REQUIRE(t != nullptr);
    return *t;
}

std::size_t role_segment(const smd::TrackActions& t, const std::string& action) {
    for (std::size_t k = 0; k < t.actions.size(); ++k)
        if (t.actions[k].action == action) return k;
    FAIL("no " << action << " segment");
    return 0;
}

} // namespace

TEST_CASE("placement (method 1): movers stand where the interaction wants them, later actions start t_off later, "
          "the walks read as walks, no pops",
          "[story][placement]") {
    const smd::Library library = smd::read_library(smd::test::default_library_path());
    const an::ActionClipSet& set = smd::test::mannequin_clips();
    std::mt19937_64 rng(61);
    int walked = 0;
    for (int trial = 0; trial < 6; ++trial) {
        const bool kiss = trial % 2 == 0;
        const SceneCase scene = random_scene(rng, kiss, library);
        const smd::InteractionSpec& spec = *std::find_if(library.interactions.begin(), library.interactions.end(),
                                                         [&](const auto& s) { return s.name == (kiss ? "Kiss" : "Slap"); });
        INFO("trial " << trial << (kiss ? " Kiss" : " Slap") << ", props " << scene.gap << " m apart, "
                      << scene.take.rate_hz << " Hz");
        REQUIRE(scene.truth.interactions.size() == 1);
        an::SceneParams params;
        params.interactions = library.interactions;
        params.actions_source = "scene.actions.json";
        st::PlacementParams placement;
        placement.all = true;
        const st::Placement out =
            st::place_interactions(scene.take, scene.truth, library, an::SceneCast{&set, {}}, an::Ground::plane(),
                                   params, placement);
        for (const std::string& w : out.warnings)
            UNSCOPED_INFO("warning: " << w);
        REQUIRE(out.placed.size() == 1);
        const st::PlacedInteraction& p = out.placed[0];
        CHECK(p.tracks == std::vector<std::string>{"a", "b"});
        CHECK(p.delta > 0.0);
        CHECK(p.t_off == Approx(2.0 * p.delta));
        const std::string part0 = kiss ? "Kiss" : "Slap", part1 = kiss ? "Kiss" : "Slapped";

        // 1. Where the characters stand at the interaction's first frame.
        const smd::TrackActions& la = list_of(out.actions, "a");
        const smd::TrackActions& lb = list_of(out.actions, "b");
        const smd::ActionSegment& ra = la.actions[role_segment(la, part0)];
        const smd::ActionSegment& rb = lb.actions[role_segment(lb, part1)];
        const an::TransferredTrajectory sa = stands(*out.take.find("a"), la);
        const an::TransferredTrajectory sb = stands(*out.take.find("b"), lb);
        const glm::dvec3 offset(spec.placement[0].offset[0], 0.0, spec.placement[0].offset[2]);
        glm::dvec3 want = sa.points[ra.first] + glm::angleAxis(sa.yaw[ra.first], glm::dvec3(0, 1, 0)) * offset;
        glm::dvec3 got = sb.points[rb.first];
        got.y = want.y = 0.0;
        const double yaw_error = wrap(sb.yaw[rb.first] - sa.yaw[ra.first] - spec.placement[0].yaw);
        INFO("mover " << glm::length(got - want) << " m and " << yaw_error * 180.0 / kPi
                      << "° from its place, after walking " << p.roles[1].distance << " m with "
                      << p.roles[1].walk_action);
        CHECK(glm::length(got - want) < 0.02);
        CHECK(std::abs(yaw_error) < 5.0 * kPi / 180.0);
        // The facing the sequence plays (the yaw smoothed over the transition window) agrees too.
        double mean = 0.0;
        int count = 0;
        for (std::size_t i = rb.first; i < sb.yaw.size() && out.take.find("b")->samples[i].t <= rb.t0 + 0.15; ++i, ++count)
            mean += sb.yaw[i];
        for (std::size_t i = rb.first; i-- > 0 && out.take.find("b")->samples[i].t >= rb.t0 - 0.15; ++count)
            mean += sb.yaw[i];
        CHECK(std::abs(wrap(mean / count - sa.yaw[ra.first] - spec.placement[0].yaw)) < 5.0 * kPi / 180.0);
        walked += p.roles[1].walk_seconds > 0.0;

        // 2. Time: before the walks nothing moves; the parts start δt later; everything after, 2δt.
        for (const smd::TrackActions& before : scene.truth.tracks) {
            const smd::TrackActions& after = list_of(out.actions, before.id);
            std::size_t k = 0;
            for (const smd::ActionSegment& s : before.actions) {
                const bool part = s.action == part0 || s.action == part1;
                const double shift = s.t0 < p.walks_start ? 0.0 : part ? p.delta : p.t_off;
                while (k < after.actions.size() &&
                       !(after.actions[k].action == s.action && std::abs(after.actions[k].t0 - (s.t0 + shift)) < 1e-9))
                    ++k;
                INFO("track " << before.id << ": " << s.action << " at " << s.t0 << " s should start at "
                              << s.t0 + shift);
                REQUIRE(k < after.actions.size());
                if (!(part && before.id != "bystander")) CHECK(after.actions[k].t1 - after.actions[k].t0 == Approx(s.t1 - s.t0));
            }
        }
        CHECK(out.actions.interactions[0].t0 == Approx(scene.truth.interactions[0].t0 + p.delta));

        // 3. The implicit walk, cut out of the placed take, is recognized as the walk it plays.
        if (p.roles[1].walk_seconds > 0.0) {
            const smd::Track& b = *out.take.find("b");
            smd::Track walk;
            walk.id = "walk";
            walk.samples.assign(b.samples.begin() + std::ptrdiff_t(p.roles[1].walk_first - 1),
                                b.samples.begin() + std::ptrdiff_t(p.roles[1].walk_last + 1));
            const smd::TrackActions read = rc::recognize_track(walk, out.take.rate_hz, library);
            std::string seen;
            for (const smd::ActionSegment& s : read.actions)
                seen += s.action + " ";
            INFO("recognized: " << seen);
            REQUIRE(!read.actions.empty());
            std::size_t covered = 0;
            for (const smd::ActionSegment& s : read.actions)
                if (s.action == p.roles[1].walk_action) covered += s.last - s.first + 1;
            CHECK(double(covered) >= 0.8 * double(walk.samples.size()));
        }
    }
    CHECK(walked >= 4); // most scenes need the mover to walk
}

// The movers stand one way and walk off another (a straight leg towards their place, or the scripted
// walk after a return): the sequence turns them on the spot over as long as max_turn_rate needs.
TEST_CASE("placement (method 1): the transfer's joint-speed bound across walks, waits and interactions",
          "[story][placement]") {
    const smd::Library library = smd::read_library(smd::test::default_library_path());
    const an::ActionClipSet& set = smd::test::mannequin_clips();
    std::mt19937_64 rng(61);
    for (int trial = 0; trial < 6; ++trial) {
        const bool kiss = trial % 2 == 0;
        const SceneCase scene = random_scene(rng, kiss, library);
        INFO("trial " << trial << (kiss ? " Kiss" : " Slap"));
        an::SceneParams params;
        params.interactions = library.interactions;
        st::PlacementParams placement;
        placement.all = true;
        const st::Placement out = st::place_interactions(scene.take, scene.truth, library, an::SceneCast{&set, {}},
                                                         an::Ground::plane(), params, placement);
        const an::Scene played = an::transfer_scene(out.take, out.actions, set, an::Ground::plane(), params);
        const std::vector<an::InteractionRecord> records =
            an::read_interaction_extras(played.gltf.scene_extras_json, "", "");
        REQUIRE(records.size() == 1);
        for (const an::GltfOutputCharacter& c : played.gltf.characters) {
            const std::vector<an::SegmentRecord> segments =
                an::read_segments_extras(c.animations.front().extras_json, "", "");
            const an::Clip& clip = c.animations.front().clip;
            const std::vector<double> turn = smd::test::turn_speeds(c.skeleton, an::to_matrix(c.placement), clip);
            for (std::size_t s = 0; s + 1 < segments.size(); ++s) {
                const smd::test::BoundaryTurn x = smd::test::boundary_turn(turn, clip.rate_hz, segments[s], segments[s + 1]);
                INFO(c.name << ": " << segments[s].action << " -> " << segments[s + 1].action << " at " << segments[s].t1
                            << " s: " << x.inside << " rad/s inside, " << x.around << " around");
                CHECK(x.inside <= 1.5 * x.around + 1.0);
            }
        }
    }
}

TEST_CASE("placement (method 1), shortened: nothing moves in time, the parts give the walks their time",
          "[story][placement]") {
    const smd::Library library = smd::read_library(smd::test::default_library_path());
    const an::ActionClipSet& set = smd::test::mannequin_clips();
    std::mt19937_64 rng(5);
    const SceneCase scene = random_scene(rng, true, library, 3.0);
    an::SceneParams params;
    params.interactions = library.interactions;
    st::PlacementParams placement;
    placement.all = true;
    placement.time = st::PlacementTime::shorten;
    const st::Placement out = st::place_interactions(scene.take, scene.truth, library, an::SceneCast{&set, {}},
                                                     an::Ground::plane(), params, placement);
    for (const std::string& w : out.warnings)
        UNSCOPED_INFO("warning: " << w);
    REQUIRE(out.placed.size() == 1);
    CHECK(out.placed[0].t_off == 0.0);
    for (std::size_t k = 0; k < scene.take.tracks.size(); ++k) {
        REQUIRE(out.take.tracks[k].samples.size() == scene.take.tracks[k].samples.size());
        for (std::size_t i = 0; i < scene.take.tracks[k].samples.size(); ++i)
            REQUIRE(out.take.tracks[k].samples[i].t == scene.take.tracks[k].samples[i].t);
    }
    const smd::ActionSegment& before = list_of(scene.truth, "a").actions[role_segment(list_of(scene.truth, "a"), "Kiss")];
    const smd::ActionSegment& after = list_of(out.actions, "a").actions[role_segment(list_of(out.actions, "a"), "Kiss")];
    CHECK(after.t0 > before.t0);
    CHECK(after.t1 < before.t1);
    CHECK(out.actions.interactions[0].t1 - out.actions.interactions[0].t0 ==
          Approx(scene.truth.interactions[0].t1 - scene.truth.interactions[0].t0 - 2.0 * out.placed[0].delta));
    // Untouched: the bystander's list.
    CHECK(list_of(out.actions, "bystander").actions.size() == list_of(scene.truth, "bystander").actions.size());
}

TEST_CASE("placement (method 1): only the interactions asked for, and what cannot be placed is said", "[story][placement]") {
    const smd::Library library = smd::read_library(smd::test::default_library_path());
    const an::ActionClipSet& set = smd::test::mannequin_clips();
    std::mt19937_64 rng(7);
    const SceneCase scene = random_scene(rng, false, library);
    an::SceneParams params;
    params.interactions = library.interactions;
    // The default library's interactions play by contacts: without `all`, nothing is placed.
    const st::Placement none = st::place_interactions(scene.take, scene.truth, library, an::SceneCast{&set, {}},
                                                      an::Ground::plane(), params, {});
    CHECK(none.placed.empty());
    CHECK(none.take.tracks[0].samples.size() == scene.take.tracks[0].samples.size());
    // An interaction whose track does not play its role there is left alone, with a warning.
    smd::ActionList wrong = scene.truth;
    wrong.interactions[0].tracks = {"a", "bystander"};
    st::PlacementParams all;
    all.all = true;
    const st::Placement skipped = st::place_interactions(scene.take, wrong, library, an::SceneCast{&set, {}},
                                                         an::Ground::plane(), params, all);
    CHECK(skipped.placed.empty());
    REQUIRE(skipped.warnings.size() == 1);
    CHECK_THAT(skipped.warnings[0], Catch::Matchers::Contains("track 'bystander' plays no 'Slapped' there; not placed"));
}
