// Humanoid retargeting (retarget.hpp, issue 21): limb names of the common rigs; the mannequin's map;
// mannequin → mannequin is the identity on every clip; mannequin → puppet (the mannequin's clips
// rebuilt on other proportions by smd-character) agrees with the puppet's own clips; and the
// third-party game rigs (../shared/data/gltf, skipped when absent) are found humanoid.
#include <smd/animation/attachments.hpp>
#include <smd/animation/character_file.hpp>
#include <smd/animation/pose.hpp>
#include <smd/animation/retarget.hpp>

#include "test_support.hpp"
#include "contact_slide.hpp"
#include "transfer_fixture.hpp"

#include <catch2/catch.hpp>

#include <filesystem>

using namespace smd::animation;

namespace {

std::string project_character(const std::string& name) {
    return (std::filesystem::path(SMD_TEST_DATA_DIR) / ".." / ".." / "data" / "characters" / name).lexically_normal().string();
}

RetargetCharacter character_of(const CharacterFile& file, const SkeletonPartition& partition) {
    std::string why;
    const auto map = find_humanoid(file.skeleton, partition, &why);
    INFO(file.file << ": " << why);
    REQUIRE(map);
    return {&file.skeleton, to_matrix(file.placement), *map, {}};
}

} // namespace

TEST_CASE("limb names of the common rigs", "[retarget]") {
    const auto is = [](const char* name, std::size_t side, LimbBone bone) {
        const auto got = limb_of_name(name);
        INFO(name);
        REQUIRE(got);
        CHECK(got->first == side);
        CHECK(got->second == bone);
    };
    is("mixamorig:LeftForeArm", 0, LimbBone::lower_arm);
    is("LeftArm", 0, LimbBone::upper_arm);
    is("RightUpLeg", 1, LimbBone::upper_leg);
    is("LeftLeg", 0, LimbBone::lower_leg);
    is("LeftToeBase", 0, LimbBone::toe);
    is("LowerArm.L", 0, LimbBone::lower_arm);
    is("UpperLeg.R", 1, LimbBone::upper_leg);
    is("Foot.R", 1, LimbBone::foot);
    is("Palm2.L", 0, LimbBone::hand);
    is("PalmP.R", 1, LimbBone::hand);
    is("Fist.L", 0, LimbBone::hand);
    is("leftUpperArm", 0, LimbBone::upper_arm);
    is("rightLowerLeg", 1, LimbBone::lower_leg);
    is("leftToes", 0, LimbBone::toe);
    is("forearm.R", 1, LimbBone::lower_arm);
    is("thigh_l", 0, LimbBone::upper_leg);
    is("Bip01 L UpperArm", 0, LimbBone::upper_arm);
    is("CharacterArmature|Shoulder.L", 0, LimbBone::shoulder);
    for (const char* none : {"Hips", "Spine1", "LeftHandThumb1", "LeftToe_End", "Head", "PoleTarget.L", "Leg", "LR_arm"}) {
        INFO(none);
        CHECK_FALSE(limb_of_name(none));
    }
}

TEST_CASE("the mannequin's humanoid map", "[retarget]") {
    const ActionClipSet& set = smd::test::mannequin_clips();
    const Skeleton& s = set.rig.skeleton;
    const auto map = find_humanoid(s, set.rig.partition);
    REQUIRE(map);
    const auto name = [&](std::optional<std::size_t> j) { return j ? s.joints[*j].name : std::string("-"); };
    CHECK(name(map->pelvis) == "Hips");
    CHECK(name(map->head) == "Head");
    std::string spine;
    for (const std::size_t j : map->spine)
        spine += s.joints[j].name + " ";
    CHECK(spine == "Spine Spine1 Spine2 Neck ");
    CHECK(name(map->limbs[0][std::size_t(LimbBone::shoulder)]) == "LeftShoulder");
    CHECK(name(map->limbs[0][std::size_t(LimbBone::upper_arm)]) == "LeftArm");
    CHECK(name(map->limbs[1][std::size_t(LimbBone::lower_arm)]) == "RightForeArm");
    CHECK(name(map->limbs[1][std::size_t(LimbBone::hand)]) == "RightHand");
    CHECK(name(map->limbs[0][std::size_t(LimbBone::upper_leg)]) == "LeftUpLeg");
    CHECK(name(map->limbs[0][std::size_t(LimbBone::lower_leg)]) == "LeftLeg");
    CHECK(name(map->limbs[1][std::size_t(LimbBone::foot)]) == "RightFoot");
    CHECK(name(map->limbs[1][std::size_t(LimbBone::toe)]) == "RightToeBase");
    // A skeleton without arms is not a humanoid, and says what it lacks.
    Skeleton stick;
    stick.joints = {{"Hips", -1, {}, glm::dmat4(1.0)}, {"Head", 0, {}, glm::dmat4(1.0)}};
    stick.joints[1].rest.translation = {0, 1, 0};
    std::string why;
    CHECK_FALSE(find_humanoid(stick, partition_skeleton(stick), &why));
    CHECK(why == "no joint named as a left upper arm, left lower arm, left upper leg, left lower leg, right upper arm, "
                 "right lower arm, right upper leg, right lower leg (e.g. LeftForeArm, LowerArm.L, leftLowerArm, "
                 "forearm.L; or name them in a partition override's \"limbs\", smd-partition/1)");
}

