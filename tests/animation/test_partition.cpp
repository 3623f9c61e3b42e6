// Skeleton partition into spine, primary and secondary bones (partition.hpp, thesis §5.4.1) for the
// naming schemes of our data: Mixamo, CMU and Boxing BVH, RobotExpressive, the Quaternius rigs and
// our mannequin; the override file and the error when no spine is found.

#include <smd/animation/partition.hpp>
#include <smd/error.hpp>

#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

using namespace smd::animation;

namespace {

// A skeleton from (name, parent name) pairs, parents listed first ("" for a root).
Skeleton hierarchy(const std::string& name, const std::vector<std::pair<std::string, std::string>>& joints) {
    Skeleton s;
    s.name = name;
    for (const auto& [joint, parent] : joints) {
        Joint j;
        j.name = joint;
        if (!parent.empty()) {
            const auto p = s.find(parent);
            REQUIRE(p.has_value());
            j.parent = static_cast<int>(*p);
        }
        s.joints.push_back(j);
    }
    s.validate();
    return s;
}

// The HIERARCHY section of a BVH file: joint names and parents only (End Sites skipped). A reader of
// our own so that this test does not depend on the BVH library.
Skeleton read_bvh_hierarchy(const std::string& path) {
    std::ifstream in(path);
    REQUIRE(in.good());
    Skeleton s;
    s.name = path.substr(path.find_last_of('/') + 1);
    std::vector<int> stack; // joint index per open brace; -1 for an End Site
    int pending = -2;       // what the next '{' opens
    std::string word;
    while (in >> word && word != "MOTION") {
        if (word == "ROOT" || word == "JOINT") {
            std::string name;
            in >> name;
            Joint j;
            j.name = name;
            j.parent = -1;
            for (auto it = stack.rbegin(); it != stack.rend(); ++it)
                if (*it >= 0) {
                    j.parent = *it;
                    break;
                }
            pending = static_cast<int>(s.joints.size());
            s.joints.push_back(j);
        } else if (word == "End") {
            in >> word; // "Site"
            pending = -1;
        } else if (word == "{") {
            stack.push_back(pending);
        } else if (word == "}") {
            REQUIRE_FALSE(stack.empty());
            stack.pop_back();
        }
    }
    s.validate();
    return s;
}

std::set<std::string> names_of(const Skeleton& s, const SkeletonPartition& p, BoneClass c) {
    std::set<std::string> out;
    for (const std::size_t j : joints_of(p, c))
        out.insert(s.joints[j].name);
    return out;
}

std::string name(const Skeleton& s, std::size_t joint) { return s.joints[joint].name; }

void check_classes_cover(const Skeleton& s, const SkeletonPartition& p) {
    REQUIRE(p.classes.size() == s.size());
    CHECK(joints_of(p, BoneClass::spine).size() + joints_of(p, BoneClass::primary).size() +
              joints_of(p, BoneClass::secondary).size() ==
          s.size());
    // Primary bones are exactly the off-spine children of spine bones.
    for (std::size_t j = 0; j < s.size(); ++j) {
        const int parent = s.joints[j].parent;
        const bool off_spine_child =
            !p.is(j, BoneClass::spine) && parent >= 0 && p.is(static_cast<std::size_t>(parent), BoneClass::spine);
        CHECK(p.is(j, BoneClass::primary) == off_spine_child);
    }
}

// Mixamo's standard humanoid (hands without fingers for brevity), names with `prefix`.
Skeleton mixamo(const std::string& prefix, const std::string& skeleton_name) {
    std::vector<std::pair<std::string, std::string>> j{{"Hips", ""},           {"Spine", "Hips"},  {"Spine1", "Spine"},
                                                       {"Spine2", "Spine1"},   {"Neck", "Spine2"}, {"Head", "Neck"},
                                                       {"HeadTop_End", "Head"}};
    for (const std::string side : {"Left", "Right"}) {
        j.emplace_back(side + "Shoulder", "Spine2");
        j.emplace_back(side + "Arm", side + "Shoulder");
        j.emplace_back(side + "ForeArm", side + "Arm");
        j.emplace_back(side + "Hand", side + "ForeArm");
        j.emplace_back(side + "UpLeg", "Hips");
        j.emplace_back(side + "Leg", side + "UpLeg");
        j.emplace_back(side + "Foot", side + "Leg");
        j.emplace_back(side + "ToeBase", side + "Foot");
    }
    for (auto& [joint, parent] : j) {
        joint = prefix + joint;
        if (!parent.empty()) parent = prefix + parent;
    }
    return hierarchy(skeleton_name, j);
}

// Joint hierarchies of the glTF characters in ../shared/data/gltf (names as CLIPS.txt lists them,
// parents read from the files' node trees); fingers and accessories left out where they do not
// touch the spine.
Skeleton robot_expressive() {
    std::vector<std::pair<std::string, std::string>> j{{"Bone", ""},
                                                       {"Foot.L", "Bone"},
                                                       {"Body", "Bone"},
                                                       {"Hips", "Body"},
                                                       {"Abdomen", "Hips"},
                                                       {"Torso", "Abdomen"},
                                                       {"Neck", "Torso"},
                                                       {"Head", "Neck"},
                                                       {"Shoulder.L", "Torso"},
                                                       {"UpperArm.L", "Shoulder.L"},
                                                       {"LowerArm.L", "UpperArm.L"},
                                                       {"Palm2.L", "LowerArm.L"},
                                                       {"Shoulder.R", "Torso"},
                                                       {"UpperArm.R", "Shoulder.R"},
                                                       {"LowerArm.R", "UpperArm.R"},
                                                       {"Palm2.R", "LowerArm.R"},
                                                       {"UpperLeg.L", "Body"},
                                                       {"LowerLeg.L", "UpperLeg.L"},
                                                       {"UpperLeg.R", "Body"},
                                                       {"LowerLeg.R", "UpperLeg.R"},
                                                       {"PoleTarget.L", "Bone"},
                                                       {"Foot.R", "Bone"},
                                                       {"PoleTarget.R", "Bone"}};
    return hierarchy("RobotExpressive", j);
}

Skeleton quaternius_cyberpunk() {
    std::vector<std::pair<std::string, std::string>> j{{"Root", ""},
                                                       {"Body", "Root"},
                                                       {"Hips", "Body"},
                                                       {"Abdomen", "Hips"},
                                                       {"Torso", "Abdomen"},
                                                       {"Chest", "Torso"},
                                                       {"Neck", "Chest"},
                                                       {"Head", "Neck"},
                                                       {"Shoulder.L", "Chest"},
                                                       {"UpperArm.L", "Shoulder.L"},
                                                       {"LowerArm.L", "UpperArm.L"},
                                                       {"Hand.L", "LowerArm.L"},
                                                       {"Shoulder.R", "Chest"},
                                                       {"UpperArm.R", "Shoulder.R"},
                                                       {"LowerArm.R", "UpperArm.R"},
                                                       {"Hand.R", "LowerArm.R"},
                                                       {"Weapon", "Hand.R"},
                                                       {"UpperLeg.L", "Body"},
                                                       {"LowerLeg.L", "UpperLeg.L"},
                                                       {"UpperLeg.R", "Body"},
                                                       {"LowerLeg.R", "UpperLeg.R"},
                                                       {"Foot.L", "Root"},
                                                       {"PT.L", "Root"},
                                                       {"Foot.R", "Root"},
                                                       {"PT.R", "Root"}};
    return hierarchy("cyberpunk_pack_Character", j);
}

Skeleton quaternius_mech() {
    std::vector<std::pair<std::string, std::string>> j{{"Body", ""},
                                                       {"Torso", "Body"},
                                                       {"Chest", "Torso"},
                                                       {"Neck", "Chest"},
                                                       {"Head", "Neck"},
                                                       {"Shoulder.L", "Neck"},
                                                       {"UpperArm.L", "Shoulder.L"},
                                                       {"LowerArm.L", "UpperArm.L"},
                                                       {"Shoulder.R", "Neck"},
                                                       {"UpperArm.R", "Shoulder.R"},
                                                       {"LowerArm.R", "UpperArm.R"},
                                                       {"UpperLeg.L", "Body"},
                                                       {"LowerLeg.L", "UpperLeg.L"},
                                                       {"UpperLeg.R", "Body"},
                                                       {"LowerLeg.R", "UpperLeg.R"},
                                                       {"PoleTarget.L", "Body"},
                                                       {"PoleTarget.R", "Body"},
                                                       {"Foot.L", ""},
                                                       {"Foot.R", ""}};
    return hierarchy("mech_pack_Stan", j);
}

Skeleton quaternius_platformer() {
    std::vector<std::pair<std::string, std::string>> j{{"Root", ""},
                                                       {"Foot.L", "Root"},
                                                       {"Body", "Root"},
                                                       {"Hips", "Body"},
                                                       {"Abdomen", "Hips"},
                                                       {"Torso", "Abdomen"},
                                                       {"Neck", "Torso"},
                                                       {"Head", "Neck"},
                                                       {"Ear1.L", "Head"},
                                                       {"Ear2.L", "Ear1.L"},
                                                       {"Ear1.R", "Head"},
                                                       {"Ear2.R", "Ear1.R"},
                                                       {"Shoulder.L", "Torso"},
                                                       {"UpperArm.L", "Shoulder.L"},
                                                       {"Shoulder.R", "Torso"},
                                                       {"UpperArm.R", "Shoulder.R"},
                                                       {"UpperLeg.L", "Body"},
                                                       {"LowerLeg.L", "UpperLeg.L"},
                                                       {"UpperLeg.R", "Body"},
                                                       {"LowerLeg.R", "UpperLeg.R"},
                                                       {"PoleTarget.L", "Root"},
                                                       {"Foot.R", "Root"},
                                                       {"PoleTarget.R", "Root"}};
    return hierarchy("platformer_game_pack_Character", j);
}

// CLIPS.txt lists every file's joint names: the hand-built hierarchies must use names from it.
void check_names_in_clips(const Skeleton& s, const std::string& file) {
    const auto clips = smd::test::shared_data_path("gltf/CLIPS.txt");
    if (!clips) {
        WARN("not checked: the names of " << file << " (../shared/data/gltf/CLIPS.txt is absent)");
        return;
    }
    const std::string text = smd::test::slurp(*clips);
    const std::size_t at = text.find("== " + file);
    REQUIRE(at != std::string::npos);
    const std::size_t end = text.find("\n== ", at + 1);
    const std::string section = text.substr(at, end == std::string::npos ? std::string::npos : end - at);
    for (const Joint& j : s.joints) {
        INFO(file << ": joint " << j.name);
        CHECK(section.find("'" + j.name + "'") != std::string::npos);
    }
}

} // namespace

