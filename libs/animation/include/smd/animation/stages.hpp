#pragma once
// The automatic extraction of an action's stages (action_stages.hpp) from the
// clip's motion (§5.3.2: extreme poses are simultaneous minima of speed and acceleration); the
// Ramer–Douglas–Peucker keyframe reduction §5.3.2 names as the alternative; and the stage
// annotation file: smd-stages/1, docs/formats.md#stages--smd-stages1-stagesjson.
// Decisions: docs/decisions.md#532-extracting-animation-stages

#include <smd/animation/clip.hpp>
#include <smd/animation/action_stages.hpp>
#include <smd/animation/rig.hpp>
#include <smd/animation/skeleton.hpp>
#include <smd/error.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace smd::animation {

// The hand-given stages of one of the project's keyframe clips (rig.hpp), source manual.
Stages manual_stages(const KeyframeClip& clip);

// --- Automatic extraction (§5.3.2) -------------------------------------------------------------

struct StageExtractionParams {
    // Thesis: extreme poses are slower than s = min_speed · (1 + p), "0.15 is appropriate";
    // min_speed is over the interior frames (the first and last have one-sided differences).
    double p = 0.15;
    // s is raised to at least still_fraction × the clip's 90th-percentile speed and to
    // still_floor_mps: with exact stops min_speed is ~0 and (1 + p) · 0 would only admit the one
    // slowest pause (stillness relative to the motion, with an absolute floor:
    // docs/decisions.md#532-extracting-animation-stages).
    double still_fraction = 0.10;
    double still_floor_mps = 1e-3;
    // The acceleration minimum may lie this far (at least one frame) from the speed minimum. At
    // low rates a fast stage's extreme pose can fall between frames, too fast for s, and be missed.
    double acceleration_tolerance_s = 1.0 / 30.0;
    // Candidate frames at most this far apart (at least one frame) are one extreme pose, and a
    // pose this near the first or last frame is the clip's end pose, not a stage boundary.
    double merge_s = 0.05;
    // Two segments change direction when the cosine of their pose-space displacements is below
    // this (0: they point away from each other).
    double direction_change_cos = 0.0;
    // RDP variant: a split whose error (RMS joint distance, metres) is at most this is not a key.
    double rdp_min_error_m = 1e-3;
    // Travelling cycles (analyze_gait_stages). A foot is planted while its ankle or its toe joint is
    // within contact_height_m of that joint's lowest height in the clip and moves slower than
    // contact_speed_mps (3-D speed: a foot coming down onto the ground is not planted yet). A
    // support change within merge_s of the clip's first or last frame is the contact the loop shares
    // with the next cycle, not a stage end.
    bool travelling_cycle = false; // analyze_stages / extract_stages / resolve_stages dispatch on it
    double contact_height_m = 0.03;
    double contact_speed_mps = 0.3;
};

// Per-frame motion of the clip's world joint positions, h = 1 / rate_hz: speed uses central
// differences (p[f+1] − p[f−1]) / 2h, one-sided at the first and last frame; acceleration the
// second difference (p[f+1] − 2p[f] + p[f−1]) / h², copied from the neighbour at the ends. Each is
// the mean over joints of the vector's length.
struct MotionProfile {
    double rate_hz = 0.0;
    std::vector<double> speed;        // m/s
    std::vector<double> acceleration; // m/s²
};

// World (model-space) joint positions of every frame, frame-major (frame_count × joint_count).
std::vector<glm::dvec3> world_joint_positions(const Clip& clip, const Skeleton& skeleton);
MotionProfile motion_profile(const Clip& clip, const Skeleton& skeleton);

// What the extraction saw, for tools and tests.
struct StageExtraction {
    Stages stages;
    MotionProfile profile;
    double speed_threshold = 0.0;           // s (m/s)
    std::vector<std::size_t> extreme_poses; // every interior extreme pose found (frames, in order)
    std::vector<std::size_t> boundaries;    // the (at most 4) chosen as stage ends (frames, in order)
};

// §5.3.2. Extreme poses: interior frames that are local minima of speed (≤ both neighbours), have
// an acceleration local minimum within ±acceleration_tolerance_s, and are slower than s; runs of
// such frames within merge_s are one pose, at its slowest frame (the middle one on ties: a held
// pose ends its stage halfway through the hold). A hold — the pose keyed twice — is how animators
// key an extreme pose, and how the mannequin's clips key every stage end (0.1 s): a smooth spline
// through a single key does not stop there (a component comes to rest only where it turns, and the
// acceleration peaks at such a key), so on clips keyed that way few stage ends are found. A clip
// that never stops has no extreme pose in the thesis's sense: in a travelling cycle (a walk) the
// body — or, seen from the travelling frame, the stance foot — moves at about stride / period at
// every frame, and of its shallow speed minima only those within (1 + p) of the slowest are found.
// Labelling, with k extreme poses t1 < t2 < …, the
// five stages always in order and D the duration (ends listed in ActionStage order):
//   k ≥ 4: the 4 whose piecewise-linear reconstruction of the clip (through the first frame, the
//          4 poses and the last frame) has the least squared error over frames and joints — Roberts
//          et al. 2019's optimal keyframe selection, cited by §5.3.2, restricted to the extreme
//          poses (dynamic programming; ties to the earlier) — in time order, end preparation …
//          follow-through: [t1, t2, t3, t4, D].
//   k = 3: anticipation, execution, follow-through [0, t1, t2, t3, D], unless the direction of
//          motion reverses between the 2nd and 3rd segments but not between the 1st and 2nd:
//          then preparation, anticipation, execution [t1, t2, t3, D, D].
//   k = 2: the thesis's rule: when the direction changes between the segments ending at t1 and
//          t2, (anticipation, execution) [0, t1, t2, D, D]; otherwise (execution, follow-through)
//          [0, 0, t1, t2, D].
//   k = 1: the same rule on the two segments: [0, t1, D, D, D] or [0, 0, t1, D, D].
//   k = 0: the whole clip is execution: [0, 0, D, D, D].
// A segment's direction is its pose-space displacement: every joint's world displacement from the
// segment's first to its last frame, concatenated (so the joints that move most weigh most); the
// direction changes when the cosine of two segments' displacements is below direction_change_cos
// (a segment that does not move changes nothing). After execution the remainder is
// follow-through, and transition is empty, whenever there are not enough poses to split it (§5.3.1
// reads a transition as implying a follow-through).
// With params.travelling_cycle, analyze_gait_stages.
StageExtraction analyze_stages(const Clip& clip, const Skeleton& skeleton, const StageExtractionParams& params = {});

