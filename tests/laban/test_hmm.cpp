// Gaussian HMM (hmm.hpp, hmm_io.hpp): the thesis's worked example (§4.4.2, SMD1–SMD3, Fig. 4.21),
// forward and Viterbi against brute force over every state path, Baum–Welch properties (the
// log-likelihood never decreases, structural zeros and the variance floor hold), recovery of known
// parameters, the scaled E-step against the log-space one, bad input (full covariances that are not
// symmetric positive definite among it), the M-step of a degenerate full covariance, topology_of, and
// the smd-hmm/1 format.

#include <smd/error.hpp>
#include <smd/laban/hmm.hpp>
#include <smd/laban/hmm_io.hpp>

#include "hmm_detail.hpp"
#include "hmm_fixture.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

using namespace smd::laban;
using smd::test::error_of;

namespace {

constexpr double neg_inf = -std::numeric_limits<double>::infinity();

Sequence make_sequence(const std::vector<double>& scalars) { return Sequence{scalars.size(), 1, scalars}; }

// The three speed sequences of the thesis's worked example.
std::vector<Sequence> thesis_speeds() {
    return {make_sequence({0.01, 0.5, 1.1, 2.4, 2.5, 2.7, 2.5, 2.0, 1.2, 0.3, 0.002}),
            make_sequence({0.1, 0.4, 1.0, 1.7, 2.3, 2.8, 2.7, 2.8, 2.4, 1.5, 0.3, 0.003}),
            make_sequence({0.01, 0.8, 2.0, 2.8, 3.0, 2.7, 1.9, 0.4, 0.0001})};
}

std::vector<std::size_t> labels_of(std::size_t a, std::size_t b, std::size_t c) {
    std::vector<std::size_t> l;
    l.insert(l.end(), a, 0);
    l.insert(l.end(), b, 1);
    l.insert(l.end(), c, 2);
    return l;
}

std::vector<double> random_row(std::mt19937_64& rng, std::size_t n) { return smd::test::random_probabilities(rng, n); }

GaussianHmm random_model(std::mt19937_64& rng, std::size_t n, std::size_t d, bool left_right,
                         Covariance covariance = Covariance::diag) {
    GaussianHmm m;
    m.states = n;
    m.dimension = d;
    m.covariance = covariance;
    m.start = left_right ? std::vector<double>(n, 0.0) : random_row(rng, n);
    if (left_right) m.start[0] = 1.0;
    m.trans.assign(n * n, 0.0);
    std::uniform_real_distribution<double> u(0.1, 0.9), mean(-2.0, 2.0), var(0.3, 2.0);
    for (std::size_t i = 0; i < n; ++i) {
        if (left_right) {
            if (i + 1 < n) {
                const double stay = u(rng);
                m.trans[i * n + i] = stay;
                m.trans[i * n + i + 1] = 1.0 - stay;
            } else {
                m.trans[i * n + i] = 1.0;
            }
        } else {
            const std::vector<double> r = random_row(rng, n);
            std::copy(r.begin(), r.end(), m.trans.begin() + static_cast<std::ptrdiff_t>(i * n));
        }
    }
    for (std::size_t k = 0; k < n * d; ++k)
        m.means.push_back(mean(rng));
    if (covariance == Covariance::diag) {
        for (std::size_t k = 0; k < n * d; ++k)
            m.vars.push_back(var(rng));
    } else {
        for (std::size_t i = 0; i < n; ++i) {
            // A A^T + diag: symmetric positive definite.
            std::vector<double> a(d * d);
            for (double& v : a)
                v = mean(rng) * 0.5;
            for (std::size_t r = 0; r < d; ++r)
                for (std::size_t c = 0; c < d; ++c) {
                    double s = r == c ? var(rng) : 0.0;
                    for (std::size_t k = 0; k < d; ++k)
                        s += a[r * d + k] * a[c * d + k];
                    m.vars.push_back(s);
                }
            for (std::size_t r = 0; r < d; ++r) // exact symmetry
                for (std::size_t c = 0; c < r; ++c)
                    m.vars[i * d * d + r * d + c] = m.vars[i * d * d + c * d + r];
        }
    }
    m.validate();
    return m;
}

using smd::test::sample;

Sequence random_sequence(std::mt19937_64& rng, std::size_t frames, std::size_t d) {
    std::normal_distribution<double> z(0.0, 1.5);
    Sequence s{frames, d, {}};
    for (std::size_t k = 0; k < frames * d; ++k)
        s.values.push_back(z(rng));
    return s;
}

// log P(O, path) for one path; −inf when the path is impossible.
double path_log_probability(const GaussianHmm& m, const std::vector<double>& log_b, const std::vector<std::size_t>& p) {
    const std::size_t n = m.states;
    double lp = std::log(m.start[p[0]]) + log_b[p[0]];
    for (std::size_t t = 1; t < p.size(); ++t)
        lp += std::log(m.trans[p[t - 1] * n + p[t]]) + log_b[t * n + p[t]];
    return lp;
}

struct BruteForce {
    double log_sum = neg_inf; // log Σ_paths P(O, path)
    double log_max = neg_inf; // max_paths log P(O, path)
};

BruteForce brute_force(const GaussianHmm& m, const Sequence& s) {
    const std::size_t n = m.states, frames = s.frames;
    std::vector<double> log_b(frames * n);
    log_emissions(m, s, log_b);
    std::vector<std::size_t> path(frames, 0);
    std::vector<double> terms;
    BruteForce out;
    for (;;) {
        const double lp = path_log_probability(m, log_b, path);
        terms.push_back(lp);
        out.log_max = std::max(out.log_max, lp);
        std::size_t k = 0;
        while (k < frames && ++path[k] == n)
            path[k++] = 0;
        if (k == frames) break;
    }
    out.log_sum = logsumexp(terms);
    return out;
}

double relative(double a, double b) { return std::abs(a - b) / std::max(1.0, std::abs(b)); }

} // namespace