TEST_CASE("joint names are normalized for matching", "[partition]") {
    CHECK(normalized_joint_name("mixamorig:Spine1") == "spine1");
    CHECK(normalized_joint_name("mixamorig1:Hips") == "hips");
    CHECK(normalized_joint_name("mixamorig_Head") == "head");
    CHECK(normalized_joint_name("Armature|Hips") == "hips");
    CHECK(normalized_joint_name("CharacterArmature|Body") == "body");
    CHECK(normalized_joint_name("Bip01 Pelvis") == "pelvis");
    CHECK(normalized_joint_name("Bip001 Spine2") == "spine2");
    CHECK(normalized_joint_name("Bip01") == "bip01");
    CHECK(normalized_joint_name("Upper_Chest") == "upperchest");
    CHECK(normalized_joint_name("Foot.L") == "footl");
    CHECK(normalized_joint_name("HEAD") == "head");
    CHECK(normalized_joint_name("Head:") == "head:");
}

TEST_CASE("Mixamo skeletons, with and without the mixamorig prefix", "[partition]") {
    for (const std::string prefix : {"mixamorig:", "", "Armature|mixamorig:", "mixamorig_"}) {
        INFO("prefix '" << prefix << "'");
        const Skeleton s = mixamo(prefix, "mixamo");
        const SkeletonPartition p = partition_skeleton(s);
        check_classes_cover(s, p);
        CHECK(name(s, p.pelvis) == prefix + "Hips");
        CHECK(name(s, p.chest) == prefix + "Spine2");
        CHECK(name(s, p.head) == prefix + "Head");
        std::set<std::string> spine, primary;
        for (const char* n : {"Hips", "Spine", "Spine1", "Spine2", "Neck", "Head"})
            spine.insert(prefix + n);
        for (const char* n : {"LeftShoulder", "RightShoulder", "LeftUpLeg", "RightUpLeg", "HeadTop_End"})
            primary.insert(prefix + n);
        CHECK(names_of(s, p, BoneClass::spine) == spine);
        CHECK(names_of(s, p, BoneClass::primary) == primary);
        CHECK(p.is(*s.find(prefix + "LeftForeArm"), BoneClass::secondary));
        CHECK(p.is(*s.find(prefix + "RightToeBase"), BoneClass::secondary));
    }
}

