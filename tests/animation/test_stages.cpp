// Stage extraction (thesis §5.3.2) on synthetic clips with known extreme poses, the two-pose rule,
// manual override, RDP keyframe reduction, the smd-stages/1 file, and invariance to rigid motion.

#include <smd/animation/character_file.hpp>
#include <smd/animation/pose.hpp>
#include <smd/animation/rig.hpp>
#include <smd/animation/stages.hpp>
#include <smd/error.hpp>

#include "test_support.hpp"

#include <catch2/catch.hpp>
#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace smd::animation;
using smd::test::error_of;

namespace {

// A shoulder–elbow–hand arm hanging down (−Y) from a root: a positive shoulder angle about X swings
// the hand back (−Z), a negative one forward (+Z).
Skeleton arm_skeleton() {
    Skeleton s;
    s.name = "arm";
    auto add = [&](const char* name, int parent, glm::dvec3 offset) {
        Joint joint{name, parent, {}, glm::dmat4(1.0)};
        joint.rest.translation = offset;
        s.joints.push_back(joint);
    };
    add("Root", -1, {0, 0, 0});
    add("Shoulder", 0, {0.2, 1.4, 0});
    add("Elbow", 1, {0, -0.3, 0});
    add("Hand", 2, {0, -0.3, 0});
    return s;
}

struct Key {
    double t;
    double shoulder; // radians about X
    double elbow;
};

// Quintic ease: speed and acceleration both vanish at every key, as at an animator's extreme pose.
double smootherstep(double u) { return u * u * u * (u * (6.0 * u - 15.0) + 10.0); }

Clip arm_clip(const std::vector<Key>& keys, double rate_hz = 30.0) {
    const Skeleton skeleton = arm_skeleton();
    Clip clip("Strike", skeleton.size(), static_cast<std::size_t>(std::lround(keys.back().t * rate_hz)) + 1, rate_hz);
    for (std::size_t f = 0; f < clip.frame_count(); ++f) {
        const double t = double(f) / rate_hz;
        std::size_t k = 0;
        while (k + 2 < keys.size() && t >= keys[k + 1].t)
            ++k;
        const double u = std::clamp((t - keys[k].t) / (keys[k + 1].t - keys[k].t), 0.0, 1.0);
        const double s = smootherstep(u);
        const double shoulder = keys[k].shoulder + s * (keys[k + 1].shoulder - keys[k].shoulder);
        const double elbow = keys[k].elbow + s * (keys[k + 1].elbow - keys[k].elbow);
        for (std::size_t j = 0; j < clip.joint_count(); ++j)
            clip.at(f, j) = skeleton.joints[j].rest;
        clip.at(f, 1).rotation = glm::angleAxis(shoulder, glm::dvec3(1, 0, 0));
        clip.at(f, 2).rotation = glm::angleAxis(elbow, glm::dvec3(1, 0, 0));
    }
    return clip;
}

// Preparation (bend the elbow), anticipation (swing back), execution (strike forward),
// follow-through (overshoot a little further forward), transition (back to rest).
const std::vector<Key> strike_keys{{0.0, 0.0, 0.0},  {0.3, 0.0, -0.5},  {0.6, 0.8, -0.6},
                                   {0.9, -1.2, 0.0}, {1.1, -1.4, -0.1}, {1.6, 0.0, 0.0}};

void check_ends(const Stages& stages, const std::array<double, 5>& expected, double rate_hz) {
    for (std::size_t k = 0; k < 5; ++k) {
        INFO("stage " << to_string(static_cast<ActionStage>(k)) << ": " << stages.ends[k] << " vs " << expected[k]);
        CHECK(std::abs(stages.ends[k] - expected[k]) <= 2.0 / rate_hz + 1e-9);
    }
}

} // namespace

