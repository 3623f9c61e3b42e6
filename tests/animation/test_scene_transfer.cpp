// The main job as one call (scene_transfer.hpp) and the extras.segments contract
// (segment_extras.hpp): encode → decode round trips and located decoding errors; transfer_scene
// plays each track with actions exactly as transfer_sequence does, names characters after their
// tracks (unique), records every segment with its character in the scene's extras, plays unknown
// segments as Idle with a warning, and refuses lists that do not fit; ground_for_take falls back to
// the plane for a ground the doodle does not overhang.
#include <smd/animation/scene_transfer.hpp>
#include <smd/animation/segment_extras.hpp>
#include <smd/io.hpp>

#include "transfer_fixture.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <filesystem>

using namespace smd::animation;
using Catch::Matchers::Contains;

namespace {

using smd::test::mannequin_clips;

// 1 s still, then 2 m along +X in 2 s, then 1 s still, at 60 Hz from `start` seconds, offset by `at`.
smd::Track walker(const std::string& id, glm::dvec3 at, double start) {
    smd::Track t;
    t.id = id;
    for (int i = 0; i < 240; ++i) {
        const double s = i < 60 ? 0.0 : i < 180 ? (i - 60) / 120.0 : 1.0;
        t.samples.push_back({start + i / 60.0, at + glm::dvec3(2.0 * s, 1.0, 0.0), glm::dquat(1, 0, 0, 0)});
    }
    return t;
}

using smd::test::segment;

smd::TrackActions idle_walk_idle(const smd::Track& track) {
    return {track.id,
            {segment("Idle", 0, 60, track), segment("Walk", 60, 180, track), segment("Idle", 180, 239, track)},
            {}};
}

SceneParams scene_params() {
    SceneParams p;
    p.take_name = "two.smd.json";
    p.actions_source = "two.actions.json";
    return p;
}

} // namespace

TEST_CASE("extras.segments round-trips through its encoder and decoder", "[scene]") {
    SegmentRecord walk;
    walk.action = "Walk";
    walk.clip = "walk";
    walk.t0 = 0.25;
    walk.t1 = 2.0;
    walk.effort = smd::Effort{std::nullopt, 0.5, -1.0, std::nullopt};
    walk.cycles = 3;
    walk.last_cycle_fraction = 0.4;
    walk.character = "left";
    SegmentRecord idle;
    idle.action = "Idle";
    idle.clip = "idle";
    idle.t0 = 2.0;
    idle.t1 = 3.5;
    const std::vector<SegmentRecord> records{walk, idle};
    const std::string text = segments_extras_json(records, "take.smd.json");
    CHECK(read_segments_extras(text, "f.glb", "animation 'scene'") == records);
    // Defaults are left out; the take comes first.
    CHECK(segments_extras_json(std::vector<SegmentRecord>{idle}, "t") ==
          R"({"take":"t","segments":[{"action":"Idle","clip":"idle","t0":2.0,"t1":3.5}]})");
    CHECK(segments_extras_json({}) == R"({"segments":[]})");
    CHECK(read_segments_extras("", "f.glb", "animation 'a'").empty());
    CHECK(read_segments_extras(R"({"other":1})", "f.glb", "animation 'a'").empty());
}

TEST_CASE("extras.segments decoding names the file, the animation and the segment", "[scene]") {
    auto error = [](const std::string& text) {
        return smd::test::error_of([&] { read_segments_extras(text, "f.glb", "animation 'walk'"); });
    };
    CHECK(error(R"({"segments":3})") == "f.glb: animation 'walk', extras.segments: is not an array");
    CHECK(error(R"({"segments":[{"t0":0,"t1":1}]})") ==
          "f.glb: animation 'walk', extras.segments[0]: needs an 'action' name");
    CHECK(error(R"({"segments":[{"action":"Walk","t0":0,"t1":1},{"action":"Idle","t0":1}]})") ==
          "f.glb: animation 'walk', extras.segments[1]: needs a finite number 't1'");
    CHECK(error(R"({"segments":[{"action":"Walk","t0":2,"t1":1}]})") ==
          "f.glb: animation 'walk', extras.segments[0]: ends (t1) before it starts (t0)");
    CHECK_THAT(error(R"({"segments":[{"action":"Walk","t0":0,"t1":1,"effort":{"time":"fast"}}]})"),
               Contains("extras.segments[0]") && Contains("time"));
    // Efforts are read as action lists read them: in [-1, 1], no other member.
    CHECK_THAT(error(R"({"segments":[{"action":"Walk","t0":0,"t1":1,"effort":{"weight":1.5}}]})"),
               Contains("extras.segments[0], member 'effort'") && Contains("outside [-1, 1]"));
    CHECK_THAT(error(R"({"segments":[{"action":"Walk","t0":0,"t1":1,"effort":{"wieght":1}}]})"),
               Contains("unknown member"));
}