TEST_CASE("our mannequin uses Mixamo names without a prefix", "[partition]") {
    // What data/characters' mannequin is authored with; a root above the hips (a "Root" motion
    // joint) must not change the spine.
    Skeleton s = mixamo("", "mannequin");
    Skeleton rooted;
    rooted.name = "mannequin";
    rooted.joints.push_back(Joint{"Root", -1, {}, glm::dmat4(1.0)});
    for (Joint j : s.joints) {
        j.parent += 1;
        rooted.joints.push_back(j);
    }
    rooted.joints[1].parent = 0;
    const SkeletonPartition p = partition_skeleton(rooted);
    check_classes_cover(rooted, p);
    CHECK(name(rooted, p.pelvis) == "Hips");
    CHECK(p.is(0, BoneClass::secondary));
    CHECK(names_of(rooted, p, BoneClass::spine) ==
          std::set<std::string>{"Hips", "Spine", "Spine1", "Spine2", "Neck", "Head"});
}

TEST_CASE("CMU and Boxing BVH skeletons", "[partition]") {
    struct Case {
        std::string file, chest;
        std::set<std::string> spine, primary;
    };
    const std::set<std::string> cmu_spine{"Hips", "LowerBack", "Spine", "Spine1", "Neck", "Neck1", "Head"};
    const std::set<std::string> cmu_primary{"LHipJoint", "RHipJoint", "LeftShoulder", "RightShoulder"};
    const std::vector<Case> cases{
        {"bvh/assimp-testmodels/01_01.bvh", "Spine1", cmu_spine, cmu_primary},
        {"bvh/assimp-testmodels/01_03.bvh", "Spine1", cmu_spine, cmu_primary},
        {"bvh/cmu_via_motion-similarity/walking_136_602.bvh", "Spine1", cmu_spine, cmu_primary},
        {"bvh/cmu_via_motion-similarity/walking_143_781.bvh", "Spine1", cmu_spine, cmu_primary},
        {"bvh/cmu_via_motion-similarity/running_141_113.bvh", "Spine1", cmu_spine, cmu_primary},
        {"bvh/cmu_via_motion-similarity/jumping_118_481.bvh", "Spine1", cmu_spine, cmu_primary},
        {"bvh/assimp-testmodels/Boxing_Toes.bvh",
         "Chest",
         {"Hips", "Ab", "Chest", "Neck", "Head"},
         {"LeftCollar", "RightCollar", "LeftHip", "RightHip"}},
    };
    for (const Case& c : cases) {
        const auto path = smd::test::shared_data_path(c.file);
        if (!path) {
            WARN("not checked: " << c.file << " (../shared/data is absent)");
            continue;
        }
        INFO(c.file);
        const Skeleton s = read_bvh_hierarchy(*path);
        REQUIRE(s.size() >= 19);
        const SkeletonPartition p = partition_skeleton(s);
        check_classes_cover(s, p);
        CHECK(name(s, p.pelvis) == "Hips");
        CHECK(name(s, p.head) == "Head");
        CHECK(name(s, p.chest) == c.chest);
        CHECK(names_of(s, p, BoneClass::spine) == c.spine);
        CHECK(names_of(s, p, BoneClass::primary) == c.primary);
    }
}