TEST_CASE("equal-length segmentation cuts the thesis's speeds as in its example", "[hmm]") {
    // SMD1 (11 values) 4 | 4 | 3, SMD2 (12) 4 | 4 | 4, SMD3 (9) 3 | 3 | 3.
    CHECK(equal_segmentation(11, 3) == labels_of(4, 4, 3));
    CHECK(equal_segmentation(12, 3) == labels_of(4, 4, 4));
    CHECK(equal_segmentation(9, 3) == labels_of(3, 3, 3));

    const GaussianHmm init = initialize(thesis_speeds(), 3, Topology::left_right, {});
    // First segmentation: state 1 holds 4 + 4 + 3 frames, 3 of which end at the border.
    CHECK(init.start == std::vector<double>{1.0, 0.0, 0.0});
    CHECK(init.trans[0 * 3 + 1] == Approx(3.0 / 11.0));
    CHECK(init.trans[0 * 3 + 2] == 0.0);
    CHECK(init.trans[1 * 3 + 0] == 0.0);
    CHECK(init.trans[2 * 3 + 2] == 1.0);
}

TEST_CASE("the thesis's re-segmentation gives a12 = 3/8 (worked example, §4.4.2)", "[hmm]") {
    // After re-segmentation: SMD1 3 | 5 | 3, SMD2 3 | 6 | 3, SMD3 2 | 5 | 2.
    const std::vector<std::vector<std::size_t>> labels = {labels_of(3, 5, 3), labels_of(3, 6, 3), labels_of(2, 5, 2)};
    const GaussianHmm m = estimate_from_labels(thesis_speeds(), labels, 3, Topology::left_right, {});
    // State 1: 8 frames, 3 mark the border → a12 = 3/8 = 0.375, a11 = 5/8.
    CHECK(m.trans[0 * 3 + 1] == Approx(0.375));
    CHECK(m.trans[0 * 3 + 0] == Approx(0.625));
    // State 2: 16 frames, 3 at the border (the factors 0.8125 and 0.1875 of Fig. 4.21).
    CHECK(m.trans[1 * 3 + 1] == Approx(0.8125));
    CHECK(m.trans[1 * 3 + 2] == Approx(0.1875));
    // State 3 has no exit state here (the thesis's last factor 3/8 is one, see below): it stays.
    CHECK(m.trans[2 * 3 + 2] == 1.0);
    // The normal laws of Fig. 4.20: means of each group (variances are population variances).
    CHECK(m.means[0] == Approx(0.49));
    CHECK(m.means[1] == Approx(2.45));
    CHECK(m.means[2] == Approx(0.4631375));
    CHECK(m.vars[1] == Approx(0.135).epsilon(1e-9));
}

