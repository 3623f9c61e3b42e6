#pragma once
// Laban Effort features of a trajectory (thesis §4.3, §4.4.1, Table 4.3): 25 per-sample signals and
// the 50 per-segment statistics (mean and standard deviation of each signal) of the naive Bayes
// classifier, each with a stable name. Decisions: docs/decisions.md#43-motion-quality-recognition
//
// The signals, in order (the prop frame is +X left, +Y up, +Z front, docs/decisions.md#conventions):
//   euclidean    speed, accel, jerk: ‖V_e‖, ‖A_e‖, ‖J_e‖ of the world 6-vectors V_e = (v_e, ω),
//                A_e = (v̇_e, ω̇), J_e = (v̈_e, ω̈) as §4.3 defines them (m/s and rad/s summed in one
//                norm, as printed; a translation-only take reduces to the linear norms)
//   equi_affine  equi_affine_speed V_a, equi_affine_accel A_a, curvature κ, torsion τ
//   moving_frame local_speed_{left,up,front}, local_accel_*, local_jerk_* (v, v̇, v̈ of the prop-frame
//                linear velocity) and local_angular_speed_*, local_angular_accel_*, local_angular_jerk_*
//                (the same of the prop-frame angular velocity): v of §4.2.2 is the 6-vector (v, ω)
// 3 + 4 + 18 = 25 signals, × {mean, std} = the 50 features of §4.4.1.
//
// κ and τ are 0 where the linear speed is below kStillFraction × the segment's 90th-percentile speed
// (at least kStillFloorMps): see docs/decisions.md#43-motion-quality-recognition
#include <smd/laban/hmm.hpp>
#include <smd/track.hpp>

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace smd::laban {

inline constexpr std::size_t kDerivativeMargin = 8;
inline constexpr double kStillFraction = 0.05;
inline constexpr double kStillFloorMps = 1e-3;

// Table 4.3's feature sets, as bits; the HMM classifiers use a union of them (an unsigned, so these
// are constants that or together, not the enumerators of a type no value has).
inline constexpr unsigned kEuclidean = 1u;
inline constexpr unsigned kEquiAffine = 2u;
inline constexpr unsigned kMovingFrame = 4u;
inline constexpr unsigned kAllFeatures = kEuclidean | kEquiAffine | kMovingFrame;
// Not a set but a rule on them (issue 20, "per-size" in text): every signal is made independent of
// the segment's size, its positions' radius of gyration L about their mean (at least 1 cm) — linear
// speeds, accelerations and jerks divided by L, the equi-affine speed and acceleration by √L
// (they scale as the square root of a 3-D curve's size), curvature and torsion multiplied by L;
// angular rates are already free of size. A large slow gesture is then not read as a small fast
// one. Decisions: docs/decisions.md#43-motion-quality-recognition.
inline constexpr unsigned kPerSize = 8u;
// A rule on the statistics ("+log" in text): each of them followed, after all of them, by
// log(|x| + 1e-6), named "log_abs_<statistic>", so that a linear classifier can weigh ratios (a
// speed's standard deviation over its mean: bursts, whatever the size). Per-sample signals are
// unchanged. Decisions: docs/decisions.md#reading-efforts-of-real-motion.
inline constexpr unsigned kLogStatistics = 16u;

// "euclidean", "euclidean+equi-affine", "euclidean+equi-affine+moving-frame" (the thesis's three),
// or any '+'-joined union of euclidean, equi-affine, moving-frame; "all" is all three; "+per-size"
// adds kPerSize ("all+per-size"), "+log" kLogStatistics. Throws smd::Error naming the text otherwise.
unsigned parse_feature_sets(std::string_view text);
std::string format_feature_sets(unsigned sets);

// Names of the signals in `sets`, in the order above.
std::vector<std::string> signal_names(unsigned sets = kAllFeatures);

// The signals of samples [first, last] (inclusive) of a track, frames × signals (Sequence rows are
// samples). Derivatives are taken over the segment and kDerivativeMargin samples either side (as
// far as the track goes), then cut: the values are those of the whole track's derivatives, and a
// segment's ends are not one-sided, while a segment of a long take costs its own length. Throws smd::Error naming the track for an empty range, a range out of bounds, fewer than
// 2 samples or non-finite samples; the values are always finite (κ and τ are 0 where undefined).
Sequence feature_sequence(const Track& track, std::size_t first, std::size_t last, unsigned sets = kAllFeatures);
Sequence feature_sequence(const Track& track, unsigned sets = kAllFeatures);

// The statistic names of the signals in `sets`: for each, "<signal>_mean" then "<signal>_std" (the
// naive Bayes features), then with kLogStatistics the same again as "log_abs_…". statistic_names()
// are the 50 of all sets.
std::vector<std::string> statistic_names(unsigned sets);
const std::vector<std::string>& statistic_names();

// Those statistics of samples [first, last] (population standard deviation); without `sets`, the 50.
std::vector<double> segment_statistics(const Track& track, std::size_t first, std::size_t last,
                                       unsigned sets = kAllFeatures);
std::vector<double> segment_statistics(const Track& track);

} // namespace smd::laban