TEST_CASE("RobotExpressive and the Quaternius rigs: legs hang off Body", "[partition]") {
    SECTION("RobotExpressive") {
        const Skeleton s = robot_expressive();
        check_names_in_clips(s, "threejs_RobotExpressive/RobotExpressive.glb");
        const SkeletonPartition p = partition_skeleton(s);
        check_classes_cover(s, p);
        CHECK(name(s, p.pelvis) == "Body");
        CHECK(name(s, p.chest) == "Torso");
        CHECK(name(s, p.head) == "Head");
        CHECK(names_of(s, p, BoneClass::spine) ==
              std::set<std::string>{"Body", "Hips", "Abdomen", "Torso", "Neck", "Head"});
        CHECK(names_of(s, p, BoneClass::primary) ==
              std::set<std::string>{"Shoulder.L", "Shoulder.R", "UpperLeg.L", "UpperLeg.R"});
        // The IK targets and the feet (children of the armature root) are secondary.
        for (const char* n : {"Bone", "Foot.L", "Foot.R", "PoleTarget.L", "UpperArm.L", "LowerLeg.R"})
            CHECK(p.is(*s.find(n), BoneClass::secondary));
    }
    SECTION("cyberpunk character") {
        const Skeleton s = quaternius_cyberpunk();
        check_names_in_clips(s, "quaternius_showcase/cyberpunk_pack_Character.glb");
        const SkeletonPartition p = partition_skeleton(s);
        check_classes_cover(s, p);
        CHECK(name(s, p.pelvis) == "Body");
        CHECK(name(s, p.chest) == "Chest");
        CHECK(names_of(s, p, BoneClass::spine) ==
              std::set<std::string>{"Body", "Hips", "Abdomen", "Torso", "Chest", "Neck", "Head"});
        CHECK(names_of(s, p, BoneClass::primary) ==
              std::set<std::string>{"Shoulder.L", "Shoulder.R", "UpperLeg.L", "UpperLeg.R"});
    }
    SECTION("mech: no Hips joint, Body is the pelvis") {
        const Skeleton s = quaternius_mech();
        check_names_in_clips(s, "quaternius_showcase/mech_pack_Stan.glb");
        const SkeletonPartition p = partition_skeleton(s);
        check_classes_cover(s, p);
        CHECK(name(s, p.pelvis) == "Body");
        CHECK(name(s, p.chest) == "Chest");
        CHECK(names_of(s, p, BoneClass::spine) == std::set<std::string>{"Body", "Torso", "Chest", "Neck", "Head"});
        CHECK(names_of(s, p, BoneClass::primary) == std::set<std::string>{"Shoulder.L", "Shoulder.R", "UpperLeg.L",
                                                                          "UpperLeg.R", "PoleTarget.L",
                                                                          "PoleTarget.R"});
        CHECK(p.is(*s.find("Foot.L"), BoneClass::secondary));
    }
    SECTION("platformer character: ears are children of the head") {
        const Skeleton s = quaternius_platformer();
        check_names_in_clips(s, "quaternius_showcase/platformer_game_pack_Character.glb");
        const SkeletonPartition p = partition_skeleton(s);
        check_classes_cover(s, p);
        CHECK(name(s, p.pelvis) == "Body");
        CHECK(name(s, p.chest) == "Torso");
        CHECK(names_of(s, p, BoneClass::primary) ==
              std::set<std::string>{"Shoulder.L", "Shoulder.R", "UpperLeg.L", "UpperLeg.R", "Ear1.L", "Ear1.R"});
    }
}