TEST_CASE("Stages helpers: start, end, empty stages and the stage of a time", "[stages]") {
    const Stages s{{0.0, 0.4, 0.9, 0.9, 1.5}, StageSource::computed};
    CHECK(s.duration() == 1.5);
    CHECK(s.empty(ActionStage::preparation));
    CHECK(s.empty(ActionStage::follow_through));
    CHECK_FALSE(s.empty(ActionStage::execution));
    CHECK(s.start(ActionStage::execution) == 0.4);
    CHECK(s.end(ActionStage::execution) == 0.9);
    CHECK(s.length(ActionStage::transition) == Approx(0.6));
    CHECK(s.stage_at(-1.0) == ActionStage::anticipation);
    CHECK(s.stage_at(0.0) == ActionStage::anticipation);
    CHECK(s.stage_at(0.4) == ActionStage::execution);
    CHECK(s.stage_at(0.899) == ActionStage::execution);
    CHECK(s.stage_at(0.9) == ActionStage::transition);
    CHECK(s.stage_at(1.5) == ActionStage::transition);
    CHECK(s.stage_at(9.0) == ActionStage::transition);
    const Stages still{{0, 0, 0, 0, 0}, StageSource::computed};
    CHECK(still.stage_at(0.0) == ActionStage::execution);
    CHECK_NOTHROW(s.validate());
    CHECK_THROWS_AS((Stages{{0.0, 0.5, 0.4, 0.9, 1.0}}.validate()), smd::Error);
    CHECK_THROWS_AS((Stages{{-0.1, 0.5, 0.6, 0.9, 1.0}}.validate()), smd::Error);
    CHECK_THROWS_AS((Stages{{0.0, NAN, 0.6, 0.9, 1.0}}.validate()), smd::Error);
}

TEST_CASE("the extreme poses of an eased strike end its five stages", "[stages]") {
    const Skeleton skeleton = arm_skeleton();
    // Key times fall on frames at these rates (at 24 Hz the strike's 0.3 s is 7.2 frames: its
    // extreme pose falls between frames, faster than s, and is missed).
    for (const double rate : {30.0, 60.0, 120.0}) {
        INFO("rate " << rate << " Hz");
        const Clip clip = arm_clip(strike_keys, rate);
        const StageExtraction x = analyze_stages(clip, skeleton);
        CHECK(x.extreme_poses.size() == 4);
        CHECK(x.boundaries == x.extreme_poses);
        CHECK(x.stages.source == StageSource::computed);
        check_ends(x.stages, {0.3, 0.6, 0.9, 1.1, 1.6}, rate);
        CHECK(x.stages.ends.back() == clip.duration());
        CHECK(x.speed_threshold > 0.0);
        CHECK(x.profile.speed.size() == x.profile.acceleration.size());
    }
}

TEST_CASE("motion profile: central differences of world joint positions, mean over joints", "[stages]") {
    // Every joint moves with the root at constant velocity: speed is that velocity, acceleration 0.
    const Skeleton skeleton = arm_skeleton();
    Clip clip = arm_clip({{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}});
    for (std::size_t f = 0; f < clip.frame_count(); ++f)
        clip.at(f, 0).translation = glm::dvec3(0.0, 0.0, 2.0 * double(f) / clip.rate_hz);
    const MotionProfile profile = motion_profile(clip, skeleton);
    REQUIRE(profile.speed.size() == clip.frame_count());
    for (std::size_t f = 0; f < clip.frame_count(); ++f) {
        CHECK(profile.speed[f] == Approx(2.0));
        CHECK(profile.acceleration[f] == Approx(0.0).margin(1e-9));
    }
    const Clip wrong(clip.name, 3, clip.frame_count(), clip.rate_hz);
    CHECK_THROWS_AS(motion_profile(wrong, skeleton), smd::Error);
}

TEST_CASE("more than four extreme poses: the four that reconstruct the clip best", "[stages]") {
    // A hesitation halfway through the transition (a stop on the way back, same direction): the
    // interpolation through it loses little, so it is the pose dropped.
    std::vector<Key> keys = strike_keys;
    keys.back() = {41.0 / 30.0, -0.7, -0.05};
    keys.push_back({1.6, 0.0, 0.0});
    const StageExtraction x = analyze_stages(arm_clip(keys), arm_skeleton());
    CHECK(x.extreme_poses.size() == 5);
    REQUIRE(x.boundaries.size() == 4);
    check_ends(x.stages, {0.3, 0.6, 0.9, 1.1, 1.6}, 30.0);
}