TEST_CASE("Fig. 4.21: the path product 0.0007808 is a Viterbi (max-path) product", "[hmm]") {
    // Input speeds 0.01 1.7 2.8 0.1, start on S1. The thesis multiplies, along S1 S2 S2 S3,
    //   b1(0.01) a12 b2(1.7) a22 b2(2.8) a23 b3(0.1) a3,end
    //   = 0.5 · 0.375 · 0.16 · 0.8125 · 0.68 · 0.1875 · 0.67 · 0.375 = 0.0007808,
    // "the path with the highest probability": a Viterbi score, not the forward sum. The last
    // 0.375 is state 3's exit (3 of its 8 frames end a sequence, so a33 = 5/8 and a3,end = 3/8).
    // The figure's densities are printed rounded and are only roughly the normal laws of the groups
    // (0.5 and 0.68 match the sample standard deviation, 0.16 and 0.67 do not), so the lattice uses
    // the printed factors on the path and the groups' normal densities elsewhere.
    const std::vector<std::vector<std::size_t>> labels = {labels_of(3, 5, 3), labels_of(3, 6, 3), labels_of(2, 5, 2)};
    const GaussianHmm m = estimate_from_labels(thesis_speeds(), labels, 3, Topology::left_right, {});
    const Sequence input = make_sequence({0.01, 1.7, 2.8, 0.1});
    std::vector<double> log_b(4 * 3);
    log_emissions(m, input, log_b);
    log_b[0 * 3 + 0] = std::log(0.5);
    log_b[1 * 3 + 1] = std::log(0.16);
    log_b[2 * 3 + 1] = std::log(0.68);
    log_b[3 * 3 + 2] = std::log(0.67);

    const double a11 = 0.625, a12 = 0.375, a22 = 0.8125, a23 = 0.1875, a33 = 0.625, a3_end = 0.375;
    const std::vector<double> log_start = {0.0, neg_inf, neg_inf};
    const std::vector<double> log_trans = {std::log(a11), std::log(a12), neg_inf,       //
                                           neg_inf,       std::log(a22), std::log(a23), //
                                           neg_inf,       neg_inf,       std::log(a33)};
    // Only S3 may end the input (its exit): the other states' last frame is impossible.
    std::vector<double> ended = log_b;
    ended[3 * 3 + 0] = ended[3 * 3 + 1] = neg_inf;
    const ViterbiPath best = viterbi_log(log_start, log_trans, ended, 3);
    CHECK(best.states == std::vector<std::size_t>{0, 1, 1, 2});
    CHECK(std::exp(best.log_probability + std::log(a3_end)) == Approx(0.0007808).epsilon(1e-4));
    CHECK(0.5 * 0.375 * 0.16 * 0.8125 * 0.68 * 0.1875 * 0.67 * 0.375 == Approx(0.000780838).epsilon(1e-6));

    // The forward algorithm sums every path, so it is larger than the best one.
    std::vector<double> alpha(ended.size());
    CHECK(forward_log(log_start, log_trans, ended, 3, alpha) > best.log_probability);
}

TEST_CASE("logsumexp is safe with −inf", "[hmm]") {
    CHECK(logsumexp(std::vector<double>{}) == neg_inf);
    CHECK(logsumexp(std::vector<double>{neg_inf, neg_inf}) == neg_inf);
    CHECK(logsumexp(std::vector<double>{neg_inf, 0.0}) == 0.0);
    CHECK(logsumexp(std::vector<double>{-1000.0, -1000.0}) == Approx(-1000.0 + std::log(2.0)));
    CHECK(logsumexp(std::vector<double>{700.0, 700.0}) == Approx(700.0 + std::log(2.0)));
}

TEST_CASE("forward log-likelihood and Viterbi equal brute force over every state path", "[hmm]") {
    std::mt19937_64 rng(5);
    for (int trial = 0; trial < 60; ++trial) {
        const std::size_t n = 2 + static_cast<std::size_t>(trial % 2), d = 1 + static_cast<std::size_t>(trial % 3 == 0);
        const std::size_t frames = 1 + static_cast<std::size_t>(trial % 6);
        const bool left_right = trial % 4 == 1;
        const Covariance cov = trial % 5 == 2 && d > 1 ? Covariance::full : Covariance::diag;
        const GaussianHmm m = random_model(rng, n, d, left_right, cov);
        const Sequence s = random_sequence(rng, frames, d);
        const BruteForce bf = brute_force(m, s);
        INFO("trial " << trial << ", N " << n << ", D " << d << ", T " << frames);
        CHECK(relative(log_likelihood(m, s), bf.log_sum) < 1e-12);
        const ViterbiPath vp = viterbi(m, s);
        CHECK(relative(vp.log_probability, bf.log_max) < 1e-12);
        std::vector<double> log_b(frames * n);
        log_emissions(m, s, log_b);
        CHECK(relative(path_log_probability(m, log_b, vp.states), bf.log_max) < 1e-12);
        // Backward agrees with forward: log Σ_i π_i b_i(o_0) β_0(i) = log P(O).
        std::vector<double> beta(frames * n), terms(n), log_trans(n * n);
        for (std::size_t k = 0; k < n * n; ++k)
            log_trans[k] = std::log(m.trans[k]);
        backward_log(log_trans, log_b, n, beta);
        for (std::size_t i = 0; i < n; ++i)
            terms[i] = std::log(m.start[i]) + log_b[i] + beta[i];
        CHECK(relative(logsumexp(terms), bf.log_sum) < 1e-12);
    }
}

// States whose emissions differ by thousands of nats: a frame's maximum can lie > 745 above every
// predecessor of some state, where a sum factorised by that one maximum underflows to 0. The
// lattice must still give every state its finite log-probability (the naive N² logsumexp's).
// Three left-to-right states at 0, 10 and 20 with variance 0.01: 5000 nats apart.
GaussianHmm sharp_model() {
    GaussianHmm m;
    m.states = 3;
    m.dimension = 1;
    m.start = {1.0, 0.0, 0.0};
    m.trans = {0.9, 0.1, 0.0, 0.0, 0.9, 0.1, 0.0, 0.0, 1.0};
    m.means = {0.0, 10.0, 20.0};
    m.vars = {0.01, 0.01, 0.01};
    return m;
}

