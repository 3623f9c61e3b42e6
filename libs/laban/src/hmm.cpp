// Gaussian HMMs, thesis §4.4.2: equal-length segmentation as the initialisation (the worked example
// with the speeds SMD1–SMD3), forward / backward / Viterbi in log space, Baum–Welch over many
// sequences (Rabiner 1989, §III-C and eq. 40, 52–53) split into e_step and m_step (DESIGN §6.5).
//
// The E-step runs Rabiner's scaled recursions (§V-A: per frame, emissions relative to the frame's
// likeliest, forward probabilities normalised to sum 1) and falls back to log space where scaling
// would lose precision: docs/decisions.md#gaussian-hmms. forward_log / backward_log /
// log_likelihood are log space.
//
// The log-space recursions are logsumexp over predecessors, factorised: with
// m = max_i α_{t−1}(i), log Σ_i exp(α_{t−1}(i) + log a_ij) = m + log Σ_i exp(α_{t−1}(i) − m) a_ij,
// so a frame costs N exponentials and N logarithms instead of N², and the inner products run on
// the transition probabilities, skipping structural zeros. That is the number logsumexp gives as
// long as some term of each destination survives exp(α_{t−1}(i) − m); when all of a destination's
// terms underflow (its predecessors all lie > ~650 below the frame's maximum, as with long 25-D
// curves whose states separate sharply) the entry is recomputed with its own maximum, otherwise it
// would be −inf and γ = exp(α + β − log P) would blow up. Exponentials of arguments below the
// smallest subnormal are 0 without calling exp (glibc's underflow path is slow).
//
// Full covariances go through Eigen, over the flat buffers of GaussianHmm and Statistics: LLT for the
// Cholesky factors (positive definiteness, log det Σ), one triangular solve per state over all of a
// sequence's frames for the emissions, and one product Δ W Δᵀ per state and sequence for the second
// moments. The diagonal path (the classifiers', timed by bench_hmm) runs on the kernels of
// hmm_kernels.hpp (AVX2 + FMA when the processor has them): the log-densities of a whole sequence
// (which also tell whether its values are finite), and its γ-weighted sums over the frames where γ
// is positive. Up to 8 states the scaled recursions run there too, on four sequences of as many
// frames at once, one per lane of a vector (the rescaled emissions and their exponentials in one
// pass, then the forward and the backward pass with ξ and γ; specialised per state count and for
// left-to-right models, two diagonals), their arrays interleaved by lane; each lane is computed as
// it would be alone. Sequences are split into blocks fixed by their number, taken by threads, and
// the blocks' sums are added in block order: the statistics do not depend on the number of
// threads. Its cost against the arithmetic floor: docs/benchmarks.md.

#include <smd/laban/hmm.hpp>

#include <smd/error.hpp>

#include "messages.hpp"

#include "hmm_detail.hpp"
#include "hmm_kernels.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>
#include <thread>

namespace smd::laban {

namespace {

constexpr double neg_inf = -std::numeric_limits<double>::infinity();
const double log_two_pi = std::log(2.0 * std::numbers::pi);

// exp(x), with 0 for x below the smallest subnormal's logarithm: glibc takes a slow path (errno,
// underflow flag) for those, and the lattice meets them on most states of most frames.
inline double exp_or_zero(double x) { return x < -745.2 ? 0.0 : std::exp(x); }

using detail::fail;
using detail::num;

// Views of the flat buffers: a state's D × D covariance or second-moment sums (row-major, as
// GaussianHmm and Statistics store them), a D-vector, and a sequence as D × T (frame t is column t).
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using MatrixView = Eigen::Map<RowMatrix>;
using ConstMatrixView = Eigen::Map<const RowMatrix>;
using VectorView = Eigen::Map<Eigen::VectorXd>;
using ConstVectorView = Eigen::Map<const Eigen::VectorXd>;
using FramesView = Eigen::Map<const Eigen::MatrixXd>;
using Cholesky = Eigen::LLT<Eigen::MatrixXd>;

ConstMatrixView matrix_view(const double* a, std::size_t d) {
    return {a, static_cast<Eigen::Index>(d), static_cast<Eigen::Index>(d)};
}
MatrixView matrix_view(double* a, std::size_t d) {
    return {a, static_cast<Eigen::Index>(d), static_cast<Eigen::Index>(d)};
}
ConstVectorView vector_view(const double* v, std::size_t d) { return {v, static_cast<Eigen::Index>(d)}; }
VectorView vector_view(double* v, std::size_t d) { return {v, static_cast<Eigen::Index>(d)}; }
FramesView frames_of(const Sequence& s) {
    return {s.values.data(), static_cast<Eigen::Index>(s.dimension), static_cast<Eigen::Index>(s.frames)};
}

// The Cholesky factorisation A = L Lᵀ of a symmetric matrix (its lower triangle is read); nothing
// when A is not positive definite: a pivot is not positive, or not finite.
std::optional<Cholesky> cholesky(const Eigen::Ref<const RowMatrix>& a) {
    Cholesky llt(a);
    if (llt.info() != Eigen::Success || !llt.matrixLLT().diagonal().allFinite()) return std::nullopt;
    return llt;
}

// Per-state constants of the emission densities, computed once per model; read-only, so that the
// E-step's threads share one.
struct EmissionCache {
    std::size_t states = 0, dimension = 0;
    Covariance covariance = Covariance::diag;
    std::vector<double> means;     // N × D
    std::vector<double> inv_var;   // N × D (diag)
    std::vector<Cholesky> factors; // N (full)
    std::vector<double> constant;  // N: −½ (D log 2π + log det Σ)
    const detail::DiagKernels* kernels = nullptr;

    EmissionCache(const GaussianHmm& m, const detail::DiagKernels& set)
        : states(m.states), dimension(m.dimension), covariance(m.covariance), means(m.means), constant(m.states),
          kernels(&set) {
        const std::size_t n = m.states, d = m.dimension;
        if (covariance == Covariance::diag) {
            inv_var.resize(n * d);
            for (std::size_t i = 0; i < n; ++i) {
                double log_det = 0.0;
                for (std::size_t k = 0; k < d; ++k) {
                    inv_var[i * d + k] = 1.0 / m.vars[i * d + k];
                    log_det += std::log(m.vars[i * d + k]);
                }
                constant[i] = -0.5 * (static_cast<double>(d) * log_two_pi + log_det);
            }
        } else {
            factors.reserve(n);
            for (std::size_t i = 0; i < n; ++i) {
                std::optional<Cholesky> llt = cholesky(matrix_view(m.vars.data() + i * d * d, d));
                if (!llt) fail("state " + std::to_string(i), "covariance is not positive definite");
                // log det Σ = 2 Σ_k log L_kk.
                const double log_det = 2.0 * llt->matrixLLT().diagonal().array().log().sum();
                constant[i] = -0.5 * (static_cast<double>(d) * log_two_pi + log_det);
                factors.push_back(std::move(*llt));
            }
        }
    }
    explicit EmissionCache(const GaussianHmm& m)
        : EmissionCache(m, detail::diag_kernels(detail::KernelSet::automatic)) {}

