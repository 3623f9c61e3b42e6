#pragma once
// Laban Time and Weight modifiers (thesis §5.4.3): a neutral clip and its five stages in, the
// Sudden/Sustained, Strong/Light version out. Built from the §5.4.2 operators (operators.hpp).
// Neutral values (0) leave a clip unchanged; Weight keeps the duration, Time changes it; combined,
// Time is applied first (the thesis found that order more plausible).

#include <smd/animation/clip.hpp>
#include <smd/animation/operators.hpp>
#include <smd/animation/partition.hpp>
#include <smd/animation/skeleton.hpp>

#include <memory>
#include <optional>

namespace smd::animation {

struct StylizeParams {
    double rate_hz = 30.0; // of the output clip
    // Weight's motion scale is partial (spine and primary bones) except for actions whose motion is
    // not carried by them (the thesis names Stomp, Raise One Arm, Point, Dismiss): full.
    ScaleMode weight_scale = ScaleMode::partial;
    double weight_alpha = 1.5;      // exponent factor of the arc-length weight retiming (eq. 5.4)
    double light_speed_floor = 0.1; // normalized speed floor for Light retiming (see stylize.cpp)
    double reshape_factor = 0.1;    // δθ = reshape_factor · L_w (Horizontal feature)
    bool preserve_contacts = true;  // FABRIK on the frames where a foot was planted
    ContactParams contacts;
};

struct StylizedClip {
    Clip clip;
    Stages stages{}; // the stage ends in the output's time
};

// Time modifier, L_t ∈ [−1, 1] (+1 Sudden, −1 Sustained): preparation and anticipation fully
// down-scaled by c = 1 / (3|L_t| + 1) (eq. 5.1 about the clip's first frame, over both stages at
// once, then eq. 5.2 cohesion), then retimed by the printed piecewise formulas: anticipation
// f(t) = t / (1 − 0.5 L_t) for L_t ≥ 0, (1 + 0.5 L_t) t otherwise; execution
// f(t) = t^(1 − 0.4 L_t) / (1 + 2 L_t) for L_t ≥ 0, (1 − 2 L_t) t^(1 − 0.4 L_t) otherwise (t in
// seconds from the stage's start); other stages unchanged.
StylizedClip apply_time(Clip clip, const Skeleton& skeleton, const SkeletonPartition& partition,
                        const Stages& stages, double time, const StylizeParams& params = {});

// Weight modifier, L_w ∈ [−1, 1] (+1 Strong, −1 Light): motion scale of the whole clip about its
// first frame with c = 1 / (1 − L_w) (Light) or 1 + L_w (Strong), contacts restored by IK; then the
// arc-length retiming of eq. 5.4–5.5 with speeds raised to α L_w (duration kept); then the
// Horizontal reshape with δθ = 0.1 L_w during execution.
StylizedClip apply_weight(Clip clip, const Skeleton& skeleton, const SkeletonPartition& partition,
                          const Stages& stages, double weight, const StylizeParams& params = {});

// Time then Weight; an absent or zero value skips its modifier.
StylizedClip stylize(const Clip& clip, const Skeleton& skeleton, const SkeletonPartition& partition,
                     const Stages& stages, std::optional<double> time, std::optional<double> weight,
                     const StylizeParams& params = {});

// Scratch memory of the modifiers kept from one call to the next, for a batch that stylizes many
// clips in a row: frames saved while a clip is retimed in place, foot positions and contacts,
// forward-kinematics buffers, speeds, and optionally the frames of an output the caller is done
// with. The results are exactly those of the calls without a workspace. Any clip size; one
// thread at a time.
class StylizeWorkspace {
public:
    StylizeWorkspace();
    ~StylizeWorkspace();
    StylizeWorkspace(StylizeWorkspace&&) noexcept;
    StylizeWorkspace& operator=(StylizeWorkspace&&) noexcept;

    // Hands back a clip the caller no longer needs (say, once it is written): its frame storage
    // receives the next output, so that a steady batch allocates nothing.
    void recycle(Clip&& finished);

    struct Buffers; // laban_modifiers.cpp
    Buffers& buffers() { return *buffers_; }

private:
    std::unique_ptr<Buffers> buffers_;
};

StylizedClip apply_time(Clip clip, const Skeleton& skeleton, const SkeletonPartition& partition,
                        const Stages& stages, double time, const StylizeParams& params,
                        StylizeWorkspace& workspace);
StylizedClip apply_weight(Clip clip, const Skeleton& skeleton, const SkeletonPartition& partition,
                          const Stages& stages, double weight, const StylizeParams& params,
                          StylizeWorkspace& workspace);
StylizedClip stylize(const Clip& clip, const Skeleton& skeleton, const SkeletonPartition& partition,
                     const Stages& stages, std::optional<double> time, std::optional<double> weight,
                     const StylizeParams& params, StylizeWorkspace& workspace);

} // namespace smd::animation
