#pragma once
// Animation sequence transfer (thesis §5.3): a track's action segments become one animation of the
// character. Per segment the action's clip is stylized by the segment's effort (Laban modifiers,
// §5.4.3; neutral when absent) and retimed to the segment's duration; cyclic actions are cut into
// cycles of the clip's stride along the transferred path (by the clip's duration for in-place ones
// such as Idle), the last partial cycle motion-scaled by its fraction; consecutive segments are
// joined by a transition at the distance map's local minimum nearest the stages' time pair
// (§5.3.1), blended over a short window; and the clip's root motion is replaced by the transferred
// trajectory (§5.2), the root's height kept relative to the ground.
//
// Decisions where the thesis is silent: docs/decisions.md#53-animation-sequence-transfer (segment
// timing, cycles and min_cycle_fraction, root motion and height),
// docs/decisions.md#531-ensuring-correct-animation-transitions (the blend over transition_window, at
// most a third of either side's piece) and docs/decisions.md#52-trajectory-transfer (a jump's lift).

#include <smd/action_list.hpp>
#include <smd/animation/clip.hpp>
#include <smd/animation/ground.hpp>
#include <smd/animation/laban_modifiers.hpp>
#include <smd/animation/operators.hpp>
#include <smd/animation/partition.hpp>
#include <smd/animation/segment_extras.hpp>
#include <smd/animation/skeleton.hpp>
#include <smd/animation/trajectory_transfer.hpp>
#include <smd/animation/transitions.hpp>
#include <smd/track.hpp>

#include <cstddef>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace smd::animation {

// One library action as a character plays it.
struct ActionClip {
    std::string action;    // the library action
    std::string clip_name; // the animation played (may stand in for a missing one)
    bool cyclic = false;
    bool in_place = false;
    bool jumping = false;
    bool full_weight_scale = false; // §5.4.3: Weight scales every bone (Stomp, Raise One Arm, …)
    Clip clip;         // at the output rate, in the character's frame (faces +Z, ground y = 0)
    Stages stages; // of `clip`
    double stride_m = 0.0;             // root travel per clip (per cycle), 0 in place
    glm::dvec3 travel{0.0, 0.0, 1.0}; // unit travel direction, character frame
};

// The character the sequence animates.
struct SequenceCharacter {
    Skeleton skeleton;
    SkeletonPartition partition;
    Transform placement; // of the character in the scene (the output's placement node)
};

struct SequenceParams {
    double fps = 30.0; // the output rate: the sequence's, and the stylized clips' (stylize_params.rate_hz is not read)
    TrajectoryParams trajectory;
    double transition_window = 0.3; // s, the blend's full width at a boundary
    // A facing that steps at a boundary (a character standing one way that walks off another) turns
    // over the transition window, or longer where that would turn it faster than this (rad/s): the
    // turn then starts earlier, on the spot, and ends where the window's would. 0: no limit.
    double max_turn_rate = 3.14159265358979;
    TransitionParams transitions;
    bool stylize = true; // apply the segments' efforts
    StylizeParams stylize_params;
    double min_cycle_fraction = 0.15;
    // §5.2's "enforce doodle positioning" variant: an in-place action whose doodle moved more than
    // `enforce_min_distance` (horizontally) ends with the `enforce_travel` action walking the
    // character to where the doodle went, instead of the doodle being shifted back (the offset).
    // The walk takes the time it needs at the clip's own pace, at most half the action's duration.
    bool enforce_positioning = false;
    std::string enforce_travel = "Walk";
    double enforce_min_distance = 0.15;
    // The take seconds the rendered clip covers (a scene's span over all its tracks); NaN: the
    // track's own first and last sample. Outside the track's samples the character holds its first
    // (before) or last (after) pose. Must contain the track's span.
    double scene_start = std::numeric_limits<double>::quiet_NaN();
    double scene_end = std::numeric_limits<double>::quiet_NaN();
};

struct SequenceTransition {
    std::size_t segment = 0; // the transition from this segment to the next
    Transition transition;
};

struct Sequence {
    Clip clip;               // the character's animation, frames over [0, scene_end − scene_start]
    double start_time = 0.0; // take time of output time 0 (scene_start, else the track's first sample)
    std::vector<SegmentRecord> segments; // t0, t1: output seconds (0 = start_time)
    std::vector<SequenceTransition> transitions;
    TransferredTrajectory trajectory; // per take sample
    std::vector<glm::dvec3> root_path; // the root's ground point per output frame (debug curve)
    std::vector<std::string> warnings;
};

// --- The pipeline ------------------------------------------------------------------------------
// transfer_sequence is plan_sequence then render_sequence. The plan holds every decision — which
// clip plays when, cut into cycles, joined where, along which path — as values tests can check
// without rendering; rendering samples it at the output rate.

// One stretch of the output played by one clip: source seconds [s0, s1] shown over take seconds
// [o0, o1] (linearly).
struct SequencePiece {
    const ActionClip* action = nullptr;
    const Clip* clip = nullptr; // the action's clip, stylized or motion-scaled (then owned by the plan)
    Stages stages;              // of `clip`
    double s0 = 0.0, s1 = 0.0;
    double o0 = 0.0, o1 = 0.0;
    std::size_t segment = 0;   // the segment it plays (index into SequencePlan::segments)
    glm::dvec3 root0{0.0};     // the clip's root world position at its first frame (character frame)
    glm::dvec3 root1{0.0};     // ... and at its last
    double travel_scale = 1.0; // the clip's stride as played (a motion-scaled last cycle travels less)
    double clip_apex = 0.0;    // jumps: the clip's highest root lift over its first frame
    double lift_scale = 1.0;   // jumps: the factor on that lift

    double source_time(double take_time) const; // within [0, the clip's duration]
};

struct SequencePlan {
    double start_time = 0.0, end_time = 0.0; // take seconds of the track's first and last sample
    // The segments as played: the given ones, and the walks enforced positioning adds, each with
    // the clip that plays it, its path segment and its record (output seconds from start_time).
    std::vector<ActionSegment> actions;
    std::vector<const ActionClip*> clips;
    std::vector<PathSegment> path;
    std::vector<SegmentRecord> segments;
    std::vector<SequencePiece> pieces; // in time order, covering [start_time, end_time]
    std::vector<SequenceTransition> transitions;
    TransferredTrajectory trajectory; // per take sample, jumps retimed to their pieces
    std::vector<std::unique_ptr<Clip>> owned; // the stylized and motion-scaled clips pieces play
    std::vector<std::string> warnings;
};

// `actions`: the track's segments (in order, within the track); every segment's action must be in
// `clips` (keyed by action name), or smd::Error names the segment and the action. Throws for a
// track of fewer than 2 samples, segments out of range or order, or clips of another skeleton.
SequencePlan plan_sequence(const Track& track, std::span<const ActionSegment> actions,
                           const std::map<std::string, ActionClip>& clips, const SequenceCharacter& character,
                           const Ground& ground, const SequenceParams& params = {});

// The plan played at params.fps: every frame's pose, the root on the planned path and facing.
Sequence render_sequence(SequencePlan plan, const Track& track, const SequenceCharacter& character,
                         const SequenceParams& params = {});

// plan_sequence, then render_sequence.
Sequence transfer_sequence(const Track& track, std::span<const ActionSegment> actions,
                           const std::map<std::string, ActionClip>& clips, const SequenceCharacter& character,
                           const Ground& ground, const SequenceParams& params = {});

} // namespace smd::animation
