#pragma once
// Retargeting between humanoids (issue 21): any humanoid plays clips authored on another skeleton.
// The body is found by the partition (pelvis, the spine up to the head) and the limbs by name
// (Mixamo "LeftForeArm", Quaternius / RobotExpressive "LowerArm.L", Unity / VRM "leftLowerArm",
// Blender "forearm.L", the mannequin's). Each mapped joint turns, in the world, as its source joint
// turns from its rest, after the target's rest bone is aligned on the source's (so an A-pose plays a
// T-pose's clips); the pelvis travels and rises in proportion to the hip heights, then the whole
// clip is lifted or lowered so that its lowest foot stands as the source's does (legs of other
// proportions); every other joint keeps its rest. Decisions: docs/decisions.md#retargeting.

#include <smd/animation/attachments.hpp>
#include <smd/animation/clip.hpp>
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

class Retargeter {
public:
    Retargeter(RetargetCharacter source, RetargetCharacter target);
    // The source clip played by the target: same frames, same rate, the target's joints.
    Clip retarget(const Clip& source) const;
    // The (target joint, source joint) pairs it drives.
    const std::vector<std::pair<std::size_t, std::size_t>>& pairs() const { return m_pairs; }
    double hip_ratio() const { return m_ratio; }

private:
    RetargetCharacter m_source, m_target;
    std::vector<std::pair<std::size_t, std::size_t>> m_pairs;
    std::vector<glm::dquat> m_align;       // per pair: target rest bone onto the source's (world)
    std::vector<glm::dquat> m_source_rest; // per pair: the source joint's rest world rotation
    std::vector<glm::dquat> m_target_rest; // per pair: the target joint's rest world rotation
    glm::dvec3 m_source_pelvis{0.0}, m_target_pelvis{0.0}; // rest world positions
    double m_ratio = 1.0; // target hip height over the source's
    double m_source_feet = 0.0, m_target_feet = 0.0; // rest heights of the lowest foot joint
};

} // namespace smd::animation