TEST_CASE("forward and backward stay exact when a state's terms underflow the frame's maximum", "[hmm]") {
    const GaussianHmm m = sharp_model();
    std::vector<double> x;
    for (int t = 0; t < 6; ++t)
        x.push_back(0.0);
    for (int t = 0; t < 6; ++t)
        x.push_back(10.0);
    for (int t = 0; t < 6; ++t)
        x.push_back(20.0);
    const Sequence s = make_sequence(x);
    const std::size_t n = 3, frames = x.size();
    std::vector<double> log_b(frames * n), log_trans(n * n), log_start(n), alpha(frames * n), beta(frames * n);
    log_emissions(m, s, log_b);
    for (std::size_t k = 0; k < n * n; ++k)
        log_trans[k] = std::log(m.trans[k]);
    for (std::size_t i = 0; i < n; ++i)
        log_start[i] = std::log(m.start[i]);
    const double ll = forward_log(log_start, log_trans, log_b, n, alpha);
    backward_log(log_trans, log_b, n, beta);
    // The naive recursions.
    std::vector<double> a(frames * n), b(frames * n, 0.0), terms(n);
    for (std::size_t i = 0; i < n; ++i)
        a[i] = log_start[i] + log_b[i];
    for (std::size_t t = 1; t < frames; ++t)
        for (std::size_t j = 0; j < n; ++j) {
            for (std::size_t i = 0; i < n; ++i)
                terms[i] = a[(t - 1) * n + i] + log_trans[i * n + j];
            a[t * n + j] = logsumexp(terms) + log_b[t * n + j];
        }
    for (std::size_t t = frames - 1; t-- > 0;)
        for (std::size_t i = 0; i < n; ++i) {
            for (std::size_t j = 0; j < n; ++j)
                terms[j] = log_trans[i * n + j] + log_b[(t + 1) * n + j] + b[(t + 1) * n + j];
            b[t * n + i] = logsumexp(terms);
        }
    std::size_t underflowing = 0;
    for (std::size_t t = 1; t < frames; ++t) {
        const double top = std::max({a[t * n], a[t * n + 1], a[t * n + 2]});
        for (std::size_t j = 0; j < n; ++j) {
            INFO("frame " << t << ", state " << j);
            if (a[t * n + j] == neg_inf) {
                CHECK(alpha[t * n + j] == neg_inf);
                continue;
            }
            underflowing += a[t * n + j] - log_b[t * n + j] < top - 800.0;
            CHECK(std::isfinite(alpha[t * n + j]));
            CHECK(relative(alpha[t * n + j], a[t * n + j]) < 1e-12);
        }
        for (std::size_t i = 0; i < n; ++i)
            if (std::isfinite(b[t * n + i])) CHECK(relative(beta[t * n + i], b[t * n + i]) < 1e-12);
    }
    CHECK(underflowing > 0); // the case is the one that needs the recomputation
    CHECK(relative(ll, logsumexp(std::span<const double>(a.data() + (frames - 1) * n, n))) < 1e-12);
    // Baum–Welch from here stays a valid model.
    FitParams fp;
    fp.max_iterations = 3;
    CHECK_NOTHROW(fit(m, {s}, fp).model.validate());
}

// Every statistic of the scaled E-step (e_step) against the log-space lattice's: relative 1e-9, or
// both below 1e-290 (one path's underflow is the other's subnormal).
void check_same_statistics(const Statistics& a, const Statistics& b) { smd::test::check_close(a, b, 1e-9); }

TEST_CASE("the scaled E-step gives the log-space statistics, and hands over what it cannot scale", "[hmm]") {
    using smd::laban::detail::e_step_with;
    using smd::laban::detail::EStepMethod;
    std::mt19937_64 rng(29);
    for (int trial = 0; trial < 24; ++trial) {
        const bool left_right = trial % 2 == 0;
        const Covariance cov = trial % 3 == 2 ? Covariance::full : Covariance::diag;
        const std::size_t n = 2 + static_cast<std::size_t>(trial % 5), d = 1 + static_cast<std::size_t>(trial % 4);
        const GaussianHmm m = random_model(rng, n, d, left_right, cov);
        std::vector<Sequence> data;
        for (int k = 0; k < 6; ++k)
            data.push_back(k % 2 == 0 && cov == Covariance::diag // sample() draws diagonal models
                               ? sample(m, 30 + 17 * static_cast<std::size_t>(k), rng)
                               : random_sequence(rng, 25 + static_cast<std::size_t>(k), d));
        INFO("trial " << trial << ": " << n << " states, " << d << " features");
        const Statistics scaled = e_step(m, data);
        CHECK(scaled.scaled_sequences == data.size());
        check_same_statistics(scaled, e_step_with(m, data, EStepMethod::log_space));
    }
    // States 5000 nats apart. Within reach of each other the scaled pass still serves (the states it
    // drops are e^-5000 behind); a jump from state 0's values to state 2's, which the left-to-right
    // chain cannot make in one frame, leaves the frame no mass at that scale: the log lattice takes it.
    const GaussianHmm sharp = sharp_model();
    std::vector<double> steps, jump;
    for (int t = 0; t < 18; ++t)
        steps.push_back(10.0 * (t / 6));
    for (int t = 0; t < 12; ++t)
        jump.push_back(t < 6 ? 0.0 : 20.0);
    const std::vector<Sequence> data = {make_sequence(steps), make_sequence(jump)};
    const Statistics scaled = e_step(sharp, data);
    CHECK(scaled.scaled_sequences == 1);
    check_same_statistics(scaled, e_step_with(sharp, data, EStepMethod::log_space));
    CHECK(std::isfinite(scaled.log_likelihood));
    CHECK(scaled.trans[1 * 3 + 2] > 0.5); // the jump's sequence did reach state 2, through state 1
}

