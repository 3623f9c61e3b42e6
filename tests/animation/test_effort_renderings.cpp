// Effort-labelled gestures from real motion (effort_renderings.hpp): gesture windows, and both
// renderings doing what the Effort definitions say — Sudden plays the window faster than Sustained,
// Strong moves the joints farther than Light — on the mannequin's own clips.
#include <smd/animation/character_file.hpp>
#include <smd/animation/effort_renderings.hpp>
#include <smd/animation/partition.hpp>
#include <smd/animation/pose.hpp>

#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

using namespace smd::animation;

namespace {

const CharacterFile& mannequin() {
    static const CharacterFile file = read_character_file(
        (std::filesystem::path(SMD_TEST_DATA_DIR) / ".." / ".." / "data" / "characters" / "mannequin.glb").string());
    return file;
}

// The hand's path length over a clip.
double travel(const Clip& clip, const Skeleton& skeleton, std::size_t joint) {
    std::vector<glm::dmat4> world(skeleton.size());
    double out = 0.0;
    glm::dvec3 last(0.0);
    for (std::size_t f = 0; f < clip.frame_count(); ++f) {
        forward_kinematics(skeleton, clip.frame(f), world);
        const glm::dvec3 p(world[joint][3]);
        if (f > 0) out += glm::length(p - last);
        last = p;
    }
    return out;
}

} // namespace

TEST_CASE("gesture windows: consecutive, of the asked length, where the joint travels", "[effort-renderings]") {
    const CharacterFile& file = mannequin();
    const Clip walk = build_clip(find_clip(file, "Walk"), file.skeleton, 30.0);
    const std::size_t hand = *file.skeleton.find("RightHand");
    GestureWindowParams params;
    params.seconds = 0.5;
    const auto windows = gesture_windows(walk, file.skeleton, to_matrix(file.placement), hand, params);
    REQUIRE_FALSE(windows.empty());
    for (std::size_t k = 0; k < windows.size(); ++k) {
        CHECK(windows[k].second - windows[k].first + 1 == 15);
        if (k > 0) CHECK(windows[k].first >= windows[k - 1].second + 1);
    }
    // A still joint (the hips of Idle, barely moving) has no gesture at a strict threshold.
    params.min_path_fraction = 5.0;
    CHECK(gesture_windows(walk, file.skeleton, to_matrix(file.placement), hand, params).empty());
    CHECK(clip_window(walk, 3, 7).frame_count() == 5);
    CHECK(clip_window(walk, 3, 7).at(0, hand).rotation == walk.at(3, hand).rotation);
    CHECK_THAT(smd::test::error_of([&] { (void)clip_window(walk, 7, 3); }), Catch::Contains("are not within"));
    CHECK(parse_effort_rendering("kinematic") == EffortRendering::kinematic);
    CHECK(smd::test::error_of([] { (void)parse_effort_rendering("toon"); }) ==
          "unknown Effort rendering 'toon' (the renderings are 'modifiers' and 'kinematic')");
}

TEST_CASE("both renderings: Sudden is shorter than Sustained, Strong travels farther than Light", "[effort-renderings]") {
    const CharacterFile& file = mannequin();
    const SkeletonPartition partition = partition_skeleton(file.skeleton);
    const std::size_t hand = *file.skeleton.find("RightHand");
    for (const char* name : {"Punch", "Greet", "Throw"}) {
        const Clip clip = build_clip(find_clip(file, name), file.skeleton, 30.0);
        // The kinematic rendering, from the definitions: Sudden is quicker, Sustained slower, Strong
        // moves farther than Light.
        const EffortRendering r = EffortRendering::kinematic;
        INFO(name);
        const Clip sudden = render_effort(clip, file.skeleton, partition, 1.0, 0.0, r, 30.0);
        const Clip sustained = render_effort(clip, file.skeleton, partition, -1.0, 0.0, r, 30.0);
        CHECK(sudden.duration() == Approx(clip.duration() * std::pow(2.0, -0.8)).epsilon(0.02));
        CHECK(sustained.duration() == Approx(clip.duration() * std::pow(2.0, 0.8)).epsilon(0.02));
        const Clip strong = render_effort(clip, file.skeleton, partition, 0.0, 1.0, r, 30.0);
        const Clip light = render_effort(clip, file.skeleton, partition, 0.0, -1.0, r, 30.0);
        CHECK(travel(strong, file.skeleton, hand) > travel(clip, file.skeleton, hand));
        CHECK(travel(light, file.skeleton, hand) < travel(clip, file.skeleton, hand));
        CHECK(strong.joint_count() == file.skeleton.size());
        // The modifiers' rendering is smd-stylize's (§5.4.3, tested with it): here, that it plays.
        for (const double time : {-1.0, 1.0})
            for (const double weight : {-1.0, 1.0}) {
                const Clip m = render_effort(clip, file.skeleton, partition, time, weight, EffortRendering::modifiers, 30.0);
                CHECK(m.joint_count() == file.skeleton.size());
                CHECK(m.frame_count() > 3);
            }
        // Neutral is the clip as performed.
        for (const EffortRendering any : {EffortRendering::modifiers, EffortRendering::kinematic})
            CHECK(render_effort(clip, file.skeleton, partition, 0.0, 0.0, any, 30.0).frame_count() == clip.frame_count());
    }
}