TEST_CASE("two extreme poses: the direction of motion picks the stages (§5.3.2)", "[stages]") {
    const Skeleton skeleton = arm_skeleton();
    SECTION("back, then forward: anticipation and execution") {
        const Clip clip = arm_clip({{0.0, 0.0, 0.0}, {0.5, 0.8, 0.0}, {1.0, -1.0, 0.0}, {1.5, 0.0, 0.0}});
        const StageExtraction x = analyze_stages(clip, skeleton);
        CHECK(x.boundaries.size() == 2);
        check_ends(x.stages, {0.0, 0.5, 1.0, 1.5, 1.5}, 30.0);
        CHECK(x.stages.empty(ActionStage::preparation));
        CHECK(x.stages.empty(ActionStage::transition));
    }
    SECTION("forward, then further forward: execution and follow-through") {
        const Clip clip = arm_clip({{0.0, 0.0, 0.0}, {0.5, -0.6, 0.0}, {1.0, -1.2, 0.0}, {1.5, 0.0, 0.0}});
        const StageExtraction x = analyze_stages(clip, skeleton);
        CHECK(x.boundaries.size() == 2);
        check_ends(x.stages, {0.0, 0.0, 0.5, 1.0, 1.5}, 30.0);
        CHECK(x.stages.empty(ActionStage::anticipation));
    }
    SECTION("the cosine threshold is a parameter") {
        // Forward then further forward turns by 0.6 rad (cos ≈ 0.83): a change for a threshold of 0.9.
        const Clip clip = arm_clip({{0.0, 0.0, 0.0}, {0.5, -0.6, 0.0}, {1.0, -1.2, 0.0}, {1.5, 0.0, 0.0}});
        StageExtractionParams params;
        params.direction_change_cos = 0.9;
        check_ends(extract_stages(clip, skeleton, params), {0.0, 0.5, 1.0, 1.5, 1.5}, 30.0);
    }
}

TEST_CASE("fallbacks for three, one and no extreme poses", "[stages]") {
    const Skeleton skeleton = arm_skeleton();
    SECTION("three: anticipation, execution, follow-through") {
        const Clip clip =
            arm_clip({{0.0, 0.0, 0.0}, {0.4, 0.8, 0.0}, {0.8, -1.0, 0.0}, {1.1, -1.3, 0.0}, {1.6, 0.0, 0.0}});
        check_ends(extract_stages(clip, skeleton), {0.0, 0.4, 0.8, 1.1, 1.6}, 30.0);
    }
    SECTION("three, reversal after the second: preparation, anticipation, execution") {
        // Preparation bends the elbow forward, anticipation continues (slightly) the same way with
        // the shoulder, and execution swings the arm back through it.
        const Clip clip =
            arm_clip({{0.0, 0.0, 0.0}, {0.3, 0.0, -0.6}, {0.6, -0.3, -0.8}, {1.0, 1.2, 0.0}, {1.5, 0.9, 0.0}});
        check_ends(extract_stages(clip, skeleton), {0.3, 0.6, 1.0, 1.5, 1.5}, 30.0);
    }
    SECTION("one, after a reversal: anticipation then execution") {
        const Clip clip = arm_clip({{0.0, 0.0, 0.0}, {0.6, 0.8, 0.0}, {1.4, -1.0, 0.0}});
        check_ends(extract_stages(clip, skeleton), {0.0, 0.6, 1.4, 1.4, 1.4}, 30.0);
    }
    SECTION("one, no reversal: execution then follow-through") {
        const Clip clip = arm_clip({{0.0, 0.0, 0.0}, {0.6, -0.8, 0.0}, {1.4, -1.2, 0.0}});
        check_ends(extract_stages(clip, skeleton), {0.0, 0.0, 0.6, 1.4, 1.4}, 30.0);
    }
    SECTION("none: the whole clip is execution") {
        const Clip clip = arm_clip({{0.0, 0.0, 0.0}, {1.0, -1.0, 0.0}});
        const StageExtraction x = analyze_stages(clip, skeleton);
        CHECK(x.extreme_poses.empty());
        CHECK(x.stages.ends == std::array<double, 5>{0.0, 0.0, 1.0, 1.0, 1.0});
    }
    SECTION("a held pose ends its stage halfway through the hold") {
        const Clip clip =
            arm_clip({{0.0, 0.0, 0.0}, {0.5, 0.8, 0.0}, {0.8, 0.8, 0.0}, {1.2, -1.0, 0.0}, {1.8, 0.0, 0.0}});
        const StageExtraction x = analyze_stages(clip, skeleton);
        CHECK(x.extreme_poses.size() == 2);
        check_ends(x.stages, {0.0, 0.65, 1.2, 1.8, 1.8}, 30.0);
    }
    SECTION("clips of one or two frames") {
        for (const std::size_t frames : {1, 2}) {
            const Clip full = arm_clip({{0.0, 0.0, 0.0}, {1.0, -1.0, 0.0}});
            const Clip clip(full.name, full.joint_count(), frames, full.rate_hz,
                            std::vector<Transform>(full.frames().begin(), full.frames().end()));
            const Stages s = extract_stages(clip, skeleton);
            CHECK(s.ends.back() == Approx(clip.duration()));
            CHECK_NOTHROW(s.validate());
        }
    }
}