TEST_CASE("transfer_scene plays every track with actions as transfer_sequence does", "[scene]") {
    const ActionClipSet& clips = mannequin_clips();
    smd::Take take;
    take.rate_hz = 60.0;
    take.tracks = {walker("left", {0, 0, 0}, 0.0), walker("right", {0, 0, 2}, 0.0), walker("idle", {0, 0, 4}, 0.0)};
    take.tracks[1].character = "left"; // names its character, not its node: nodes are named after tracks
    smd::ActionList actions;
    actions.tracks = {idle_walk_idle(take.tracks[0]), idle_walk_idle(take.tracks[1])};
    actions.tracks[1].actions[2].match = smd::MatchKind::unknown;
    actions.tracks[1].actions[2].action = smd::kUnknownAction;
    SceneParams params = scene_params();
    params.debug_curves = true;
    std::vector<std::string> progress;
    params.on_track = [&](const std::string& id) { progress.push_back(id); };
    const Scene scene = transfer_scene(take, actions, clips, Ground::plane(), params);

    REQUIRE(scene.gltf.characters.size() == 2);
    CHECK(scene.gltf.characters[0].name == "left");
    CHECK(scene.gltf.characters[1].name == "right");
    CHECK(progress == std::vector<std::string>{"left", "right"});
    CHECK(scene.gltf.polylines.size() == 4); // each track's doodle and path
    CHECK(scene.gltf.surfaces.empty());      // the plane is not drawn
    CHECK_THAT(scene.warnings.front(), Contains("right: segment 3 ('unknown')") && Contains("playing Idle"));
    CHECK_THAT(scene.warnings.back(), Contains("track 'idle' has no actions; it is not animated"));

    // The first character's animation is transfer_sequence's, frame for frame.
    const Sequence direct = transfer_sequence(take.tracks[0], actions.tracks[0].actions, clips.clips, clips.rig,
                                              Ground::plane(), params.sequence);
    const Clip& played = scene.gltf.characters[0].animations.at(0).clip;
    REQUIRE(played.frame_count() == direct.clip.frame_count());
    for (std::size_t i = 0; i < played.frames().size(); ++i) {
        CHECK(played.frames()[i].translation == direct.clip.frames()[i].translation);
        CHECK(played.frames()[i].rotation == direct.clip.frames()[i].rotation);
    }
    const std::vector<SegmentRecord> own =
        read_segments_extras(scene.gltf.characters[0].animations[0].extras_json, "", "");
    CHECK(own == direct.segments);

    // The scene lists every character's segments, each naming its character; the take is named.
    const std::vector<SegmentRecord> all = read_segments_extras(scene.gltf.scene_extras_json, "", "");
    REQUIRE(all.size() == 6);
    CHECK(all[0].character == "left");
    CHECK(all[5].character == "right");
    CHECK(all[5].action == "Idle");
    CHECK_THAT(scene.gltf.scene_extras_json, Contains(R"("take":"two.smd.json")"));
}

