#pragma once
// The project's own characters as readable data (data/characters/README.md): a rig file
// (smd-rig/1: joints, body capsules, joint groups) and keyframe clips (smd-keyframes/1: Euler-angle
// key poses with cyclic / travel metadata and the five stage end times of thesis §2.1.2, Fig. 2.2).

#include <smd/animation/action_stages.hpp>
#include <smd/animation/capsule_mesh.hpp>
#include <smd/animation/clip.hpp>
#include <smd/animation/skeleton.hpp>

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace smd::animation {

// A point fixed to a joint (its local space), e.g. the heel under the ankle.
struct JointPoint {
    std::size_t joint = 0;
    glm::dvec3 point{0.0};
};

// One foot for ground contact: the ankle and toe joints and the sole points that touch the ground
// when the foot stands flat (heel, ball, toe tip).
struct FootGroup {
    std::string name;
    std::size_t ankle = 0;
    std::size_t toe = 0;
    std::vector<JointPoint> sole;
};

// Named joint groups (thesis §5.4.1: the spine is the chain pelvis → chest → head).
struct RigGroups {
    std::size_t pelvis = 0;
    std::size_t chest = 0;
    std::size_t head = 0;
    std::vector<std::size_t> spine;
    std::vector<std::size_t> hands;
    std::vector<FootGroup> feet;
};

struct RigFile {
    Skeleton skeleton;             // inverse bind matrices computed from the rest pose
    std::vector<Capsule> capsules; // body shapes: the mannequin's mesh and collision capsules
    RigGroups groups;
    double height = 0.0; // declared standing height (metres)
    // "color": the body's base colour (linear RGBA; absent: the builder's default), and each
    // capsule's own "color" (index-aligned with `capsules`; absent, or a shorter list: the body's).
    std::optional<glm::vec4> color;
    std::vector<std::optional<glm::vec4>> capsule_colors;
    // "clips": where the character's keyframe clips are (relative to the rig's folder; default
    // "clips") and the factor their root translations and strides are scaled by (a character whose
    // legs are the clips' rig's scaled by k plays them with k).
    std::string clips_folder = "clips";
    double clip_root_scale = 1.0;
};

// What a rig or clip file may ask for; more is refused with an error at the value. The readers'
// work and memory grow with these counts beyond the size of the text: every channel of a clip holds
// one value per key for every keyed joint (joints × keys), every capsule becomes a mesh of a few
// hundred vertices, and the clip is sampled at the build rate over its duration (duration × rate ×
// joints poses). Real rigs have under 256 joints (Mixamo 65, CMU 31, the mannequin 22), hand-keyed
// action clips tens of keys and a few seconds; the caps leave two orders of magnitude above that
// while keeping the worst case near 100 MB.
inline constexpr std::size_t kMaxRigJoints = 1024;  // joints, and every joint list of "groups"
inline constexpr std::size_t kMaxRigEntries = 1024; // capsules, feet, sole points of a foot
inline constexpr std::size_t kMaxClipKeys = 1000;   // keys of a keyframe clip
inline constexpr double kMaxClipSeconds = 60.0;     // duration of a keyframe clip

// smd-rig/1. `source` names the document in messages. Throws smd::Error naming the file and the
// element (joint, capsule, group) for unknown or repeated joint names, parents listed after their
// children, non-finite numbers or non-positive radii.
RigFile parse_rig(std::string_view text, const std::string& source);
RigFile read_rig(const std::string& path);


struct KeyframeClip {
    RawClip raw;            // one channel per animated joint, every channel keyed at the same times
    bool cyclic = false;    // last key repeats the first (root advanced by stride_m along travel)
    bool in_place = false;  // the root stays over its start
    bool jumping = false;   // leaves the ground during execution
    double stride_m = 0.0;  // root displacement per clip (per cycle when cyclic), 0 when in place
    glm::dvec3 travel{0.0}; // unit travel direction in the character frame ({0,0,0} when in place)
    double duration = 0.0;
    // The stages, hand-given (source manual): ends non-decreasing, the last equal to the duration.
    Stages stages{{}, StageSource::manual};
    std::vector<double> key_times; // the clip's key times (shared by every channel)

};

// smd-keyframes/1 for `skeleton`. Throws smd::Error naming the file and the element: unknown joint
// names in a key, key times that do not increase or do not end at the duration, stage times out of
// order or outside the clip, a cyclic clip whose last key differs from its first.
KeyframeClip parse_keyframe_clip(std::string_view text, const std::string& source, const Skeleton& skeleton);
KeyframeClip read_keyframe_clip(const std::string& path, const Skeleton& skeleton);
// Every *.clip.json in a folder, sorted by clip name.
std::vector<KeyframeClip> read_keyframe_clips(const std::string& folder, const Skeleton& skeleton);

// Scales a clip's root motion by `factor` > 0: its root translation keys (and their tangents) and
// its stride, so that a rig whose legs are `factor` times the clip's rig's plays it with the same
// footing. Rotations and times are unchanged.
void scale_root_motion(KeyframeClip& clip, double factor);

} // namespace smd::animation
