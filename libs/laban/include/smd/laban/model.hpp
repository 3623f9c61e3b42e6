#pragma once
// Laban model files (smd-laban/1, `*.laban.json`: docs/formats.md#laban-model--smd-laban1-labanjson):
// one trained Effort classifier of any method, with its feature set and training provenance, and what
// the tools do with it: classify an action segment, or every segment of an action list.
//
// Format smd-laban/1 (JSON):
//   { "format": "smd-laban/1",
//     "method": "nb" | "hmm-drive" | "hmm-element",
//     "features": "euclidean+equi-affine+moving-frame",   // Table 4.3 sets (features.hpp)
//     "classifier": { ... },                              // the method's parameters (below)
//     "provenance": { ... } }                              // optional, free JSON object, kept verbatim
//   nb:         the three axis classifiers (naive_bayes.hpp) over the segment statistics (mean and
//               standard deviation) of the signals of "features", named as statistic_names();
//   hmm-drive / hmm-element: the HMMs, their standardization and curve length (hmm_classifier.hpp).
// Readers throw smd::Error naming the file and the member for a wrong format or kind, a missing or
// malformed member, or a classifier whose features disagree with "features".
#include <smd/action_list.hpp>
#include <smd/effort.hpp>
#include <smd/laban/dataset.hpp>
#include <smd/laban/evaluation.hpp>
#include <smd/laban/hmm_classifier.hpp>
#include <smd/laban/naive_bayes.hpp>
#include <smd/take.hpp>
#include <smd/track.hpp>

#include <cstddef>
#include <set>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace smd::laban {

enum class LabanMethod { naive_bayes, hmm_drive, hmm_element };
// "nb", "hmm-drive", "hmm-element"; parse throws smd::Error naming the text.
const char* to_string(LabanMethod method);
LabanMethod parse_laban_method(std::string_view text);

struct LabanModel {
    LabanMethod method = LabanMethod::naive_bayes;
    unsigned feature_sets = kAllFeatures;
    std::variant<DriveNaiveBayes, HmmClassifier> classifier;
    std::string provenance_json; // a JSON object's text ("" = none), kept verbatim
    // Throws smd::Error when the classifier's kind or features disagree with method/feature_sets.
    void validate() const;
};

// The Effort of samples [first, last] (space, time and weight each −1 or +1, flow absent). Throws
// smd::Error naming the track for a range out of bounds or fewer than 2 samples.
Effort classify_segment(const LabanModel& model, const Track& track, std::size_t first, std::size_t last);

struct ClassifyOptions {
    std::set<std::string> skip_actions{"Idle"}; // stillness has no motion quality to read
    bool skip_unknown = true;                   // segments recognition could not name
    bool overwrite = true;                      // replace an effort already in the list
    // §4.4.3: Space is not read from action segments. Drawing an action Direct or Indirect changes
    // its motion tokens, so recognition and Space conflict, and the thesis classifies States (Time ×
    // Weight) there. Set it to also write the model's Space.
    bool space = false;
};
struct ClassifyReport {
    std::size_t classified = 0, skipped = 0;
};
// Writes `effort` into every segment of `actions` (whose tracks are found in `take` by id). Throws
// smd::Error naming the track and the segment when the list does not fit the take (validate_actions).
ClassifyReport classify_actions(const LabanModel& model, const Take& take, ActionList& actions,
                                const ClassifyOptions& options = {});

// --- Training and evaluation on a dataset manifest (smd-laban-dataset/1) ---------------------------

struct LabanTrainParams {
    LabanMethod method = LabanMethod::hmm_drive;
    unsigned feature_sets = kAllFeatures;
    HmmClassifierParams hmm;     // method and feature_sets are taken from above
    SelectionParams naive_bayes; // feature selection (folds, seed) of the three axes
    std::string dataset_name;    // recorded in the provenance
    std::string note;            // recorded in the provenance when not empty (e.g. how the data was made)
};
// Trains a model of any method on the examples of a dataset (load_example; `source` names the
// manifest in errors). Naive Bayes trains on the examples with all three Factors labelled (it needs
// the same rows for the three axes). The provenance records the dataset, the example count, the
// method's parameters and the kept naive Bayes features by name.
LabanModel train_laban_model(const LabanDataset& dataset, const std::string& source, const LabanTrainParams& params);

struct LabanEvaluation {
    Evaluation evaluation;
    std::vector<EffortLabel> truths, predictions; // per example, in manifest order
};
// Classifies every example (classify_segment) and compares with its labels.
LabanEvaluation evaluate_laban_model(const LabanModel& model, const LabanDataset& dataset, const std::string& source);

LabanModel parse_laban_model(std::string_view text, const std::string& source);
LabanModel read_laban_model(const std::string& path);
std::string format_laban_model(const LabanModel& model);
void write_laban_model(const LabanModel& model, const std::string& path); // atomic

} // namespace smd::laban
