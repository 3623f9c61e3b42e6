#pragma once
// Sequences drawn from a diagonal Gaussian HMM, for the HMM tests.
#include <smd/laban/hmm.hpp>

#include <cmath>
#include <cstddef>
#include <random>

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

} // namespace smd::test
