#pragma once
// The dense per-frame work of the diagonal E-step (hmm.cpp), as kernels over contiguous arrays:
// the Gaussian log-densities of every frame and state, the exponentials of the rescaled emissions,
// the scaled forward and backward recursions of up to 8 states over four sequences at once, and
// the γ-weighted sums of the M-step statistics. One portable set, and one for AVX2 with FMA chosen
// at run time when the processor has them; both give the same numbers to rounding (the recursions
// the same bits but for the exponentials). Private.

#include <cstddef>

namespace smd::laban::detail {

enum class KernelSet { automatic, baseline, avx2 };

// The sequences the scaled recursions of up to 8 states take at once, one per lane of a vector.
inline constexpr std::size_t kGroupLanes = 4;
// The largest number of states of those recursions.
inline constexpr std::size_t kGroupStates = 8;

// Below kMinScale a frame's probability mass, relative to its likeliest emission, leaves too few
// significant digits in the scaled pass (the forward mass cannot reach the states the frame looks
// like: a frame that rescaled by its likeliest reachable term instead could not tell a state it
// underflowed on the way from one it never reached); above kMaxScaledBeta a backward value could
// multiply a forward value that has lost its precision to underflow (or overflow itself).
inline constexpr double kMinScale = 1e-250;
inline constexpr double kMaxScaledBeta = 1e250;

// kGroupLanes sequences of as many frames through Rabiner's scaled recursions (hmm.cpp), their
// arrays interleaved by lane: value (t, i) of lane l at [(t·N + i)·kGroupLanes + l]. The kernel
// reads log_b, writes b (the rescaled emissions), alpha (α̂, then γ), scale (the reciprocals of the
// scales 1 / s_t, T × kGroupLanes), and
// per lane Σ_t ξ_t (xi[l·N·N + i·N + j]) and the positive terms of Σ_t γ_t (occupancy[l·N + i]),
// the frames [range[2·(l·N + i)], range[2·(l·N + i) + 1]) outside which γ_t(i) ≤ 0 (an empty range
// when there is none; accumulate's `range`), log P(O) and whether the lane's scaling can be trusted. Every lane is computed as it would be
// alone, so a lane that only pads a group (log_b 0, say) costs time but changes nothing.
struct ScaledGroup {
    std::size_t states = 0, frames = 0;
    bool banded = false;          // every a_ij > 0 has j = i or j = i + 1
    const double* start = nullptr; // N probabilities
    const double* trans = nullptr; // N × N probabilities
    const double* log_b = nullptr;
    double* b = nullptr;
    double* alpha = nullptr;
    double* scale = nullptr;
    double xi[kGroupLanes * kGroupStates * kGroupStates] = {};
    double occupancy[kGroupLanes * kGroupStates] = {};
    std::size_t range[2 * kGroupLanes * kGroupStates] = {};
    double ll[kGroupLanes] = {};
    bool ok[kGroupLanes] = {};
};

struct DiagKernels {
    const char* name;
    // log_b[t·frame_stride + i·state_stride] = constant[i] − ½ Σ_k (x[t·D + k] − mean[i·D + k])²
    // inv_var[i·D + k], t < frames. When non_finite is not null it is set to whether some x[t·D + k]
    // is infinite or NaN.
    void (*emissions)(const double* x, std::size_t frames, std::size_t dimension, std::size_t states,
                      const double* mean, const double* inv_var, const double* constant, double* log_b,
                      std::size_t frame_stride, std::size_t state_stride, bool* non_finite);
    // v[k] = exp(v[k]) for v[k] ≤ 0 (or −∞); 0 below the smallest subnormal's logarithm, like
    // exp_or_zero.
    void (*exp_nonpositive)(double* v, std::size_t count);
    // The scaled recursions of group.states ≤ kGroupStates states over kGroupLanes sequences.
    void (*scaled_group)(ScaledGroup& group);
    // For every state i, with w_t = max(gamma[t·frame_stride + i·state_stride], 0):
    // sum[i·D + k] += Σ_t w_t (x_tk − shift_ik), sum_square[i·D + k] += Σ_t w_t (x_tk − shift_ik)².
    // range (or null: the kernel finds them) holds for each state the frames [range[2i],
    // range[2i + 1]) outside which w_t = 0, which the sums skip.
    void (*accumulate)(const double* x, std::size_t frames, std::size_t dimension, std::size_t states,
                       const double* gamma, std::size_t frame_stride, std::size_t state_stride,
                       const std::size_t* range, const double* shift, double* sum, double* sum_square);
    // Whether no v[k] is infinite or NaN.
    bool (*all_finite)(const double* v, std::size_t count);
};

// The kernels of `set`: automatic is AVX2 when the processor has AVX2 and FMA, baseline otherwise;
// avx2 on a processor (or a build) without them is baseline too.
const DiagKernels& diag_kernels(KernelSet set);

// Whether the AVX2 kernels can run here.
bool avx2_available();

} // namespace smd::laban::detail