    // out[t * frame_stride + i * state_stride] for t in [0, T). whitened: D × T scratch for full
    // covariances (unused for diag). non_finite (diag, when not null): whether some value of the
    // sequence is infinite or NaN, or a log-density overflowed.
    void evaluate(const Sequence& s, double* out, double* whitened, std::size_t frame_stride, std::size_t state_stride,
                  bool* non_finite) const {
        if (covariance == Covariance::full) {
            evaluate_full(s, out, whitened, frame_stride, state_stride);
            if (non_finite != nullptr) *non_finite = false;
            return;
        }
        kernels->emissions(s.values.data(), s.frames, dimension, states, means.data(), inv_var.data(), constant.data(),
                           out, frame_stride, state_stride, non_finite);
    }
    // out[t * N + i].
    void evaluate(const Sequence& s, double* out) const {
        std::vector<double> whitened(covariance == Covariance::full ? dimension * s.frames : 0);
        evaluate(s, out, whitened.data(), states, 1, nullptr);
    }

    // (x − μ)ᵀ Σ⁻¹ (x − μ) = ‖z‖² with L z = x − μ: one triangular solve per state over all the
    // sequence's frames. Out of line, like add_second_moments and for its reason.
    [[gnu::noinline]] void evaluate_full(const Sequence& s, double* out, double* whitened, std::size_t frame_stride,
                                         std::size_t state_stride) const {
        const std::size_t n = states, d = dimension;
        Eigen::Map<Eigen::MatrixXd> z(whitened, static_cast<Eigen::Index>(d), static_cast<Eigen::Index>(s.frames));
        for (std::size_t i = 0; i < n; ++i) {
            z = frames_of(s).colwise() - vector_view(means.data() + i * d, d);
            factors[i].matrixL().solveInPlace(z);
            for (std::size_t t = 0; t < s.frames; ++t)
                out[t * frame_stride + i * state_stride] =
                    constant[i] - 0.5 * z.col(static_cast<Eigen::Index>(t)).squaredNorm();
        }
    }
};

// Σ_t γ_t(i) (x_t − shift_i)(x_t − shift_i)ᵀ = Δ W Δᵀ (Δ: D × T deviations, W = diag(γ_t(i)), a frame
// with γ_t(i) ≤ 0 weighing 0) added into each state's D × D sums, one product per state. γ_t(i) is
// gamma[t · frame_stride + i · state_stride]; deviation and weighted hold D × T, weight T. Out of line: inlined into e_step_with, Eigen's
// products take the compiler's inlining budget for it, the scaled recursions are no longer inlined
// there, and the diagonal iteration (bench_hmm) is 3–7 % slower.
[[gnu::noinline]] void add_second_moments(const Sequence& seq, const double* gamma, std::size_t frame_stride,
                                          std::size_t state_stride, Statistics& st, double* deviation,
                                          double* weighted, double* weight) {
    const std::size_t n = st.states, d = st.dimension, frames = seq.frames;
    const auto rows = static_cast<Eigen::Index>(d), cols = static_cast<Eigen::Index>(frames);
    Eigen::Map<Eigen::MatrixXd> dev(deviation, rows, cols), wdev(weighted, rows, cols);
    const ConstVectorView w(weight, cols);
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t t = 0; t < frames; ++t) {
            const double g = gamma[t * frame_stride + i * state_stride];
            weight[t] = g > 0.0 ? g : 0.0;
        }
        dev = frames_of(seq).colwise() - vector_view(st.shift.data() + i * d, d);
        wdev = dev * w.asDiagonal();
        matrix_view(st.sum_square.data() + i * d * d, d).noalias() += wdev * dev.transpose();
    }
}

// Transitions as probabilities plus, per destination, the list of predecessors with a_ij > 0.
struct Lattice {
    std::size_t n = 0;
    std::vector<double> log_start;
    std::vector<double> start;        // N probabilities
    std::vector<double> trans;        // N × N probabilities
    std::vector<double> log_trans;    // N × N
    std::vector<std::size_t> pred;    // CSR by destination j: predecessors i
    std::vector<std::size_t> pred_at; // N + 1
    std::vector<std::size_t> succ;    // CSR by source i: successors j
    std::vector<std::size_t> succ_at;
    // Up to 8 states the scaled pass runs on the kernels' scaled_group, four sequences at once, over
    // the dense N × N transitions or the two diagonals of a banded (left-to-right) model.
    static constexpr std::size_t kDenseStates = detail::kGroupStates;
    bool dense = false;
    bool banded = true; // every a_ij > 0 has j = i or j = i + 1