TEST_CASE("Baum–Welch never decreases the log-likelihood and keeps zeros, floor and topology", "[hmm]") {
    std::mt19937_64 rng(11);
    for (int trial = 0; trial < 8; ++trial) {
        const bool left_right = trial % 2 == 0;
        const Covariance cov = trial % 4 == 3 ? Covariance::full : Covariance::diag;
        const std::size_t n = 3 + static_cast<std::size_t>(trial % 3), d = 2;
        std::vector<Sequence> data;
        for (int k = 0; k < 12; ++k)
            data.push_back(random_sequence(rng, 20 + static_cast<std::size_t>(k), d));
        // A constant feature in one sequence's middle: zero variance there, to be floored.
        for (std::size_t t = 0; t < data[0].frames; ++t)
            data[0].values[t * d + 1] = 0.25;
        HmmParams hp;
        hp.covariance = cov;
        const GaussianHmm init = initialize(data, n, left_right ? Topology::left_right : Topology::ergodic, hp);
        FitParams fp;
        fp.max_iterations = 25;
        fp.tolerance = -1.0;
        fp.min_var = 1e-3;
        const FitResult r = fit(init, data, fp);
        INFO("trial " << trial);
        CHECK(r.iterations == 25);
        REQUIRE(r.log_likelihood_history.size() == 26);
        for (std::size_t k = 1; k < r.log_likelihood_history.size(); ++k) {
            const double prev = r.log_likelihood_history[k - 1], cur = r.log_likelihood_history[k];
            CHECK(cur >= prev - 1e-9 * std::abs(prev));
        }
        CHECK_NOTHROW(r.model.validate());
        for (std::size_t k = 0; k < init.trans.size(); ++k)
            if (init.trans[k] == 0.0) CHECK(r.model.trans[k] == 0.0);
        for (std::size_t k = 0; k < init.start.size(); ++k)
            if (init.start[k] == 0.0) CHECK(r.model.start[k] == 0.0);
        if (left_right)
            for (std::size_t i = 0; i < n; ++i)
                for (std::size_t j = 0; j < n; ++j)
                    if (j != i && j != i + 1) CHECK(r.model.trans[i * n + j] == 0.0);
        CHECK(topology_of(init) == (left_right ? Topology::left_right : Topology::ergodic));
        CHECK(topology_of(r.model) == topology_of(init));
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t k = 0; k < d; ++k) {
                const double v =
                    cov == Covariance::diag ? r.model.vars[i * d + k] : r.model.vars[i * d * d + k * d + k];
                CHECK(std::isfinite(v));
                CHECK(v >= fp.min_var);
            }
    }
}

TEST_CASE("a constant feature is floored, never NaN", "[hmm]") {
    std::vector<Sequence> data(3, Sequence{10, 1, std::vector<double>(10, 2.0)});
    const GaussianHmm init = initialize(data, 2, Topology::left_right, {});
    CHECK(init.vars == std::vector<double>{1e-6, 1e-6});
    FitParams fp;
    fp.max_iterations = 5;
    const FitResult r = fit(init, data, fp);
    for (const double v : r.model.vars)
        CHECK(v == 1e-6);
    for (const double h : r.log_likelihood_history)
        CHECK(std::isfinite(h));
}

TEST_CASE("a model sampled from known parameters is recovered", "[hmm]") {
    std::mt19937_64 rng(3);
    GaussianHmm truth;
    truth.states = 3;
    truth.dimension = 2;
    truth.start = {1.0, 0.0, 0.0};
    truth.trans = {0.9, 0.1, 0.0, 0.0, 0.85, 0.15, 0.0, 0.0, 1.0};
    truth.means = {0.0, 1.0, 3.0, -1.0, -2.0, 2.0};
    truth.vars = {0.3, 0.2, 0.4, 0.5, 0.25, 0.3};
    std::vector<Sequence> data;
    for (int k = 0; k < 300; ++k)
        data.push_back(sample(truth, 40, rng));
    const GaussianHmm init = initialize(data, 3, Topology::left_right, {});
    FitParams fp;
    fp.max_iterations = 200;
    fp.tolerance = 1e-6;
    const FitResult r = fit(init, data, fp);
    CHECK(r.converged);
    for (std::size_t k = 0; k < truth.means.size(); ++k) {
        CHECK(r.model.means[k] == Approx(truth.means[k]).margin(0.1));
        CHECK(r.model.vars[k] == Approx(truth.vars[k]).margin(0.08));
    }
    for (std::size_t k = 0; k < truth.trans.size(); ++k)
        CHECK(r.model.trans[k] == Approx(truth.trans[k]).margin(0.03));
    // The fitted model explains the data at least as well as the truth (it is the MLE).
    double ll_truth = 0.0;
    for (const Sequence& s : data)
        ll_truth += log_likelihood(truth, s);
    CHECK(r.log_likelihood_history.back() >= ll_truth);
}

