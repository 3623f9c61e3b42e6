# libs/laban — Laban Effort analysis: motion features, the naive Bayes and Drive HMM classifiers,
# the Gaussian HMM (log-space forward/backward/Viterbi, Baum–Welch over many sequences) and the
# smd-laban/1 and smd-hmm/1 files. Thesis §4.3–4.4.
# smd::internal: the one JSON reading layer (model files, smd-hmm/1, sequence data, dataset
# manifests), never installed; nlohmann_json builds what the writers write.
# Eigen (header only): the full-covariance HMM's linear algebra, in hmm.cpp alone; no public header
# includes it, so it is a build-time dependency only and the exported package does not name it.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
smd_add_library(laban PUBLIC smd::smd
  PRIVATE $<BUILD_INTERFACE:smd::internal> $<BUILD_INTERFACE:Eigen3::Eigen> nlohmann_json::nlohmann_json)
# The E-step kernels promise the portable and the AVX2 recursions the same bits (hmm_kernels.hpp):
# GCC and Clang would otherwise fuse a * b + c into one FMA in the AVX2 functions alone (their
# default -ffp-contract for C++), rounding those sums differently. Explicit FMA intrinsics stay.
set_source_files_properties(src/hmm_kernels.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