    Lattice(std::span<const double> start_log, std::span<const double> trans_log, std::size_t states)
        : n(states), log_start(start_log.begin(), start_log.end()), start(states), trans(states * states),
          log_trans(trans_log.begin(), trans_log.end()), dense(states <= kDenseStates) {
        for (std::size_t i = 0; i < n; ++i)
            start[i] = std::exp(log_start[i]);
        for (std::size_t k = 0; k < n * n; ++k)
            trans[k] = std::exp(log_trans[k]);
        pred_at.assign(n + 1, 0);
        succ_at.assign(n + 1, 0);
        for (std::size_t j = 0; j < n; ++j) {
            for (std::size_t i = 0; i < n; ++i)
                if (trans[i * n + j] > 0.0) pred.push_back(i);
            pred_at[j + 1] = pred.size();
        }
        for (std::size_t i = 0; i < n; ++i) {
            for (std::size_t j = 0; j < n; ++j)
                if (trans[i * n + j] > 0.0) succ.push_back(j);
            succ_at[i + 1] = succ.size();
        }
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t j = 0; j < n; ++j)
                if (trans[i * n + j] > 0.0 && j != i && j != i + 1) banded = false;
    }

    static Lattice of(const GaussianHmm& m) {
        std::vector<double> ls(m.states), lt(m.states * m.states);
        for (std::size_t i = 0; i < m.states; ++i)
            ls[i] = std::log(m.start[i]);
        for (std::size_t k = 0; k < lt.size(); ++k)
            lt[k] = std::log(m.trans[k]);
        return Lattice(ls, lt, m.states);
    }

    // Below this a factorised sum may have lost its terms to underflow (exp(x − m) < 2^-1074 for
    // x < m − 745) or their precision (subnormals): the entry is recomputed with its own maximum.
    static constexpr double kTiny = 1e-280;

    // log Σ_i exp(prev_i + log a_ij) over j's predecessors, with j's own maximum.
    double exact_into(const double* prev, std::size_t j) const {
        double m = neg_inf;
        for (std::size_t k = pred_at[j]; k < pred_at[j + 1]; ++k)
            m = std::max(m, prev[pred[k]] + log_trans[pred[k] * n + j]);
        if (m == neg_inf) return neg_inf;
        double s = 0.0;
        for (std::size_t k = pred_at[j]; k < pred_at[j + 1]; ++k)
            s += exp_or_zero(prev[pred[k]] + log_trans[pred[k] * n + j] - m);
        return m + std::log(s);
    }
    // log Σ_j exp(log a_ij + v_j) over i's successors, with i's own maximum.
    double exact_from(const double* v, std::size_t i) const {
        double m = neg_inf;
        for (std::size_t k = succ_at[i]; k < succ_at[i + 1]; ++k)
            m = std::max(m, log_trans[i * n + succ[k]] + v[succ[k]]);
        if (m == neg_inf) return neg_inf;
        double s = 0.0;
        for (std::size_t k = succ_at[i]; k < succ_at[i + 1]; ++k)
            s += exp_or_zero(log_trans[i * n + succ[k]] + v[succ[k]] - m);
        return m + std::log(s);
    }

    // Returns log P(O); alpha is T × N. scratch has N entries.
    double forward(const double* log_b, std::size_t frames, double* alpha, double* scratch) const {
        for (std::size_t i = 0; i < n; ++i)
            alpha[i] = log_start[i] + log_b[i];
        for (std::size_t t = 1; t < frames; ++t) {
            const double* prev = alpha + (t - 1) * n;
            double* cur = alpha + t * n;
            const double m = *std::max_element(prev, prev + n);
            if (m == neg_inf) {
                std::fill(cur, cur + n, neg_inf);
                continue;
            }
            for (std::size_t i = 0; i < n; ++i)
                scratch[i] = exp_or_zero(prev[i] - m);
            for (std::size_t j = 0; j < n; ++j) {
                double s = 0.0;
                for (std::size_t k = pred_at[j]; k < pred_at[j + 1]; ++k)
                    s += scratch[pred[k]] * trans[pred[k] * n + j];
                // Every term of j underflowed against the frame's maximum (j's predecessors are
                // all > ~650 below it): take j's own maximum instead, so j stays finite.
                cur[j] = (s > kTiny ? m + std::log(s) : exact_into(prev, j)) + log_b[t * n + j];
            }
        }
        return logsumexp(std::span<const double>(alpha + (frames - 1) * n, n));
    }

    // beta is T × N; v and q are N scratch each.
    void backward(const double* log_b, std::size_t frames, double* beta, double* v, double* q) const {
        std::fill(beta + (frames - 1) * n, beta + frames * n, 0.0);
        for (std::size_t t = frames - 1; t-- > 0;) {
            const double* next = beta + (t + 1) * n;
            double* cur = beta + t * n;
            for (std::size_t j = 0; j < n; ++j)
                v[j] = log_b[(t + 1) * n + j] + next[j];
            const double m = *std::max_element(v, v + n);
            if (m == neg_inf) {
                std::fill(cur, cur + n, neg_inf);
                continue;
            }
            for (std::size_t j = 0; j < n; ++j)
                q[j] = exp_or_zero(v[j] - m);
            for (std::size_t i = 0; i < n; ++i) {
                double s = 0.0;
                for (std::size_t k = succ_at[i]; k < succ_at[i + 1]; ++k)
                    s += trans[i * n + succ[k]] * q[succ[k]];
                cur[i] = s > kTiny ? m + std::log(s) : exact_from(v, i);
            }
        }
    }

    // The posteriors of one sequence in log space: γ_t(i) into alpha (T × N, which first holds
    // α), Σ_t ξ_t(i, j) added into xi (N × N); returns log P(O). beta is T × N; v, q: N scratch.
    double log_posteriors(const double* log_b, std::size_t frames, double* alpha, double* beta, double* v, double* q,
                          double* xi) const {
        const double ll = forward(log_b, frames, alpha, v);
        if (ll == neg_inf) return ll;
        backward(log_b, frames, beta, v, q);
        for (std::size_t t = 0; t < frames; ++t) {
            double* at = alpha + t * n;
            const double* bt = beta + t * n;
            if (t + 1 < frames) {
                const double* b1 = log_b + (t + 1) * n;
                const double* beta1 = beta + (t + 1) * n;
                for (std::size_t i = 0; i < n; ++i) {
                    if (at[i] == neg_inf) continue;
                    for (std::size_t k = succ_at[i]; k < succ_at[i + 1]; ++k) {
                        const std::size_t j = succ[k];
                        xi[i * n + j] += exp_or_zero(at[i] + log_trans[i * n + j] + b1[j] + beta1[j] - ll);
                    }
                }
            }
            for (std::size_t i = 0; i < n; ++i)
                at[i] = exp_or_zero(at[i] + bt[i] - ll);
        }
        return ll;
    }

    // The bounds of trusted scaling: hmm_kernels.hpp.
    static constexpr double kMinScale = detail::kMinScale;
    static constexpr double kMaxScaledBeta = detail::kMaxScaledBeta;

    // One sequence in the scaled pass: its log emissions (T × N, kept), and what the pass writes —
    // the rescaled emissions b (T × N), γ in alpha (T × N), the scales (T), Σ_t ξ_t added into xi
    // (N × N) and Σ_t γ_t (its positive terms) into occupancy (N), both from 0, and log P(O).
    struct ScaledLane {
        const double* log_b = nullptr;
        double* b = nullptr;
        double* alpha = nullptr;
        double* scale = nullptr;
        double* xi = nullptr;
        double* occupancy = nullptr;
        double ll = 0.0;
        bool ok = false;
    };

    // Each frame's emissions relative to its likeliest into b, then their exponentials (the
    // kernels', over the whole sequence at once); ll gets Σ_t c_t. ok: no frame is −∞ everywhere.
    void rescale_emissions(ScaledLane& lane, std::size_t frames, const detail::DiagKernels& kernels) const {
        lane.ll = 0.0;
        lane.ok = frames > 0;
        for (std::size_t t = 0; t < frames && lane.ok; ++t) {
            const double* row = lane.log_b + t * n;
            double* bt = lane.b + t * n;
            const double c = *std::max_element(row, row + n);
            lane.ok = c != neg_inf;
            lane.ll += c;
            for (std::size_t i = 0; i < n; ++i)
                bt[i] = row[i] - c;
        }
        if (lane.ok) kernels.exp_nonpositive(lane.b, frames * n);
    }

    // The posteriors of one sequence by Rabiner's scaled recursions (1989, §V-A), for any number of
    // states, through the lists of predecessors and successors; up to 8 states the kernels'
    // scaled_group does the same over four sequences at once (hmm_kernels.hpp). Each frame's
    // emissions relative to its likeliest (rescale_emissions): exp(log b_t(i) − c_t) with
    // c_t = max_k log b_t(k), forward probabilities normalised to sum 1 per frame (the scale s_t),
    // backward ones divided by the same scales, so that γ_t(i) = α̂_t(i) β̂_t(i) and ξ_t(i, j) =
    // α̂_t(i) a_ij b̂_{t+1}(j) β̂_{t+1}(j) / s_{t+1}, and log P(O) = Σ_t (log s_t + c_t). One exponential
    // per frame and state and a logarithm every few dozen frames (of the scales' running product),
    // instead of the log lattice's seven per frame and state. The lane ends with ok false when a
    // scale falls below kMinScale or a backward value exceeds kMaxScaledBeta (the sequence is
    // near-impossible under the model, or its states separate by hundreds of nats): the caller then
    // takes the log lattice for it. beta and w are N scratch.
    void scaled_sparse(ScaledLane& lane, std::size_t frames, double* beta, double* w) const {
        double product = 1.0; // Π s_t since the last logarithm taken
        for (std::size_t t = 0; t < frames; ++t) {
            double* cur = lane.alpha + t * n;
            const double* bt = lane.b + t * n;
            if (t == 0) {
                std::copy(start.begin(), start.end(), w);
            } else {
                const double* prev = lane.alpha + (t - 1) * n;
                for (std::size_t j = 0; j < n; ++j) {
                    double a = 0.0;
                    for (std::size_t k = pred_at[j]; k < pred_at[j + 1]; ++k)
                        a += prev[pred[k]] * trans[pred[k] * n + j];
                    w[j] = a;
                }
            }
            double s = 0.0;
            for (std::size_t j = 0; j < n; ++j) {
                cur[j] = w[j] * bt[j];
                s += cur[j];
            }
            if (!(s >= kMinScale)) {
                lane.ok = false;
                return;
            }
            const double inv = 1.0 / s;
            for (std::size_t i = 0; i < n; ++i)
                cur[i] *= inv;
            lane.scale[t] = s;
            product *= s;
            if (product < 1e-50) {
                lane.ll += std::log(product);
                product = 1.0;
            }
        }
        lane.ll += std::log(product);
        std::fill(beta, beta + n, 1.0);
        for (std::size_t i = 0; i < n; ++i) {
            const double g = lane.alpha[(frames - 1) * n + i];
            if (g > 0.0) lane.occupancy[i] += g;
        }
        for (std::size_t t = frames - 1; t-- > 0;) {
            const double* b1 = lane.b + (t + 1) * n;
            const double inv = 1.0 / lane.scale[t + 1];
            double* at = lane.alpha + t * n;
            for (std::size_t j = 0; j < n; ++j)
                w[j] = b1[j] * beta[j] * inv;
            double top = 0.0;
            for (std::size_t i = 0; i < n; ++i) {
                double sum = 0.0;
                for (std::size_t k = succ_at[i]; k < succ_at[i + 1]; ++k) {
                    const std::size_t j = succ[k];
                    const double tj = trans[i * n + j] * w[j];
                    lane.xi[i * n + j] += at[i] * tj;
                    sum += tj;
                }
                beta[i] = sum;
                top = std::max(top, sum);
                const double g = at[i] * sum;
                at[i] = g;
                if (g > 0.0) lane.occupancy[i] += g;
            }
            if (!(top <= kMaxScaledBeta)) {
                lane.ok = false;
                return;
            }
        }
    }

    // One sequence's scaled pass: rescale_emissions, then scaled_sparse (lane.ok says whether it
    // can be trusted).
    void scaled_posteriors(ScaledLane& lane, std::size_t frames, const detail::DiagKernels& kernels, double* beta,
                           double* w) const {
        rescale_emissions(lane, frames, kernels);
        if (lane.ok) scaled_sparse(lane, frames, beta, w);
    }

    ViterbiPath viterbi(const double* log_b, std::size_t frames) const {
        ViterbiPath path;
        if (frames == 0) return path;
        std::vector<double> delta(frames * n);
        std::vector<std::size_t> back(frames * n, 0);
        for (std::size_t i = 0; i < n; ++i)
            delta[i] = log_start[i] + log_b[i];
        for (std::size_t t = 1; t < frames; ++t) {
            for (std::size_t j = 0; j < n; ++j) {
                double best = neg_inf;
                std::size_t arg = 0;
                for (std::size_t k = pred_at[j]; k < pred_at[j + 1]; ++k) {
                    const std::size_t i = pred[k];
                    const double c = delta[(t - 1) * n + i] + log_trans[i * n + j];
                    if (c > best) {
                        best = c;
                        arg = i;
                    }
                }
                delta[t * n + j] = best + log_b[t * n + j];
                back[t * n + j] = arg;
            }
        }
        const double* last = delta.data() + (frames - 1) * n;
        std::size_t s = 0;
        for (std::size_t i = 1; i < n; ++i)
            if (last[i] > last[s]) s = i;
        path.log_probability = last[s];
        path.states.resize(frames);
        for (std::size_t t = frames; t-- > 0;) {
            path.states[t] = s;
            s = back[t * n + s];
        }
        return path;
    }
};