TEST_CASE("bad HMM input is reported with its place", "[hmm]") {
    std::vector<Sequence> data = {make_sequence({1, 2, 3, 4}), make_sequence({1, 2, 3})};
    CHECK_THAT(error_of([&] { initialize(data, 4, Topology::left_right, {}); }),
               Catch::Contains("sequence 1") && Catch::Contains("3 frames, fewer than the 4 states"));
    CHECK_NOTHROW(initialize(data, 4, Topology::ergodic, {}));
    data[1].values[2] = std::nan("");
    CHECK_THAT(error_of([&] { initialize(data, 2, Topology::left_right, {}); }),
               Catch::Contains("sequence 1, frame 2, feature 0") && Catch::Contains("not finite"));
    data[1] = Sequence{2, 2, {1, 2, 3, 4}};
    CHECK_THAT(error_of([&] { initialize(data, 2, Topology::left_right, {}); }),
               Catch::Contains("sequence 1") && Catch::Contains("2 features, expected 1"));
    const GaussianHmm m = initialize({make_sequence({1, 2, 3, 4})}, 2, Topology::left_right, {});
    CHECK_THAT(error_of([&] { log_likelihood(m, Sequence{1, 2, {1, 2}}); }), Catch::Contains("2 features, expected 1"));
    CHECK_THAT(error_of([&] { fit(m, {Sequence{0, 1, {}}}, {}); }), Catch::Contains("no frames"));
    GaussianHmm bad = m;
    bad.trans[0] = 0.7;
    CHECK_THAT(error_of([&] { bad.validate(); }), Catch::Contains("trans[0]") && Catch::Contains("sums to"));
    bad = m;
    bad.vars[1] = 0.0;
    CHECK_THAT(error_of([&] { bad.validate(); }), Catch::Contains("vars[1][0]"));
}

TEST_CASE("full covariances must be symmetric positive definite, and a degenerate M-step keeps the variances",
          "[hmm]") {
    GaussianHmm m;
    m.states = 1;
    m.dimension = 2;
    m.covariance = Covariance::full;
    m.start = {1.0};
    m.trans = {1.0};
    m.means = {0.0, 0.0};
    m.vars = {2.0, 0.5, 0.5, 1.0};
    CHECK_NOTHROW(m.validate());
    GaussianHmm bad = m;
    bad.vars[1] = 0.25;
    CHECK_THAT(error_of([&] { bad.validate(); }),
               Catch::Contains("covariances[0]") && Catch::Contains("not a finite symmetric matrix"));
    bad.vars = {1.0, 2.0, 2.0, 1.0}; // eigenvalues 3 and −1
    CHECK_THAT(error_of([&] { bad.validate(); }),
               Catch::Contains("covariances[0]") && Catch::Contains("not positive definite"));
    std::vector<double> out(1);
    CHECK_THAT(error_of([&] {
                   log_emissions(bad, Sequence{1, 2, {0.0, 0.0}}, out);
               }),
               Catch::Contains("state 0") && Catch::Contains("not positive definite"));

    // Statistics whose covariance is [[1, 1], [1, 1]] (two features that always move together):
    // singular, so the new state keeps only its variances.
    Statistics st;
    st.states = 1;
    st.dimension = 2;
    st.covariance = Covariance::full;
    st.start = {1.0};
    st.trans = {1.0};
    st.occupancy = {4.0};
    st.shift = {1.0, -1.0};
    st.sum = {0.0, 0.0};
    st.sum_square = {4.0, 4.0, 4.0, 4.0};
    const GaussianHmm next = m_step(m, st, 1e-6);
    CHECK(next.means == std::vector<double>{1.0, -1.0});
    CHECK(next.vars == std::vector<double>{1.0, 0.0, 0.0, 1.0});
    st.sum_square = {8.0, 2.0, 2.0, 4.0};
    CHECK(m_step(m, st, 1e-6).vars == std::vector<double>{2.0, 0.5, 0.5, 1.0});
}

TEST_CASE("topology_of tells a left-to-right model by its zeros", "[hmm]") {
    GaussianHmm m;
    m.states = 3;
    m.start = {1.0, 0.0, 0.0};
    m.trans = {0.5, 0.5, 0.0, 0.0, 0.5, 0.5, 0.0, 0.0, 1.0};
    CHECK(topology_of(m) == Topology::left_right);
    m.start = {0.9, 0.1, 0.0};
    CHECK(topology_of(m) == Topology::ergodic);
    m.start = {1.0, 0.0, 0.0};
    m.trans[2] = 0.1; // 0 → 2 skips a state
    CHECK(topology_of(m) == Topology::ergodic);
    m.trans[2] = 0.0;
    m.trans[3] = 0.1; // 1 → 0 goes back
    CHECK(topology_of(m) == Topology::ergodic);
}

