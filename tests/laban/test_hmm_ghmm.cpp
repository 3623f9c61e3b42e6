// Differential test of the Gaussian HMM (hmm.hpp) against GHMM's C library (Debian libghmm-dev):
// the same random continuous-Gaussian models and data, forward log-likelihoods equal to 1e-9
// relative and one Baum–Welch step (ghmm_cmodel_baum_welch with max_iter 1) equal to 1e-6.
//
// GHMM re-estimates a variance around the *previous* mean, Σγ (x − μ_old)² / Σγ, which is the
// centred variance plus (μ_new − μ_old)²; our m_step centres on the new mean (the exact M-step).
// The comparison adds that term to ours, so start, transitions, means and the variance statistics
// are all compared. GHMM's multivariate normal always re-estimates a full covariance, so the
// multivariate step is compared with our full-covariance model started from diagonal covariances.

#include <smd/laban/hmm.hpp>

#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <vector>

#ifdef SMD_HAVE_GHMM
extern "C" {
#include <ghmm/ghmm.h>
#include <ghmm/sfoba.h>
#include <ghmm/smodel.h>
#include <ghmm/sreestimate.h>
}

#include "ghmm_bridge.hpp"
#endif

using namespace smd::laban;

#ifdef SMD_HAVE_GHMM
// The clapack_* entry points Debian's libghmm1 needs come from tests/support/ghmm_clapack.cpp; our
// models and data become GHMM's through tests/support/ghmm_bridge.hpp.
using smd::test::GhmmModel;
using smd::test::GhmmSequences;

namespace {

std::vector<double> random_row(std::mt19937_64& rng, std::size_t n) {
    return smd::test::random_probabilities(rng, n, 0.1);
}

GaussianHmm random_diag_model(std::mt19937_64& rng, std::size_t n, std::size_t d, bool left_right) {
    GaussianHmm m;
    m.states = n;
    m.dimension = d;
    m.start = left_right ? std::vector<double>(n, 0.0) : random_row(rng, n);
    if (left_right) m.start[0] = 1.0;
    m.trans.assign(n * n, 0.0);
    std::uniform_real_distribution<double> u(0.2, 0.9), mean(-2.0, 2.0), var(0.3, 2.0);
    for (std::size_t i = 0; i < n; ++i) {
        if (left_right) {
            const double stay = i + 1 < n ? u(rng) : 1.0;
            m.trans[i * n + i] = stay;
            if (i + 1 < n) m.trans[i * n + i + 1] = 1.0 - stay;
        } else {
            const std::vector<double> r = random_row(rng, n);
            std::copy(r.begin(), r.end(), m.trans.begin() + static_cast<std::ptrdiff_t>(i * n));
        }
        for (std::size_t k = 0; k < d; ++k) {
            m.means.push_back(mean(rng));
            m.vars.push_back(var(rng));
        }
    }
    m.validate();
    return m;
}

// The diagonal model as a full-covariance one.
GaussianHmm as_full(const GaussianHmm& m) {
    GaussianHmm f = m;
    f.covariance = Covariance::full;
    const std::size_t d = m.dimension;
    f.vars.assign(m.states * d * d, 0.0);
    for (std::size_t i = 0; i < m.states; ++i)
        for (std::size_t k = 0; k < d; ++k)
            f.vars[i * d * d + k * d + k] = m.vars[i * d + k];
    return f;
}


std::vector<Sequence> sample_data(std::mt19937_64& rng, std::size_t count, std::size_t d) {
    std::normal_distribution<double> z(0.0, 1.5);
    std::uniform_int_distribution<std::size_t> len(8, 30);
    std::vector<Sequence> data;
    for (std::size_t k = 0; k < count; ++k) {
        Sequence s{len(rng), d, {}};
        for (std::size_t i = 0; i < s.frames * d; ++i)
            s.values.push_back(z(rng));
        data.push_back(std::move(s));
    }
    return data;
}

double relative(double a, double b) { return std::abs(a - b) / std::max(1.0, std::abs(b)); }

} // namespace
#endif

TEST_CASE("forward log-likelihoods and one Baum–Welch step equal GHMM's", "[hmm][ghmm]") {
#ifndef SMD_HAVE_GHMM
    SMD_SKIP("GHMM (libghmm-dev) was not found when the tests were configured");
#else
    std::mt19937_64 rng(17);
    for (int trial = 0; trial < 12; ++trial) {
        const std::size_t n = 2 + static_cast<std::size_t>(trial % 4), d = trial % 3 == 2 ? 3 : 1;
        const bool left_right = trial % 2 == 1;
        INFO("trial " << trial << ": N " << n << ", D " << d << (left_right ? ", left-to-right" : ", ergodic"));
        const GaussianHmm ours = random_diag_model(rng, n, d, left_right);
        const std::vector<Sequence> data = sample_data(rng, 6, d);
        GhmmModel theirs(ours);
        GhmmSequences sequences(data);

        for (std::size_t k = 0; k < data.size(); ++k) {
            double log_p = 0.0;
            REQUIRE(ghmm_cmodel_logp(theirs.p, sequences.p->seq[k], static_cast<int>(data[k].values.size()), &log_p) ==
                    0);
            CHECK(relative(log_likelihood(ours, data[k]), log_p) < 1e-9);
        }

        // One step: GHMM in place, ours through e_step / m_step.
        const GaussianHmm start_model = d > 1 ? as_full(ours) : ours;
        const Statistics st = e_step(start_model, data);
        const GaussianHmm next = m_step(start_model, st, 1e-12);
        double log_p = 0.0;
        ghmm_cmodel_baum_welch_context context{theirs.p, sequences.p, &log_p, 0.0, 1};
        REQUIRE(ghmm_cmodel_baum_welch(&context) == 0);
        CHECK(relative(st.log_likelihood, log_p) < 1e-9);

        for (std::size_t i = 0; i < n; ++i) {
            const ghmm_cstate& s = theirs.p->s[i];
            CHECK(std::abs(next.start[i] - s.pi) < 1e-6);
            for (int k = 0; k < s.out_states; ++k)
                CHECK(std::abs(next.trans[i * n + static_cast<std::size_t>(s.out_id[k])] - s.out_a[0][k]) < 1e-6);
            for (std::size_t r = 0; r < d; ++r) {
                const double their_mean = d > 1 ? s.e[0].mean.vec[r] : s.e[0].mean.val;
                CHECK(relative(next.means[i * d + r], their_mean) < 1e-6);
            }
            for (std::size_t r = 0; r < d; ++r)
                for (std::size_t c = 0; c < d; ++c) {
                    // GHMM centres on the previous mean: add (μ_new − μ_old)_r (μ_new − μ_old)_c.
                    const double dr = next.means[i * d + r] - start_model.means[i * d + r];
                    const double dc = next.means[i * d + c] - start_model.means[i * d + c];
                    const double our_u = (d > 1 ? next.vars[i * d * d + r * d + c] : next.vars[i]) + dr * dc;
                    const double their_u = d > 1 ? s.e[0].variance.mat[r * d + c] : s.e[0].variance.val;
                    if (std::abs(their_u) <= GHMM_EPS_U) continue; // GHMM clamps |u| ≤ 1e-4 to ±1e-4
                    CHECK(relative(our_u, their_u) < 1e-6);
                }
        }
    }
#endif
}
