#pragma once
// Evaluation of Laban Effort classifiers, whatever the method (thesis §4.4.1–§4.4.3): accuracy and
// confusion matrices per Factor (Space, Time, Weight), per Drive (the 8 Space × Time × Weight
// combinations, Fig. 4.24) and per State (Time × Weight, 4 classes, §4.4.3's "State classification"
// where Space is left out).
//
// Labels are +1 / −1 per Factor with the signs of docs/decisions.md#conventions; 0 means unlabelled in
// a truth and no answer in a prediction. An example counts in a matrix when its truth has every Factor
// the matrix needs; a prediction missing one of them lands in the matrix's last column, "none", and is
// wrong.

#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace smd::laban {

struct EffortLabel {
    int space = 0;  // +1 Direct, −1 Indirect, 0 unlabelled
    int time = 0;   // +1 Sudden, −1 Sustained
    int weight = 0; // +1 Strong, −1 Light
    friend bool operator==(const EffortLabel&, const EffortLabel&) = default;
};

enum class Factor { space, time, weight };

inline constexpr std::size_t kDrives = 8;
inline constexpr std::size_t kEffortStates = 4;

// The element name of one side of a Factor: (space, +1) → "Direct", (weight, −1) → "Light".
const char* element_name(Factor factor, int sign);
// Value of a label's Factor.
int factor_value(const EffortLabel& label, Factor factor);

// Drives in a fixed order: index = 4·[space = −1] + 2·[time = −1] + [weight = −1], i.e. Punch, Dab,
// Press, Glide, Slash, Flick, Wring, Float.
const std::array<const char*, kDrives>& drive_names();
// "Direct/Sudden/Strong" for drive 0.
std::string drive_elements(std::size_t drive);
EffortLabel drive_label(std::size_t drive);
// The drive index of a label with all three Factors ±1; kDrives otherwise.
std::size_t drive_index(const EffortLabel& label);

// States (Time × Weight): index = 2·[time = −1] + [weight = −1]: "Sudden/Strong", "Sudden/Light",
// "Sustained/Strong", "Sustained/Light".
const std::array<const char*, kEffortStates>& state_names();
// kEffortStates when time or weight is 0.
std::size_t state_index(const EffortLabel& label);

// Rows are true classes, columns predicted classes plus a last "none" column.
struct ConfusionMatrix {
    std::vector<std::string> classes;
    std::vector<std::size_t> counts; // classes × (classes + 1), row-major

    std::size_t at(std::size_t truth, std::size_t predicted) const {
        return counts[truth * (classes.size() + 1) + predicted];
    }
    std::size_t total() const;
    std::size_t correct() const;
    // correct / total; NaN when no example was counted.
    double accuracy() const;
};

struct Evaluation {
    std::size_t examples = 0;
    ConfusionMatrix space, time, weight, drive, state;
};

// Throws smd::Error (naming the example index) when the sizes differ or a value is not −1, 0 or 1.
Evaluation evaluate(std::span<const EffortLabel> truths, std::span<const EffortLabel> predictions);

// A readable report: a title line (when given), accuracies, then the five matrices.
std::string format_evaluation(const Evaluation& evaluation, const std::string& title = "");
// {"examples": n, "space": {"classes": [...], "columns": [..., "none"], "confusion": [[...]],
//  "total": n, "correct": c, "accuracy": a | null}, "time": ..., "weight": ..., "drive": ..., "state": ...}
std::string format_evaluation_json(const Evaluation& evaluation);

} // namespace smd::laban