TEST_CASE("transfer_scene: one clock for tracks that start at different times", "[scene]") {
    const ActionClipSet& clips = mannequin_clips();
    smd::Take take;
    take.rate_hz = 60.0;
    // The second track is the first moved 2 m and started 3 s later (what two devices give).
    take.tracks = {walker("first", {0, 0, 0}, 0.0), walker("late", {0, 0, 2}, 3.0)};
    smd::ActionList actions;
    actions.tracks = {idle_walk_idle(take.tracks[0]), idle_walk_idle(take.tracks[1])};
    const Scene scene = transfer_scene(take, actions, clips, Ground::plane(), scene_params());
    REQUIRE(scene.gltf.characters.size() == 2);
    const Clip& first = scene.gltf.characters[0].animations.at(0).clip;
    const Clip& late = scene.gltf.characters[1].animations.at(0).clip;
    // The scene lasts the take: 0 to 3 + 239/60 s, both characters over all of it.
    const double take_seconds = 3.0 + 239.0 / 60.0;
    CHECK(first.duration() == Approx(take_seconds).margin(1e-9));
    CHECK(late.duration() == Approx(take_seconds).margin(1e-9));
    REQUIRE(first.frame_count() == late.frame_count());

    // The late character holds its first pose until its track starts, then plays what the first
    // one played 3 s earlier, 2 m further along +Z: same motion, same relative place.
    const double rate = late.rate_hz;
    const std::size_t joints = late.joint_count();
    const std::size_t before = static_cast<std::size_t>(std::floor(3.0 * rate)); // last frame ≤ 3 s
    REQUIRE(before > 60);
    for (std::size_t f = 1; f <= before; ++f)
        for (std::size_t j = 0; j < joints; ++j) {
            CHECK(glm::length(late.frame(f)[j].translation - late.frame(0)[j].translation) < 1e-9);
            CHECK(std::abs(glm::dot(late.frame(f)[j].rotation, late.frame(0)[j].rotation)) > 1.0 - 1e-12);
        }
    CHECK(glm::length(late.frame(before + 8)[0].translation - late.frame(0)[0].translation) > 1e-3);
    const std::size_t pelvis = clips.rig.partition.pelvis;
    std::vector<Transform> a(joints), b(joints);
    for (int k = 0; k <= 39; ++k) {
        const double t = 0.1 * k;
        sample(first, t, a);
        sample(late, t + 3.0, b);
        INFO("t = " << t);
        CHECK(b[pelvis].translation.x == Approx(a[pelvis].translation.x).margin(0.01));
        CHECK(b[pelvis].translation.z - a[pelvis].translation.z == Approx(2.0).margin(0.01));
    }
    // After its track ends the first character holds its last pose.
    const std::size_t end_first = static_cast<std::size_t>(std::ceil(239.0 / 60.0 * rate));
    for (std::size_t f = end_first; f < first.frame_count(); ++f)
        CHECK(glm::length(first.frame(f)[pelvis].translation - first.frame(end_first)[pelvis].translation) < 1e-9);
    // The segments are at take times.
    const std::vector<SegmentRecord> segments =
        read_segments_extras(scene.gltf.characters[1].animations[0].extras_json, "", "");
    REQUIRE(!segments.empty());
    CHECK(segments.front().t0 == Approx(3.0).margin(1e-9));
    CHECK(segments.back().t1 == Approx(take_seconds).margin(1e-9));
}

TEST_CASE("transfer_scene refuses lists that do not fit the take or the library", "[scene]") {
    const ActionClipSet& clips = mannequin_clips();
    smd::Take take;
    take.rate_hz = 60.0;
    take.tracks = {walker("left", {0, 0, 0}, 0.0)};
    smd::ActionList actions;
    actions.tracks = {idle_walk_idle(take.tracks[0])};
    const SceneParams params = scene_params();

    smd::ActionList stranger = actions;
    stranger.tracks[0].id = "villain";
    CHECK(smd::test::error_of([&] { transfer_scene(take, stranger, clips, Ground::plane(), params); }) ==
          "two.actions.json: track 'villain': is not a track of two.smd.json");
    smd::ActionList unknown_action = actions;
    unknown_action.tracks[0].actions[1].action = "Moonwalk";
    CHECK_THAT(smd::test::error_of([&] { transfer_scene(take, unknown_action, clips, Ground::plane(), params); }),
               Contains("two.actions.json: track 'left', segment 2 ('Moonwalk'): the library has no action "
                        "'Moonwalk' (it has "));
    unknown_action.tracks[0].actions[1].action = "Wlak";
    CHECK_THAT(smd::test::error_of([&] { transfer_scene(take, unknown_action, clips, Ground::plane(), params); }),
               Contains("segment 2 ('Wlak'): the library has no action 'Wlak' (did you mean 'Walk'?) (it has 'Back "
                        "Flip', "));
    smd::ActionList empty = actions;
    empty.tracks[0].actions.clear();
    CHECK(smd::test::error_of([&] { transfer_scene(take, empty, clips, Ground::plane(), params); }) ==
          "two.actions.json: no track of two.smd.json has actions to transfer");
}

