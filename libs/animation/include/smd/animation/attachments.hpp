#pragma once
// Rigs stay whole: helper joints outside the body that follow it. Game rigs (RobotExpressive, the
// Quaternius characters) keep their feet as IK-driven bones under the root, beside the legs; their
// own clips bake the feet onto the shins' ends. Whatever moves the body (root motion, in-place
// offsets, stride cuts, transitions, Laban modifiers, contact IK) leaves such a helper behind, and the
// skinned foot detaches. find_attachments reads, from the character's own clips, which helpers stay
// with which body joint; keep_attached puts them back there in any pose. Decisions:
// docs/decisions.md#541-skeleton-partitioning ("Helpers").

#include <smd/animation/character_file.hpp>
#include <smd/animation/clip.hpp>
#include <smd/animation/partition.hpp>
#include <smd/animation/skeleton.hpp>

#include <span>
#include <vector>

namespace smd::animation {

struct AttachmentParams {
    // A helper is attached to the body joint about which its position spreads least over the clips,
    // when that spread (the median distance from its median place) is within this fraction of the
    // character's height.
    double max_spread = 0.005;
    std::size_t max_frames = 2400; // frames read over all clips (evenly strided beyond)
};

// The character's height in its own units: the vertical extent of its rest pose's joints (the
// placement applied), at least 1e-9.
double rest_height(const Skeleton& skeleton, const glm::dmat4& placement);

// The helpers of `skeleton` (joints that are neither the pelvis, nor one of its ancestors, nor one of
// its descendants) that stay with a body joint (the pelvis or a descendant) over `clips`, parents
// first. No clip, no attachment.
std::vector<Attachment> find_attachments(const Skeleton& skeleton, const SkeletonPartition& partition,
                                         std::span<const Clip> clips, const glm::dmat4& placement,
                                         const AttachmentParams& params = {});

// The same over a character file's own clips (sampled at 15 Hz), in its placement.
std::vector<Attachment> find_attachments(const CharacterFile& file, const SkeletonPartition& partition,
                                         const AttachmentParams& params = {});

// Puts each helper back where its anchor holds it: its position becomes the anchor's frame applied
// to the offset; its rotation and scale relative to its parent stay the pose's.
void keep_attached(const Skeleton& skeleton, std::span<const Attachment> attachments, std::span<Transform> pose);
void keep_attached(const Skeleton& skeleton, std::span<const Attachment> attachments, Clip& clip);

// How far each helper is from where its anchor holds it, at worst over the clip, in the character's
// units (the placement applied): what a viewer would see as a detached foot.
std::vector<double> attachment_errors(const Skeleton& skeleton, std::span<const Attachment> attachments,
                                      const Clip& clip, const glm::dmat4& placement);

} // namespace smd::animation
