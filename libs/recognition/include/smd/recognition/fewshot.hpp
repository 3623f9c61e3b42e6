#pragma once
// Few-shot evaluation of learned gestures (the thesis's user study of §4.2.5 / §5.1: actions taught
// with about three examples each, then recognized): learn every action from K labelled examples,
// recognize the others, count.

#include <smd/recognition/learn.hpp>
#include <smd/recognition/recognize.hpp>
#include <smd/track.hpp>

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace smd::recognition {

// Examples with their label set (learn.hpp).
using LabelledTake = Example;

// DIR/<label>/<file> for every regular file ending in .json or .jsonl (a take or a stream), files
// and folders in name order, hidden ones skipped. `track_id` picks the gesture's track in each take
// ("" = the only one). Throws smd::Error naming the file that does not read, and when DIR has no
// label folder.
std::vector<LabelledTake> read_labelled_takes(const std::string& dir, const std::string& track_id = "");

struct FewShotOptions {
    std::size_t shots = 3;           // examples learned from, per action (≥ 2)
    RecognizeOptions recognize;      // segmenter and matcher of the learning and recognition runs
    // Pauses are recognized as this action ("(T_STILL)+") unless a label already has the name.
    std::string idle_action = "Idle";
    // Called after each action is learned (index, count), for progress output.
    std::function<void(std::size_t, std::size_t)> progress;
};

struct FewShotPrediction {
    std::string file;
    std::string label;
    std::string predicted;  // an action, or "unknown"
};

struct FewShotResult {
    std::size_t shots = 0;
    std::vector<std::string> labels;          // actions evaluated, in name order
    std::vector<std::string> patterns;        // the pattern learned for each label
    std::vector<std::string> skipped;         // labels with fewer than shots + 1 examples
    std::vector<std::string> columns;         // labels, then "unknown"
    std::vector<std::vector<std::size_t>> confusion;  // [label][column]
    std::vector<FewShotPrediction> predictions;
    std::size_t correct = 0;
    std::size_t total = 0;
    double accuracy() const { return total == 0 ? 0.0 : static_cast<double>(correct) / static_cast<double>(total); }
};

// For each label (in name order) the first `shots` takes (in file order) train, the rest are
// recognized with the library of every learned action (+ Idle). A take's prediction is the action
// of its longest non-Idle segment (by samples), or "unknown" when it has none. Examples recorded at
// another rate than the label's first are resampled to it. Throws smd::Error for shots < 2, when no
// label has enough takes, or when an action cannot be learned (naming its files).
FewShotResult evaluate_few_shot(const std::vector<LabelledTake>& takes, const FewShotOptions& options = {});

// Text: accuracy, per-label accuracy and learned pattern, the confusion matrix.
std::string format_few_shot(const FewShotResult& result);
// {"shots", "accuracy", "correct", "total", "labels": [{"label","pattern","correct","total"}],
//  "skipped": [...], "columns": [...], "confusion": [[...]], "predictions": [{"file","label","predicted"}]}
std::string format_few_shot_json(const FewShotResult& result);

} // namespace smd::recognition