void check_lattice_sizes(std::size_t start, std::size_t trans, std::size_t emission, std::size_t states) {
    if (states == 0) throw Error("HMM lattice: no states");
    if (start != states || trans != states * states || emission % states != 0)
        throw Error("HMM lattice: sizes disagree with " + std::to_string(states) + " states");
}

} // namespace

void GaussianHmm::validate() const {
    const std::size_t n = states, d = dimension;
    if (n == 0) fail("states", "an HMM needs at least one state");
    if (d == 0) fail("dimension", "an HMM needs at least one feature");
    if (start.size() != n)
        fail("start", "has " + std::to_string(start.size()) + " entries, expected " + std::to_string(n));
    if (trans.size() != n * n)
        fail("trans", "has " + std::to_string(trans.size()) + " entries, expected " + std::to_string(n * n));
    if (means.size() != n * d)
        fail("means", "has " + std::to_string(means.size()) + " entries, expected " + std::to_string(n * d));
    const std::size_t per_state = covariance == Covariance::diag ? d : d * d;
    if (vars.size() != n * per_state)
        fail("vars", "has " + std::to_string(vars.size()) + " entries, expected " + std::to_string(n * per_state));
    auto check_row = [](const double* p, std::size_t count, const std::string& where) {
        double s = 0.0;
        for (std::size_t k = 0; k < count; ++k) {
            if (!std::isfinite(p[k]) || p[k] < 0.0)
                fail(where + "[" + std::to_string(k) + "]", "is not a probability (" + num(p[k]) + ")");
            s += p[k];
        }
        if (std::abs(s - 1.0) > 1e-6) fail(where, "sums to " + num(s) + ", not 1");
    };
    check_row(start.data(), n, "start");
    for (std::size_t i = 0; i < n; ++i)
        check_row(trans.data() + i * n, n, "trans[" + std::to_string(i) + "]");
    for (std::size_t k = 0; k < means.size(); ++k)
        if (!std::isfinite(means[k]))
            fail("means[" + std::to_string(k / d) + "][" + std::to_string(k % d) + "]", "is not finite");
    if (covariance == Covariance::diag) {
        for (std::size_t k = 0; k < vars.size(); ++k)
            if (!std::isfinite(vars[k]) || !(vars[k] > 0.0))
                fail("vars[" + std::to_string(k / d) + "][" + std::to_string(k % d) + "]",
                     "is not a positive variance (" + num(vars[k]) + ")");
    } else {
        for (std::size_t i = 0; i < n; ++i) {
            const ConstMatrixView a = matrix_view(vars.data() + i * d * d, d);
            if (!a.allFinite() || a != a.transpose())
                fail("covariances[" + std::to_string(i) + "]", "is not a finite symmetric matrix");
            if (!cholesky(a)) fail("covariances[" + std::to_string(i) + "]", "is not positive definite");
        }
    }
}

