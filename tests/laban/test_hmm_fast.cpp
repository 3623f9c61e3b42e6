// The fast E-step (hmm.hpp, hmm_kernels.hpp): its statistics against a plain log-space reference
// built here from forward_log / backward_log (γ and ξ as exponentials of α + β − log P, summed
// naively), on random models with close, far-apart and sharply separated states and on sequences
// the model makes near-impossible; the AVX2 kernels against the portable ones (exponential,
// emissions, weighted sums, the whole E-step); and the statistics and fits the same bits whatever
// the number of threads, and whether sequences share the scaled pass four at a time.

#include <smd/laban/hmm.hpp>

#include "hmm_detail.hpp"
#include "hmm_kernels.hpp"
#include "hmm_fixture.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

using namespace smd::laban;
using smd::laban::detail::EStepOptions;
using smd::laban::detail::KernelSet;

namespace {

// A random diagonal model; `spread` scales the means (far-apart states) and `sharpness` divides the
// variances (states thousands of nats apart).
GaussianHmm random_model(std::mt19937_64& rng, std::size_t n, std::size_t d, bool left_right, double spread,
                         double sharpness) {
    GaussianHmm m;
    m.states = n;
    m.dimension = d;
    m.start.assign(n, 0.0);
    m.trans.assign(n * n, 0.0);
    std::uniform_real_distribution<double> u(0.1, 0.9), mean(-2.0, 2.0), var(0.3, 2.0);
    if (left_right) {
        m.start[0] = 1.0;
        for (std::size_t i = 0; i < n; ++i) {
            const double stay = i + 1 < n ? u(rng) : 1.0;
            m.trans[i * n + i] = stay;
            if (i + 1 < n) m.trans[i * n + i + 1] = 1.0 - stay;
        }
    } else {
        m.start = smd::test::random_probabilities(rng, n);
        for (std::size_t i = 0; i < n; ++i) {
            const std::vector<double> row = smd::test::random_probabilities(rng, n);
            std::copy(row.begin(), row.end(), m.trans.begin() + static_cast<std::ptrdiff_t>(i * n));
        }
    }
    m.means.reserve(n * d);
    m.vars.reserve(n * d);
    for (std::size_t k = 0; k < n * d; ++k)
        m.means.push_back(spread * mean(rng));
    for (std::size_t k = 0; k < n * d; ++k)
        m.vars.push_back(var(rng) / sharpness);
    m.validate();
    return m;
}

using smd::test::sample;

// Frames far from every state (near-impossible under the model), or jumping across a
// left-to-right chain faster than it can move.
Sequence outlandish(const GaussianHmm& m, std::size_t frames, std::mt19937_64& rng, bool jump) {
    Sequence s{frames, m.dimension, {}};
    s.values.reserve(frames * m.dimension);
    std::normal_distribution<double> z(0.0, 1.0);
    for (std::size_t t = 0; t < frames; ++t) {
        const std::size_t state = jump ? (t < frames / 2 ? 0 : m.states - 1) : 0;
        for (std::size_t k = 0; k < m.dimension; ++k)
            s.values.push_back(jump ? m.means[state * m.dimension + k] + 0.1 * z(rng) : 40.0 + 5.0 * z(rng));
    }
    return s;
}

// The statistics of one E-step the plain way: per sequence log α and log β by the log lattice,
// γ_t(i) = exp(α_t(i) + β_t(i) − log P), ξ_t(i, j) = exp(α_t(i) + log a_ij + log b_{t+1}(j) +
// β_{t+1}(j) − log P), and every sum frame by frame. largest_log: the largest |log P| of a sequence,
// which bounds how well any log-space computation can know γ (its arguments' rounding).
Statistics reference_statistics(const GaussianHmm& m, const std::vector<Sequence>& data, double& largest_log) {
    largest_log = 0.0;
    const std::size_t n = m.states, d = m.dimension;
    Statistics st;
    st.states = n;
    st.dimension = d;
    st.start.assign(n, 0.0);
    st.trans.assign(n * n, 0.0);
    st.occupancy.assign(n, 0.0);
    st.shift = m.means;
    st.sum.assign(n * d, 0.0);
    st.sum_square.assign(n * d, 0.0);
    std::vector<double> log_start(n), log_trans(n * n);
    for (std::size_t i = 0; i < n; ++i)
        log_start[i] = std::log(m.start[i]);
    for (std::size_t k = 0; k < n * n; ++k)
        log_trans[k] = std::log(m.trans[k]);
    for (const Sequence& s : data) {
        const std::size_t frames = s.frames;
        std::vector<double> log_b(frames * n), alpha(frames * n), beta(frames * n);
        log_emissions(m, s, log_b);
        const double ll = forward_log(log_start, log_trans, log_b, n, alpha);
        backward_log(log_trans, log_b, n, beta);
        st.log_likelihood += ll;
        if (ll == -std::numeric_limits<double>::infinity()) continue;
        largest_log = std::max(largest_log, std::abs(ll));
        for (std::size_t t = 0; t < frames; ++t) {
            for (std::size_t i = 0; i < n; ++i) {
                const double g = std::exp(alpha[t * n + i] + beta[t * n + i] - ll);
                if (t == 0) st.start[i] += g;
                st.occupancy[i] += g;
                for (std::size_t k = 0; k < d; ++k) {
                    const double e = s.at(t, k) - m.means[i * d + k];
                    st.sum[i * d + k] += g * e;
                    st.sum_square[i * d + k] += g * e * e;
                }
                if (t + 1 == frames) continue;
                for (std::size_t j = 0; j < n; ++j)
                    st.trans[i * n + j] += std::exp(alpha[t * n + i] + log_trans[i * n + j] + log_b[(t + 1) * n + j] +
                                                    beta[(t + 1) * n + j] - ll);
            }
        }
    }
    return st;
}

// Relative `tolerance`, or both below 1e-290 (one computation's underflow is the other's subnormal).
using smd::test::check_close;

bool same_bits(double x, double y) { return std::bit_cast<std::uint64_t>(x) == std::bit_cast<std::uint64_t>(y); }

bool same_bits(const std::vector<double>& x, const std::vector<double>& y) {
    return x.size() == y.size() && std::equal(x.begin(), x.end(), y.begin(), [](double a, double b) {
               return same_bits(a, b);
           });
}

bool same_bits(const Statistics& a, const Statistics& b) {
    return same_bits(a.log_likelihood, b.log_likelihood) && same_bits(a.start, b.start) &&
           same_bits(a.trans, b.trans) && same_bits(a.occupancy, b.occupancy) && same_bits(a.sum, b.sum) &&
           same_bits(a.sum_square, b.sum_square) && a.scaled_sequences == b.scaled_sequences;
}

Statistics e_step_on(const GaussianHmm& m, const std::vector<Sequence>& data, KernelSet kernels, std::size_t threads) {
    EStepOptions options;
    options.kernels = kernels;
    options.threads = threads;
    return detail::e_step_with(m, data, options);
}

} // namespace