TEST_CASE("retargeting the mannequin onto itself is the identity", "[retarget]") {
    const CharacterFile file = read_character_file(project_character("mannequin.glb"));
    const SkeletonPartition partition = partition_skeleton(file.skeleton);
    const RetargetCharacter c = character_of(file, partition);
    const Retargeter same(c, c);
    CHECK(same.hip_ratio() == Approx(1.0));
    std::vector<glm::dmat4> a(file.skeleton.size()), b(file.skeleton.size());
    for (const RawClip& raw : file.clips) {
        const Clip clip = build_clip(raw, file.skeleton, 30.0);
        const Clip out = same.retarget(clip);
        REQUIRE(out.frame_count() == clip.frame_count());
        double worst = 0.0;
        for (std::size_t f = 0; f < clip.frame_count(); ++f) {
            forward_kinematics(file.skeleton, clip.frame(f), a);
            forward_kinematics(file.skeleton, out.frame(f), b);
            for (std::size_t j = 0; j < a.size(); ++j)
                worst = std::max(worst, glm::length(glm::dvec3(a[j][3]) - glm::dvec3(b[j][3])));
        }
        INFO(raw.name);
        CHECK(worst < 1e-9);
    }
}

TEST_CASE("the mannequin's clips retargeted onto the puppet agree with the puppet's own", "[retarget]") {
    // The puppet's clips are the mannequin's, rebuilt on its proportions (its root motion scaled):
    // an independent rendering of what a retarget should give.
    const CharacterFile from = read_character_file(project_character("mannequin.glb"));
    const CharacterFile to = read_character_file(project_character("puppet.glb"));
    const SkeletonPartition pf = partition_skeleton(from.skeleton), pt = partition_skeleton(to.skeleton);
    const Retargeter r(character_of(from, pf), character_of(to, pt));
    const double height = rest_height(to.skeleton, to_matrix(to.placement));
    std::vector<glm::dmat4> a(to.skeleton.size()), b(to.skeleton.size());
    for (const char* name : {"Walk", "Idle", "Jump", "Stomp", "Punch"}) {
        const Clip mine = r.retarget(build_clip(find_clip(from, name), from.skeleton, 30.0));
        const Clip own = build_clip(find_clip(to, name), to.skeleton, 30.0);
        REQUIRE(mine.frame_count() == own.frame_count());
        double worst = 0.0;
        for (std::size_t f = 0; f < own.frame_count(); ++f) {
            forward_kinematics(to.skeleton, own.frame(f), a, to_matrix(to.placement));
            forward_kinematics(to.skeleton, mine.frame(f), b, to_matrix(to.placement));
            for (std::size_t j = 0; j < a.size(); ++j)
                worst = std::max(worst, glm::length(glm::dvec3(a[j][3]) - glm::dvec3(b[j][3])));
        }
        INFO(name << ": joints up to " << worst << " m (" << worst / height * 100.0 << " % of the height) from the "
                  << "puppet's own clip");
        CHECK(worst < 0.03 * height);
    }
}