Topology topology_of(const GaussianHmm& model) {
    const std::size_t n = model.states;
    for (std::size_t i = 0; i < n; ++i) {
        if (i > 0 && model.start[i] != 0.0) return Topology::ergodic;
        for (std::size_t j = 0; j < n; ++j)
            if (j != i && j != i + 1 && model.trans[i * n + j] != 0.0) return Topology::ergodic;
    }
    return Topology::left_right;
}

namespace {

// One sequence of check_data, checked in place (the single-sequence calls must not copy it); its
// values too unless `values` is false.
void check_sequence(const Sequence& q, std::size_t s, std::size_t dimension, bool values = true) {
    auto where = [s] { return "sequence " + std::to_string(s); };
    if (q.dimension != dimension)
        fail(where(), "has " + std::to_string(q.dimension) + " features, expected " + std::to_string(dimension));
    if (q.frames == 0) fail(where(), "has no frames");
    if (q.values.size() != q.frames * q.dimension)
        fail(where(), "holds " + std::to_string(q.values.size()) +
                          " values, not frames × features = " + std::to_string(q.frames * q.dimension));
    // The E-step checks every value of every sequence: a kernel first, the place only on failure.
    if (!values || detail::diag_kernels(detail::KernelSet::automatic).all_finite(q.values.data(), q.values.size())) return;
    for (std::size_t k = 0; k < q.values.size(); ++k)
        if (!std::isfinite(q.values[k]))
            fail(where() + ", frame " + std::to_string(k / dimension) + ", feature " + std::to_string(k % dimension),
                 "value is not finite (" + num(q.values[k]) + ")");
}

// check_data, the values too unless `values` is false.
void check_data(const std::vector<Sequence>& data, std::size_t dimension, bool values) {
    if (data.empty()) throw Error("HMM data: no sequences");
    for (std::size_t s = 0; s < data.size(); ++s)
        check_sequence(data[s], s, dimension, values);
}

} // namespace

void check_data(const std::vector<Sequence>& data, std::size_t dimension) { check_data(data, dimension, true); }

std::vector<std::size_t> equal_segmentation(std::size_t frames, std::size_t states) {
    std::vector<std::size_t> labels(frames);
    for (std::size_t t = 0; t < frames; ++t)
        labels[t] = t * states / frames;
    return labels;
}

GaussianHmm estimate_from_labels(const std::vector<Sequence>& data, const std::vector<std::vector<std::size_t>>& labels,
                                 std::size_t states, Topology topology, const HmmParams& params) {
    if (states == 0) throw Error("HMM: the number of states must be at least 1");
    if (data.empty()) throw Error("HMM data: no sequences");
    const std::size_t n = states, d = data[0].dimension;
    check_data(data, d);
    if (labels.size() != data.size()) throw Error("HMM labels: one label sequence per data sequence expected");
    const bool full = params.covariance == Covariance::full;
    const std::size_t per_state = full ? d * d : d;

    GaussianHmm m;
    m.states = n;
    m.dimension = d;
    m.covariance = params.covariance;
    m.start.assign(n, 0.0);
    m.trans.assign(n * n, 0.0);
    m.means.assign(n * d, 0.0);
    m.vars.assign(n * per_state, 0.0);

    std::vector<double> count(n, 0.0), all_mean(d, 0.0);
    double total = 0.0;
    for (std::size_t s = 0; s < data.size(); ++s) {
        const Sequence& q = data[s];
        if (labels[s].size() != q.frames)
            fail("sequence " + std::to_string(s),
                 "has " + std::to_string(labels[s].size()) + " labels for " + std::to_string(q.frames) + " frames");
        for (std::size_t t = 0; t < q.frames; ++t) {
            const std::size_t a = labels[s][t];
            if (a >= n) fail("sequence " + std::to_string(s) + ", frame " + std::to_string(t), "label out of range");
            if (t + 1 < q.frames) {
                const std::size_t b = labels[s][t + 1];
                if (b >= n)
                    fail("sequence " + std::to_string(s) + ", frame " + std::to_string(t + 1), "label out of range");
                if (topology == Topology::left_right && b != a && b != a + 1)
                    fail("sequence " + std::to_string(s) + ", frame " + std::to_string(t + 1),
                         "labels jump from state " + std::to_string(a) + " to " + std::to_string(b) +
                             " in a left-to-right model");
                m.trans[a * n + b] += 1.0;
            }
            count[a] += 1.0;
            total += 1.0;
            for (std::size_t k = 0; k < d; ++k) {
                m.means[a * d + k] += q.at(t, k);
                all_mean[k] += q.at(t, k);
            }
        }
        m.start[labels[s][0]] += 1.0;
    }
    for (std::size_t k = 0; k < d; ++k)
        all_mean[k] /= total;
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t k = 0; k < d; ++k)
            m.means[i * d + k] = count[i] > 0.0 ? m.means[i * d + k] / count[i] : all_mean[k];

    // Second pass: centred (co)variances, per state and of all data (for empty states).
    std::vector<double> all_var(per_state, 0.0);
    Eigen::VectorXd e(d), g(d); // x − the state's mean, x − the mean of all data
    for (std::size_t s = 0; s < data.size(); ++s) {
        const Sequence& q = data[s];
        for (std::size_t t = 0; t < q.frames; ++t) {
            const std::size_t a = labels[s][t];
            e = vector_view(q.frame(t), d) - vector_view(m.means.data() + a * d, d);
            g = vector_view(q.frame(t), d) - vector_view(all_mean.data(), d);
            if (!full) {
                vector_view(m.vars.data() + a * d, d) += e.cwiseAbs2();
                vector_view(all_var.data(), d) += g.cwiseAbs2();
            } else {
                matrix_view(m.vars.data() + a * d * d, d).noalias() += e * e.transpose();
                matrix_view(all_var.data(), d).noalias() += g * g.transpose();
            }
        }
    }
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t k = 0; k < per_state; ++k) {
            double v = count[i] > 0.0 ? m.vars[i * per_state + k] / count[i] : all_var[k] / total;
            m.vars[i * per_state + k] = v;
        }
        for (std::size_t r = 0; r < d; ++r) {
            double& v = m.vars[i * per_state + (full ? r * d + r : r)];
            v = std::max(v, params.min_var);
        }
    }

    if (topology == Topology::ergodic) {
        // Counting a segmentation only sees i→i and i→i+1; an ergodic model must not inherit those
        // zeros (Baum–Welch would keep them), so every transition gets one pseudo-count and the start
        // is uniform.
        for (double& a : m.trans)
            a += 1.0;
        std::fill(m.start.begin(), m.start.end(), 1.0);
    }
    for (std::size_t i = 0; i < n; ++i) {
        double s = 0.0;
        for (std::size_t j = 0; j < n; ++j)
            s += m.trans[i * n + j];
        if (s == 0.0) {
            m.trans[i * n + i] = 1.0;
            continue;
        }
        for (std::size_t j = 0; j < n; ++j)
            m.trans[i * n + j] /= s;
    }
    double ss = 0.0;
    for (double p : m.start)
        ss += p;
    for (double& p : m.start)
        p /= ss;
    return m;
}

