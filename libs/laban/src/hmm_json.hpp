#pragma once
// One smd-hmm/1 model as a JSON value (the format of hmm_io.hpp), shared by the model files
// (hmm_io.cpp) and by the HMM classifiers, which hold one such object per class
// (hmm_classifier_json.cpp): one per-model layout and one set of checks. Private to libs/laban.

#include <smd/laban/hmm.hpp>


#include "located_json.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace smd::laban::detail {

// Reads the members of an smd-hmm/1 object ("format" included; members it does not know, such as
// "log_likelihood_history" or a classifier's "class", are ignored), then validate()s the model.
// Errors are located at the value (in `doc`) and name it by `where` joined with the member
// ("models[3].trans[1]"; `where` is "" at the top of a file).
GaussianHmm hmm_from_json(const nlohmann::json& object, const LocatedJson& doc, const std::string& where);

// The smd-hmm/1 object of a valid model, members in the format's order; `history` (may be empty)
// as "log_likelihood_history", −inf as null. J: nlohmann::json or nlohmann::ordered_json.
template <class J>
J hmm_to_json(const GaussianHmm& m, const std::vector<double>& history = {}) {
    auto rows_of = [](const std::vector<double>& v, std::size_t rows, std::size_t cols, std::size_t offset) {
        J out = J::array();
        for (std::size_t r = 0; r < rows; ++r) {
            J line = J::array();
            for (std::size_t c = 0; c < cols; ++c)
                line.push_back(v[offset + r * cols + c]);
            out.push_back(std::move(line));
        }
        return out;
    };
    J j = J::object();
    j["format"] = "smd-hmm/1";
    j["covariance"] = m.covariance == Covariance::diag ? "diag" : "full";
    j["start"] = m.start;
    j["trans"] = rows_of(m.trans, m.states, m.states, 0);
    j["means"] = rows_of(m.means, m.states, m.dimension, 0);
    if (m.covariance == Covariance::diag) {
        j["vars"] = rows_of(m.vars, m.states, m.dimension, 0);
    } else {
        J c = J::array();
        for (std::size_t i = 0; i < m.states; ++i)
            c.push_back(rows_of(m.vars, m.dimension, m.dimension, i * m.dimension * m.dimension));
        j["covariances"] = std::move(c);
    }
    if (!history.empty()) {
        J h = J::array();
        for (const double v : history)
            if (std::isfinite(v))
                h.push_back(v);
            else
                h.push_back(nullptr); // −inf: a sequence impossible under the model
        j["log_likelihood_history"] = std::move(h);
    }
    return j;
}

} // namespace smd::laban::detail
