#pragma once
// Animation modifier operators (thesis §5.4.2) and gesture-based retiming (§5.3.3): motion scale
// (eq. 5.1, partial or full) with the cohesion of the following frames (eq. 5.2) and ground-contact
// preservation by FABRIK IK; the stage-wise retiming family (eq. 5.3); retiming to a gesture's arc
// length; and reshaping (a rotation shift of spine or articulation bones). The Laban modifiers
// (laban_modifiers.hpp) are built from these.

#include <smd/animation/action_stages.hpp>
#include <smd/animation/clip.hpp>
#include <smd/animation/partition.hpp>
#include <smd/animation/skeleton.hpp>
#include <smd/track.hpp>

#include <array>
#include <cstddef>
#include <functional>
#include <vector>

namespace smd::animation {

// §5.4.2: S_c(b) = c for spine and primary bones and 1 for the others (partial), or c for all (full).
enum class ScaleMode { partial, full };

// `scale(q, s)` of eq. 5.1: Slerp(identity, q, s) along the shorter arc, extrapolating for s > 1
// (the rotation angle times s about the same axis).
glm::dquat scale_rotation(const glm::dquat& q, double s);

// Eq. 5.1 on frames [first, last]: every bone's local rotation and translation are scaled about
// their value at frame `first` (c = 1 is the identity, c = 0 holds the stage's start pose), then
// eq. 5.2 carries the change at `last` into the following frames, fading linearly to nothing at the
// clip's end, so the clip stays continuous. Eq. 5.2 as printed pre-multiplies q_old⁻¹ q_new, which
// does not give q_new at t_e; we use the delta q_new q_old⁻¹ (and p_new − p_old), which does.
void motion_scale(Clip& clip, const SkeletonPartition& partition, std::size_t first, std::size_t last, double c,
                  ScaleMode mode);

// A leg for contact preservation: hip-side joint, knee, foot (parents first), and the contact point
// height over the ground that counts as touching.
struct FootChain {
    std::array<std::size_t, 3> joints{};
};
// The legs of a partition: each primary bone below the pelvis in the rest pose with a chain of at
// least two joints under it (UpLeg → Leg → Foot), following first children.
std::vector<FootChain> find_legs(const Skeleton& skeleton, const SkeletonPartition& partition);

struct ContactParams {
    double height = 0.03; // m above the clip's lowest foot height
    double speed = 0.25;  // m/s, foot speed below which a low foot is planted
};
// Per frame and leg: the foot is within `height` of the lowest foot height of the clip and slower
// than `speed` (world space, root at the origin as the clip places it).
std::vector<std::vector<bool>> detect_contacts(const Clip& clip, const Skeleton& skeleton,
                                               const std::vector<FootChain>& legs, const ContactParams& params = {});
// §5.4.2: on every frame where a foot was in contact in `before`, FABRIK (pole = the knee's current
// position, foot orientation kept) moves the foot back to (x_new, y_old, z_new), so a scaled motion
// keeps its feet on the ground. Returns the number of frames × legs corrected.
std::size_t preserve_contacts(Clip& clip, const Clip& before, const Skeleton& skeleton,
                              const std::vector<FootChain>& legs, const std::vector<std::vector<bool>>& contacts);

// Eq. 5.3, per stage i: output time f_i(t) = f_{i−1}(end_{i−1}) + a_i (t − start_i)^{b_i} for source
// times t in stage i (seconds, as printed), f_0 = 0. a = b = 1 everywhere is the identity.
struct StageTiming {
    double a = 1.0;
    double b = 1.0;
};
struct StageRetiming {
    Stages source; // the clip's stages
    std::array<StageTiming, action_stage_count> timing{};
    StageTiming& timing_of(ActionStage stage) { return timing[stage_index(stage)]; }
    const StageTiming& timing_of(ActionStage stage) const { return timing[stage_index(stage)]; }
    double forward(double source_time) const; // source → output time (monotonic)
    double inverse(double output_time) const; // output → source time
    Stages output_ends() const;               // forward() of every stage end
};

// A clip sampled at `rate_hz` over [0, output_duration] where output time τ shows the source pose
// at source_time(τ) (monotonic, within the source clip).
Clip retime(const Clip& clip, const std::function<double(double)>& source_time, double output_duration, double rate_hz);
Clip retime(const Clip& clip, const StageRetiming& retiming, double rate_hz);

// §5.3.3: the clip stretched to the gesture's duration T with Φ(t) = T β(t) / L, β the gesture's
// cumulative arc length (translation in m, or rotation angle), so the clip advances where the
// gesture moves. A motionless gesture (L = 0) gives a plain linear stretch.
enum class ArcLength { translation, rotation };
Clip retime_to_gesture(const Clip& clip, const Track& gesture, ArcLength kind, double rate_hz);

// Reshaping (§5.4.2): a rotation shift of δθ rad about each spine bone's local x axis (Horizontal
// feature) or each primary ("articulation") bone's local z axis (Vertical), q ← q · R(axis, δθ·w(t)),
// on the frames where the weight w(t) > 0: 1 during the execution stage, ramping linearly from 0
// across the anticipation and back to 0 across the follow-through, so the posture changes without a
// pop. (The printed q_i(δθ, 0, 0, δθ) is read as this axis–angle shift.) A spine of more than six
// joints (the thesis's and the mannequin's, pelvis to head) shares the same total bend: each of its
// n bones turns by 6δθ/n, so a rig's longer spine does not bend it further.
enum class ReshapeFeature { horizontal, vertical };
void reshape(Clip& clip, const SkeletonPartition& partition, const Stages& stages, ReshapeFeature feature,
             double delta_theta);

// Mean world joint speed per frame (m/s; eq. 5.4's V̄_e: forward differences, the last frame
// repeating the previous one), root placed as the clip places it.
std::vector<double> mean_joint_speeds(const Clip& clip, const Skeleton& skeleton);

} // namespace smd::animation