GaussianHmm initialize(const std::vector<Sequence>& data, std::size_t states, Topology topology,
                       const HmmParams& params) {
    if (states == 0) throw Error("HMM: the number of states must be at least 1");
    if (data.empty()) throw Error("HMM data: no sequences");
    check_data(data, data[0].dimension);
    std::vector<std::vector<std::size_t>> labels(data.size());
    for (std::size_t s = 0; s < data.size(); ++s) {
        if (topology == Topology::left_right && data[s].frames < states)
            fail("sequence " + std::to_string(s), "has " + std::to_string(data[s].frames) + " frames, fewer than the " +
                                                      std::to_string(states) + " states of a left-to-right model");
        labels[s] = equal_segmentation(data[s].frames, states);
    }
    return estimate_from_labels(data, labels, states, topology, params);
}

double logsumexp(std::span<const double> x) {
    if (x.empty()) return neg_inf;
    const double m = *std::max_element(x.begin(), x.end());
    if (m == neg_inf) return neg_inf;
    if (m == std::numeric_limits<double>::infinity()) return m;
    double s = 0.0;
    for (double v : x)
        s += std::exp(v - m);
    return m + std::log(s);
}

void log_emissions(const GaussianHmm& model, const Sequence& sequence, std::span<double> out) {
    if (out.size() != sequence.frames * model.states) throw Error("log_emissions: output size is not frames × states");
    check_sequence(sequence, 0, model.dimension);
    EmissionCache(model).evaluate(sequence, out.data());
}

double forward_log(std::span<const double> log_start, std::span<const double> log_trans,
                   std::span<const double> log_emission, std::size_t states, std::span<double> alpha) {
    check_lattice_sizes(log_start.size(), log_trans.size(), log_emission.size(), states);
    if (alpha.size() != log_emission.size()) throw Error("forward_log: alpha is not frames × states");
    const std::size_t frames = log_emission.size() / states;
    if (frames == 0) return 0.0;
    std::vector<double> scratch(states);
    return Lattice(log_start, log_trans, states).forward(log_emission.data(), frames, alpha.data(), scratch.data());
}

void backward_log(std::span<const double> log_trans, std::span<const double> log_emission, std::size_t states,
                  std::span<double> beta) {
    std::vector<double> ls(states, 0.0);
    check_lattice_sizes(ls.size(), log_trans.size(), log_emission.size(), states);
    if (beta.size() != log_emission.size()) throw Error("backward_log: beta is not frames × states");
    const std::size_t frames = log_emission.size() / states;
    if (frames == 0) return;
    std::vector<double> v(states), q(states);
    Lattice(ls, log_trans, states).backward(log_emission.data(), frames, beta.data(), v.data(), q.data());
}

ViterbiPath viterbi_log(std::span<const double> log_start, std::span<const double> log_trans,
                        std::span<const double> log_emission, std::size_t states) {
    check_lattice_sizes(log_start.size(), log_trans.size(), log_emission.size(), states);
    return Lattice(log_start, log_trans, states).viterbi(log_emission.data(), log_emission.size() / states);
}

double log_likelihood(const GaussianHmm& model, const Sequence& sequence) {
    model.validate();
    check_sequence(sequence, 0, model.dimension);
    std::vector<double> b(sequence.frames * model.states), alpha(b.size()), scratch(model.states);
    EmissionCache(model).evaluate(sequence, b.data());
    return Lattice::of(model).forward(b.data(), sequence.frames, alpha.data(), scratch.data());
}

ViterbiPath viterbi(const GaussianHmm& model, const Sequence& sequence) {
    model.validate();
    check_sequence(sequence, 0, model.dimension);
    std::vector<double> b(sequence.frames * model.states);
    EmissionCache(model).evaluate(sequence, b.data());
    return Lattice::of(model).viterbi(b.data(), sequence.frames);
}

namespace {

// At most this many blocks of consecutive sequences: the E-step's units of work and of summation.
// The blocks depend on the number of sequences alone and their sums are added in block order, so
// the statistics are the same bits whatever the number of threads.
constexpr std::size_t kMaxBlocks = 64;
// Below this many frame × state products a second thread costs more than it saves.
constexpr std::size_t kMinParallelWork = std::size_t{1} << 16;

Statistics empty_statistics(const GaussianHmm& model) {
    const std::size_t n = model.states, d = model.dimension;
    const std::size_t per_state = model.covariance == Covariance::full ? d * d : d;
    Statistics st;
    st.states = n;
    st.dimension = d;
    st.covariance = model.covariance;
    st.start.assign(n, 0.0);
    st.trans.assign(n * n, 0.0);
    st.occupancy.assign(n, 0.0);
    st.shift = model.means;
    st.sum.assign(n * d, 0.0);
    st.sum_square.assign(n * per_state, 0.0);
    return st;
}

void add_to(std::vector<double>& total, const std::vector<double>& part) {
    for (std::size_t k = 0; k < total.size(); ++k)
        total[k] += part[k];
}

// One worker's buffers, sized for the longest sequence: nothing in the E-step's loop allocates (but
// Eigen's products, for full covariances, when D is so large that their blocks outgrow its stack
// limit). The scaled pass's arrays hold `lanes` sequences interleaved (hmm_kernels.hpp's
// ScaledGroup: value (t, i) of lane l at [(t · N + i) · lanes + l]); with one lane that is the plain
// T × N layout.
struct Workspace {
    std::size_t lanes;
    std::vector<double> log_b, b, alpha, scale; // T × N × lanes, T × lanes
    // One lane's log emissions and posteriors for the log lattice (T × N), and its scratch.
    std::vector<double> lane_log_b, lane_gamma, beta, v, q, xi, occupancy;
    // Full covariances: the whitened frames (D × T), a state's deviations x_t − shift_i (D × T), the
    // same weighted by γ_t(i), and the weights.
    std::vector<double> whitened, deviation, weighted, weight;
    // Whether some emission was not finite (a value of the data, or an overflow): the data are then
    // checked once the E-step is done.
    bool non_finite = false;

