#pragma once
// JSON form of a trained HMM classifier (hmm_classifier.hpp), the part of a *.laban.json model file
// that holds the HMMs. Private to libs/laban: the model file reader wraps it.
//
// {"classifier": "hmm-drive" | "hmm-element", "features": "euclidean+equi-affine", "frames": 512,
//  "standardization": {"names": [D], "mean": [D], "scale": [D]},
//  "models": [{"class": "Punch", "format": "smd-hmm/1", "covariance": "diag", "start": [...],
//              "trans": [[...]], "means": [[...]], "vars": [[...]]}, ...]}
// Each model is an smd-hmm/1 object (hmm_json.hpp) plus its "class". Numbers are written as the
// shortest decimal that reads back to the same double, so a round trip gives identical likelihoods.

#include <smd/laban/hmm_classifier.hpp>


#include "located_json.hpp"

#include <nlohmann/json.hpp>

namespace smd::laban {

nlohmann::json to_json(const HmmClassifier& classifier);
// Reads the classifier object `j`, a value of `doc`. Throws smd::Error at the line and column of
// the value, naming the member ("models[3].trans[1]"), for anything missing or invalid.
HmmClassifier hmm_classifier_from_json(const nlohmann::json& j, const detail::LocatedJson& doc);

} // namespace smd::laban