TEST_CASE("smd-hmm/1 and HMM data round-trip and name the bad member", "[hmm]") {
    std::mt19937_64 rng(2);
    for (const Covariance cov : {Covariance::diag, Covariance::full}) {
        const GaussianHmm m = random_model(rng, 3, 2, true, cov);
        const std::string text = format_hmm(m, {-10.5, -9.25});
        CHECK_THAT(text, Catch::Contains("\"log_likelihood_history\""));
        const GaussianHmm back = parse_hmm(text, "m.json");
        CHECK(back.states == 3);
        CHECK(back.dimension == 2);
        CHECK(back.covariance == cov);
        CHECK(back.start == m.start);
        CHECK(back.trans == m.trans);
        CHECK(back.means == m.means);
        CHECK(back.vars == m.vars);
    }
    const std::string good = R"({"format": "smd-hmm/1", "covariance": "diag", "start": [1, 0],
        "trans": [[0.5, 0.5], [0, 1]], "means": [[0, 1], [2, 3]], "vars": [[1, 1], [1, 1]]})";
    CHECK(parse_hmm(good, "m.json").vars == std::vector<double>{1, 1, 1, 1});
    auto fails = [](const std::string& text) { return error_of([&] { parse_hmm(text, "m.json"); }); };
    std::string t = good;
    CHECK_THAT(fails(t.replace(t.find("smd-hmm/1"), 9, "smd-hmm/2")),
               Catch::Contains("m.json") && Catch::Contains("format"));
    t = good;
    CHECK_THAT(fails(t.replace(t.find("[[1, 1], [1, 1]]"), 16, "[[1, 1], [1, -1]]")),
               Catch::Contains("m.json") && Catch::Contains("vars[1][1]"));
    t = good;
    CHECK_THAT(fails(t.replace(t.find("[0, 1]]"), 7, "[0, 1, 2]]")), Catch::Contains("trans[1]"));
    CHECK_THAT(fails("{\"format\": \"smd-hmm/1\"}"), Catch::Contains("covariance") && Catch::Contains("missing"));
    CHECK_THAT(fails("{"), Catch::Contains("m.json: line 1") && Catch::Contains("syntax error"));

    const std::vector<Sequence> data = {Sequence{2, 2, {1, 2, 3, 4}}, Sequence{1, 2, {5, 6}}};
    const std::vector<Sequence> read = parse_sequences(format_sequences(data), "d.json");
    REQUIRE(read.size() == 2);
    CHECK(read[0].values == data[0].values);
    CHECK(read[1].frames == 1);
    CHECK_THAT(error_of([] { parse_sequences(R"({"sequences": [[[1, 2]], [[1]]]})", "d.json"); }),
               Catch::Contains("d.json") && Catch::Contains("sequences[1][0]") && Catch::Contains("expected 2"));
    CHECK_THAT(error_of([] { parse_sequences(R"({"sequences": [[[1, "x"]]]})", "d.json"); }),
               Catch::Contains("sequences[0][0][1]"));
}

namespace {

// The error that reading `text` throws, or a failed check when there is none.
smd::Location located_error(const std::function<void()>& read, std::string& message) {
    try {
        read();
    } catch (const smd::Error& e) {
        message = e.what();
        return e.location();
    }
    FAIL("no error");
    return {};
}

} // namespace

