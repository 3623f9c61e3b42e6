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
#include <cstring>
#include <limits>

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
                        const double* inv_var, const double* constant, double* log_b, std::size_t frame_stride,
                        std::size_t state_stride, bool* non_finite) {
    bool finite = true;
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
            const double value = constant[i] - 0.5 * q;
            // A value that is not finite makes every state's value infinite or NaN: state 0's tell.
            if (i == 0) finite = finite && std::isfinite(value);
            log_b[t * frame_stride + i * state_stride] = value;
        }
    }
    if (non_finite != nullptr) *non_finite = !finite;
}

void exp_baseline(double* v, std::size_t count) {
    for (std::size_t k = 0; k < count; ++k)
        v[k] = exp_or_zero(v[k]);
}

// The frames [first, last) outside which a state's weights are all ≤ 0 (or NaN): they add nothing
// (an exact +0 or −0 to each sum), so the sums skip them.
void weighted_range(const double* gamma, std::size_t frames, std::size_t frame_stride, std::size_t& first,
                    std::size_t& last) {
    first = 0;
    while (first < frames && !(gamma[first * frame_stride] > 0.0))
        ++first;
    last = frames;
    while (last > first && !(gamma[(last - 1) * frame_stride] > 0.0))
        --last;
}

// State i's frames to accumulate: the given range (range[2i], range[2i + 1]), else weighted_range's.
void state_range(const std::size_t* range, std::size_t i, const double* gamma_i, std::size_t frames,
                 std::size_t frame_stride, std::size_t& first, std::size_t& last) {
    if (range != nullptr) {
        first = range[2 * i];
        last = range[2 * i + 1];
    } else {
        weighted_range(gamma_i, frames, frame_stride, first, last);
    }
}

