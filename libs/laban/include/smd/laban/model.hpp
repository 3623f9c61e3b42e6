#pragma once
// Laban model files (smd-laban/1, `*.laban.json`: docs/formats.md#laban-model--smd-laban1-labanjson):
// one trained Effort classifier of any method, with its feature set and training provenance, and what
// the tools do with it: classify an action segment, or every segment of an action list.
//
// Format smd-laban/1 (JSON):
//   { "format": "smd-laban/1",
//     "method": "nb" | "hmm-drive" | "hmm-element" | "logistic",
//     "features": "euclidean+equi-affine+moving-frame",   // Table 4.3 sets (features.hpp)
//     "classifier": { ... },                              // the method's parameters (below)
//     "provenance": { ... } }                              // optional, free JSON object, kept verbatim
//   nb:         the three axis classifiers (naive_bayes.hpp) over the segment statistics (mean and
//               standard deviation) of the signals of "features", named as statistic_names();
//   hmm-drive / hmm-element: the HMMs, their standardization and curve length (hmm_classifier.hpp);
//   logistic:   the three axes' logistic regressions over the same statistics as nb (logistic.hpp).
//   "action_reading" (optional, logistic models only): {"actions": [names], "examples": n,
//               "time": axis, "weight": axis} — the per-action reading (ActionReading below).
// Readers throw smd::Error naming the file and the member for a wrong format or kind, a missing or
// malformed member, or a classifier whose features disagree with "features".
#include <smd/action_list.hpp>
#include <smd/effort.hpp>
#include <smd/laban/dataset.hpp>
#include <smd/laban/evaluation.hpp>
#include <smd/laban/hmm_classifier.hpp>
#include <smd/laban/logistic.hpp>
#include <smd/laban/naive_bayes.hpp>
#include <smd/take.hpp>
#include <smd/track.hpp>

#include <cstddef>
#include <functional>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace smd::laban {

enum class LabanMethod { naive_bayes, hmm_drive, hmm_element, logistic };
// "nb", "hmm-drive", "hmm-element", "logistic"; parse throws smd::Error naming the text.
const char* to_string(LabanMethod method);
LabanMethod parse_laban_method(std::string_view text);

// Per-action reading (issue 20): how the segments of a library's actions vary with Time and Weight.
// An action is not a free gesture — a Stomp is quick and forceful-looking however it is performed,
// a Walk repeats its steps — so the model's reading of all motion sits off-centre on most actions
// (held-out performances of the default library's actions: Weight 0.61). These two logistic axes are
// trained on performances of the named actions alone, over the model's statistics, and their
// log-odds are added to the model's on a segment of one of those actions (a product of the two
// experts: the general one knows Effort in any motion, this one how the actions carry it).
struct ActionReading {
    std::set<std::string> actions; // the actions it was trained on, by library name
    std::size_t examples = 0;      // training examples
    AxisLogistic time, weight;
};

struct LabanModel {
    LabanMethod method = LabanMethod::naive_bayes;
    unsigned feature_sets = kAllFeatures;
    std::variant<DriveNaiveBayes, HmmClassifier, DriveLogistic> classifier;
    std::optional<ActionReading> action_reading; // logistic models only
    std::string provenance_json; // a JSON object's text ("" = none), kept verbatim
    // Throws smd::Error when the classifier's kind or features disagree with method/feature_sets, or
    // an action reading is on another method, names no action, or its axes do not fit the statistics.
    void validate() const;
};

// The Effort of samples [first, last] (space, time and weight each −1 or +1, flow absent). Throws
// smd::Error naming the track for a range out of bounds or fewer than 2 samples.
Effort classify_segment(const LabanModel& model, const Track& track, std::size_t first, std::size_t last);

// Per Factor, the model's log-odds of its positive Element (Direct, Sudden, Strong) over its
// negative one for samples [first, last]: naive Bayes's log P(+1 | x) − log P(−1 | x); Element HMMs'
// difference of the two log-likelihoods; Drive HMMs' likeliest Drive with the positive Element
// minus the likeliest without. Throws like classify_segment.
struct EffortMargins {
    double space = 0.0, time = 0.0, weight = 0.0;
};
EffortMargins effort_margins(const LabanModel& model, const Track& track, std::size_t first, std::size_t last);
// The same for a segment of `action`: when the model's action reading knows the action, its Time and
// Weight log-odds are added to the model's; otherwise the model's alone.
EffortMargins effort_margins(const LabanModel& model, const Track& track, std::size_t first, std::size_t last,
                             const std::string& action);
// The signs of those margins (Space and Time and Weight each −1 or +1, +1 at 0).
Effort classify_segment(const LabanModel& model, const Track& track, std::size_t first, std::size_t last,
                        const std::string& action);