TEST_CASE("manual stages override the extraction", "[stages]") {
    const Skeleton skeleton = arm_skeleton();
    const Clip clip = arm_clip(strike_keys);
    const Stages manual{{0.2, 0.5, 1.0, 1.2, 1.6}, StageSource::computed};
    const Stages got = resolve_stages(clip, skeleton, manual);
    CHECK(got.ends == manual.ends);
    CHECK(got.source == StageSource::manual);
    // Within half a frame of the duration: snapped to it.
    const Stages near = resolve_stages(clip, skeleton, Stages{{0.2, 0.5, 1.0, 1.2, 1.61}});
    CHECK(near.ends.back() == clip.duration());
    CHECK(resolve_stages(clip, skeleton, std::nullopt) == extract_stages(clip, skeleton));
    const std::string longer = error_of([&] { resolve_stages(clip, skeleton, Stages{{0.2, 0.5, 1.0, 1.2, 2.0}}); });
    CHECK_THAT(longer, Catch::Contains("clip 'Strike'") && Catch::Contains("lasts 1.6"));
    const std::string disordered = error_of([&] { resolve_stages(clip, skeleton, Stages{{0.2, 0.5, 0.4, 1.2, 1.6}}); });
    CHECK_THAT(disordered, Catch::Contains("clip 'Strike'") && Catch::Contains("\"execution\""));
}

TEST_CASE("RDP recovers the corners of a piecewise-linear curve exactly", "[stages]") {
    // A 3-d polyline in time with corners at known points, including a change of speed only
    // (same direction) — a key for the synchronous distance.
    const std::vector<std::size_t> corners{0, 17, 40, 52, 73, 99};
    const std::vector<glm::dvec3> at_corner{{0, 0, 0}, {1, 2, 0}, {3, -1, 1}, {3.5, -1.75, 1.25}, {2, 0, 5}, {0, 0, 0}};
    std::vector<double> curve;
    for (std::size_t i = 0; i <= corners.back(); ++i) {
        std::size_t k = 0;
        while (corners[k + 1] < i)
            ++k;
        const double u = double(i - corners[k]) / double(corners[k + 1] - corners[k]);
        const glm::dvec3 p = at_corner[k] + u * (at_corner[k + 1] - at_corner[k]);
        curve.insert(curve.end(), {p.x, p.y, p.z});
    }
    CHECK(rdp_keyframes(curve, 3, 1e-9) == corners);
    CHECK(rdp_top_keyframes(curve, 3, 4) == corners);
    CHECK(rdp_top_keyframes(curve, 3, 10, 1e-9) == corners); // nothing else is significant
    const std::vector<std::size_t> two = rdp_top_keyframes(curve, 3, 2);
    CHECK(two.size() == 4);
    CHECK(rdp_keyframes(curve, 3, 1e9) == std::vector<std::size_t>{0, 99});
    CHECK(rdp_keyframes({}, 3, 0.1).empty());
    CHECK(rdp_keyframes(std::vector<double>{1, 2, 3}, 3, 0.1) == std::vector<std::size_t>{0});
    CHECK(rdp_top_keyframes(std::vector<double>{1, 2, 3, 4, 5, 6}, 3, 4) == std::vector<std::size_t>{0, 1});
}