void accumulate_baseline(const double* x, std::size_t frames, std::size_t d, std::size_t n, const double* gamma,
                         std::size_t frame_stride, std::size_t state_stride, const std::size_t* range,
                         const double* shift, double* sum, double* sum_square) {
    for (std::size_t i = 0; i < n; ++i) {
        const double* mu = shift + i * d;
        double* s1 = sum + i * d;
        double* s2 = sum_square + i * d;
        const double* gi = gamma + i * state_stride;
        std::size_t first = 0, last = 0;
        state_range(range, i, gi, frames, frame_stride, first, last);
        for (std::size_t t = first; t < last; ++t) {
            const double g = gi[t * frame_stride];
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

// The scaled recursions of up to 8 states over kGroupLanes sequences, one per lane of a vector of
// four doubles (GCC's and Clang's vector extension: two SSE2 operations each for baseline x86-64,
// one AVX operation in the AVX2 set). The state count is a constant, so the per-frame vectors live
// in registers and the loops unroll; each frame's recursion waits on the previous frame's, and the
// four sequences share that wait. The operations are the scalar recursion's, lane by lane and in its
// order, so a lane's numbers do not depend on the other lanes (nor on the set, but for the
// exponentials: without FMA contraction, -std=c++20, both sets round alike). The rescaled
// emissions and their exponentials come from the set's own rescale_group (GCC inlines no AVX2
// function into the generic body).
using Lanes = double __attribute__((vector_size(32)));
using LaneMask = decltype(Lanes{} < Lanes{});
static_assert(sizeof(Lanes) == kGroupLanes * sizeof(double));

#define SMD_INLINE [[gnu::always_inline]] inline
#define SMD_UNROLL _Pragma("GCC unroll 8")

// By reference: a vector passed or returned by value outside an AVX function changes the ABI.
SMD_INLINE void load(Lanes& v, const double* p) { std::memcpy(&v, p, sizeof v); }
SMD_INLINE void store(double* p, const Lanes& v) { std::memcpy(p, &v, sizeof v); }
SMD_INLINE bool any(const LaneMask& m) { return ((m[0] | m[1]) | (m[2] | m[3])) != 0; }
SMD_INLINE bool all(const LaneMask& m) { return ((m[0] & m[1]) & (m[2] & m[3])) != 0; }

// v[0] + … + v[N − 1] as a balanced tree (hmm.cpp's tree_sum).
template <std::size_t N>
SMD_INLINE void tree_sum(const Lanes* v, Lanes& out) {
    if constexpr (N == 1) {
        out = v[0];
    } else {
        Lanes a, b;
        tree_sum<N / 2>(v, a);
        tree_sum<N - N / 2>(v + N / 2, b);
        out = a + b;
    }
}

// hmm.cpp's Lattice::scaled_posteriors, for a group: each frame's emissions relative to its
// likeliest, exp(log b_t(i) − c_t), forward probabilities normalised to sum 1 per frame (the scale
// s_t), backward ones divided by the same scales, γ_t(i) = α̂_t(i) β̂_t(i) and ξ_t(i, j) =
// α̂_t(i) a_ij b̂_{t+1}(j) β̂_{t+1}(j) / s_{t+1}, log P(O) = Σ_t (log s_t + c_t). A lane whose frame
// is −∞ everywhere, whose scale falls below kMinScale or whose backward value exceeds
// kMaxScaledBeta runs on with benign numbers and ends with ok false.
// Each frame's emissions relative to its likeliest (the first largest, as std::max_element), and
// their exponentials: b[(t·N + i)·4 + l] = exp(log_b[…] − c_tl) with c_tl = max_i log_b[(t·N + i)·4
// + l]; ll[l] = Σ_t c_tl, ok[l] whether no c_tl is −∞.
using RescaleGroup = void (*)(const double* log_b, double* b, std::size_t frames, std::size_t states, double* ll,
                              bool* ok);

void rescale_group_baseline(const double* log_b, double* b, std::size_t frames, std::size_t states, double* ll,
                            bool* ok) {
    constexpr std::size_t L = kGroupLanes;
    const Lanes zero = Lanes{}, lowest = zero - std::numeric_limits<double>::infinity();
    LaneMask fine = zero < zero + 1.0; // every lane
    Lanes sum = zero;
    for (std::size_t t = 0; t < frames; ++t) {
        const double* lb = log_b + t * states * L;
        double* bt = b + t * states * L;
        Lanes c;
        load(c, lb);
        for (std::size_t j = 1; j < states; ++j) {
            Lanes v;
            load(v, lb + j * L);
            c = c < v ? v : c;
        }
        fine &= c != lowest;
        sum += c;
        for (std::size_t j = 0; j < states; ++j) {
            Lanes v;
            load(v, lb + j * L);
            v -= c;
            for (std::size_t l = 0; l < L; ++l)
                v[l] = exp_or_zero(v[l]);
            store(bt + j * L, v);
        }
    }
    for (std::size_t l = 0; l < L; ++l) {
        ll[l] = sum[l];
        ok[l] = fine[l] != 0;
    }
}

template <std::size_t S, bool Banded>
SMD_INLINE void scaled_group_body(ScaledGroup& g, RescaleGroup rescale) {
    constexpr std::size_t L = kGroupLanes, row = S * L;
    const std::size_t frames = g.frames;
    const double* trans = g.trans;
    const Lanes zero = Lanes{}, one = zero + 1.0;

    // The rescaled emissions, and Σ_t c_t.
    double lane_ll[L];
    bool rescaled[L];
    rescale(g.log_b, g.b, frames, S, lane_ll, rescaled);
    LaneMask ok = zero == one;
    for (std::size_t l = 0; l < L; ++l)
        ok[l] = rescaled[l] ? -1 : 0;

    // Forward. wv holds the previous frame's values before their normalisation by 1 / s_{t−1}: the
    // products over the transitions run on them while the division is computed, and are scaled
    // after.
    Lanes wv[S], inv_prev = one, product = one; // product: Π s_t since the last logarithm taken
    for (std::size_t t = 0; t < frames; ++t) {
        const double* bt = g.b + t * row;
        double* cur = g.alpha + t * row;
        Lanes b[S];
        SMD_UNROLL
        for (std::size_t j = 0; j < S; ++j)
            load(b[j], bt + j * L);
        if (t == 0) {
            SMD_UNROLL
            for (std::size_t j = 0; j < S; ++j)
                wv[j] = g.start[j] * b[j];
        } else {
            Lanes p[S];
            if constexpr (Banded) {
                // Predecessors j − 1 and j only: the dense sum's nonzero terms, in its order.
                p[0] = wv[0] * trans[0];
                SMD_UNROLL
                for (std::size_t j = 1; j < S; ++j)
                    p[j] = wv[j - 1] * trans[(j - 1) * S + j] + wv[j] * trans[j * S + j];
            } else {
                SMD_UNROLL
                for (std::size_t j = 0; j < S; ++j)
                    p[j] = zero;
                SMD_UNROLL
                for (std::size_t i = 0; i < S; ++i) {
                    SMD_UNROLL
                    for (std::size_t j = 0; j < S; ++j)
                        p[j] += wv[i] * trans[i * S + j];
                }
            }
            SMD_UNROLL
            for (std::size_t j = 0; j < S; ++j)
                wv[j] = p[j] * inv_prev * b[j];
        }
        Lanes s;
        tree_sum<S>(wv, s);
        const LaneMask enough = s >= kMinScale;
        if (!all(enough)) {
            ok &= enough;
            SMD_UNROLL
            for (std::size_t j = 0; j < S; ++j)
                wv[j] = enough ? wv[j] : one;
            s = enough ? s : one;
        }
        const Lanes inv = one / s;
        SMD_UNROLL
        for (std::size_t j = 0; j < S; ++j)
            store(cur + j * L, wv[j] * inv);
        inv_prev = inv;
        store(g.scale + t * L, inv);
        // s in [kMinScale, 1] and the product above 1e-50 before it: no underflow.
        product *= s;
        const LaneMask low = product < 1e-50;
        if (any(low)) {
            for (std::size_t l = 0; l < L; ++l) {
                if (low[l] == 0) continue;
                lane_ll[l] += std::log(product[l]);
                product[l] = 1.0;
            }
        }
    }
    for (std::size_t l = 0; l < L; ++l)
        lane_ll[l] += std::log(product[l]);

    // Backward, from β̂_{T−1} = 1: w = b̂_{t+1} β̂_{t+1} / s_{t+1}, β̂_t(i) = Σ_j a_ij w_j; ξ_t needs α̂_t
    // and w, then α̂_t becomes γ_t in the same loop. Σ ξ_t over the band (or every pair) and Σ γ_t of
    // the positive terms (adding +0 for the others changes nothing) stay in vectors, and so do the
    // first and last frames (as doubles, exact) with γ_t(i) > 0.
    constexpr std::size_t width = Banded ? 2 : S;
    Lanes bv[S], occupancy[S], xi[S][width], first[S], last[S];
    const Lanes final_frame = zero + static_cast<double>(frames - 1);
    SMD_UNROLL
    for (std::size_t j = 0; j < S; ++j) {
        bv[j] = one;
        Lanes gamma;
        load(gamma, g.alpha + (frames - 1) * row + j * L);
        const LaneMask positive = gamma > 0.0;
        occupancy[j] = positive ? gamma : zero;
        first[j] = positive ? final_frame : final_frame + 1.0;
        last[j] = positive ? final_frame : zero - 1.0;
        SMD_UNROLL
        for (std::size_t k = 0; k < width; ++k)
            xi[j][k] = zero;
    }
    for (std::size_t t = frames - 1; t-- > 0;) {
        const Lanes frame = zero + static_cast<double>(t);
        const double* b1 = g.b + (t + 1) * row;
        double* at = g.alpha + t * row;
        Lanes inv; // 1 / s_{t+1}
        load(inv, g.scale + (t + 1) * L);
        Lanes w[S];
        SMD_UNROLL
        for (std::size_t j = 0; j < S; ++j) {
            Lanes bj;
            load(bj, b1 + j * L);
            w[j] = bj * bv[j] * inv;
        }
        Lanes top = zero;
        SMD_UNROLL
        for (std::size_t i = 0; i < S; ++i) {
            Lanes a;
            load(a, at + i * L);
            Lanes sum;
            if constexpr (Banded) {
                // Successors i and i + 1 only (a zero transition adds an exact 0).
                const Lanes stay = trans[i * S + i] * w[i];
                xi[i][0] += a * stay;
                sum = stay;
                if (i + 1 < S) {
                    const Lanes leave = trans[i * S + i + 1] * w[i + 1];
                    xi[i][1] += a * leave;
                    sum += leave;
                }
            } else {
                sum = zero;
                SMD_UNROLL
                for (std::size_t j = 0; j < S; ++j) {
                    if (trans[i * S + j] == 0.0) continue;
                    const Lanes tj = trans[i * S + j] * w[j];
                    xi[i][j] += a * tj;
                    sum += tj;
                }
            }
            bv[i] = sum;
            top = top < sum ? sum : top; // std::max(top, sum)
            const Lanes gamma = a * sum;
            store(at + i * L, gamma);
            const LaneMask positive = gamma > 0.0;
            occupancy[i] += positive ? gamma : zero;
            first[i] = positive ? frame : first[i]; // going back: the last one set is the first
            last[i] = (positive & (last[i] < frame)) ? frame : last[i];
        }
        const LaneMask bounded = top <= kMaxScaledBeta;
        if (!all(bounded)) {
            ok &= bounded;
            SMD_UNROLL
            for (std::size_t j = 0; j < S; ++j)
                bv[j] = bounded ? bv[j] : one;
        }
    }

    for (std::size_t l = 0; l < L; ++l) {
        g.ll[l] = lane_ll[l];
        g.ok[l] = ok[l] != 0;
        double* xl = g.xi + l * S * S;
        for (std::size_t i = 0; i < S; ++i) {
            g.occupancy[l * S + i] = occupancy[i][l];
            g.range[2 * (l * S + i)] = static_cast<std::size_t>(first[i][l]);
            g.range[2 * (l * S + i) + 1] = static_cast<std::size_t>(last[i][l] + 1.0);
            for (std::size_t j = 0; j < S; ++j)
                xl[i * S + j] = 0.0;
            if constexpr (Banded) {
                xl[i * S + i] = xi[i][0][l];
                if (i + 1 < S) xl[i * S + i + 1] = xi[i][1][l];
            } else {
                for (std::size_t j = 0; j < S; ++j)
                    xl[i * S + j] = xi[i][j][l];
            }
        }
    }
}

SMD_INLINE void scaled_group_states(ScaledGroup& g, RescaleGroup e) {
    const bool b = g.banded;
    switch (g.states) {
    case 1: b ? scaled_group_body<1, true>(g, e) : scaled_group_body<1, false>(g, e); break;
    case 2: b ? scaled_group_body<2, true>(g, e) : scaled_group_body<2, false>(g, e); break;
    case 3: b ? scaled_group_body<3, true>(g, e) : scaled_group_body<3, false>(g, e); break;
    case 4: b ? scaled_group_body<4, true>(g, e) : scaled_group_body<4, false>(g, e); break;
    case 5: b ? scaled_group_body<5, true>(g, e) : scaled_group_body<5, false>(g, e); break;
    case 6: b ? scaled_group_body<6, true>(g, e) : scaled_group_body<6, false>(g, e); break;
    case 7: b ? scaled_group_body<7, true>(g, e) : scaled_group_body<7, false>(g, e); break;
    default: b ? scaled_group_body<8, true>(g, e) : scaled_group_body<8, false>(g, e); break;
    }
}

void scaled_group_baseline(ScaledGroup& g) { scaled_group_states(g, rescale_group_baseline); }

constexpr DiagKernels baseline_kernels{"baseline", emissions_baseline, exp_baseline, scaled_group_baseline, accumulate_baseline,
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
SMD_AVX2 bool emissions_state(const double* x, std::size_t frames, std::size_t d, std::size_t stride, const double* mu,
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
    // The exponent bits of the results: all set for an infinite or NaN value.
    const __m256i exponent = _mm256_set1_epi64x(0x7ff0000000000000LL);
    __m256i bad = _mm256_setzero_si256();
    std::size_t t = 0;
    for (; t + 4 <= frames; t += 4) {
        const __m256d a0 = partial_sums(x + t * d), a1 = partial_sums(x + (t + 1) * d);
        const __m256d a2 = partial_sums(x + (t + 2) * d), a3 = partial_sums(x + (t + 3) * d);
        // [a0, a1, a2, a3] each summed: pairs by hadd, then the 128-bit halves.
        const __m256d h01 = _mm256_hadd_pd(a0, a1), h23 = _mm256_hadd_pd(a2, a3);
        const __m256d q = _mm256_add_pd(_mm256_permute2f128_pd(h01, h23, 0x20), _mm256_permute2f128_pd(h01, h23, 0x31));
        const __m256d value = _mm256_sub_pd(c, _mm256_mul_pd(half, q));
        bad = _mm256_or_si256(bad, _mm256_cmpeq_epi64(_mm256_and_si256(_mm256_castpd_si256(value), exponent), exponent));
        alignas(32) double r[4];
        _mm256_store_pd(r, value);
        out[t * stride] = r[0];
        out[(t + 1) * stride] = r[1];
        out[(t + 2) * stride] = r[2];
        out[(t + 3) * stride] = r[3];
    }
    bool finite = _mm256_testz_si256(bad, bad) != 0;
    for (; t < frames; ++t) {
        const double value = constant - 0.5 * horizontal_sum(partial_sums(x + t * d));
        finite = finite && std::isfinite(value);
        out[t * stride] = value;
    }
    return finite;
}

// Whether state 0's values are all finite (a value that is not finite makes every state's infinite
// or NaN).
template <bool Partial>
SMD_AVX2 bool emissions_states(std::size_t vectors, const double* x, std::size_t frames, std::size_t d, std::size_t n,
                               const double* mean, const double* inv_var, const double* constant, double* log_b,
                               std::size_t frame_stride, std::size_t state_stride, __m256i mask) {
    bool finite = true;
    for (std::size_t i = 0; i < n; ++i) {
        const double* mu = mean + i * d;
        const double* iv = inv_var + i * d;
        double* out = log_b + i * state_stride;
        bool f = true;
        switch (vectors) {
        case 1: f = emissions_state<1, Partial>(x, frames, d, frame_stride, mu, iv, constant[i], out, mask); break;
        case 2: f = emissions_state<2, Partial>(x, frames, d, frame_stride, mu, iv, constant[i], out, mask); break;
        case 3: f = emissions_state<3, Partial>(x, frames, d, frame_stride, mu, iv, constant[i], out, mask); break;
        default: f = emissions_state<4, Partial>(x, frames, d, frame_stride, mu, iv, constant[i], out, mask); break;
        }
        if (i == 0) finite = f;
    }
    return finite;
}

SMD_AVX2 void emissions_avx2(const double* x, std::size_t frames, std::size_t d, std::size_t n, const double* mean,
                             const double* inv_var, const double* constant, double* log_b, std::size_t frame_stride,
                             std::size_t state_stride, bool* non_finite) {
    const std::size_t full = d / 4 * 4;
    const __m256i mask = tail_mask(d - full);
    if (d <= 16) {
        const bool finite = full == d ? emissions_states<false>(d / 4, x, frames, d, n, mean, inv_var, constant, log_b,
                                                                frame_stride, state_stride, mask)
                                      : emissions_states<true>(d / 4 + 1, x, frames, d, n, mean, inv_var, constant,
                                                               log_b, frame_stride, state_stride, mask);
        if (non_finite != nullptr) *non_finite = !finite;
        return;
    }
    bool finite = true;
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
            const double value = constant[i] - 0.5 * horizontal_sum(_mm256_add_pd(acc0, acc1));
            if (i == 0) finite = finite && std::isfinite(value);
            log_b[t * frame_stride + i * state_stride] = value;
        }
    }
    if (non_finite != nullptr) *non_finite = !finite;
}

SMD_AVX2 inline __m256d exp4(__m256d x) {
    const __m256d lowest = _mm256_set1_pd(-745.2);
    const __m256d underflow = _mm256_cmp_pd(x, lowest, _CMP_LT_OQ); // also −∞
    // The lanes that underflow are computed as exp(0) and set to 0 at the end: computed from
    // −745.2, every product on the way would be subnormal, which costs this processor dearly.
    x = _mm256_andnot_pd(underflow, _mm256_min_pd(_mm256_max_pd(x, lowest), _mm256_setzero_pd()));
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
SMD_AVX2 void accumulate_block(const double* x, std::size_t first, std::size_t last, std::size_t d, std::size_t stride,
                               const double* gamma, const double* mu, double* s1, double* s2, __m256i mask) {
    __m256d m[V], a1[V], a2[V];
#pragma GCC unroll 4
    for (std::size_t v = 0; v < V; ++v) {
        m[v] = Partial && v == V - 1 ? _mm256_maskload_pd(mu + 4 * v, mask) : _mm256_loadu_pd(mu + 4 * v);
        a1[v] = _mm256_setzero_pd();
        a2[v] = _mm256_setzero_pd();
    }
    const __m256d zero = _mm256_setzero_pd();
    for (std::size_t t = first; t < last; ++t) {
        // max_pd gives its second operand for a NaN first one: a weight ≤ 0 (or NaN) adds nothing.
        const __m256d w = _mm256_max_pd(_mm256_broadcast_sd(gamma + t * stride), zero);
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
SMD_AVX2 void accumulate_vectors(std::size_t vectors, const double* x, std::size_t first, std::size_t last,
                                 std::size_t d, std::size_t stride, const double* gamma, const double* mu, double* s1,
                                 double* s2, __m256i mask) {
    switch (vectors) {
    case 1: accumulate_block<1, Partial>(x, first, last, d, stride, gamma, mu, s1, s2, mask); break;
    case 2: accumulate_block<2, Partial>(x, first, last, d, stride, gamma, mu, s1, s2, mask); break;
    case 3: accumulate_block<3, Partial>(x, first, last, d, stride, gamma, mu, s1, s2, mask); break;
    default: accumulate_block<4, Partial>(x, first, last, d, stride, gamma, mu, s1, s2, mask); break;
    }
}

// Blocks of up to 16 features, so that a state's sums stay in registers over the frames.
SMD_AVX2 void accumulate_avx2(const double* x, std::size_t frames, std::size_t d, std::size_t n, const double* gamma,
                              std::size_t frame_stride, std::size_t state_stride, const std::size_t* range,
                              const double* shift, double* sum, double* sum_square) {
    const __m256i mask = tail_mask(d % 4);
    for (std::size_t i = 0; i < n; ++i) {
        const double* gi = gamma + i * state_stride;
        std::size_t first = 0, last = 0;
        state_range(range, i, gi, frames, frame_stride, first, last);
        for (std::size_t k0 = 0; k0 < d; k0 += 16) {
            const std::size_t width = d - k0 < 16 ? d - k0 : 16;
            const std::size_t vectors = (width + 3) / 4;
            const double* xs = x + k0;
            const double* mu = shift + i * d + k0;
            double* s1 = sum + i * d + k0;
            double* s2 = sum_square + i * d + k0;
            if (width % 4 != 0)
                accumulate_vectors<true>(vectors, xs, first, last, d, frame_stride, gi, mu, s1, s2, mask);
            else
                accumulate_vectors<false>(vectors, xs, first, last, d, frame_stride, gi, mu, s1, s2, mask);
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


// rescale_group_baseline's with exp4.
SMD_AVX2 void rescale_group_avx2(const double* log_b, double* b, std::size_t frames, std::size_t states, double* ll,
                                 bool* ok) {
    constexpr std::size_t L = kGroupLanes;
    const __m256d lowest = _mm256_set1_pd(-std::numeric_limits<double>::infinity());
    __m256d fine = _mm256_castsi256_pd(_mm256_set1_epi64x(-1)), sum = _mm256_setzero_pd();
    for (std::size_t t = 0; t < frames; ++t) {
        const double* lb = log_b + t * states * L;
        double* bt = b + t * states * L;
        __m256d c = _mm256_loadu_pd(lb);
        for (std::size_t j = 1; j < states; ++j) {
            const __m256d v = _mm256_loadu_pd(lb + j * L);
            c = _mm256_blendv_pd(c, v, _mm256_cmp_pd(c, v, _CMP_LT_OQ));
        }
        fine = _mm256_and_pd(fine, _mm256_cmp_pd(c, lowest, _CMP_NEQ_UQ));
        sum = _mm256_add_pd(sum, c);
        for (std::size_t j = 0; j < states; ++j)
            _mm256_storeu_pd(bt + j * L, exp4(_mm256_sub_pd(_mm256_loadu_pd(lb + j * L), c)));
    }
    alignas(32) double lanes_sum[L];
    _mm256_store_pd(lanes_sum, sum);
    const int mask = _mm256_movemask_pd(fine);
    for (std::size_t l = 0; l < L; ++l) {
        ll[l] = lanes_sum[l];
        ok[l] = (mask >> l & 1) != 0;
    }
}

SMD_AVX2 void scaled_group_avx2(ScaledGroup& g) { scaled_group_states(g, rescale_group_avx2); }

constexpr DiagKernels avx2_kernels{"avx2", emissions_avx2, exp_avx2, scaled_group_avx2, accumulate_avx2,
                                   all_finite_avx2};

#undef SMD_AVX2_LAMBDA
#undef SMD_AVX2

#endif

#undef SMD_UNROLL
#undef SMD_INLINE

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
