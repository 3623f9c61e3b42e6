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
#endif

using namespace smd::laban;

#ifdef SMD_HAVE_GHMM
// The clapack_* entry points Debian's libghmm1 needs come from tests/support/ghmm_clapack.cpp.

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

// A GHMM model owned by this object (ghmm_cmodel_free releases states, emissions and arrays).
struct GhmmModel {
    ghmm_cmodel* p = nullptr;

    explicit GhmmModel(const GaussianHmm& m) {
        const int n = static_cast<int>(m.states), d = static_cast<int>(m.dimension);
        const bool multi = d > 1;
        p = ghmm_cmodel_calloc(n, GHMM_kContinuousHMM | (multi ? GHMM_kMultivariate : 0));
        REQUIRE(p != nullptr);
        p->M = 1;
        p->dim = d;
        p->cos = 1;
        p->prior = -1;
        for (int i = 0; i < n; ++i) {
            int out = 0, in = 0;
            for (int j = 0; j < n; ++j) {
                out += m.trans[static_cast<std::size_t>(i * n + j)] > 0.0;
                in += m.trans[static_cast<std::size_t>(j * n + i)] > 0.0;
            }
            ghmm_cstate* s = &p->s[i];
            REQUIRE(ghmm_cstate_alloc(s, 1, in, out, 1) == 0);
            s->M = 1;
            s->pi = m.start[static_cast<std::size_t>(i)];
            s->out_states = out;
            s->in_states = in;
            int k = 0;
            for (int j = 0; j < n; ++j)
                if (const double a = m.trans[static_cast<std::size_t>(i * n + j)]; a > 0.0) {
                    s->out_id[k] = j;
                    s->out_a[0][k++] = a;
                }
            k = 0;
            for (int j = 0; j < n; ++j)
                if (const double a = m.trans[static_cast<std::size_t>(j * n + i)]; a > 0.0) {
                    s->in_id[k] = j;
                    s->in_a[0][k++] = a;
                }
            s->c[0] = 1.0;
            s->fix = 0;
            ghmm_c_emission* e = &s->e[0];
            e->fixed = 0;
            if (!multi) {
                e->type = normal;
                e->dimension = 1;
                e->mean.val = m.means[static_cast<std::size_t>(i)];
                e->variance.val = m.vars[static_cast<std::size_t>(i)];
            } else {
                // ghmm_c_emission_alloc reads the type; whatever it leaves unallocated is malloc'd
                // here, as GHMM frees these arrays with free().
                e->type = multinormal;
                e->dimension = d;
                REQUIRE(ghmm_c_emission_alloc(e, d) == 0);
                const auto dd = static_cast<std::size_t>(d);
                if (!e->mean.vec) e->mean.vec = static_cast<double*>(std::malloc(dd * sizeof(double)));
                if (!e->variance.mat) e->variance.mat = static_cast<double*>(std::malloc(dd * dd * sizeof(double)));
                if (!e->sigmainv) e->sigmainv = static_cast<double*>(std::malloc(dd * dd * sizeof(double)));
                if (!e->sigmacd) e->sigmacd = static_cast<double*>(std::malloc(dd * dd * sizeof(double)));
                double det = 1.0;
                for (int r = 0; r < d; ++r) {
                    const double v = m.vars[static_cast<std::size_t>(i * d + r)];
                    e->mean.vec[r] = m.means[static_cast<std::size_t>(i * d + r)];
                    for (int c = 0; c < d; ++c) {
                        e->variance.mat[r * d + c] = r == c ? v : 0.0;
                        e->sigmainv[r * d + c] = r == c ? 1.0 / v : 0.0;
                        e->sigmacd[r * d + c] = r == c ? std::sqrt(v) : 0.0;
                    }
                    det *= v;
                }
                e->det = det;
            }
        }
        REQUIRE(ghmm_cmodel_check(p) == 0);
    }
    ~GhmmModel() { ghmm_cmodel_free(&p); }
    GhmmModel(const GhmmModel&) = delete;
    GhmmModel& operator=(const GhmmModel&) = delete;
};

// GHMM double sequences: seq[k] holds T × D values, malloc'd because ghmm_cseq_free frees them.
// GHMM's lengths count values, not frames (seq_len and the T of ghmm_cmodel_logp are T × D for a
// multivariate model, whatever sfoba.h says): with T frames it reads only the first T / D.
struct GhmmSequences {
    ghmm_cseq* p = nullptr;

    explicit GhmmSequences(const std::vector<Sequence>& data) {
        p = ghmm_cseq_calloc(static_cast<long>(data.size()));
        REQUIRE(p != nullptr);
        p->dim = static_cast<int>(data[0].dimension);
        p->total_w = 0.0;
        for (std::size_t k = 0; k < data.size(); ++k) {
            const Sequence& s = data[k];
            p->seq[k] = static_cast<double*>(std::malloc(s.values.size() * sizeof(double)));
            std::copy(s.values.begin(), s.values.end(), p->seq[k]);
            p->seq_len[k] = static_cast<int>(s.values.size());
            p->seq_w[k] = 1.0;
            p->seq_id[k] = static_cast<double>(k);
            p->total_w += 1.0;
        }
        p->seq_number = static_cast<long>(data.size());
    }
    ~GhmmSequences() { ghmm_cseq_free(&p); }
    GhmmSequences(const GhmmSequences&) = delete;
    GhmmSequences& operator=(const GhmmSequences&) = delete;
};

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
    WARN("skipped: GHMM (libghmm-dev) was not found when the tests were configured");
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
