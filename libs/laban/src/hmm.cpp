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
// moments. The diagonal path (the classifiers', timed by bench_hmm) is plain loops.

#include <smd/laban/hmm.hpp>

#include <smd/error.hpp>

#include "messages.hpp"

#include "hmm_detail.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>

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

// Per-state constants of the emission densities, computed once per model.
struct EmissionCache {
    std::size_t states = 0, dimension = 0;
    Covariance covariance = Covariance::diag;
    std::vector<double> means;            // N × D
    std::vector<double> inv_var;          // N × D (diag)
    std::vector<Cholesky> factors;        // N (full)
    std::vector<double> constant;         // N: −½ (D log 2π + log det Σ)
    mutable std::vector<double> whitened; // D × T scratch (full)

    explicit EmissionCache(const GaussianHmm& m)
        : states(m.states), dimension(m.dimension), covariance(m.covariance), means(m.means), constant(m.states) {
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

    // Scratch for sequences of up to `frames` frames, so that evaluate does not allocate for them.
    void reserve(std::size_t frames) const {
        if (covariance == Covariance::full && whitened.size() < dimension * frames) whitened.resize(dimension * frames);
    }

    // out[t * N + i] for t in [0, T).
    void evaluate(const Sequence& s, double* out) const {
        if (covariance == Covariance::full) {
            evaluate_full(s, out);
            return;
        }
        const std::size_t n = states, d = dimension;
        for (std::size_t t = 0; t < s.frames; ++t) {
            const double* x = s.frame(t);
            for (std::size_t i = 0; i < n; ++i) {
                const double* mu = means.data() + i * d;
                const double* iv = inv_var.data() + i * d;
                double q = 0.0;
                for (std::size_t k = 0; k < d; ++k) {
                    const double e = x[k] - mu[k];
                    q += e * e * iv[k];
                }
                out[t * n + i] = constant[i] - 0.5 * q;
            }
        }
    }

    // (x − μ)ᵀ Σ⁻¹ (x − μ) = ‖z‖² with L z = x − μ: one triangular solve per state over all the
    // sequence's frames. Out of line, like add_second_moments and for its reason.
    [[gnu::noinline]] void evaluate_full(const Sequence& s, double* out) const {
        const std::size_t n = states, d = dimension;
        reserve(s.frames);
        Eigen::Map<Eigen::MatrixXd> z(whitened.data(), static_cast<Eigen::Index>(d),
                                      static_cast<Eigen::Index>(s.frames));
        for (std::size_t i = 0; i < n; ++i) {
            z = frames_of(s).colwise() - vector_view(means.data() + i * d, d);
            factors[i].matrixL().solveInPlace(z);
            for (std::size_t t = 0; t < s.frames; ++t)
                out[t * n + i] = constant[i] - 0.5 * z.col(static_cast<Eigen::Index>(t)).squaredNorm();
        }
    }
};

// Σ_t γ_t(i) (x_t − shift_i)(x_t − shift_i)ᵀ = Δ W Δᵀ (Δ: D × T deviations, W = diag(γ_t(i)), a frame
// with γ_t(i) ≤ 0 weighing 0) added into each state's D × D sums, one product per state. gamma is
// T × N; deviation and weighted hold D × T, weight T. Out of line: inlined into e_step_with, Eigen's
// products take the compiler's inlining budget for it, the scaled recursions are no longer inlined
// there, and the diagonal iteration (bench_hmm) is 3–7 % slower.
[[gnu::noinline]] void add_second_moments(const Sequence& seq, const double* gamma, Statistics& st, double* deviation,
                                          double* weighted, double* weight) {
    const std::size_t n = st.states, d = st.dimension, frames = seq.frames;
    const auto rows = static_cast<Eigen::Index>(d), cols = static_cast<Eigen::Index>(frames);
    Eigen::Map<Eigen::MatrixXd> dev(deviation, rows, cols), wdev(weighted, rows, cols);
    const ConstVectorView w(weight, cols);
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t t = 0; t < frames; ++t) {
            const double g = gamma[t * n + i];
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

    Lattice(std::span<const double> start_log, std::span<const double> trans_log, std::size_t states)
        : n(states), log_start(start_log.begin(), start_log.end()), start(states), trans(states * states),
          log_trans(trans_log.begin(), trans_log.end()) {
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

    // Below this a frame's probability mass, relative to its likeliest emission, leaves too few
    // significant digits in the scaled pass; above kMaxScaledBeta a backward value could multiply
    // a forward value that has lost its precision to underflow (or overflow itself).
    static constexpr double kMinScale = 1e-250;
    static constexpr double kMaxScaledBeta = 1e250;

    // The same posteriors by Rabiner's scaled recursions (1989, §V-A): each frame's emissions
    // relative to its likeliest, exp(log b_t(i) − max_k log b_t(k)), forward probabilities
    // normalised to sum 1 per frame (the scale s_t), backward ones divided by the same scales, so
    // that γ_t(i) = α̂_t(i) β̂_t(i) and ξ_t(i, j) = α̂_t(i) a_ij b̂_{t+1}(j) β̂_{t+1}(j) / s_{t+1}, and
    // log P(O) = Σ_t (log s_t + max_k log b_t(k)). One exponential per frame and state and one
    // logarithm per frame, instead of the log lattice's seven per frame and state. log_b is
    // overwritten, and xi is added to. Returns false (xi then holds partial sums) when a scale falls below kMinScale or
    // a backward value exceeds kMaxScaledBeta (the sequence is near-impossible under the model, or its states separate
    // by hundreds of nats): the caller then takes the log lattice.
    bool scaled_posteriors(double* log_b, std::size_t frames, double* alpha, double* scale, double* beta, double* w,
                           double* xi, double& ll) const {
        if (frames == 0) return false;
        double log_p = 0.0;
        for (std::size_t t = 0; t < frames; ++t) {
            double* b = log_b + t * n;
            const double c = *std::max_element(b, b + n);
            if (c == neg_inf) return false;
            log_p += c;
            for (std::size_t i = 0; i < n; ++i)
                b[i] = exp_or_zero(b[i] - c);
        }
        const double* pb = log_b;
        for (std::size_t t = 0; t < frames; ++t) {
            double* cur = alpha + t * n;
            const double* bt = pb + t * n;
            if (t == 0) {
                for (std::size_t i = 0; i < n; ++i)
                    cur[i] = start[i] * bt[i];
            } else {
                const double* prev = alpha + (t - 1) * n;
                for (std::size_t j = 0; j < n; ++j) {
                    double a = 0.0;
                    for (std::size_t k = pred_at[j]; k < pred_at[j + 1]; ++k)
                        a += prev[pred[k]] * trans[pred[k] * n + j];
                    cur[j] = a * bt[j];
                }
            }
            double s = 0.0;
            for (std::size_t i = 0; i < n; ++i)
                s += cur[i];
            if (!(s >= kMinScale)) return false;
            const double inv = 1.0 / s;
            for (std::size_t i = 0; i < n; ++i)
                cur[i] *= inv;
            scale[t] = s;
            log_p += std::log(s);
        }
        // Backward, from β̂_{T−1} = 1: w = b̂_{t+1} β̂_{t+1} / s_{t+1}, β̂_t(i) = Σ_j a_ij w_j; ξ_t needs α̂_t
        // and w, then α̂_t becomes γ_t.
        std::fill(beta, beta + n, 1.0);
        for (std::size_t i = 0; i < n; ++i)
            alpha[(frames - 1) * n + i] *= beta[i];
        for (std::size_t t = frames - 1; t-- > 0;) {
            const double* b1 = pb + (t + 1) * n;
            const double inv = 1.0 / scale[t + 1];
            for (std::size_t j = 0; j < n; ++j)
                w[j] = b1[j] * beta[j] * inv;
            double top = 0.0;
            double* at = alpha + t * n;
            for (std::size_t i = 0; i < n; ++i) {
                double sum = 0.0;
                for (std::size_t k = succ_at[i]; k < succ_at[i + 1]; ++k) {
                    const std::size_t j = succ[k];
                    const double term = trans[i * n + j] * w[j];
                    xi[i * n + j] += at[i] * term;
                    sum += term;
                }
                beta[i] = sum;
                top = std::max(top, sum);
            }
            if (!(top <= kMaxScaledBeta)) return false;
            for (std::size_t i = 0; i < n; ++i)
                at[i] *= beta[i];
        }
        ll = log_p;
        return true;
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

// One sequence of check_data, checked in place (the single-sequence calls must not copy it).
void check_sequence(const Sequence& q, std::size_t s, std::size_t dimension) {
    const std::string where = "sequence " + std::to_string(s);
    if (q.dimension != dimension)
        fail(where, "has " + std::to_string(q.dimension) + " features, expected " + std::to_string(dimension));
    if (q.frames == 0) fail(where, "has no frames");
    if (q.values.size() != q.frames * q.dimension)
        fail(where, "holds " + std::to_string(q.values.size()) +
                        " values, not frames × features = " + std::to_string(q.frames * q.dimension));
    for (std::size_t k = 0; k < q.values.size(); ++k)
        if (!std::isfinite(q.values[k]))
            fail(where + ", frame " + std::to_string(k / dimension) + ", feature " + std::to_string(k % dimension),
                 "value is not finite (" + num(q.values[k]) + ")");
}

} // namespace

void check_data(const std::vector<Sequence>& data, std::size_t dimension) {
    if (data.empty()) throw Error("HMM data: no sequences");
    for (std::size_t s = 0; s < data.size(); ++s)
        check_sequence(data[s], s, dimension);
}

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

Statistics e_step(const GaussianHmm& model, const std::vector<Sequence>& data) {
    return detail::e_step_with(model, data, detail::EStepMethod::scaled);
}

Statistics detail::e_step_with(const GaussianHmm& model, const std::vector<Sequence>& data, EStepMethod method) {
    model.validate();
    check_data(data, model.dimension);
    const std::size_t n = model.states, d = model.dimension;
    const bool full = model.covariance == Covariance::full;
    const std::size_t per_state = full ? d * d : d;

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

    const EmissionCache emission(model);
    const Lattice lattice = Lattice::of(model);
    std::size_t max_frames = 0;
    for (const Sequence& q : data)
        max_frames = std::max(max_frames, q.frames);
    // Buffers sized once for the longest sequence; nothing below allocates or throws (but Eigen's
    // products, for full covariances, when D is so large that their blocks outgrow its stack limit).
    emission.reserve(max_frames);
    std::vector<double> b(max_frames * n), alpha(b.size()), beta(b.size()), scale(max_frames), v(n), q(n), diff(d),
        xi(n * n);
    // Full covariances: a state's deviations x_t − shift_i (D × T), the same weighted by γ_t(i), and
    // the weights.
    std::vector<double> deviation(full ? d * max_frames : 0), weighted(deviation.size()), weight(full ? max_frames : 0);

    for (const Sequence& seq : data) {
        const std::size_t frames = seq.frames;
        emission.evaluate(seq, b.data());
        // γ replaces α in `alpha`, ξ is summed into `xi`, both by the scaled pass or, when its
        // scaling cannot be trusted for this sequence, by the log-space lattice.
        std::fill(xi.begin(), xi.end(), 0.0);
        double ll = 0.0;
        if (method == EStepMethod::scaled && lattice.scaled_posteriors(b.data(), frames, alpha.data(), scale.data(),
                                                                       v.data(), q.data(), xi.data(), ll)) {
            ++st.scaled_sequences;
        } else {
            if (method == EStepMethod::scaled) { // the scaled pass overwrote b and began xi
                emission.evaluate(seq, b.data());
                std::fill(xi.begin(), xi.end(), 0.0);
            }
            ll = lattice.log_posteriors(b.data(), frames, alpha.data(), beta.data(), v.data(), q.data(), xi.data());
        }
        if (ll == neg_inf) {
            // The sequence is impossible under the model (structural zeros): it carries no
            // statistics, and the total log-likelihood says so.
            st.log_likelihood = neg_inf;
            continue;
        }
        st.log_likelihood += ll;
        for (std::size_t k = 0; k < n * n; ++k)
            st.trans[k] += xi[k];
        for (std::size_t t = 0; t < frames; ++t) {
            const double* x = seq.frame(t);
            const double* gt = alpha.data() + t * n;
            for (std::size_t i = 0; i < n; ++i) {
                const double g = gt[i];
                if (!(g > 0.0)) continue;
                if (t == 0) st.start[i] += g;
                st.occupancy[i] += g;
                const double* mu = st.shift.data() + i * d;
                double* s1 = st.sum.data() + i * d;
                for (std::size_t k = 0; k < d; ++k) {
                    diff[k] = x[k] - mu[k];
                    s1[k] += g * diff[k];
                }
                if (!full) {
                    double* s2 = st.sum_square.data() + i * d;
                    for (std::size_t k = 0; k < d; ++k)
                        s2[k] += g * diff[k] * diff[k];
                }
            }
        }
        if (full) add_second_moments(seq, alpha.data(), st, deviation.data(), weighted.data(), weight.data());
    }
    return st;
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
    for (;;) {
        const Statistics st = e_step(result.model, data);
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
