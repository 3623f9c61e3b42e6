#pragma once
// Skeleton partition into spine, primary and secondary bones (thesis §5.4.1, Fig. 5.4): the motion
// scale and reshaping operators (§5.4.2) treat the three classes differently.
//
// Spine: the joints on the paths pelvis → chest and pelvis → head. Primary: children of spine joints
// that are not on the spine (shoulders, hips / upper legs, ...). Secondary: every other joint.
//
// Override file: smd-partition/1, docs/formats.md#partition-override--smd-partition1-partitionjson.
// Decisions: docs/decisions.md#541-skeleton-partitioning

#include <smd/animation/skeleton.hpp>

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace smd::animation {

enum class BoneClass : std::uint8_t { spine, primary, secondary };

const char* to_string(BoneClass bone_class) noexcept;

// A helper joint outside the body (not the pelvis, one of its ancestors or one of its descendants:
// a root-level IK foot target, say) that stays with a body joint in the character's own clips, found
// by find_attachments (attachments.hpp). Every pose the transfer writes puts it back there.
struct Attachment {
    std::size_t joint = 0;  // the helper
    std::size_t anchor = 0; // the body joint it stays with
    glm::dvec3 offset{0.0}; // its place in the anchor's frame (median over the clips, anchor's units)
    double spread = 0.0;    // its median distance from there over the clips, in the character's units
};

struct SkeletonPartition {
    std::size_t pelvis = 0;
    std::size_t chest = 0;
    std::size_t head = 0;
    std::vector<BoneClass> classes; // one per skeleton joint
    // Helpers held by body joints (parents first). Empty unless find_attachments filled it: the
    // character loaders do, from its clips.
    std::vector<Attachment> attachments;
    // Limb roles an override names ("left upper arm" → joint), for the retargeting's humanoid map
    // (retarget.hpp), which finds the others by name.
    std::vector<std::pair<std::string, std::size_t>> limbs;

    bool is(std::size_t joint, BoneClass bone_class) const { return classes[joint] == bone_class; }
};

// Joints of one class, in skeleton order (parents first).
std::vector<std::size_t> joints_of(const SkeletonPartition& partition, BoneClass bone_class);

struct PartitionOverride {
    std::string source; // where it came from, for messages ("hero.partition.json")
    std::string pelvis;
    std::string chest; // optional
    std::string head;
    std::vector<std::string> spine;   // explicit list; when set, pelvis/head are its ends
    std::vector<std::string> primary; // explicit list; empty: children of the spine
    // Limb roles for retargeting, by role: "left|right shoulder|upper arm|lower arm|hand|upper
    // leg|lower leg|foot|toe" → joint name.
    std::vector<std::pair<std::string, std::string>> limbs;
};

// Throws smd::Error naming the source (with line and column for JSON syntax errors) for bad JSON, a
// wrong "format", unknown members, wrong types, or neither a pelvis + head pair nor a spine list.
PartitionOverride parse_partition_override(std::string_view json_text, const std::string& source);
PartitionOverride read_partition_override(const std::string& path);

// A joint name reduced for matching: lower case, without namespace prefixes ("mixamorig:",
// "Armature|", anything up to the last ':' or '|'), without a "mixamorig"/"bip01"/"bip001"-style rig
// prefix, and without separators (' ', '_', '-', '.'). "mixamorig:Spine1" → "spine1",
// "Bip01 Pelvis" → "pelvis", "Armature|Hips" → "hips".
std::string normalized_joint_name(std::string_view name);

// Finds pelvis, chest and head by name and partitions. Throws smd::Error naming the skeleton and
// listing the names it looked for when no pelvis with a head below it is found (and, like
// Skeleton::validate, for a malformed skeleton).
SkeletonPartition partition_skeleton(const Skeleton& skeleton);
// The override wins over names. Throws smd::Error naming the override's source and the skeleton when
// a named joint does not exist or the head / chest is not below the pelvis.
SkeletonPartition partition_skeleton(const Skeleton& skeleton, const PartitionOverride& override_spec);

} // namespace smd::animation
