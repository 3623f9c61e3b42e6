#pragma once
// The ways e_step (hmm.hpp) can compute a sequence's posteriors, for the tests that compare them:
// Rabiner's scaled recursions, falling back to the log-space lattice for a sequence whose scaling
// cannot be trusted (what e_step does), or the log-space lattice for every sequence; and the
// threads and kernels it runs on.

#include <smd/laban/hmm.hpp>

#include "hmm_kernels.hpp"

#include <cstddef>
#include <vector>

namespace smd::laban::detail {

enum class EStepMethod { scaled, log_space };

struct EStepOptions {
    EStepMethod method = EStepMethod::scaled;
    std::size_t threads = 0; // 0: std::thread::hardware_concurrency()
    KernelSet kernels = KernelSet::automatic;
    bool pair_sequences = true; // up to four sequences of as many frames through the scaled pass at once
};

Statistics e_step_with(const GaussianHmm& model, const std::vector<Sequence>& data, EStepMethod method);
Statistics e_step_with(const GaussianHmm& model, const std::vector<Sequence>& data, const EStepOptions& options);

} // namespace smd::laban::detail
