#pragma once
// Transitions between consecutive clips of a sequence (thesis §5.3.1): a distance map between the
// frames of the source clip S and the target clip T (after Kovar et al. 2002), its local minima, and
// the minimum nearest the time pair that the clips' stages give by the thesis's six policies.

#include <smd/animation/clip.hpp>
#include <smd/animation/operators.hpp>
#include <smd/animation/skeleton.hpp>

#include <array>
#include <cstddef>
#include <utility>
#include <vector>

namespace smd::animation {

// Per-frame feature vectors V_i: for every joint k, (p, ṗ, p̈, p⃛) of its world position (finite
// differences at the clip's rate: central inside, one-sided at the ends), concatenated over the
// joints: 12·J numbers per frame. Positions are taken with the motion root's horizontal position
// removed (x and z of `motion_root`), so that where a clip has travelled to does not count, only the
// pose and its motion. `weights` scale the four parts (the thesis uses them unweighted: 1, 1, 1, 1).
struct FrameFeatures {
    std::size_t frame_count = 0;
    std::size_t dimension = 0;  // 12 · joints
    std::vector<double> values; // frame-major
    const double* frame(std::size_t f) const { return values.data() + f * dimension; }
};
using FeatureWeights = std::array<double, 4>;
FrameFeatures frame_features(const Clip& clip, const Skeleton& skeleton, std::size_t motion_root,
                             const FeatureWeights& weights = {1.0, 1.0, 1.0, 1.0});

// D(i, j) = ‖V_s_i − V_t_j‖ (Euclidean) for every source frame i (rows) and target frame j.
struct DistanceMap {
    std::size_t rows = 0, cols = 0;
    std::vector<double> values; // row-major
    double at(std::size_t i, std::size_t j) const { return values[i * cols + j]; }
};
DistanceMap distance_map(const FrameFeatures& source, const FrameFeatures& target);

// Cells no greater than any of their (up to 8) neighbours and strictly smaller than at least one,
// within rows [row0, row1] × cols [col0, col1] (inclusive; neighbours outside the window still count).
std::vector<std::pair<std::size_t, std::size_t>> local_minima(const DistanceMap& map, std::size_t row0, std::size_t row1,
                                                              std::size_t col0, std::size_t col1);

// The (t_s, t_t) pair of §5.3.1's policies, in each clip's own seconds:
//   t_t = p_t / 2 when T has a preparation stage (ending at p_t), else a_t / 2 when it has an
//   anticipation stage (ending at a_t), else T's start;
//   t_s = (end of S's transition + f_s) / 2 when S has a transition stage (f_s: the end of its
//   follow-through), else f_s when it has a follow-through stage, else S's end.
struct TransitionTimes {
    double source = 0.0;
    double target = 0.0;
};
TransitionTimes transition_policy(const Stages& source, const Stages& target);

struct TransitionParams {
    FeatureWeights weights{1.0, 1.0, 1.0, 1.0};
};

struct Transition {
    std::size_t source_frame = 0;
    std::size_t target_frame = 0;
    double distance = 0.0;     // D at the chosen cell
    bool local_minimum = true; // false when the search window held no local minimum
    TransitionTimes policy;    // the time pair the choice was nearest to
};

// The transition S → T: among the local minima of the distance map whose source frame is at or after
// the end of S's execution and whose target frame is at or before the start of T's execution (so that
// no execution is cut), the one nearest (in seconds, Euclidean in (t_s, t_t)) to the policy pair; when
// that window holds no local minimum, the policy pair's frames themselves. Both clips must be of
// `skeleton`; their rates may differ slightly (each clip's own rate converts its frames to times).
Transition find_transition(const Clip& source, const Stages& source_stages, const Clip& target,
                           const Stages& target_stages, const Skeleton& skeleton, std::size_t motion_root,
                           const TransitionParams& params = {});

// The same with the clips' features computed beforehand (frame_features with the same motion root
// and weights), for callers that join the same clips many times.
Transition find_transition(const Clip& source, const Stages& source_stages, const FrameFeatures& source_features,
                           const Clip& target, const Stages& target_stages, const FrameFeatures& target_features);

} // namespace smd::animation