struct ClassifyOptions {
    std::set<std::string> skip_actions{"Idle"}; // stillness has no motion quality to read
    bool skip_unknown = true;                   // segments recognition could not name
    bool overwrite = true;                      // replace an effort already in the list
    // §4.4.3: Space is not read from action segments. Drawing an action Direct or Indirect changes
    // its motion tokens, so recognition and Space conflict, and the thesis classifies States (Time ×
    // Weight) there. Set it to also write the model's Space.
    bool space = false;
    // Read segments of the actions the model's action reading knows with it (effort_margins with the
    // action). Off: the model's own reading of every segment.
    bool per_action = true;
    // Per-action reading (issue 20): the segment's action performed neutrally (e.g. synthesized from
    // its pattern over the segment's duration), or nullopt when there is none. Given one, each
    // Factor is read relative to it — the sign of the segment's margin minus the neutral's — so a
    // Stomp, which the model reads Strong-ish however it is performed, is Strong only when it is
    // stronger than a neutral Stomp. Unset: every segment is read by classify_segment.
    std::function<std::optional<Track>(const ActionSegment& segment, const Track& track)> neutral;
};
struct ClassifyReport {
    std::size_t classified = 0, skipped = 0;
    std::size_t relative = 0;   // of the classified, those read relative to a neutral performance
    std::size_t per_action = 0; // of the classified, those read with the model's action reading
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
    LogisticParams logistic;     // logistic: the inverse regularization C
    // logistic: the examples whose `shape` is one of these action names also train the model's action
    // reading (ActionReading) on their Time and Weight labels; empty = no action reading.
    std::set<std::string> action_names;
    std::string dataset_name;    // recorded in the provenance
    std::string note;            // recorded in the provenance when not empty (e.g. how the data was made)
};
// Trains a model of any method on the examples of a dataset (load_example; `source` names the
// manifest in errors). Naive Bayes trains each axis on the examples that label its Factor (mocap
// examples labelled in Time and Weight alone train those two). The provenance records the dataset, the example count, the
// method's parameters and the kept naive Bayes features by name.
LabanModel train_laban_model(const LabanDataset& dataset, const std::string& source, const LabanTrainParams& params);

struct LabanEvaluation {
    Evaluation evaluation;
    std::vector<EffortLabel> truths, predictions; // per example, in manifest order
};
// Classifies every example (classify_segment; with `per_action`, an example whose `shape` is an
// action of the model's action reading is read as a segment of that action) and compares with its
// labels.
LabanEvaluation evaluate_laban_model(const LabanModel& model, const LabanDataset& dataset, const std::string& source,
                                     bool per_action = true);

// --- Calibration to a performer (issue 20; the thesis trains per user) -----------------------------
// A logistic model adapted to one performer's motion, without its training data:
//   neutral   examples of the performer moving with no particular Effort (a short neutral
//             performance; labels ignored): each axis's intercept moves so that their mean margin
//             is 0 — what the performer does by default sits on the boundary between the Elements;
//   labelled  a few of the performer's labelled examples, per axis on the examples that label it:
//             map (the default): the axis refitted on them with its own weights as the prior
//             (adapt_axis_logistic, C = prior_c: the model's knowledge weighs as much as C's
//             inverse says, the performer's examples move what they show);
//             platt: the axis's margin m recalibrated to a·m + b by a one-feature logistic
//             regression (Platt scaling, C = 1), folded into the axis's weights (a) and intercept (b).
//             An axis with examples of one Element only is shifted as by `neutral`, its examples'
//             mean margin moved to ±1.
// Both may be given (neutral first). The per-action reading, if any, is kept as it is. The
// provenance records what was done. Throws smd::Error for a model that is not logistic, or no
// examples at all.
struct AdaptParams {
    enum class Labelled { map, platt } labelled = Labelled::map;
    double prior_c = 0.1;
};
struct AdaptReport {
    std::size_t neutral = 0, labelled = 0;
    EffortMargins shift;  // what was added to each axis's intercept (neutral step; platt)
    EffortMargins gain{1.0, 1.0, 1.0}; // a of each axis (platt)
    std::size_t refitted = 0; // axes refitted (map)
};
LabanModel adapt_laban_model(const LabanModel& model, std::span<const ExampleTrack> neutral,
                             std::span<const ExampleTrack> labelled, std::span<const EffortLabel> labels,
                             AdaptReport* report = nullptr, const AdaptParams& params = {});

LabanModel parse_laban_model(std::string_view text, const std::string& source);
LabanModel read_laban_model(const std::string& path);
std::string format_laban_model(const LabanModel& model);
void write_laban_model(const LabanModel& model, const std::string& path); // atomic

} // namespace smd::laban