    Workspace(std::size_t n, std::size_t d, bool full, std::size_t max_frames, std::size_t group_lanes)
        : lanes(group_lanes), log_b(max_frames * n * lanes), b(log_b.size()), alpha(log_b.size()),
          scale(max_frames * lanes), lane_log_b(lanes > 1 ? max_frames * n : 0), lane_gamma(lane_log_b.size()),
          beta(max_frames * n), v(n), q(n), xi(n * n), occupancy(n), whitened(full ? d * max_frames : 0),
          deviation(whitened.size()), weighted(whitened.size()), weight(full ? max_frames : 0) {}
};

struct EStepContext {
    const EmissionCache& emission;
    const Lattice& lattice;
    const detail::DiagKernels& kernels;
    detail::EStepMethod method;
    bool pair_sequences;
};

// One sequence's statistics added into st from its posteriors: log P(O), γ_t(i) at
// gamma[t · frame_stride + i · state_stride], Σ_t ξ_t (N × N) and Σ_t γ_t (N, the positive terms),
// and, if not null, the frames outside which each state's γ is ≤ 0 (the kernels' accumulate).
void add_posteriors(const EStepContext& c, const Sequence& seq, double ll, const double* gamma,
                    std::size_t frame_stride, std::size_t state_stride, const double* xi, const double* occupancy,
                    const std::size_t* range, Workspace& w, Statistics& st) {
    const std::size_t n = st.states, d = st.dimension, frames = seq.frames;
    if (ll == neg_inf) {
        // The sequence is impossible under the model (structural zeros): it carries no
        // statistics, and the total log-likelihood says so.
        st.log_likelihood = neg_inf;
        return;
    }
    st.log_likelihood += ll;
    for (std::size_t k = 0; k < n * n; ++k)
        st.trans[k] += xi[k];
    for (std::size_t i = 0; i < n; ++i)
        st.occupancy[i] += occupancy[i];
    for (std::size_t i = 0; i < n; ++i)
        if (gamma[i * state_stride] > 0.0) st.start[i] += gamma[i * state_stride];
    if (st.covariance == Covariance::diag) {
        c.kernels.accumulate(seq.values.data(), frames, d, n, gamma, frame_stride, state_stride, range,
                             st.shift.data(), st.sum.data(), st.sum_square.data());
        return;
    }
    for (std::size_t t = 0; t < frames; ++t) {
        const double* x = seq.frame(t);
        for (std::size_t i = 0; i < n; ++i) {
            const double g = gamma[t * frame_stride + i * state_stride];
            if (!(g > 0.0)) continue;
            const double* mu = st.shift.data() + i * d;
            double* s1 = st.sum.data() + i * d;
            for (std::size_t k = 0; k < d; ++k)
                s1[k] += g * (x[k] - mu[k]);
        }
    }
    add_second_moments(seq, gamma, frame_stride, state_stride, st, w.deviation.data(), w.weighted.data(),
                       w.weight.data());
}

// One sequence's statistics from the log-space lattice over its log emissions (T × N), its
// posteriors into gamma (T × N).
void add_log_space(const EStepContext& c, const Sequence& seq, const double* log_b, double* gamma, Workspace& w,
                   Statistics& st) {
    const std::size_t n = st.states, frames = seq.frames;
    std::fill(w.xi.begin(), w.xi.end(), 0.0);
    std::fill(w.occupancy.begin(), w.occupancy.end(), 0.0);
    const double ll =
        c.lattice.log_posteriors(log_b, frames, gamma, w.beta.data(), w.v.data(), w.q.data(), w.xi.data());
    for (std::size_t t = 0; t < frames; ++t)
        for (std::size_t i = 0; i < n; ++i)
            if (gamma[t * n + i] > 0.0) w.occupancy[i] += gamma[t * n + i];
    add_posteriors(c, seq, ll, gamma, n, 1, w.xi.data(), w.occupancy.data(), nullptr, w, st);
}

// The statistics of sequences [first, last) added into st, in order. Up to 8 states, up to four
// consecutive sequences of as many frames go through the scaled pass together (the kernels'
// scaled_group; lanes no sequence fills run on what the buffers held); each is computed, and added,
// as it would be alone. A sequence whose scaling cannot be trusted goes through the log lattice.
void e_step_range(const EStepContext& c, const std::vector<Sequence>& data, std::size_t first, std::size_t last,
                  Workspace& w, Statistics& st) {
    const std::size_t n = st.states, lanes = w.lanes;
    const bool scaled = c.method == detail::EStepMethod::scaled;
    for (std::size_t s = first; s < last;) {
        const std::size_t frames = data[s].frames;
        std::size_t count = 1;
        if (c.pair_sequences)
            while (count < lanes && s + count < last && data[s + count].frames == frames)
                ++count;
        for (std::size_t l = 0; l < count; ++l) {
            bool non_finite = false;
            c.emission.evaluate(data[s + l], w.log_b.data() + l, w.whitened.data(), n * lanes, lanes, &non_finite);
            w.non_finite = w.non_finite || non_finite;
        }
        if (lanes > 1) {
            detail::ScaledGroup group;
            group.states = n;
            group.frames = frames;
            group.banded = c.lattice.banded;
            group.start = c.lattice.start.data();
            group.trans = c.lattice.trans.data();
            group.log_b = w.log_b.data();
            group.b = w.b.data();
            group.alpha = w.alpha.data();
            group.scale = w.scale.data();
            c.kernels.scaled_group(group);
            for (std::size_t l = 0; l < count; ++l) {
                const Sequence& seq = data[s + l];
                if (group.ok[l]) {
                    ++st.scaled_sequences;
                    add_posteriors(c, seq, group.ll[l], w.alpha.data() + l, n * lanes, lanes, group.xi + l * n * n,
                                   group.occupancy + l * n, group.range + 2 * l * n, w, st);
                    continue;
                }
                for (std::size_t k = 0; k < frames * n; ++k)
                    w.lane_log_b[k] = w.log_b[k * lanes + l];
                add_log_space(c, seq, w.lane_log_b.data(), w.lane_gamma.data(), w, st);
            }
        } else {
            const Sequence& seq = data[s];
            Lattice::ScaledLane lane;
            if (scaled) {
                std::fill(w.xi.begin(), w.xi.end(), 0.0);
                std::fill(w.occupancy.begin(), w.occupancy.end(), 0.0);
                lane.log_b = w.log_b.data();
                lane.b = w.b.data();
                lane.alpha = w.alpha.data();
                lane.scale = w.scale.data();
                lane.xi = w.xi.data();
                lane.occupancy = w.occupancy.data();
                c.lattice.scaled_posteriors(lane, frames, c.kernels, w.beta.data(), w.v.data());
            }
            if (lane.ok) {
                ++st.scaled_sequences;
                add_posteriors(c, seq, lane.ll, w.alpha.data(), n, 1, w.xi.data(), w.occupancy.data(), nullptr, w, st);
            } else {
                add_log_space(c, seq, w.log_b.data(), w.alpha.data(), w, st);
            }
        }
        s += count;
    }
}

std::size_t worker_count(std::size_t requested, std::size_t blocks, std::size_t work) {
    std::size_t threads = requested > 0 ? requested : std::thread::hardware_concurrency();
    if (work < kMinParallelWork) threads = 1;
    return std::clamp<std::size_t>(threads, 1, blocks);
}

// The E-step over data whose shape was checked: blocks of sequences taken by `threads` workers (the
// calling thread among them), their sums added in block order. Blocks hold whole groups of the
// scaled pass (four sequences up to 8 states), so that a group is not cut by a block's end. Unless
// values_checked, the data's values are checked (check_data) when some emission was not finite.
Statistics run_e_step(const GaussianHmm& model, const std::vector<Sequence>& data, const detail::EStepOptions& o,
                      bool values_checked) {
    const std::size_t n = model.states, d = model.dimension;
    const bool full = model.covariance == Covariance::full;
    const detail::DiagKernels& kernels = detail::diag_kernels(o.kernels);
    const EmissionCache emission(model, kernels);
    const Lattice lattice = Lattice::of(model);
    const EStepContext context{emission, lattice, kernels, o.method, o.pair_sequences};
    const std::size_t lanes =
        o.method == detail::EStepMethod::scaled && lattice.dense ? detail::kGroupLanes : std::size_t{1};
    std::size_t max_frames = 0, total_frames = 0;
    for (const Sequence& q : data) {
        max_frames = std::max(max_frames, q.frames);
        total_frames += q.frames;
    }
    const std::size_t sequences = data.size();
    const std::size_t groups = (sequences + lanes - 1) / lanes;
    const std::size_t blocks = std::min(groups, kMaxBlocks);
    auto block_start = [&](std::size_t b) { return std::min(sequences, b * groups / blocks * lanes); };
    std::vector<Statistics> parts(blocks, empty_statistics(model));
    const std::size_t threads = worker_count(o.threads, blocks, total_frames * n);
    std::vector<Workspace> spaces;
    spaces.reserve(threads);
    for (std::size_t k = 0; k < threads; ++k)
        spaces.emplace_back(n, d, full, max_frames, lanes);

    std::atomic<std::size_t> next{0};
    std::vector<std::exception_ptr> errors(threads);
    auto work = [&](std::size_t worker) {
        try {
            for (std::size_t b = next++; b < blocks; b = next++)
                e_step_range(context, data, block_start(b), block_start(b + 1), spaces[worker], parts[b]);
        } catch (...) {
            errors[worker] = std::current_exception();
            next = blocks;
        }
    };
    std::vector<std::thread> pool;
    pool.reserve(threads - 1);
    try {
        for (std::size_t k = 1; k < threads; ++k)
            pool.emplace_back(work, k);
    } catch (const std::system_error&) {
        // No more threads to be had: the ones running (and this one) take every block.
    }
    work(0);
    for (std::thread& t : pool)
        t.join();
    for (const std::exception_ptr& e : errors)
        if (e) std::rethrow_exception(e);
    if (!values_checked)
        for (const Workspace& w : spaces)
            if (w.non_finite) {
                check_data(data, d); // throws for the first value that is not finite
                break;
            }

    Statistics st = std::move(parts[0]);
    for (std::size_t b = 1; b < blocks; ++b) {
        const Statistics& p = parts[b];
        st.log_likelihood += p.log_likelihood;
        add_to(st.start, p.start);
        add_to(st.trans, p.trans);
        add_to(st.occupancy, p.occupancy);
        add_to(st.sum, p.sum);
        add_to(st.sum_square, p.sum_square);
        st.scaled_sequences += p.scaled_sequences;
    }
    return st;
}

} // namespace

