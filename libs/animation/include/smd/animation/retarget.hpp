#pragma once
// Retargeting between humanoids (issue 21): any humanoid plays clips authored on another skeleton.
// The body is found by the partition (pelvis, the spine up to the head) and the limbs by name
// (Mixamo "LeftForeArm", Quaternius / RobotExpressive "LowerArm.L", Unity / VRM "leftLowerArm",
// Blender "forearm.L", the mannequin's). Each mapped joint turns, in the world, as its source joint
// turns from its rest, after the target's rest bone is aligned on the source's (so an A-pose plays a
// T-pose's clips); the pelvis travels and rises in proportion to the hip heights, then the whole
// clip is lifted or lowered so that its lowest foot stands as the source's does (legs of other
// proportions); every other joint keeps its rest. Last, foot contacts are kept with the legs' IK:
// where a source foot is planted, the target's foot does what the source's does there (scaled by the
// hip ratio) instead of sliding with its legs' other proportions. Decisions:
// docs/decisions.md#retargeting.

#include <smd/animation/attachments.hpp>
#include <smd/animation/clip.hpp>
#include <smd/animation/operators.hpp>
#include <smd/animation/partition.hpp>
#include <smd/animation/skeleton.hpp>

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace smd::animation {

// The limb roles, per side.
enum class LimbBone : std::uint8_t { shoulder, upper_arm, lower_arm, hand, upper_leg, lower_leg, foot, toe };
constexpr std::size_t limb_bone_count = 8;
const char* to_string(LimbBone bone) noexcept;

struct HumanoidMap {
    std::size_t pelvis = 0;
    std::vector<std::size_t> spine; // pelvis (excluded) to head (excluded), parents first: spine…, neck
    std::size_t head = 0;
    // [side][bone], side 0 left, 1 right.
    std::array<std::array<std::optional<std::size_t>, limb_bone_count>, 2> limbs;
};

// The humanoid map of a skeleton, or nullopt with `why` set (the roles it could not find). Needs
// the upper and lower arms and legs of both sides; shoulders, hands, feet and toes are optional.
std::optional<HumanoidMap> find_humanoid(const Skeleton& skeleton, const SkeletonPartition& partition,
                                         std::string* why = nullptr);

// Which limb bone a joint name is, and its side (0 left, 1 right), by name alone.
std::optional<std::pair<std::size_t, LimbBone>> limb_of_name(const std::string& name);

struct RetargetCharacter {
    const Skeleton* skeleton = nullptr;
    glm::dmat4 placement{1.0};
    HumanoidMap map;
    std::vector<Attachment> attachments; // the target's helpers (attachments.hpp), put back every frame
};

struct RetargetParams {
    // Foot contacts kept (§5.4.2's contact IK, FABRIK with the knee as pole): on the frames where a
    // source foot is planted (detect_contacts' rule, its thresholds scaled by the source's rest height
    // over 1.7 m), the target's foot is put, by its leg's IK, where the source foot's own motion over
    // the contact (scaled by the hip ratio) puts it about the target foot's mean place there
    // (horizontally: its height stays what the turns and the feet's lift give it); the
    // correction fades in and out over `blend_seconds` around the contact. A rig whose foot is a
    // root-level IK helper is solved for the point on the shin where the foot is attached.
    bool keep_contacts = true;
    ContactParams contacts;
    double blend_seconds = 0.15;
};

struct RetargetReport {
    std::size_t contact_frames = 0; // frames × legs where a source foot was planted
    std::size_t corrected = 0;      // frames × legs the IK moved (the contacts and their fades)
    double largest_correction = 0.0; // the largest foot move, in the target's units (placement applied)
    // Of those, the frames × legs whose IK could not put the foot there (a leg too short, or one whose
    // thigh and shin differ so much that it cannot fold the foot that near the hip): the foot stops
    // as near as the leg reaches.
    std::size_t unreached = 0;
};

class Retargeter {
public:
    Retargeter(RetargetCharacter source, RetargetCharacter target, RetargetParams params = {});
    // The source clip played by the target: same frames, same rate, the target's joints.
    Clip retarget(const Clip& source, RetargetReport* report = nullptr) const;
    // The (target joint, source joint) pairs it drives.
    const std::vector<std::pair<std::size_t, std::size_t>>& pairs() const { return m_pairs; }
    double hip_ratio() const { return m_ratio; }

private:
    void keep_contacts(const Clip& source, Clip& out, RetargetReport& report) const;

    RetargetCharacter m_source, m_target;
    RetargetParams m_params;
    std::vector<std::pair<std::size_t, std::size_t>> m_pairs;
    std::vector<glm::dquat> m_align;       // per pair: target rest bone onto the source's (world)
    std::vector<glm::dquat> m_source_rest; // per pair: the source joint's rest world rotation
    std::vector<glm::dquat> m_target_rest; // per pair: the target joint's rest world rotation
    glm::dvec3 m_source_pelvis{0.0}, m_target_pelvis{0.0}; // rest world positions
    double m_ratio = 1.0; // target hip height over the source's
    double m_source_feet = 0.0, m_target_feet = 0.0; // rest heights of the lowest foot joint
};

} // namespace smd::animation