TEST_CASE("RDP stage variant: four most significant keys of the pose curve", "[stages]") {
    const Skeleton skeleton = arm_skeleton();
    const Clip clip = arm_clip(strike_keys);
    const std::vector<double> curve = pose_curve(clip, skeleton);
    CHECK(curve.size() == clip.frame_count() * clip.joint_count() * 3);
    const StageExtraction x = analyze_stages_rdp(clip, skeleton);
    CHECK(x.boundaries.size() == 4);
    check_ends(x.stages, {0.3, 0.6, 0.9, 1.1, 1.6}, 30.0);
    // A still clip has no significant key: all execution.
    const Clip still = arm_clip({{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}});
    CHECK(analyze_stages_rdp(still, skeleton).stages.ends == std::array<double, 5>{0.0, 0.0, 1.0, 1.0, 1.0});
}

TEST_CASE("extraction is invariant to a rigid motion of the whole clip at the root", "[stages]") {
    const Skeleton skeleton = arm_skeleton();
    std::mt19937_64 rng(20190611);
    const std::vector<std::vector<Key>> clips{
        strike_keys,
        {{0.0, 0.0, 0.0}, {0.5, 0.8, 0.0}, {1.0, -1.0, 0.0}, {1.5, 0.0, 0.0}},
        {{0.0, 0.0, 0.0}, {0.5, -0.6, 0.0}, {1.0, -1.2, 0.0}, {1.5, 0.0, 0.0}},
    };
    for (const auto& keys : clips) {
        const Clip clip = arm_clip(keys);
        const StageExtraction reference = analyze_stages(clip, skeleton);
        const StageExtraction reference_rdp = analyze_stages_rdp(clip, skeleton);
        for (int trial = 0; trial < 20; ++trial) {
            const smd::test::Rigid rigid = smd::test::random_rigid(rng, 50.0);
            Clip moved = clip;
            for (std::size_t f = 0; f < moved.frame_count(); ++f) {
                Transform& root = moved.at(f, 0);
                root.translation = rigid.rotation * root.translation + rigid.translation;
                root.rotation = rigid.rotation * root.rotation;
            }
            const StageExtraction x = analyze_stages(moved, skeleton);
            CHECK(x.boundaries == reference.boundaries);
            for (std::size_t k = 0; k < 5; ++k)
                CHECK(x.stages.ends[k] == Approx(reference.stages.ends[k]).margin(1e-9));
            CHECK(analyze_stages_rdp(moved, skeleton).boundaries == reference_rdp.boundaries);
        }
    }
}

TEST_CASE("smd-stages/1: round trip and golden file", "[stages]") {
    const std::string golden_path = smd::test::data_path("stages/strike.stages.json");
    const std::string golden = smd::test::slurp(golden_path);
    const StageFile file = read_stages(golden_path);
    REQUIRE(file.clips.size() == 3);
    CHECK(file.clips[0].clip == "Punch");
    CHECK(file.clips[0].stages.ends == std::array<double, 5>{0.1, 0.35, 0.5, 0.8, 1.0});
    CHECK(file.clips[0].stages.source == StageSource::manual);
    CHECK(file.clips[1].stages.source == StageSource::computed);
    CHECK(file.find("Strike \"fast\"") != nullptr);
    CHECK(file.find("Kick") == nullptr);
    CHECK(format_stages(file) == golden);

    // Extracted stages survive write → read exactly.
    StageFile out;
    out.clips.push_back({"Strike", extract_stages(arm_clip(strike_keys), arm_skeleton())});
    out.clips.push_back({"Held", Stages{{0.0, 0.0, 0.0, 0.0, 0.0}, StageSource::manual}});
    const std::string path = smd::test::scratch_dir("stages") + "/out.stages.json";
    write_stages(out, path);
    const StageFile back = read_stages(path);
    REQUIRE(back.clips.size() == 2);
    CHECK(back.clips[0].clip == "Strike");
    CHECK(back.clips[0].stages == out.clips[0].stages);
    CHECK(back.clips[1].stages == out.clips[1].stages);
    CHECK(parse_stages(format_stages(StageFile{}), "-").clips.empty());

    // "source" may be left out: hand-given.
    const StageFile hand = parse_stages(R"({"format":"smd-stages/1","clips":[{"clip":"A","preparation":0,
        "anticipation":0,"execution":0.5,"follow_through":1,"transition":1}]})",
                                        "hand.stages.json");
    CHECK(hand.clips.at(0).stages.source == StageSource::manual);

    const Stages bad{{0.0, 0.5, 0.4, 1.0, 1.0}};
    CHECK_THAT(error_of([&] {
                   (void)format_stages(StageFile{{{"Bad", bad}}});
               }),
               Catch::Contains("clip 'Bad'") && Catch::Contains("\"execution\""));
}