TEST_CASE("3ds Max Biped and Unreal names, and a chest found by structure", "[partition]") {
    const Skeleton s = hierarchy("biped", {{"Bip01", ""},
                                           {"Bip01 Pelvis", "Bip01"},
                                           {"Bip01 Spine", "Bip01 Pelvis"},
                                           {"Bip01 L Thigh", "Bip01 Spine"},
                                           {"Bip01 R Thigh", "Bip01 Spine"},
                                           {"Bip01 Spine1", "Bip01 Spine"},
                                           {"Bip01 Neck", "Bip01 Spine1"},
                                           {"Bip01 Head", "Bip01 Neck"},
                                           {"Bip01 L Clavicle", "Bip01 Neck"},
                                           {"Bip01 R Clavicle", "Bip01 Neck"}});
    const SkeletonPartition p = partition_skeleton(s);
    check_classes_cover(s, p);
    CHECK(name(s, p.pelvis) == "Bip01 Pelvis");
    CHECK(name(s, p.chest) == "Bip01 Spine1");
    CHECK(p.is(0, BoneClass::secondary));

    // Unreal's mannequin: pelvis, spine_01..03, neck_01, head; the highest-numbered spine is the chest.
    const Skeleton unreal = hierarchy("unreal", {{"root", ""},
                                                 {"pelvis", "root"},
                                                 {"spine_01", "pelvis"},
                                                 {"spine_02", "spine_01"},
                                                 {"spine_03", "spine_02"},
                                                 {"clavicle_l", "spine_03"},
                                                 {"clavicle_r", "spine_03"},
                                                 {"neck_01", "spine_03"},
                                                 {"head", "neck_01"},
                                                 {"thigh_l", "pelvis"},
                                                 {"thigh_r", "pelvis"}});
    const SkeletonPartition u = partition_skeleton(unreal);
    check_classes_cover(unreal, u);
    CHECK(name(unreal, u.pelvis) == "pelvis");
    CHECK(name(unreal, u.chest) == "spine_03");
    CHECK(names_of(unreal, u, BoneClass::primary) ==
          std::set<std::string>{"clavicle_l", "clavicle_r", "thigh_l", "thigh_r"});

    // No chest-like name: the path joint where most limbs hang.
    const Skeleton plain = hierarchy("plain", {{"pelvis", ""},
                                               {"lower", "pelvis"},
                                               {"upper", "lower"},
                                               {"neck", "upper"},
                                               {"head", "neck"},
                                               {"arm_l", "upper"},
                                               {"arm_r", "upper"},
                                               {"leg_l", "pelvis"},
                                               {"leg_r", "pelvis"}});
    const SkeletonPartition q = partition_skeleton(plain);
    CHECK(name(plain, q.chest) == "upper");
}