TEST_CASE("bad smd-hmm/1 files are errors at their file, line and column", "[hmm]") {
    const std::string good = "{\"format\": \"smd-hmm/1\", \"covariance\": \"diag\",\n"
                             "  \"start\": [1, 0],\n"
                             "  \"trans\": [[0.5, 0.5], [0, 1]],\n"
                             "  \"means\": [[0, 1], [2, 3]],\n"
                             "  \"vars\": [[1, 1], [1, 1]]}\n";
    REQUIRE_NOTHROW(parse_hmm(good, "m.json"));
    auto with = [&](const std::string& from, const std::string& to) {
        std::string text = good;
        const std::size_t at = text.find(from);
        REQUIRE(at != std::string::npos);
        return text.replace(at, from.size(), to);
    };
    struct Case {
        std::string text;
        std::size_t line, column;
        std::string message; // the end of what()
    };
    const Case cases[] = {
        // A number beyond double: refused by the lexer, where it is.
        {with("[2, 3]", "[2, 1e999]"), 4, 25, "non-finite number '1e999'"},
        // A wrong type, at the value.
        {with("[1, 1]]}", "[1, \"1\"]]}"), 5, 24, "vars[1][1]: expected a number"},
        // Out of range: validate() names the row, located at it.
        {with("[[0.5, 0.5]", "[[0.5, 0.75]"), 3, 13, "trans[0]: sums to 1.25, not 1"},
        {with("[[1, 1], [1, 1]]", "[[1, 1], [1, -1]]"), 5, 24, "vars[1][1]: is not a positive variance (-1)"},
        // A missing member, at the object that lacks it.
        {with(",\n  \"vars\": [[1, 1], [1, 1]]", ""), 1, 1, "vars: missing member"},
        // Truncated: at the end of the text.
        {good.substr(0, good.find("[0, 1]]")), 3, 25, "syntax error: unexpected end of text"},
    };
    for (const Case& c : cases) {
        std::string message;
        const smd::Location at = located_error([&] { parse_hmm(c.text, "m.json"); }, message);
        INFO(message);
        CHECK(at.file == "m.json");
        CHECK(at.line == c.line);
        CHECK(at.column == c.column);
        CHECK_THAT(message, Catch::EndsWith(c.message));
    }
    // Nesting 100000 deep ends at the reading layer's depth limit, not in a stack overflow.
    std::string message;
    const smd::Location deep = located_error([&] { parse_hmm(std::string(100000, '['), "deep.json"); }, message);
    CHECK(deep.file == "deep.json");
    CHECK(deep.line == 1);
    CHECK(deep.column == 129);
    CHECK_THAT(message, Catch::Contains("nesting deeper than 128 levels"));
}

TEST_CASE("bad HMM data is an error at its file, line and column", "[hmm]") {
    const std::string good = "{\"sequences\": [\n"
                             "  [[1, 2], [3, 4], [5, 6]],\n"
                             "  [[7, 8], [9, 10]]]}\n";
    const std::vector<Sequence> read = parse_sequences(good, "d.json");
    REQUIRE(read.size() == 2);
    CHECK(read[0].frames == 3);
    CHECK(read[0].dimension == 2);
    CHECK(read[0].values == std::vector<double>{1, 2, 3, 4, 5, 6});
    CHECK(read[1].values == std::vector<double>{7, 8, 9, 10});
    // Other members (what smd-laban features writes around the sequences) are skipped.
    CHECK(parse_sequences(R"({"names": ["a", "b"], "sequences": [[[1, 2]]], "take": {"x": [[]]}})", "d.json")
              .at(0)
              .values == std::vector<double>{1, 2});
    auto with = [&](const std::string& from, const std::string& to) {
        std::string text = good;
        const std::size_t at = text.find(from);
        REQUIRE(at != std::string::npos);
        return text.replace(at, from.size(), to);
    };
    struct Case {
        std::string text;
        std::size_t line, column;
        std::string message;
    };
    const Case cases[] = {
        {with("[9, 10]", "[9, 1e999]"), 3, 16, "non-finite number '1e999'"},
        {with("[1, 2]", "[1e999, 2]"), 2, 5, "non-finite number '1e999'"},
        {with("[5, 6]", "[5, true]"), 2, 24, "sequences[0][2][1]: expected a number, got a boolean"},
        {with("[1, 2]", "[1, \"2\"]"), 2, 8, "sequences[0][0][1]: expected a number, got a string"},
        {with("[9, 10]", "[9]"), 3, 12, "sequences[1][1]: has 1 entries, expected 2"},
        {with("[9, 10]", "9"), 3, 12, "sequences[1][1]: expected an array of features, got a number"},
        {with("[[7, 8], [9, 10]]", "[]"), 3, 3, "sequences[1]: expected a non-empty array of frames"},
        {good.substr(0, good.find("[9, 10]") + 3), 3, 15, "syntax error: unexpected end of text inside an array"},
        {"[[[1]]]", 1, 1, "HMM data is a JSON object with a \"sequences\" member, got an array"},
        {"{\"data\": []}", 1, 1, "sequences: missing member"},
        {"{\"sequences\": [[[1]]]} x", 1, 24, "syntax error: unexpected text after the JSON value"},
    };
    for (const Case& c : cases) {
        std::string message;
        const smd::Location at = located_error([&] { parse_sequences(c.text, "d.json"); }, message);
        INFO(message);
        CHECK(at.file == "d.json");
        CHECK(at.line == c.line);
        CHECK(at.column == c.column);
        CHECK_THAT(message, Catch::EndsWith(c.message));
    }
    // Deep nesting, in the data and in a member that is skipped: located errors, no stack overflow.
    const std::string deep(100000, '[');
    std::string message;
    smd::Location at = located_error([&] { parse_sequences("{\"sequences\": " + deep, "d.json"); }, message);
    CHECK(at.line == 1);
    CHECK(at.column == 18);
    CHECK_THAT(message, Catch::EndsWith("sequences[0][0][0]: expected a number, got an array"));
    at = located_error([&] { parse_sequences("{\"x\": " + deep, "d.json"); }, message);
    CHECK(at.file == "d.json");
    CHECK(at.line == 1);
    CHECK(at.column == 7 + 127);
    CHECK_THAT(message, Catch::Contains("nesting deeper than 128 levels"));
}