TEST_CASE("the fast E-step equals a plain log-space reference, far-apart states and near-impossible data included",
          "[hmm][hmm-fast]") {
    std::mt19937_64 rng(41);
    struct Case {
        double spread, sharpness;
    };
    // Close states, far-apart means, and states thousands of nats apart.
    const std::vector<Case> cases = {{1.0, 1.0}, {10.0, 1.0}, {3.0, 200.0}};
    std::size_t fell_back = 0, trials = 0;
    for (const Case& c : cases) {
        for (int trial = 0; trial < 8; ++trial) {
            const bool left_right = trial % 2 == 0;
            const std::size_t n = 2 + static_cast<std::size_t>(trial % 5) + (trial == 7 ? 6 : 0); // 12: the lists
            const std::size_t d = 1 + static_cast<std::size_t>(3 * trial % 19);
            const GaussianHmm m = random_model(rng, n, d, left_right, c.spread, c.sharpness);
            std::vector<Sequence> data;
            for (std::size_t k = 0; k < 5; ++k)
                data.push_back(sample(m, 40 + 23 * k, rng));
            data.push_back(outlandish(m, 30, rng, false));
            if (left_right && n > 2) data.push_back(outlandish(m, 30, rng, true));
            INFO("spread " << c.spread << ", sharpness " << c.sharpness << ", trial " << trial << ": " << n
                           << " states, " << d << " features");
            double largest_log = 0.0;
            const Statistics reference = reference_statistics(m, data, largest_log);
            // 1e-9, or what the rounding of log-probabilities of that size leaves of γ in any log-space
            // computation (a far-off sequence under sharp states has |log P| ~ 1e7).
            const double tolerance = std::max(1e-9, 64 * std::numeric_limits<double>::epsilon() * largest_log);
            const Statistics log_space = detail::e_step_with(m, data, detail::EStepMethod::log_space);
            for (KernelSet kernels : {KernelSet::automatic, KernelSet::baseline}) {
                const Statistics fast = e_step_on(m, data, kernels, 1);
                INFO("kernels " << detail::diag_kernels(kernels).name << ", scaled " << fast.scaled_sequences << " of "
                                << data.size() << ", tolerance " << tolerance);
                check_close(fast, reference, tolerance);
                // Against the library's own log lattice (the same for the sequences it falls back on).
                INFO("against the log lattice");
                check_close(fast, log_space, tolerance);
                if (kernels == KernelSet::automatic) fell_back += data.size() - fast.scaled_sequences;
            }
            ++trials;
        }
    }
    // The near-impossible sequences are why the log lattice is kept; most of the sampled ones scale.
    CHECK(fell_back > 0);
    CHECK(fell_back < trials * 3);
}

