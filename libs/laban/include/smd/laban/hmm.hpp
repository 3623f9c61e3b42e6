#pragma once
// Gaussian hidden Markov models (thesis §4.4.2): one parameter representation, initialisation by
// equal-length segmentation, log-space forward / backward / Viterbi, and Baum–Welch over many
// sequences as init → e_step → m_step → ConvergenceMonitor (DESIGN §6.5).

#include <cstddef>
#include <functional>
#include <limits>
#include <span>
#include <vector>

namespace smd::laban {

// One observation sequence: frames × dimension values, row-major (frame t, feature d at
// values[t * dimension + d]).
struct Sequence {
    std::size_t frames = 0;
    std::size_t dimension = 0;
    std::vector<double> values;

    const double* frame(std::size_t t) const { return values.data() + t * dimension; }
    double at(std::size_t t, std::size_t d) const { return values[t * dimension + d]; }
};

enum class Covariance { diag, full };
enum class Topology { left_right, ergodic };

// Probabilities (not logs) are stored; logs are taken where they are needed.
struct GaussianHmm {
    std::size_t states = 0;
    std::size_t dimension = 0;
    Covariance covariance = Covariance::diag;
    std::vector<double> start; // N
    std::vector<double> trans; // N × N, row-major: trans[i * N + j] = P(j at t+1 | i at t)
    std::vector<double> means; // N × D
    std::vector<double> vars;  // N × D (diag) or N × D × D covariances (full), row-major per state