TEST_CASE("a partition override wins over names", "[partition]") {
    const Skeleton s = mixamo("mixamorig:", "mixamo");

    SECTION("pelvis, chest and head") {
        const PartitionOverride spec = parse_partition_override(
            R"({"format": "smd-partition/1", "pelvis": "mixamorig:Spine", "chest": "Spine1", "head": "Neck"})",
            "hero.partition.json");
        const SkeletonPartition p = partition_skeleton(s, spec);
        check_classes_cover(s, p);
        CHECK(name(s, p.pelvis) == "mixamorig:Spine");
        CHECK(name(s, p.chest) == "mixamorig:Spine1");
        CHECK(name(s, p.head) == "mixamorig:Neck");
        CHECK(names_of(s, p, BoneClass::spine) ==
              std::set<std::string>{"mixamorig:Spine", "mixamorig:Spine1", "mixamorig:Spine2", "mixamorig:Neck"});
        CHECK(names_of(s, p, BoneClass::primary) ==
              std::set<std::string>{"mixamorig:Head", "mixamorig:LeftShoulder", "mixamorig:RightShoulder"});
        CHECK(p.is(*s.find("mixamorig:Hips"), BoneClass::secondary));
    }
    SECTION("a chest off the head's path joins the spine") {
        const PartitionOverride spec =
            parse_partition_override(R"({"pelvis": "Hips", "chest": "LeftShoulder", "head": "Head"})", "x.json");
        const SkeletonPartition p = partition_skeleton(s, spec);
        CHECK(p.is(*s.find("mixamorig:LeftShoulder"), BoneClass::spine));
        CHECK(p.is(*s.find("mixamorig:LeftArm"), BoneClass::primary));
    }
    SECTION("explicit lists") {
        const PartitionOverride spec = parse_partition_override(
            R"({"spine": ["Hips", "Spine", "Spine1", "Spine2"], "primary": ["LeftUpLeg", "RightUpLeg"]})", "x.json");
        const SkeletonPartition p = partition_skeleton(s, spec);
        CHECK(name(s, p.pelvis) == "mixamorig:Hips");
        CHECK(name(s, p.head) == "mixamorig:Spine2");
        CHECK(name(s, p.chest) == "mixamorig:Spine2");
        CHECK(names_of(s, p, BoneClass::spine).size() == 4);
        CHECK(names_of(s, p, BoneClass::primary) ==
              std::set<std::string>{"mixamorig:LeftUpLeg", "mixamorig:RightUpLeg"});
        CHECK(p.is(*s.find("mixamorig:Neck"), BoneClass::secondary));
    }
    SECTION("read from a file") {
        const std::string dir = smd::test::scratch_dir("partition_override");
        const std::string path = dir + "/robot.partition.json";
        std::ofstream(path) << R"({"format": "smd-partition/1", "pelvis": "Hips", "head": "Head"})";
        const Skeleton robot = robot_expressive();
        const SkeletonPartition p = partition_skeleton(robot, read_partition_override(path));
        CHECK(name(robot, p.pelvis) == "Hips"); // taken literally: no move to Body
        CHECK(names_of(robot, p, BoneClass::primary) == std::set<std::string>{"Shoulder.L", "Shoulder.R"});
    }
}