TEST_CASE("ground_for_take keeps a ground the doodle overhangs and falls back to the plane", "[scene]") {
    smd::Take take;
    take.rate_hz = 60.0;
    take.tracks = {walker("left", {0, 0, 0}, 0.0)}; // x from 0 to 2 m, z = 0
    auto flat = [](double, double) { return 0.1; };
    std::vector<std::string> warnings;
    const Ground far = ground_for_take({height_field(2, 10, 11, 10, 11, flat), {}}, take, "far.glb", warnings);
    CHECK(far.is_plane());
    REQUIRE(warnings.size() == 1);
    CHECK(warnings[0] == "far.glb: the doodle does not overhang this ground anywhere; using the plane y = 0");

    warnings.clear();
    const Ground half = ground_for_take({height_field(2, -1, 1, -1, 1, flat), {"a warning of the file"}}, take,
                                        "half.glb", warnings);
    CHECK_FALSE(half.is_plane());
    REQUIRE(warnings.size() == 2);
    CHECK(warnings[0] == "a warning of the file");
    CHECK_THAT(warnings[1], Contains("half.glb: ") && Contains(" of 240 doodle samples are outside the ground"));

    warnings.clear();
    const Ground whole = ground_for_take({height_field(2, -1, 3, -1, 1, flat), {}}, take, "whole.glb", warnings);
    CHECK_FALSE(whole.is_plane());
    CHECK(warnings.empty());
}

TEST_CASE("rest_bounding_radius: the mannequin's is the recognizers' default", "[scene]") {
    // The Contexter's Hall zones use r = kDefaultCharacterRadius when no character is given; the
    // bundled mannequin (the default library's character) must have that radius.
    const ActionClipSet& clips = mannequin_clips();
    const double r = rest_bounding_radius(clips);
    CHECK(r == Approx(smd::kDefaultCharacterRadius).margin(0.005));
    // T-pose arm span and height both about 1.75 m: the radius lies between half of each and the
    // half-diagonal of their box.
    CHECK(r > 0.8);
    CHECK(r < 1.25);
}

TEST_CASE("transfer_scene records the list's interactions in the scene's extras", "[scene]") {
    const ActionClipSet& clips = mannequin_clips();
    smd::Take take;
    take.rate_hz = 60.0;
    take.tracks = {walker("knight", {0, 0, 0}, 1.0), walker("witch", {0, 0, 0.6}, 0.0)};
    smd::ActionList actions;
    actions.tracks = {idle_walk_idle(take.tracks[0]), idle_walk_idle(take.tracks[1])};
    actions.tracks[0].actions[2].action = "Kiss"; // the role's action: the mannequin's Kiss clip
    actions.tracks[1].actions[2].action = "Kiss";
    actions.interactions.push_back({"Kiss", {"witch", "knight"}, 3.0, 3.9});
    const Scene scene = transfer_scene(take, actions, clips, Ground::plane(), scene_params());
    const std::vector<InteractionRecord> played = read_interaction_extras(scene.gltf.scene_extras_json, "", "");
    REQUIRE(played.size() == 1);
    CHECK(played[0].interaction == "Kiss");
    CHECK(played[0].characters == std::vector<std::string>{"witch", "knight"}); // node names, role order
    CHECK(played[0].t0 == Approx(3.0)); // output seconds: the scene starts at the witch's 0 s
    CHECK(played[0].t1 == Approx(3.9));
    CHECK(played[0].method == "synchronized");
    CHECK_THAT(scene.gltf.scene_extras_json, Contains(R"("contacts":[])"));
    // The Kiss plays the character's own clip, not a fallback.
    const std::vector<SegmentRecord> segments =
        read_segments_extras(scene.gltf.characters[0].animations[0].extras_json, "", "");
    CHECK(segments.back().clip == "Kiss");

    // An interaction of a track that is not animated is left out, with a warning.
    smd::ActionList partial = actions;
    partial.tracks.pop_back();
    const Scene alone = transfer_scene(take, partial, clips, Ground::plane(), scene_params());
    CHECK(read_interaction_extras(alone.gltf.scene_extras_json, "", "").empty());
    CHECK_THAT(alone.warnings.back(), Contains("interaction 'Kiss' names a track that is not animated"));
    // Malformed records are refused at their place.
    CHECK_THAT(smd::test::error_of([] {
                   read_interaction_extras(R"({"interactions":[{"interaction":"Kiss","tracks":[],"t0":0,"t1":1}]})",
                                           "s.glb", "animation 'scene'");
               }),
               Contains("s.glb: animation 'scene', extras.interactions[0]: needs 'tracks'"));
}