// Travelling cycles (a cyclic action that is not in place: walks, side steps). A steady cycle never
// stops, so §5.3.2's extreme poses do not exist in it; its stages are its support phases instead.
// The events are the frames where the set of planted feet changes (a foot touches down or lifts
// off; legs from partition_skeleton + find_legs, the toe joint is the ankle's first child), except
// within merge_s of the clip's ends. The first four events t1 < … < tk are the stage ends
// in order, [t1, …, tk, D, …]: for a walk from the left heel strike, preparation is the double
// support until the right toe-off, anticipation the left single support, execution the double
// support of the weight transfer, follow-through the right single support, and transition is empty
// (the next cycle follows). boundaries == extreme_poses: the event frames. A skeleton without two
// legs falls back to the §5.3.2 extraction.
StageExtraction analyze_gait_stages(const Clip& clip, const Skeleton& skeleton,
                                    const StageExtractionParams& params = {});
// analyze_stages' (or analyze_gait_stages') stages; a clip (8 frames or more, not a travelling
// cycle) in which no extreme pose is found — it never comes to rest, as game clips that blend
// through their poses — is staged by its speed instead of being all execution (which would leave
// the Time and Weight modifiers no anticipation or follow-through to shape): execution is the run
// about its fastest frame at half that speed or more, anticipation runs from the slowest frame
// before it, follow-through to the slowest frame after it. A clip whose speed has no such shape
// (its top speed under twice its median: a steady motion) stays all execution.
Stages extract_stages(const Clip& clip, const Skeleton& skeleton, const StageExtractionParams& params = {});

// Manual annotations win: returns `manual` (source manual, the last end snapped to the clip's
// duration) when given, else extract_stages. Throws smd::Error naming the clip when the manual
// stages are invalid or their last end is more than half a frame from the clip's duration.
Stages resolve_stages(const Clip& clip, const Skeleton& skeleton, const std::optional<Stages>& manual,
                      const StageExtractionParams& params = {});

// --- Ramer–Douglas–Peucker keyframe reduction (§5.3.2's alternative) ---------------------------

// `curve` holds n points of `dimension` coordinates, row-major, point i at time i. A point's error
// against a segment [a, b] is its distance to the linear interpolation of points a and b at its
// time (the synchronous distance: a keyframe reduction's reconstruction error, not the distance to
// the chord, so a change of speed along a straight line is a key too). Returns the kept indices in
// order, the first and last always included (an empty curve gives none, one point gives {0}).
// Iterative (an explicit stack), so long curves cannot overflow the call stack.
std::vector<std::size_t> rdp_keyframes(std::span<const double> curve, std::size_t dimension, double epsilon);
// The `interior_keys` most significant splits, greedily: the segment with the largest error is
// split first. Stops early when no point's error exceeds min_error.
std::vector<std::size_t> rdp_top_keyframes(std::span<const double> curve, std::size_t dimension,
                                           std::size_t interior_keys, double min_error = 0.0);
// The clip as a curve for RDP: per frame, every joint's world position concatenated and divided by
// √joint_count, so that distances are RMS joint distances in metres.
std::vector<double> pose_curve(const Clip& clip, const Skeleton& skeleton);

// Stages from the 4 most significant RDP keys of pose_curve (min error params.rdp_min_error_m),
// labelled like analyze_stages. boundaries == extreme_poses: the interior keys.
StageExtraction analyze_stages_rdp(const Clip& clip, const Skeleton& skeleton,
                                   const StageExtractionParams& params = {});

// --- smd-stages/1 ------------------------------------------------------------------------------

struct ClipStages {
    std::string clip;
    Stages stages;
};

struct StageFile {
    std::vector<ClipStages> clips; // clip names are unique
    // The stages of a clip, nullptr when the file has none for it.
    const Stages* find(std::string_view clip) const;
};

// `source` names the document in messages. Throws smd::Error naming the file (line and column for
// JSON syntax errors), the clip and the field: bad JSON, a wrong or missing "format", unknown
// members, missing or non-numeric stage ends, negative or decreasing ends, an unknown "source",
// repeated clip names.
StageFile parse_stages(std::string_view text, const std::string& source);
StageFile read_stages(const std::string& path);
// One clip a line. Throws smd::Error naming the clip when its stages are invalid.
std::string format_stages(const StageFile& file);
void write_stages(const StageFile& file, const std::string& path);

} // namespace smd::animation