TEST_CASE("a partition override names the limbs of a rig whose names say nothing", "[retarget][partition]") {
    const CharacterFile file = read_character_file(project_character("mannequin.glb"));
    // The mannequin with its arms and legs renamed bone_1, bone_2, …: no name says what they are.
    Skeleton renamed = file.skeleton;
    const char* const limbs[] = {"LeftArm", "LeftForeArm", "RightArm", "RightForeArm",
                                 "LeftUpLeg", "LeftLeg", "RightUpLeg", "RightLeg"};
    for (std::size_t k = 0; k < std::size(limbs); ++k)
        renamed.joints[*renamed.find(limbs[k])].name = "bone_" + std::to_string(k + 1);
    std::string why;
    CHECK_FALSE(find_humanoid(renamed, partition_skeleton(renamed), &why));
    CHECK(why.find("no joint named as a left upper arm, left lower arm") == 0);
    const PartitionOverride spec = parse_partition_override(
        R"({"format": "smd-partition/1", "pelvis": "Hips", "head": "Head", "limbs": {
              "left upper arm": "bone_1", "left lower arm": "bone_2", "right upper arm": "bone_3",
              "right lower arm": "bone_4", "left upper leg": "bone_5", "left lower leg": "bone_6",
              "right upper leg": "bone_7", "right lower leg": "bone_8"}})",
        "rig.partition.json");
    const SkeletonPartition partition = partition_skeleton(renamed, spec);
    const auto map = find_humanoid(renamed, partition);
    REQUIRE(map);
    CHECK(renamed.joints[*map->limbs[1][std::size_t(LimbBone::lower_arm)]].name == "bone_4");
    CHECK(renamed.joints[*map->limbs[0][std::size_t(LimbBone::hand)]].name == "LeftHand"); // the rest by name
    // The mannequin's clips on it: the identity.
    const SkeletonPartition original = partition_skeleton(file.skeleton);
    const Retargeter r(character_of(file, original), {&renamed, to_matrix(file.placement), *map, {}});
    const Clip walk = build_clip(find_clip(file, "Walk"), file.skeleton, 30.0);
    const Clip out = r.retarget(walk);
    std::vector<glm::dmat4> a(file.skeleton.size()), b(renamed.size());
    double worst = 0.0;
    for (std::size_t f = 0; f < walk.frame_count(); ++f) {
        forward_kinematics(file.skeleton, walk.frame(f), a);
        forward_kinematics(renamed, out.frame(f), b);
        for (std::size_t j = 0; j < a.size(); ++j)
            worst = std::max(worst, glm::length(glm::dvec3(a[j][3]) - glm::dvec3(b[j][3])));
    }
    CHECK(worst < 1e-9);
    // A misspelt role and a joint that does not exist are named.
    CHECK(smd::test::error_of([] {
              (void)parse_partition_override(R"({"pelvis": "Hips", "head": "Head", "limbs": {"left uper arm": "x"}})",
                                             "rig.partition.json");
          }) == "rig.partition.json: line 1, column 63: limbs/left uper arm: unknown limb role 'left uper arm' (did you "
                "mean 'left upper arm', 'left lower arm' or 'left upper leg'?); the roles are left or right, then shoulder, upper arm, lower arm, hand, "
                "upper leg, lower leg, foot or toe");
    CHECK(smd::test::error_of([&] {
              (void)partition_skeleton(renamed, parse_partition_override(
                                                    R"({"pelvis": "Hips", "head": "Head", "limbs": {"left hand": "Paw"}})",
                                                    "rig.partition.json"));
          }).find("limbs/left hand: no joint named 'Paw'") != std::string::npos);
}

TEST_CASE("retargeted feet stay planted where the source's are: legs of other proportions", "[retarget][contacts]") {
    // The mannequin with short thighs and long shins (hip height about the same): turned joint by
    // joint, its planted feet slide; the legs' IK keeps each contact doing what the source foot does.
    const CharacterFile from = read_character_file(project_character("mannequin.glb"));
    Skeleton odd = from.skeleton;
    for (const char* side : {"Left", "Right"}) {
        odd.joints[*odd.find(std::string(side) + "Leg")].rest.translation *= 0.7;
        odd.joints[*odd.find(std::string(side) + "Foot")].rest.translation *= 1.3;
    }
    const SkeletonPartition pf = partition_skeleton(from.skeleton), pt = partition_skeleton(odd);
    const RetargetCharacter source = character_of(from, pf);
    const auto odd_map = find_humanoid(odd, pt);
    REQUIRE(odd_map);
    const RetargetCharacter target{&odd, to_matrix(from.placement), *odd_map, {}};
    RetargetParams off;
    off.keep_contacts = false;
    const Retargeter plain(source, target, off), kept(source, target);
    const double height = rest_height(odd, target.placement);
    const auto feet = [](const HumanoidMap& m) {
        return std::array<std::size_t, 2>{*m.limbs[0][std::size_t(LimbBone::foot)],
                                          *m.limbs[1][std::size_t(LimbBone::foot)]};
    };
    std::size_t runs = 0, unreached = 0, corrected = 0;
    double worst_before = 0.0;
    for (const RawClip& raw : from.clips) {
        const Clip clip = build_clip(raw, from.skeleton, 30.0);
        RetargetReport report;
        const Clip before = plain.retarget(clip), after = kept.retarget(clip, &report);
        const smd::test::FootedClip s{&from.skeleton, source.placement, &clip, feet(source.map)};
        const auto slide = [&](const Clip& c) {
            return smd::test::contact_slide(s, {&odd, target.placement, &c, feet(target.map)}, kept.hip_ratio());
        };
        const smd::test::ContactSlide b = slide(before), a = slide(after);
        runs += a.runs;
        worst_before = std::max(worst_before, b.worst);
        INFO(raw.name << ": " << a.runs << " contacts; feet slide up to " << b.worst * 1000.0 << " mm turned joint by "
                      << "joint, " << a.worst * 1000.0 << " mm with the contacts kept (the source's own: "
                      << a.source_worst * 1000.0 << " mm); IK on " << report.corrected << " frames × legs, up to "
                      << report.largest_correction * 1000.0 << " mm, " << report.unreached << " out of reach");
        // A crouch (Duck, Pick up) asks the short-thighed leg to fold its foot nearer the hip than
        // shin − thigh: those frames stop as near as the leg folds.
        if (report.unreached == 0)
            CHECK(a.worst <= 1e-4 * height);
        else
            CHECK(a.worst <= 0.05 * b.worst);
        unreached += report.unreached;
        corrected += report.corrected;
    }
    INFO(unreached << " of " << corrected << " frames × legs out of reach");
    CHECK(double(unreached) < 0.03 * double(corrected));
    CHECK(runs > 20);
    CHECK(worst_before > 0.01 * height); // the proportions did make them slide
}