TEST_CASE("the AVX2 kernels give the portable kernels' numbers", "[hmm][hmm-fast]") {
    using detail::diag_kernels;
    const detail::DiagKernels& fast = diag_kernels(KernelSet::avx2);
    const detail::DiagKernels& plain = diag_kernels(KernelSet::baseline);
    if (!detail::avx2_available()) {
        WARN("SKIP: this processor has no AVX2 + FMA; the portable kernels serve both");
        CHECK(&fast == &plain);
        return;
    }
    CHECK(&fast == &diag_kernels(KernelSet::automatic));
    std::mt19937_64 rng(3);

    // exp over [−760, 0]: subnormal results, the cut to 0 below −745.2, and −∞.
    std::vector<double> x;
    x.reserve(20006);
    std::uniform_real_distribution<double> arg(-760.0, 0.0);
    for (int k = 0; k < 20003; ++k)
        x.push_back(k < 3 ? -0.0 - k : arg(rng));
    x.push_back(-std::numeric_limits<double>::infinity());
    x.push_back(-708.5);
    x.push_back(-745.1);
    std::vector<double> a = x, b = x;
    fast.exp_nonpositive(a.data(), a.size());
    plain.exp_nonpositive(b.data(), b.size());
    double worst = 0.0;
    for (std::size_t k = 0; k < x.size(); ++k) {
        INFO("exp(" << x[k] << "): " << a[k] << " vs " << b[k]);
        if (b[k] >= std::numeric_limits<double>::min()) {
            worst = std::max(worst, std::abs(a[k] - b[k]) / b[k]);
        } else {
            // Subnormal: within a few units of the smallest subnormal.
            CHECK(std::abs(a[k] - b[k]) <= 4 * std::numeric_limits<double>::denorm_min());
        }
    }
    CHECK(worst < 1e-15);
    CHECK(a[x.size() - 3] == 0.0);

    // Emissions and weighted sums for every tail length of the vectors.
    for (std::size_t d = 1; d <= 37; ++d) {
        const std::size_t n = 1 + d % 7, frames = 33;
        INFO(d << " features, " << n << " states");
        std::normal_distribution<double> z(0.0, 3.0);
        std::uniform_real_distribution<double> pos(0.1, 2.0), g(-0.2, 1.0);
        std::vector<double> values(frames * d), mean(n * d), inv_var(n * d), constant(n), gamma(frames * n);
        for (double& v : values)
            v = z(rng);
        for (double& v : mean)
            v = z(rng);
        for (double& v : inv_var)
            v = pos(rng);
        for (double& v : constant)
            v = z(rng);
        for (double& v : gamma)
            v = std::max(0.0, g(rng)); // zero weights among them
        std::vector<double> la(frames * n), lb(frames * n);
        bool bad_a = true, bad_b = true;
        fast.emissions(values.data(), frames, d, n, mean.data(), inv_var.data(), constant.data(), la.data(), n, 1,
                       &bad_a);
        plain.emissions(values.data(), frames, d, n, mean.data(), inv_var.data(), constant.data(), lb.data(), n, 1,
                        &bad_b);
        CHECK(!bad_a);
        CHECK(!bad_b);
        for (std::size_t k = 0; k < la.size(); ++k)
            CHECK(std::abs(la[k] - lb[k]) <= 1e-13 * std::max(1.0, std::abs(lb[k])));
        // Interleaved by lane (the scaled pass's layout): lane 2 of 4, the same values.
        std::vector<double> lanes(frames * n * 4, -1.0);
        fast.emissions(values.data(), frames, d, n, mean.data(), inv_var.data(), constant.data(), lanes.data() + 2,
                       4 * n, 4, nullptr);
        for (std::size_t k = 0; k < la.size(); ++k) {
            CHECK(lanes[4 * k + 2] == la[k]);
            CHECK(lanes[4 * k] == -1.0);
        }
        std::vector<double> s1a(n * d, 1.0), s2a(n * d, 2.0), s1b = s1a, s2b = s2a;
        fast.accumulate(values.data(), frames, d, n, gamma.data(), n, 1, nullptr, mean.data(), s1a.data(),
                        s2a.data());
        plain.accumulate(values.data(), frames, d, n, gamma.data(), n, 1, nullptr, mean.data(), s1b.data(),
                         s2b.data());
        for (std::size_t k = 0; k < s1a.size(); ++k) {
            CHECK(std::abs(s1a[k] - s1b[k]) <= 1e-12 * std::max(1.0, std::abs(s1b[k])));
            CHECK(std::abs(s2a[k] - s2b[k]) <= 1e-13 * std::abs(s2b[k]));
        }
        // The weights interleaved (lane 1 of 3): the same sums, to the bit.
        std::vector<double> spread(frames * n * 3, 5.0);
        for (std::size_t k = 0; k < gamma.size(); ++k)
            spread[3 * k + 1] = gamma[k];
        std::vector<double> s1c(n * d, 1.0), s2c(n * d, 2.0);
        fast.accumulate(values.data(), frames, d, n, spread.data() + 1, 3 * n, 3, nullptr, mean.data(), s1c.data(),
                        s2c.data());
        CHECK(s1c == s1a);
        CHECK(s2c == s2a);
        // Given the frames outside which the weights are 0 (here: the whole sequence, and ranges of
        // states whose weights were zeroed outside them): the same sums, to the bit.
        std::vector<double> cut = gamma;
        std::vector<std::size_t> range(2 * n);
        for (std::size_t i = 0; i < n; ++i) {
            range[2 * i] = std::min(frames, i + 2);
            range[2 * i + 1] = std::max(range[2 * i], frames - i);
            for (std::size_t t = 0; t < frames; ++t)
                if (t < range[2 * i] || t >= range[2 * i + 1]) cut[t * n + i] = 0.0;
        }
        for (const detail::DiagKernels* set : {&fast, &plain}) {
            std::vector<double> s1d(n * d, 1.0), s2d(n * d, 2.0), s1e = s1d, s2e = s2d;
            set->accumulate(values.data(), frames, d, n, cut.data(), n, 1, nullptr, mean.data(), s1d.data(),
                            s2d.data());
            set->accumulate(values.data(), frames, d, n, cut.data(), n, 1, range.data(), mean.data(), s1e.data(),
                            s2e.data());
            CHECK(s1d == s1e);
            CHECK(s2d == s2e);
        }
        CHECK(fast.all_finite(values.data(), values.size()));
        values[d / 2] = std::numeric_limits<double>::quiet_NaN();
        CHECK(!fast.all_finite(values.data(), values.size()));
        for (const detail::DiagKernels* set : {&fast, &plain}) {
            bool bad = false;
            set->emissions(values.data(), frames, d, n, mean.data(), inv_var.data(), constant.data(), la.data(), n, 1,
                           &bad);
            CHECK(bad);
        }
        values[d / 2] = -std::numeric_limits<double>::infinity();
        CHECK(!fast.all_finite(values.data(), values.size()));
        CHECK(!plain.all_finite(values.data(), values.size()));
        for (const detail::DiagKernels* set : {&fast, &plain}) {
            bool bad = false;
            set->emissions(values.data(), frames, d, n, mean.data(), inv_var.data(), constant.data(), la.data(), n, 1,
                           &bad);
            CHECK(bad);
        }
    }
}