TEST_CASE("smd-stages/1: bad input names the file, the clip and the field", "[stages]") {
    const std::string clip = R"("clip":"Punch","preparation":0.1,"anticipation":0.35,"execution":0.5,)"
                             R"("follow_through":0.8,"transition":1.0)";
    auto doc = [](const std::string& clips) { return R"({"format":"smd-stages/1","clips":[)" + clips + "]}"; };
    auto error = [](const std::string& text) { return error_of([&] { (void)parse_stages(text, "bad.stages.json"); }); };
    REQUIRE_NOTHROW(parse_stages(doc("{" + clip + "}"), "ok"));
    auto with = [&](const std::string& from, const std::string& to) {
        std::string c = clip;
        c.replace(c.find(from), from.size(), to);
        return doc("{" + c + "}");
    };
    struct Case {
        std::string text;
        std::vector<std::string> expected;
    };
    const std::vector<Case> cases{
        {with("\"execution\":0.5", "\"execution\":0.3"),
         {"bad.stages.json", "clip 'Punch'", "\"execution\"", "before the end of \"anticipation\""}},
        {with("\"preparation\":0.1", "\"preparation\":-0.1"), {"clip 'Punch'", "\"preparation\"", "negative"}},
        {with("\"follow_through\":0.8,", ""), {"clip 'Punch'", "missing \"follow_through\""}},
        {with("\"transition\":1.0", "\"transition\":1.0,\"trasition\":1.0"),
         {"clip 'Punch'", "unknown member \"trasition\""}},
        {with("\"execution\":0.5", "\"execution\":\"0.5\""), {"clip 'Punch'", "\"execution\"", "expected a number"}},
        {with("\"transition\":1.0", "\"transition\":1.0,\"source\":\"guessed\""), {"clip 'Punch'", "\"source\""}},
        {doc("{" + clip + "},{" + clip + "}"), {"clip 'Punch'", "listed twice"}},
        {doc(R"({"preparation":0.1})"), {"clips[0]", "missing \"clip\""}},
        {doc(R"({"clip":"","preparation":0.1})"), {"clips[0]", "\"clip\""}},
        {doc("3"), {"clips[0]", "expected an object"}},
        {R"({"clips":[]})", {"bad.stages.json", "missing \"format\""}},
        {R"({"format":"smd-stages/2","clips":[]})", {"\"format\"", "smd-stages/1"}},
        {R"({"format":"smd-stages/1"})", {"missing \"clips\""}},
        {R"({"format":"smd-stages/1","clips":{}})", {"\"clips\"", "expected an array"}},
        {R"({"format":"smd-stages/1","clips":[],"notes":1})", {"document", "unknown member \"notes\""}},
        {"[]", {"expected an object"}},
        {"{\"format\":\n  \"smd-stages/1\",\n  \"clips\": [,]}", {"bad.stages.json: line 3", "syntax error"}},
    };
    for (const Case& c : cases) {
        const std::string message = error(c.text);
        INFO(c.text << "\n→ " << message);
        for (const std::string& e : c.expected)
            CHECK_THAT(message, Catch::Contains(e));
    }
    // Errors from read_stages name the file as given.
    const std::string bad_path = smd::test::data_path("stages/decreasing.stages.json");
    CHECK_THAT(error_of([&] { (void)read_stages(bad_path); }),
               Catch::Contains(bad_path) && Catch::Contains("clip 'Kick'") && Catch::Contains("\"transition\""));
    CHECK_THROWS_AS(read_stages(smd::test::data_path("stages/no-such.stages.json")), smd::Error);
}