    // Throws smd::Error when sizes disagree, a probability is negative or not finite, a row of
    // start/trans does not sum to 1 (1e-6), a variance is not positive or a covariance is not
    // symmetric positive definite.
    void validate() const;
};

// The topology a model's parameters have: left_right when only state 0 has a start probability and
// every transition goes i → i or i → i + 1, ergodic otherwise.
Topology topology_of(const GaussianHmm& model);

struct HmmParams {
    Covariance covariance = Covariance::diag;
    double min_var = 1e-6; // variance floor (diagonal terms of full covariances)
};

// The frame → state labels of cutting `frames` frames into `states` equal parts: frame t goes to
// floor(t · N / T) (an 11-frame sequence in 3 states is cut 4 | 4 | 3, as in the thesis's example).
std::vector<std::size_t> equal_segmentation(std::size_t frames, std::size_t states);

// Maximum-likelihood parameters of a labelled segmentation: means and variances of each state's
// frames (floored at min_var), transitions counted from consecutive labels (a left-to-right model
// only keeps i→i and i→i+1), start from the first labels (state 0 for left-to-right). A state that
// receives no frame takes the mean and variance of all data; a row with no outgoing count stays on
// its state.
GaussianHmm estimate_from_labels(const std::vector<Sequence>& data, const std::vector<std::vector<std::size_t>>& labels,
                                 std::size_t states, Topology topology, const HmmParams& params);

// estimate_from_labels over equal_segmentation of every sequence. Throws smd::Error (sequence
// index, frame, feature) for no data, a dimension mismatch, a non-finite value, or a sequence
// shorter than the number of states (left-to-right).
GaussianHmm initialize(const std::vector<Sequence>& data, std::size_t states, Topology topology,
                       const HmmParams& params);

// log(Σ exp(x)); −inf when every x is −inf (or x is empty), never NaN for −inf inputs.
double logsumexp(std::span<const double> x);

// log N(x_t | state i) for every frame and state: out[t * N + i], out.size() == T × N.
void log_emissions(const GaussianHmm& model, const Sequence& sequence, std::span<double> out);

// Lattice algorithms on precomputed log emissions (T × N, row-major), log start (N) and log
// transitions (N × N). alpha/beta are T × N. They return log P(observations).
double forward_log(std::span<const double> log_start, std::span<const double> log_trans,
                   std::span<const double> log_emission, std::size_t states, std::span<double> alpha);
void backward_log(std::span<const double> log_trans, std::span<const double> log_emission, std::size_t states,
                  std::span<double> beta);

struct ViterbiPath {
    std::vector<std::size_t> states;                                   // one per frame
    double log_probability = -std::numeric_limits<double>::infinity(); // log P(observations, path)
};
ViterbiPath viterbi_log(std::span<const double> log_start, std::span<const double> log_trans,
                        std::span<const double> log_emission, std::size_t states);

// Whole-model conveniences (the sequence is checked against the model; smd::Error otherwise).
double log_likelihood(const GaussianHmm& model, const Sequence& sequence);
ViterbiPath viterbi(const GaussianHmm& model, const Sequence& sequence);

// Expected sufficient statistics of one E-step over many sequences. Emission sums are taken
// around the current means (shifted sums), which keeps variances accurate when |mean| ≫ std.
struct Statistics {
    std::size_t states = 0, dimension = 0;
    Covariance covariance = Covariance::diag;
    double log_likelihood = 0.0;    // Σ over sequences of log P(sequence | model)
    std::vector<double> start;      // N: Σ γ_0(i)
    std::vector<double> trans;      // N × N: Σ ξ_t(i, j)
    std::vector<double> occupancy;  // N: Σ γ_t(i)
    std::vector<double> shift;      // N × D: the means the sums below are centred on
    std::vector<double> sum;        // N × D: Σ γ_t(i) (x_t − shift_i)
    std::vector<double> sum_square; // N × D: Σ γ_t(i) (x_t − shift_i)² (diag) or N × D × D products (full)
    // How many sequences the scaled recursions served; the others (near-impossible under the model:
    // a frame no forward mass reaches, or a backward value past 1e250, as when the data jump between
    // states hundreds of nats apart faster than the transitions allow) went through the log-space
    // lattice.
    std::size_t scaled_sequences = 0;
};

// Posteriors by Rabiner's scaled recursions over emissions rescaled per frame, one exponential per
// frame and state; a frame whose likeliest emission the forward mass cannot reach is rescaled by
// its likeliest reachable term, and a sequence whose scaling would still lose precision is
// recomputed in log space (DESIGN §6.5), so the statistics are the log-space ones to rounding
// either way. Diagonal emissions and sums run on AVX2 + FMA kernels when the processor has them.
// Sequences are split into at most 64 blocks, fixed by their number, which `threads` workers take
// in turn (0: std::thread::hardware_concurrency(); one for small data); the blocks' sums are added
// in block order, so the statistics do not depend on the number of threads, to the bit.
Statistics e_step(const GaussianHmm& model, const std::vector<Sequence>& data);
Statistics e_step(const GaussianHmm& model, const std::vector<Sequence>& data, std::size_t threads);
// New parameters from the statistics: structural zeros of start and trans stay zero (they collect
// no mass), variances are floored at min_var; a state with no occupancy keeps its emission and a
// row with no outgoing mass keeps its transitions.
GaussianHmm m_step(const GaussianHmm& model, const Statistics& statistics, double min_var);

// Stops after max_iterations, or when the log-likelihood gains less than tolerance (a negative
// tolerance runs every iteration).
class ConvergenceMonitor {
public:
    ConvergenceMonitor(std::size_t max_iterations, double tolerance)
        : m_max_iterations(max_iterations), m_tolerance(tolerance) {}
    // Records the log-likelihood of the current parameters; false when training should stop.
    bool report(double log_likelihood);
    const std::vector<double>& history() const { return m_history; }
    bool converged() const { return m_converged; }

private:
    std::size_t m_max_iterations;
    double m_tolerance;
    std::vector<double> m_history;
    bool m_converged = false;
};

struct FitParams {
    std::size_t max_iterations = 100;
    double tolerance = 1e-4; // on the total log-likelihood; negative: run every iteration
    double min_var = 1e-6;
    std::size_t threads = 0; // the E-step's (e_step); 0: std::thread::hardware_concurrency()
    // Called after each E-step with (updates so far, total log-likelihood of the current model).
    std::function<void(std::size_t, double)> progress;
};

struct FitResult {
    GaussianHmm model;
    // history[k]: total log-likelihood of the data under the parameters after k updates (the
    // E-step of iteration k); the last entry is the returned model's.
    std::vector<double> log_likelihood_history;
    std::size_t iterations = 0; // M-steps performed
    bool converged = false;
};

// Baum–Welch from `initial` (trained exactly from those parameters). Throws smd::Error for bad
// data (sequence index, frame, feature) before any work.
FitResult fit(GaussianHmm initial, const std::vector<Sequence>& data, const FitParams& params);

// Checks that every sequence fits the model (dimension, at least one frame, finite values);
// smd::Error naming sequence, frame and feature otherwise.
void check_data(const std::vector<Sequence>& data, std::size_t dimension);

} // namespace smd::laban