TEST_CASE("the E-step's statistics and a fit are the same bits whatever the number of threads", "[hmm][hmm-fast]") {
    std::mt19937_64 rng(17);
    const GaussianHmm m = random_model(rng, 6, 16, true, 2.0, 1.0);
    std::vector<Sequence> data;
    for (std::size_t k = 0; k < 70; ++k) // 70 sequences: 64 blocks of 1 or 2, enough work for threads
        data.push_back(k == 9 ? outlandish(m, 200, rng, true) : sample(m, 150 + k, rng));
    const Statistics one = e_step(m, data, 1);
    CHECK(one.scaled_sequences > 0);
    for (std::size_t threads : {2, 3, 7, 0}) {
        INFO(threads << " threads");
        CHECK(same_bits(e_step(m, data, threads), one));
    }
    CHECK(same_bits(e_step(m, data), one));
    // The baseline kernels agree with the dispatched ones to rounding.
    check_close(e_step_on(m, data, KernelSet::baseline, 2), one, 1e-9);

    // Sequences of as many frames go through the scaled pass four at a time: each as it would alone,
    // a near-impossible one beside a sampled one included.
    std::vector<Sequence> even;
    for (std::size_t k = 0; k < 140; ++k)
        even.push_back(k % 9 == 4 ? outlandish(m, 128, rng, true) : sample(m, 128, rng));
    EStepOptions unpaired;
    unpaired.pair_sequences = false;
    const Statistics paired = e_step(m, even, 1);
    CHECK(same_bits(paired, detail::e_step_with(m, even, unpaired)));
    CHECK(paired.scaled_sequences > 0);
    // The same with the portable kernels.
    EStepOptions portable;
    portable.kernels = KernelSet::baseline;
    portable.threads = 1;
    EStepOptions portable_unpaired = portable;
    portable_unpaired.pair_sequences = false;
    CHECK(same_bits(detail::e_step_with(m, even, portable), detail::e_step_with(m, even, portable_unpaired)));

    FitParams params;
    params.max_iterations = 4;
    params.tolerance = -1.0;
    params.threads = 1;
    const FitResult serial = fit(m, data, params);
    params.threads = 4;
    const FitResult parallel = fit(m, data, params);
    CHECK(same_bits(serial.log_likelihood_history, parallel.log_likelihood_history));
    CHECK(same_bits(serial.model.means, parallel.model.means));
    CHECK(same_bits(serial.model.vars, parallel.model.vars));
    CHECK(same_bits(serial.model.trans, parallel.model.trans));
}

TEST_CASE("the E-step reports a value that is not finite with its place, whatever the threads", "[hmm][hmm-fast]") {
    std::mt19937_64 rng(23);
    for (const bool left_right : {true, false}) {
        const GaussianHmm m = random_model(rng, 5, 7, left_right, 2.0, 1.0);
        std::vector<Sequence> data;
        for (std::size_t k = 0; k < 70; ++k)
            data.push_back(sample(m, 200, rng));
        data[41].values[13 * 7 + 3] = std::numeric_limits<double>::quiet_NaN();
        data[57].values[2] = std::numeric_limits<double>::infinity();
        for (std::size_t threads : {1, 2, 0}) {
            INFO(threads << " threads");
            CHECK_THAT(smd::test::error_of([&] { e_step(m, data, threads); }),
                       Catch::Contains("sequence 41, frame 13, feature 3") && Catch::Contains("not finite"));
        }
        // Finite values whose log-densities overflow: no error, the sequence is impossible.
        data[41].values[13 * 7 + 3] = 1e200;
        data[57].values[2] = 0.0;
        const Statistics st = e_step(m, data, 2);
        CHECK(st.log_likelihood == -std::numeric_limits<double>::infinity());
        CHECK(st.scaled_sequences == data.size() - 1);
    }
}
