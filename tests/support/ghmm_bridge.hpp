#pragma once
// Our HMMs and data as GHMM's (Debian libghmm-dev) C structures, for the differential test
// (tests/laban/test_hmm_ghmm.cpp) and the speed comparison (tests/bench/bench_hmm_ghmm.cpp). Link
// tests/support/ghmm_clapack.cpp with them. A failed GHMM call throws std::runtime_error.
#include <smd/laban/hmm.hpp>

#include <ghmm/ghmm.h>
#include <ghmm/smodel.h>
#include <ghmm/sreestimate.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

namespace smd::test {

using laban::GaussianHmm;
using laban::Sequence;

inline void ghmm_require(bool ok, const char* what) {
    if (!ok) throw std::runtime_error(std::string("GHMM: ") + what + " failed");
}

// A GHMM copy of a diagonal model (multinormal with diagonal covariances when D > 1).
struct GhmmModel {
    ghmm_cmodel* p = nullptr;

    explicit GhmmModel(const GaussianHmm& m) {
        const int n = static_cast<int>(m.states), d = static_cast<int>(m.dimension);
        const bool multi = d > 1;
        p = ghmm_cmodel_calloc(n, GHMM_kContinuousHMM | (multi ? GHMM_kMultivariate : 0));
        ghmm_require(p != nullptr, "ghmm_cmodel_calloc");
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
            ghmm_require(ghmm_cstate_alloc(s, 1, in, out, 1) == 0, "ghmm_cstate_alloc");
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
                continue;
            }
            e->type = multinormal;
            e->dimension = d;
            ghmm_require(ghmm_c_emission_alloc(e, d) == 0, "ghmm_c_emission_alloc");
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
        ghmm_require(ghmm_cmodel_check(p) == 0, "ghmm_cmodel_check");
    }
    ~GhmmModel() { ghmm_cmodel_free(&p); }
    GhmmModel(const GhmmModel&) = delete;
    GhmmModel& operator=(const GhmmModel&) = delete;
};

// GHMM's lengths count values (T × D), not frames.
struct GhmmSequences {
    ghmm_cseq* p = nullptr;

    GhmmSequences(const std::vector<Sequence>& data, std::size_t count) {
        ghmm_require(count <= data.size() && count > 0, "GhmmSequences: sequence count");
        p = ghmm_cseq_calloc(static_cast<long>(count));
        ghmm_require(p != nullptr, "ghmm_cseq_calloc");
        p->dim = static_cast<int>(data[0].dimension);
        p->total_w = 0.0;
        for (std::size_t k = 0; k < count; ++k) {
            const Sequence& s = data[k];
            p->seq[k] = static_cast<double*>(std::malloc(s.values.size() * sizeof(double)));
            std::copy(s.values.begin(), s.values.end(), p->seq[k]);
            p->seq_len[k] = static_cast<int>(s.values.size());
            p->seq_w[k] = 1.0;
            p->seq_id[k] = static_cast<double>(k);
            p->total_w += 1.0;
        }
        p->seq_number = static_cast<long>(count);
    }
    explicit GhmmSequences(const std::vector<Sequence>& data) : GhmmSequences(data, data.size()) {}
    ~GhmmSequences() { ghmm_cseq_free(&p); }
    GhmmSequences(const GhmmSequences&) = delete;
    GhmmSequences& operator=(const GhmmSequences&) = delete;
};

} // namespace smd::test