Statistics e_step(const GaussianHmm& model, const std::vector<Sequence>& data) {
    return detail::e_step_with(model, data, detail::EStepOptions{});
}

Statistics e_step(const GaussianHmm& model, const std::vector<Sequence>& data, std::size_t threads) {
    detail::EStepOptions options;
    options.threads = threads;
    return detail::e_step_with(model, data, options);
}

Statistics detail::e_step_with(const GaussianHmm& model, const std::vector<Sequence>& data, EStepMethod method) {
    EStepOptions options;
    options.method = method;
    return e_step_with(model, data, options);
}

// The values of diagonal data are checked by the emission kernels as they go (a value that is not
// finite makes its frame's log-densities infinite or NaN), and in full only when one is: reading
// every value first took 7 % of a diagonal iteration.
Statistics detail::e_step_with(const GaussianHmm& model, const std::vector<Sequence>& data,
                               const EStepOptions& options) {
    model.validate();
    const bool full = model.covariance == Covariance::full;
    check_data(data, model.dimension, full);
    return run_e_step(model, data, options, full);
}

GaussianHmm m_step(const GaussianHmm& model, const Statistics& st, double min_var) {
    const std::size_t n = model.states, d = model.dimension;
    if (st.states != n || st.dimension != d || st.covariance != model.covariance)
        throw Error("m_step: statistics were collected for another model shape");
    const bool full = model.covariance == Covariance::full;
    const std::size_t per_state = full ? d * d : d;
    GaussianHmm m = model;

    double start_total = 0.0;
    for (double s : st.start)
        start_total += s;
    if (start_total > 0.0)
        for (std::size_t i = 0; i < n; ++i)
            m.start[i] = st.start[i] / start_total;

    for (std::size_t i = 0; i < n; ++i) {
        double row = 0.0;
        for (std::size_t j = 0; j < n; ++j)
            row += st.trans[i * n + j];
        if (row > 0.0)
            for (std::size_t j = 0; j < n; ++j)
                m.trans[i * n + j] = st.trans[i * n + j] / row;
    }

    for (std::size_t i = 0; i < n; ++i) {
        const double occ = st.occupancy[i];
        if (!(occ > 0.0)) continue;
        std::vector<double> mean_shift(d);
        for (std::size_t k = 0; k < d; ++k) {
            mean_shift[k] = st.sum[i * d + k] / occ;
            m.means[i * d + k] = st.shift[i * d + k] + mean_shift[k];
        }
        if (!full) {
            for (std::size_t k = 0; k < d; ++k) {
                const double v = st.sum_square[i * d + k] / occ - mean_shift[k] * mean_shift[k];
                m.vars[i * d + k] = std::max(v, min_var);
            }
        } else {
            // Σ = S₂ / occ − m mᵀ (m the mean's shift), made exactly symmetric, its variances floored.
            MatrixView c = matrix_view(m.vars.data() + i * per_state, d);
            const ConstVectorView shift(mean_shift.data(), static_cast<Eigen::Index>(d));
            c = matrix_view(st.sum_square.data() + i * per_state, d) / occ - shift * shift.transpose();
            c = (0.5 * (c + c.transpose())).eval();
            for (Eigen::Index r = 0; r < c.rows(); ++r)
                c(r, r) = std::max(c(r, r), min_var);
            if (!cholesky(c)) { // a degenerate state: keep only the (floored) variances
                const Eigen::VectorXd variances = c.diagonal();
                c = variances.asDiagonal();
            }
        }
    }
    return m;
}

bool ConvergenceMonitor::report(double log_likelihood) {
    m_history.push_back(log_likelihood);
    if (m_history.size() > m_max_iterations) return false;
    if (m_tolerance >= 0.0 && m_history.size() >= 2) {
        const double gain = m_history.back() - m_history[m_history.size() - 2];
        if (gain < m_tolerance) {
            m_converged = true;
            return false;
        }
    }
    return true;
}

FitResult fit(GaussianHmm initial, const std::vector<Sequence>& data, const FitParams& params) {
    initial.validate();
    check_data(data, initial.dimension);
    ConvergenceMonitor monitor(params.max_iterations, params.tolerance);
    FitResult result;
    result.model = std::move(initial);
    detail::EStepOptions options;
    options.threads = params.threads;
    for (;;) {
        result.model.validate(); // the data were checked above, once
        const Statistics st = run_e_step(result.model, data, options, true);
        if (params.progress) params.progress(result.iterations, st.log_likelihood);
        if (!monitor.report(st.log_likelihood)) break;
        result.model = m_step(result.model, st, params.min_var);
        ++result.iterations;
    }
    result.log_likelihood_history = monitor.history();
    result.converged = monitor.converged();
    return result;
}

} // namespace smd::laban
