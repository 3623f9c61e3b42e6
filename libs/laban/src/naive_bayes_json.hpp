#pragma once
// JSON form of the naive Bayes classifiers (naive_bayes.hpp), for the Laban model files. Private:
// nlohmann stays out of the public headers (DESIGN §2).
//
// Gaussian naive Bayes: {"classes": [K ints], "prior": [K], "means": [[F] × K], "vars": [[F] × K]
//                        (smoothed variances), "epsilon": e}
// Axis:  {"features": [kept feature names, most relevant first], "normalization": {"min": [M],
//         "range": [M]}, "model": {...}, "relevance": [F] (+inf written as "inf"), "accuracy": [F]}
// Drive: {"classifier": "naive-bayes", "feature_names": [F], "space": {...}, "time": {...},
//         "weight": {...}}
// Readers take a value of a located document (located_json.hpp) and throw smd::Error at the line
// and column of the value, naming the member; doubles are written in the shortest
// form that reads back to the same value, so a model survives a round trip bit for bit.

#include <smd/laban/logistic.hpp>
#include <smd/laban/naive_bayes.hpp>


#include "located_json.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace smd::laban {

nlohmann::json to_json(const GaussianNaiveBayes& model);
nlohmann::json to_json(const AxisNaiveBayes& axis, const std::vector<std::string>& feature_names);
nlohmann::json to_json(const DriveNaiveBayes& drive);

// `where` prefixes the member names in errors ("space.model").
GaussianNaiveBayes gaussian_nb_from_json(const nlohmann::json& j, const detail::LocatedJson& doc,
                                         const std::string& where = "");
AxisNaiveBayes axis_nb_from_json(const nlohmann::json& j, const std::vector<std::string>& feature_names,
                                 const detail::LocatedJson& doc, const std::string& where = "");
DriveNaiveBayes drive_nb_from_json(const nlohmann::json& j, const detail::LocatedJson& doc);

// The logistic classifiers (logistic.hpp), the other per-axis classifier over the statistics:
// Axis:  {"mean": [F], "scale": [F], "weights": [F], "bias": b, "c": C, "rows": n}
// Drive: {"classifier": "logistic", "feature_names": [F], "space": {...}, "time": {...}, "weight": {...}}
nlohmann::json to_json(const AxisLogistic& axis);
AxisLogistic axis_logistic_from_json(const nlohmann::json& j, std::size_t features, const detail::LocatedJson& doc,
                                     const std::string& where);
nlohmann::json to_json(const DriveLogistic& drive);
DriveLogistic drive_logistic_from_json(const nlohmann::json& j, const detail::LocatedJson& doc);

} // namespace smd::laban
