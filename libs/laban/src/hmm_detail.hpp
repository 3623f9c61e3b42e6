#pragma once
// The two ways e_step (hmm.hpp) computes a sequence's posteriors, for the tests that compare them:
// Rabiner's scaled recursions, falling back to the log-space lattice for a sequence whose scaling
// cannot be trusted (what e_step does), or the log-space lattice for every sequence.

#include <smd/laban/hmm.hpp>

#include <vector>

namespace smd::laban::detail {

enum class EStepMethod { scaled, log_space };

Statistics e_step_with(const GaussianHmm& model, const std::vector<Sequence>& data, EStepMethod method);

} // namespace smd::laban::detail
