#pragma once
// The dense per-frame work of the diagonal E-step (hmm.cpp), as kernels over contiguous arrays:
// the Gaussian log-densities of every frame and state, the exponentials of the rescaled emissions,
// and the γ-weighted sums of the M-step statistics. One portable set, and one for AVX2 with FMA
// chosen at run time when the processor has them; both give the same numbers to rounding. Private.

#include <cstddef>

namespace smd::laban::detail {

enum class KernelSet { automatic, baseline, avx2 };

struct DiagKernels {
    const char* name;
    // log_b[t·N + i] = constant[i] − ½ Σ_k (x[t·D + k] − mean[i·D + k])² inv_var[i·D + k], t < frames.
    void (*emissions)(const double* x, std::size_t frames, std::size_t dimension, std::size_t states,
                      const double* mean, const double* inv_var, const double* constant, double* log_b);
    // v[k] = exp(v[k]) for v[k] ≤ 0 (or −∞); 0 below the smallest subnormal's logarithm, like
    // exp_or_zero.
    void (*exp_nonpositive)(double* v, std::size_t count);
    // For every state i, with w_t = max(gamma[t·N + i], 0): sum[i·D + k] += Σ_t w_t (x_tk − shift_ik),
    // sum_square[i·D + k] += Σ_t w_t (x_tk − shift_ik)².
    void (*accumulate)(const double* x, std::size_t frames, std::size_t dimension, std::size_t states,
                       const double* gamma, const double* shift, double* sum, double* sum_square);
    // Whether no v[k] is infinite or NaN.
    bool (*all_finite)(const double* v, std::size_t count);
};

// The kernels of `set`: automatic is AVX2 when the processor has AVX2 and FMA, baseline otherwise;
// avx2 on a processor (or a build) without them is baseline too.
const DiagKernels& diag_kernels(KernelSet set);

// Whether the AVX2 kernels can run here.
bool avx2_available();

} // namespace smd::laban::detail
