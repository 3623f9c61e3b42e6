#pragma once
// For the HMM tests: sequences drawn from a diagonal Gaussian HMM, and E-step statistics compared.
#include <smd/laban/hmm.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

namespace smd::test {

// One sequence of `frames` frames from `m` (diagonal covariances): the first state from m.start,
// each frame's features from its state's normal, the next state from its row of m.trans.
inline laban::Sequence sample(const laban::GaussianHmm& m, std::size_t frames, std::mt19937_64& rng) {
    laban::Sequence s{frames, m.dimension, {}};
    s.values.reserve(frames * m.dimension);
    std::discrete_distribution<std::size_t> first(m.start.begin(), m.start.end());
    std::size_t state = first(rng);
    std::normal_distribution<double> z(0.0, 1.0);
    for (std::size_t t = 0; t < frames; ++t) {
        for (std::size_t k = 0; k < m.dimension; ++k)
            s.values.push_back(m.means[state * m.dimension + k] + std::sqrt(m.vars[state * m.dimension + k]) * z(rng));
        const auto row = m.trans.begin() + static_cast<std::ptrdiff_t>(state * m.states);
        std::discrete_distribution<std::size_t> next(row, row + static_cast<std::ptrdiff_t>(m.states));
        state = next(rng);
    }
    return s;
}

// Every statistic of `a` against `b`: relative `tolerance`, or both below 1e-290 (one path's
// underflow is the other's subnormal); the log-likelihoods to 1e-12.
inline void check_close(const laban::Statistics& a, const laban::Statistics& b, double tolerance) {
    auto same = [tolerance](const std::vector<double>& x, const std::vector<double>& y, const char* what) {
        REQUIRE(x.size() == y.size());
        for (std::size_t k = 0; k < x.size(); ++k) {
            INFO(what << "[" << k << "]: " << x[k] << " vs " << y[k]);
            CHECK(std::abs(x[k] - y[k]) <= tolerance * std::abs(y[k]) + 1e-290);
        }
    };
    CHECK(std::abs(a.log_likelihood - b.log_likelihood) <= 1e-12 * std::abs(b.log_likelihood));
    same(a.start, b.start, "start");
    same(a.trans, b.trans, "trans");
    same(a.occupancy, b.occupancy, "occupancy");
    same(a.sum, b.sum, "sum");
    same(a.sum_square, b.sum_square, "sum_square");
}

} // namespace smd::test
