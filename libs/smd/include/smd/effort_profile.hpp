#pragma once
// How a Laban Effort shapes a movement (thesis §2.1.2 for the qualities, §4.3 for what each one does
// to the trajectory): the one rendering law shared by everything that synthesizes Effort-labelled
// motion. Pure functions of an smd::Effort (components in [-1, 1], absent = neutral = 0, out-of-range
// values clamped). Decisions: docs/decisions.md#the-effort-generator
//
//   Time   — the time warp s(u) of the movement's progress over its normalized time u ∈ [0, 1], and
//            its duration. Neutral: minimum jerk, s = 10u³ − 15u⁴ + 6u⁵ (speed 30u²(1−u)²).
//            Sudden (+1): front-loaded, speed 252 u² (1−u)⁶ (peak at u = 1/4, 2.8× the mean): the
//            jerk is largest at the onset, 504 (8.4× minimum jerk's 60, before the duration factor)
//            — the initial jerk impulse of §4.3 — then the movement settles quickly (91 % of the
//            way done at u = 0.5). Sustained (−1): the symmetric bell 140 u³(1−u)³ (minimum snap):
//            zero acceleration and zero jerk at the onset, no impulse anywhere. Intermediate values blend the neutral and the extreme curve linearly in |time|.
//            Duration × 0.6 (Sudden) … × 1 … × 1.8 (Sustained), geometric in between.
//   Weight — amplitude × 0.7 (Light) … × 1 … × 1.35 (Strong), geometric in between, and speed bursts
//            for Strong: the progress is further warped by b(s) = s − w/(2πk) · sin(2πk s), speed
//            × (1 − w cos 2πk s), depth w = 0.6 · max(0, weight), k = 3 bursts. Light has no bursts;
//            a renderer that follows a curved path additionally parametrizes it by equi-affine arc
//            length in proportion `equi_affine_share` = (1 − weight) / 2 (the 1/6 power law of §4.3:
//            constant equi-affine speed is what reads as uniform, i.e. Light; Strong follows the
//            Euclidean arc length instead, so V_a varies with κ^(1/3) τ^(1/6)).
//   Space  — `deviation`: the amplitude, as a fraction of the gesture's size, of the detours an
//            Indirect path takes (curvature and torsion wiggles that vanish at both ends, so the path
//            still goes from A to B, Fig. 4.16): 0.25 (Indirect) … 0.125 … 0 (Direct), linear.
//   Flow is carried by the label but not rendered (the thesis studies Space, Time and Weight, §2.1.2).
//
// s is continuous, non-decreasing, s(0) = 0 and s(1) = 1 for every Effort.

#include <smd/effort.hpp>

namespace smd {

struct EffortRendering {
    double space = 0.0; // the resolved components, clamped to [-1, 1]
    double time = 0.0;
    double weight = 0.0;
    double duration_factor = 1.0;     // × the neutral duration
    double amplitude_scale = 1.0;     // × the neutral size (and rotation angles)
    double speed_nonuniformity = 0.0; // burst depth w in [0, 0.6]
    int speed_bursts = 3;             // k
    double equi_affine_share = 0.5;   // in [0, 1]: 1 = constant equi-affine speed (Light)
    double deviation = 0.125;         // Indirect detours, fraction of the gesture size
};

EffortRendering effort_rendering(const Effort& effort);

// The Time warp alone for a time value in [-1, 1] (clamped), u clamped to [0, 1].
double time_progress(double time, double u) noexcept;
// Its derivative ds/du (the speed profile, mean 1 over [0, 1]).
double time_progress_rate(double time, double u) noexcept;
// The Weight bursts b(s) (depth w in [0, 1), k bursts), s clamped to [0, 1].
double burst_progress(double depth, int bursts, double s) noexcept;

// s(u) = burst_progress(w, k, time_progress(time, u)) for the Effort.
double effort_progress(const Effort& effort, double u);
double effort_progress(const EffortRendering& rendering, double u) noexcept;

} // namespace smd
