// The dense kernels of the diagonal E-step (hmm_kernels.hpp): per frame and state the diagonal
// Gaussian log-density, the exponentials of the emissions rescaled per frame, and the γ-weighted
// first and second moments around the current means. A portable set (plain loops, whatever the
// compiler makes of them for baseline x86-64) and an AVX2 + FMA set, compiled for that target with
// GCC's and Clang's target attribute and chosen at run time by the processor's CPUID bits, so the
// library still runs on any x86-64 (and builds on other processors, where only the portable set
// exists).
//
// The AVX2 exponential is the textbook one: x = k ln 2 + r with |r| ≤ ½ ln 2 (ln 2 in two parts, so
// the reduction is exact to a few ulp of r), e^r by its Taylor polynomial to degree 13 (remainder
// below 4e-18 relative), times 2^k built in the exponent bits; it agrees with glibc's exp to about
// 2 ulp, subnormal results included (2^k is applied in two factors).

#include "hmm_kernels.hpp"

#include <bit>
#include <cmath>
#include <cstdint>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define SMD_HMM_AVX2 1
#include <immintrin.h>
#endif

namespace smd::laban::detail {

namespace {

// exp(x), with 0 for x below the smallest subnormal's logarithm: glibc takes a slow path (errno,
// underflow flag) for those.
inline double exp_or_zero(double x) { return x < -745.2 ? 0.0 : std::exp(x); }

void emissions_baseline(const double* x, std::size_t frames, std::size_t d, std::size_t n, const double* mean,
                        const double* inv_var, const double* constant, double* log_b) {
    for (std::size_t t = 0; t < frames; ++t) {
        const double* xt = x + t * d;
        for (std::size_t i = 0; i < n; ++i) {
            const double* mu = mean + i * d;
            const double* iv = inv_var + i * d;
            double q = 0.0;
            for (std::size_t k = 0; k < d; ++k) {
                const double e = xt[k] - mu[k];
                q += e * e * iv[k];
            }
            log_b[t * n + i] = constant[i] - 0.5 * q;
        }
    }
}

void exp_baseline(double* v, std::size_t count) {
    for (std::size_t k = 0; k < count; ++k)
        v[k] = exp_or_zero(v[k]);
}

void accumulate_baseline(const double* x, std::size_t frames, std::size_t d, std::size_t n, const double* gamma,
                         const double* shift, double* sum, double* sum_square) {
    for (std::size_t i = 0; i < n; ++i) {
        const double* mu = shift + i * d;
        double* s1 = sum + i * d;
        double* s2 = sum_square + i * d;
        for (std::size_t t = 0; t < frames; ++t) {
            const double g = gamma[t * n + i];
            if (!(g > 0.0)) continue;
            const double* xt = x + t * d;
            for (std::size_t k = 0; k < d; ++k) {
                const double e = xt[k] - mu[k];
                const double ge = g * e;
                s1[k] += ge;
                s2[k] += ge * e;
            }
        }
    }
}

// Branch-free over the exponent bits (all set: infinite or NaN).
bool all_finite_baseline(const double* v, std::size_t count) {
    constexpr std::uint64_t exponent = 0x7ff0000000000000ULL;
    std::uint64_t bad = 0;
    for (std::size_t k = 0; k < count; ++k)
        bad |= static_cast<std::uint64_t>((std::bit_cast<std::uint64_t>(v[k]) & exponent) == exponent);
    return bad == 0;
}

constexpr DiagKernels baseline_kernels{"baseline", emissions_baseline, exp_baseline, accumulate_baseline,
                                       all_finite_baseline};

#ifdef SMD_HMM_AVX2

#define SMD_AVX2 __attribute__((target("avx2,fma")))
// A lambda inside an AVX2 function is a function of its own: it needs the attribute too.
#define SMD_AVX2_LAMBDA __attribute__((target("avx2,fma")))

// The lanes of the last, partial vector of a row of d values: the first d mod 4 lanes set.
SMD_AVX2 inline __m256i tail_mask(std::size_t lanes) {
    const __m256i index = _mm256_setr_epi64x(0, 1, 2, 3);
    return _mm256_cmpgt_epi64(_mm256_set1_epi64x(static_cast<long long>(lanes)), index);
}

SMD_AVX2 inline double horizontal_sum(__m256d v) {
    const __m128d pair = _mm_add_pd(_mm256_castpd256_pd128(v), _mm256_extractf128_pd(v, 1));
    return _mm_cvtsd_f64(_mm_add_sd(pair, _mm_unpackhi_pd(pair, pair)));
}

// One state's log-densities over all frames, for D ≤ 16 (V vectors, the last partial when
// Partial): the state's means and inverse variances stay in registers (loading them again for
// every frame would make the kernel wait on loads), and four frames' sums are reduced together.
template <std::size_t V, bool Partial>
SMD_AVX2 void emissions_state(const double* x, std::size_t frames, std::size_t d, std::size_t n, const double* mu,
                              const double* iv, double constant, double* out, __m256i mask) {
    __m256d m[V], w[V];
#pragma GCC unroll 4
    for (std::size_t v = 0; v < V; ++v) {
        const bool last = Partial && v == V - 1;
        m[v] = last ? _mm256_maskload_pd(mu + 4 * v, mask) : _mm256_loadu_pd(mu + 4 * v);
        w[v] = last ? _mm256_maskload_pd(iv + 4 * v, mask) : _mm256_loadu_pd(iv + 4 * v);
    }
    // Σ_k (x_k − μ_k)² / σ_k² of one frame, as four partial sums (masked lanes add 0).
    auto partial_sums = [&](const double* xt) SMD_AVX2_LAMBDA {
        __m256d acc = _mm256_setzero_pd();
#pragma GCC unroll 4
        for (std::size_t v = 0; v < V; ++v) {
            const __m256d xv =
                Partial && v == V - 1 ? _mm256_maskload_pd(xt + 4 * v, mask) : _mm256_loadu_pd(xt + 4 * v);
            const __m256d e = _mm256_sub_pd(xv, m[v]);
            acc = _mm256_fmadd_pd(_mm256_mul_pd(e, e), w[v], acc);
        }
        return acc;
    };
    const __m256d c = _mm256_set1_pd(constant), half = _mm256_set1_pd(0.5);
    std::size_t t = 0;
    for (; t + 4 <= frames; t += 4) {
        const __m256d a0 = partial_sums(x + t * d), a1 = partial_sums(x + (t + 1) * d);
        const __m256d a2 = partial_sums(x + (t + 2) * d), a3 = partial_sums(x + (t + 3) * d);
        // [a0, a1, a2, a3] each summed: pairs by hadd, then the 128-bit halves.
        const __m256d h01 = _mm256_hadd_pd(a0, a1), h23 = _mm256_hadd_pd(a2, a3);
        const __m256d q = _mm256_add_pd(_mm256_permute2f128_pd(h01, h23, 0x20), _mm256_permute2f128_pd(h01, h23, 0x31));
        alignas(32) double r[4];
        _mm256_store_pd(r, _mm256_sub_pd(c, _mm256_mul_pd(half, q)));
        out[t * n] = r[0];
        out[(t + 1) * n] = r[1];
        out[(t + 2) * n] = r[2];
        out[(t + 3) * n] = r[3];
    }
    for (; t < frames; ++t)
        out[t * n] = constant - 0.5 * horizontal_sum(partial_sums(x + t * d));
}

template <bool Partial>
SMD_AVX2 void emissions_states(std::size_t vectors, const double* x, std::size_t frames, std::size_t d, std::size_t n,
                               const double* mean, const double* inv_var, const double* constant, double* log_b,
                               __m256i mask) {
    for (std::size_t i = 0; i < n; ++i) {
        const double* mu = mean + i * d;
        const double* iv = inv_var + i * d;
        switch (vectors) {
        case 1: emissions_state<1, Partial>(x, frames, d, n, mu, iv, constant[i], log_b + i, mask); break;
        case 2: emissions_state<2, Partial>(x, frames, d, n, mu, iv, constant[i], log_b + i, mask); break;
        case 3: emissions_state<3, Partial>(x, frames, d, n, mu, iv, constant[i], log_b + i, mask); break;
        default: emissions_state<4, Partial>(x, frames, d, n, mu, iv, constant[i], log_b + i, mask); break;
        }
    }
}

SMD_AVX2 void emissions_avx2(const double* x, std::size_t frames, std::size_t d, std::size_t n, const double* mean,
                             const double* inv_var, const double* constant, double* log_b) {
    const std::size_t full = d / 4 * 4;
    const __m256i mask = tail_mask(d - full);
    if (d <= 16) {
        if (full == d)
            emissions_states<false>(d / 4, x, frames, d, n, mean, inv_var, constant, log_b, mask);
        else
            emissions_states<true>(d / 4 + 1, x, frames, d, n, mean, inv_var, constant, log_b, mask);
        return;
    }
    for (std::size_t t = 0; t < frames; ++t) {
        const double* xt = x + t * d;
        for (std::size_t i = 0; i < n; ++i) {
            const double* mu = mean + i * d;
            const double* iv = inv_var + i * d;
            __m256d acc0 = _mm256_setzero_pd(), acc1 = _mm256_setzero_pd();
            std::size_t k = 0;
            for (; k + 8 <= full; k += 8) {
                const __m256d e0 = _mm256_sub_pd(_mm256_loadu_pd(xt + k), _mm256_loadu_pd(mu + k));
                const __m256d e1 = _mm256_sub_pd(_mm256_loadu_pd(xt + k + 4), _mm256_loadu_pd(mu + k + 4));
                acc0 = _mm256_fmadd_pd(_mm256_mul_pd(e0, e0), _mm256_loadu_pd(iv + k), acc0);
                acc1 = _mm256_fmadd_pd(_mm256_mul_pd(e1, e1), _mm256_loadu_pd(iv + k + 4), acc1);
            }
            if (k < full) {
                const __m256d e0 = _mm256_sub_pd(_mm256_loadu_pd(xt + k), _mm256_loadu_pd(mu + k));
                acc0 = _mm256_fmadd_pd(_mm256_mul_pd(e0, e0), _mm256_loadu_pd(iv + k), acc0);
                k += 4;
            }
            if (k < d) { // masked lanes load 0 on both sides: they add 0
                const __m256d e1 = _mm256_sub_pd(_mm256_maskload_pd(xt + k, mask), _mm256_maskload_pd(mu + k, mask));
                acc1 = _mm256_fmadd_pd(_mm256_mul_pd(e1, e1), _mm256_maskload_pd(iv + k, mask), acc1);
            }
            log_b[t * n + i] = constant[i] - 0.5 * horizontal_sum(_mm256_add_pd(acc0, acc1));
        }
    }
}

SMD_AVX2 inline __m256d exp4(__m256d x) {
    const __m256d lowest = _mm256_set1_pd(-745.2);
    const __m256d underflow = _mm256_cmp_pd(x, lowest, _CMP_LT_OQ); // also −∞
    x = _mm256_min_pd(_mm256_max_pd(x, lowest), _mm256_setzero_pd());
    const __m256d k = _mm256_round_pd(_mm256_mul_pd(x, _mm256_set1_pd(1.4426950408889634)),
                                      _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
    __m256d r = _mm256_fnmadd_pd(k, _mm256_set1_pd(0.6931471805599453), x);
    r = _mm256_fnmadd_pd(k, _mm256_set1_pd(2.3190468138462996e-17), r);
    // Σ_{m ≤ 13} r^m / m!, by Horner.
    __m256d p = _mm256_set1_pd(1.0 / 6227020800.0);
    p = _mm256_fmadd_pd(p, r, _mm256_set1_pd(1.0 / 479001600.0));
    p = _mm256_fmadd_pd(p, r, _mm256_set1_pd(1.0 / 39916800.0));
    p = _mm256_fmadd_pd(p, r, _mm256_set1_pd(1.0 / 3628800.0));
    p = _mm256_fmadd_pd(p, r, _mm256_set1_pd(1.0 / 362880.0));
    p = _mm256_fmadd_pd(p, r, _mm256_set1_pd(1.0 / 40320.0));
    p = _mm256_fmadd_pd(p, r, _mm256_set1_pd(1.0 / 5040.0));
    p = _mm256_fmadd_pd(p, r, _mm256_set1_pd(1.0 / 720.0));
    p = _mm256_fmadd_pd(p, r, _mm256_set1_pd(1.0 / 120.0));
    p = _mm256_fmadd_pd(p, r, _mm256_set1_pd(1.0 / 24.0));
    p = _mm256_fmadd_pd(p, r, _mm256_set1_pd(1.0 / 6.0));
    p = _mm256_fmadd_pd(p, r, _mm256_set1_pd(0.5));
    p = _mm256_fmadd_pd(p, r, _mm256_set1_pd(1.0));
    p = _mm256_fmadd_pd(p, r, _mm256_set1_pd(1.0));
    // 2^k = 2^(k + 600) · 2^−600: k ≥ −1075 would not fit the exponent field alone. k + 1623 is an
    // integer in [548, 1623]; added to 2^52 it sits in the low mantissa bits, shifted into the
    // exponent field it is the double 2^(k + 600).
    const __m256d biased = _mm256_add_pd(k, _mm256_set1_pd(1623.0 + 4503599627370496.0));
    const __m256d pow2 = _mm256_castsi256_pd(_mm256_slli_epi64(_mm256_castpd_si256(biased), 52));
    const __m256d y = _mm256_mul_pd(_mm256_mul_pd(p, pow2), _mm256_set1_pd(0x1p-600));
    return _mm256_andnot_pd(underflow, y);
}

SMD_AVX2 void exp_avx2(double* v, std::size_t count) {
    std::size_t k = 0;
    for (; k + 4 <= count; k += 4)
        _mm256_storeu_pd(v + k, exp4(_mm256_loadu_pd(v + k)));
    if (k < count) {
        const __m256i mask = tail_mask(count - k);
        _mm256_maskstore_pd(v + k, mask, exp4(_mm256_maskload_pd(v + k, mask)));
    }
}

// One state's sums over all frames for features [k0, k0 + 4·V) (the last vector partial when
// Partial), in registers: e = x − shift, w e into sum, w e² into sum_square. The loops over the V
// vectors are unrolled at -O2 too (RelWithDebInfo), or the sums would live in memory.
template <std::size_t V, bool Partial>
SMD_AVX2 void accumulate_block(const double* x, std::size_t frames, std::size_t d, std::size_t n, const double* gamma,
                               const double* mu, double* s1, double* s2, __m256i mask) {
    __m256d m[V], a1[V], a2[V];
#pragma GCC unroll 4
    for (std::size_t v = 0; v < V; ++v) {
        m[v] = Partial && v == V - 1 ? _mm256_maskload_pd(mu + 4 * v, mask) : _mm256_loadu_pd(mu + 4 * v);
        a1[v] = _mm256_setzero_pd();
        a2[v] = _mm256_setzero_pd();
    }
    const __m256d zero = _mm256_setzero_pd();
    for (std::size_t t = 0; t < frames; ++t) {
        // max_pd gives its second operand for a NaN first one: a weight ≤ 0 (or NaN) adds nothing.
        const __m256d w = _mm256_max_pd(_mm256_broadcast_sd(gamma + t * n), zero);
        const double* xt = x + t * d;
#pragma GCC unroll 4
        for (std::size_t v = 0; v < V; ++v) {
            const __m256d xv =
                Partial && v == V - 1 ? _mm256_maskload_pd(xt + 4 * v, mask) : _mm256_loadu_pd(xt + 4 * v);
            const __m256d e = _mm256_sub_pd(xv, m[v]);
            const __m256d we = _mm256_mul_pd(w, e);
            a1[v] = _mm256_add_pd(a1[v], we);
            a2[v] = _mm256_fmadd_pd(we, e, a2[v]);
        }
    }
#pragma GCC unroll 4
    for (std::size_t v = 0; v < V; ++v) {
        if (Partial && v == V - 1) {
            _mm256_maskstore_pd(s1 + 4 * v, mask, _mm256_add_pd(_mm256_maskload_pd(s1 + 4 * v, mask), a1[v]));
            _mm256_maskstore_pd(s2 + 4 * v, mask, _mm256_add_pd(_mm256_maskload_pd(s2 + 4 * v, mask), a2[v]));
        } else {
            _mm256_storeu_pd(s1 + 4 * v, _mm256_add_pd(_mm256_loadu_pd(s1 + 4 * v), a1[v]));
            _mm256_storeu_pd(s2 + 4 * v, _mm256_add_pd(_mm256_loadu_pd(s2 + 4 * v), a2[v]));
        }
    }
}

template <bool Partial>
SMD_AVX2 void accumulate_vectors(std::size_t vectors, const double* x, std::size_t frames, std::size_t d, std::size_t n,
                                 const double* gamma, const double* mu, double* s1, double* s2, __m256i mask) {
    switch (vectors) {
    case 1: accumulate_block<1, Partial>(x, frames, d, n, gamma, mu, s1, s2, mask); break;
    case 2: accumulate_block<2, Partial>(x, frames, d, n, gamma, mu, s1, s2, mask); break;
    case 3: accumulate_block<3, Partial>(x, frames, d, n, gamma, mu, s1, s2, mask); break;
    default: accumulate_block<4, Partial>(x, frames, d, n, gamma, mu, s1, s2, mask); break;
    }
}

// Blocks of up to 16 features, so that a state's sums stay in registers over the frames.
SMD_AVX2 void accumulate_avx2(const double* x, std::size_t frames, std::size_t d, std::size_t n, const double* gamma,
                              const double* shift, double* sum, double* sum_square) {
    const __m256i mask = tail_mask(d % 4);
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t k0 = 0; k0 < d; k0 += 16) {
            const std::size_t width = d - k0 < 16 ? d - k0 : 16;
            const std::size_t vectors = (width + 3) / 4;
            const double* xs = x + k0;
            const double* mu = shift + i * d + k0;
            double* s1 = sum + i * d + k0;
            double* s2 = sum_square + i * d + k0;
            if (width % 4 != 0)
                accumulate_vectors<true>(vectors, xs, frames, d, n, gamma + i, mu, s1, s2, mask);
            else
                accumulate_vectors<false>(vectors, xs, frames, d, n, gamma + i, mu, s1, s2, mask);
        }
    }
}

SMD_AVX2 bool all_finite_avx2(const double* v, std::size_t count) {
    const __m256i exponent = _mm256_set1_epi64x(0x7ff0000000000000LL);
    __m256i bad = _mm256_setzero_si256();
    std::size_t k = 0;
    for (; k + 4 <= count; k += 4) {
        const __m256i e = _mm256_and_si256(_mm256_castpd_si256(_mm256_loadu_pd(v + k)), exponent);
        bad = _mm256_or_si256(bad, _mm256_cmpeq_epi64(e, exponent));
    }
    bool finite = _mm256_testz_si256(bad, bad) != 0;
    for (; k < count; ++k)
        finite = finite && std::isfinite(v[k]);
    return finite;
}

#undef SMD_AVX2_LAMBDA
#undef SMD_AVX2

constexpr DiagKernels avx2_kernels{"avx2", emissions_avx2, exp_avx2, accumulate_avx2, all_finite_avx2};

#endif

} // namespace

bool avx2_available() {
#ifdef SMD_HMM_AVX2
    static const bool available = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    return available;
#else
    return false;
#endif
}

const DiagKernels& diag_kernels(KernelSet set) {
#ifdef SMD_HMM_AVX2
    if (set != KernelSet::baseline && avx2_available()) return avx2_kernels;
#else
    (void)set;
#endif
    return baseline_kernels;
}

} // namespace smd::laban::detail