TEST_CASE("bad overrides are located errors", "[partition]") {
    const Skeleton s = mixamo("", "mixamo");
    const auto message = [&](const std::string& text) {
        try {
            (void)partition_skeleton(s, parse_partition_override(text, "bad.json"));
        } catch (const smd::Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    CHECK_THAT(message(R"({"pelvis": "Hips", "head": )"), Catch::Contains("bad.json: line 1, column"));
    CHECK_THAT(message(R"({"pelvis": "Hips", "heda": "Head"})"), Catch::Contains("heda") && Catch::Contains("unknown"));
    CHECK_THAT(message(R"({"format": "smd-partition/2", "pelvis": "Hips", "head": "Head"})"),
               Catch::Contains("smd-partition/1"));
    CHECK_THAT(message(R"({"pelvis": "Hips"})"), Catch::Contains("head"));
    CHECK_THAT(message(R"({"pelvis": "Hips", "head": 3})"), Catch::Contains("head"));
    CHECK_THAT(message(R"({"spine": []})"), Catch::Contains("empty"));
    CHECK_THAT(message(R"({"spine": ["Hips"], "pelvis": "Hips"})"), Catch::Contains("not both"));
    CHECK_THAT(message(R"({"pelvis": "Hips", "head": "Skull"})"),
               Catch::Contains("bad.json") && Catch::Contains("mixamo") && Catch::Contains("'Skull'"));
    CHECK_THAT(message(R"({"pelvis": "Head", "head": "Hips"})"), Catch::Contains("not below the pelvis"));
    CHECK_THAT(message(R"({"spine": ["Hips", "Spine"], "primary": ["Spine"]})"),
               Catch::Contains("both spine and primary"));
    CHECK_THROWS_AS(read_partition_override("/nonexistent/partition.json"), smd::Error);
}

TEST_CASE("no spine: the error names the skeleton and what was looked for", "[partition]") {
    // raylib's greenman (../shared/data/gltf/raylib/greenman.glb) has no head joint.
    const Skeleton greenman = hierarchy("greenman", {{"root", ""},
                                                     {"body_low", "root"},
                                                     {"body_up", "body_low"},
                                                     {"socket_hat", "body_up"},
                                                     {"hand_L", "body_low"},
                                                     {"hand_R", "body_low"},
                                                     {"hip_L", "root"},
                                                     {"leg_L", "hip_L"},
                                                     {"hip_R", "root"},
                                                     {"leg_R", "hip_R"}});
    try {
        (void)partition_skeleton(greenman);
        FAIL("expected smd::Error");
    } catch (const smd::Error& e) {
        const std::string what = e.what();
        CHECK_THAT(what, Catch::Contains("greenman") && Catch::Contains("no spine") && Catch::Contains("'hips'") &&
                             Catch::Contains("'pelvis'") && Catch::Contains("'head'") && Catch::Contains("body_low") &&
                             Catch::Contains("override"));
    }
    // A head that is not below any pelvis candidate.
    const Skeleton apart = hierarchy("apart", {{"Hips", ""}, {"Head", ""}});
    CHECK_THROWS_AS(partition_skeleton(apart), smd::Error);
    CHECK_THROWS_AS(partition_skeleton(Skeleton{}), smd::Error);
}