// Extraction against the mannequin's hand-given stages (data/characters/mannequin), at 30 Hz, both
// methods; the per-clip numbers are printed (`smd_animation_tests "[stages-mannequin]" -s`). The
// clips key every stage end as a short hold (author.py: the extreme pose keyed twice, 0.1 s apart),
// where speed and acceleration vanish together, as §5.3.2 expects of an extreme pose. The travelling
// cycles (cyclic and not in place: Walk, Walk Back, Side Walk Left / Right) never stop and have no
// extreme pose; they are annotated with their support changes (the gait's own toe-offs and foot
// strikes, computed from author.py's phases) and extracted with analyze_gait_stages, which finds the
// feet's touch-downs and lift-offs in the motion. Every clip must agree within 2 frames.
TEST_CASE("extracted stages match the mannequin's annotations within 2 frames", "[stages][stages-mannequin]") {
    const std::filesystem::path root =
        (std::filesystem::path(SMD_TEST_DATA_DIR) / ".." / ".." / "data" / "characters" / "mannequin")
            .lexically_normal();
    if (!std::filesystem::exists(root / "rig.json") || !std::filesystem::exists(root / "clips")) {
        SMD_SKIP("no mannequin in " << root.string());
    }
    const RigFile rig = read_rig((root / "rig.json").string());
    const std::vector<KeyframeClip> clips = read_keyframe_clips((root / "clips").string(), rig.skeleton);
    constexpr double rate = 30.0;
    std::size_t agree = 0, agree_rdp = 0, travelling = 0;
    std::ostringstream table;
    auto worst_frames = [&](const Stages& a, const Stages& b) {
        double worst = 0.0;
        for (std::size_t k = 0; k < 5; ++k)
            worst = std::max(worst, std::abs(a.ends[k] - b.ends[k]) * rate);
        return worst;
    };
    for (const KeyframeClip& keyframes : clips) {
        const Clip clip = build_clip(keyframes.raw, rig.skeleton, rate);
        const Stages manual = manual_stages(keyframes);
        const bool travelling_cycle = keyframes.cyclic && !keyframes.in_place;
        StageExtractionParams params;
        params.travelling_cycle = travelling_cycle;
        const StageExtraction x = analyze_stages(clip, rig.skeleton, params);
        const StageExtraction r = analyze_stages_rdp(clip, rig.skeleton);
        const double worst = worst_frames(x.stages, manual), worst_rdp = worst_frames(r.stages, manual);
        travelling += travelling_cycle;
        agree += worst <= 2.0 + 1e-6;
        agree_rdp += worst_rdp <= 2.0 + 1e-6;
        table << keyframes.raw.name << (travelling_cycle ? " (travelling cycle)" : "") << ": annotated";
        for (const double e : manual.ends)
            table << ' ' << e;
        table << " | extracted (" << x.extreme_poses.size() << " poses)";
        for (const double e : x.stages.ends)
            table << ' ' << std::round(e * 1000.0) / 1000.0;
        table << " worst " << worst << " frames | RDP";
        for (const double e : r.stages.ends)
            table << ' ' << std::round(e * 1000.0) / 1000.0;
        table << " worst " << worst_rdp << " frames\n";
        INFO(keyframes.raw.name << ": annotated and extracted stages differ by up to " << worst << " frames");
        CHECK(worst <= 2.0 + 1e-6);
    }
    CHECK(clips.size() == 31); // the library's 28 actions and the Kiss, Slap and Slapped roles
    CHECK(travelling == 4);
    CHECK(agree == clips.size());
    INFO(table.str() << "within 2 frames: " << agree << " of " << clips.size() << " (RDP: " << agree_rdp << ")");
    SUCCEED();
}

TEST_CASE("a clip that never comes to rest is staged by its speed, not all execution", "[stages]") {
    // The test punch (tests/data/bvh) winds up, strikes (frames 15–20 at 30 Hz, above half its
    // top speed) and comes back without ever stopping: no extreme pose in §5.3.2's sense.
    const CharacterFile file = read_character_file(smd::test::data_path("bvh/humanoid_punch.bvh"));
    const Clip clip = build_clip(find_clip(file, "humanoid_punch"), file.skeleton, 30.0);
    REQUIRE(analyze_stages(clip, file.skeleton).extreme_poses.empty());
    const Stages s = extract_stages(clip, file.skeleton);
    // Preparation to the slowest frame before the strike (13), anticipation into it (15), execution
    // while at half the top speed or more (to 20), follow-through to the slowest frame after (22).
    const std::array<double, 5> expected{13.0 / 30.0, 15.0 / 30.0, 20.0 / 30.0, 22.0 / 30.0, clip.duration()};
    for (std::size_t k = 0; k < 5; ++k)
        CHECK(s.ends[k] == Approx(expected[k]).margin(1e-9));
}
