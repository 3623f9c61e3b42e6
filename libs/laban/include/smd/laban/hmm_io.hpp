#pragma once
// The smd-hmm/1 model format and the HMM data format (issue: `smd-laban fit-hmm`).
//
// Model: {"format": "smd-hmm/1", "covariance": "diag" | "full", "start": [N], "trans": [[N] × N],
//         "means": [[D] × N], "vars": [[D] × N] (diag: variances, not standard deviations) or
//         "covariances": [[[D] × D] × N] (full), optional "log_likelihood_history": [...]}.
// Data:  {"sequences": [[[f1..fD], ...], ...]} — sequences of frames of D features.
// Readers throw smd::Error naming the file and the member; writers are atomic ("-" is stdout).

#include <smd/laban/hmm.hpp>

#include <string>
#include <string_view>
#include <vector>

namespace smd::laban {

GaussianHmm parse_hmm(std::string_view text, const std::string& source);
GaussianHmm read_hmm(const std::string& path);
// `history` (may be empty) is written as "log_likelihood_history".
std::string format_hmm(const GaussianHmm& model, const std::vector<double>& history = {});
void write_hmm(const GaussianHmm& model, const std::string& path, const std::vector<double>& history = {});

std::vector<Sequence> parse_sequences(std::string_view text, const std::string& source);
std::vector<Sequence> read_sequences(const std::string& path);
std::string format_sequences(const std::vector<Sequence>& data);
void write_sequences(const std::vector<Sequence>& data, const std::string& path);

} // namespace smd::laban
