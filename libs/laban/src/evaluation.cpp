// Evaluation of Laban Effort classifiers (evaluation.hpp): the per-Factor, per-Drive (thesis
// Fig. 4.24–4.26) and per-State (Time × Weight, §4.4.2 Fig. 4.27 and §4.4.3) confusion matrices and
// accuracies, as text and JSON. Method-agnostic: the HMM and naive Bayes classifiers are compared
// with the same counts.

#include <smd/laban/evaluation.hpp>

#include <smd/error.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace smd::laban {

namespace {

constexpr std::array<const char*, kDrives> kDriveNames = {"Punch", "Dab",   "Press", "Glide",
                                                          "Slash", "Flick", "Wring", "Float"};
constexpr std::array<const char*, kEffortStates> kStateNames = {"Sudden/Strong", "Sudden/Light", "Sustained/Strong",
                                                                "Sustained/Light"};

ConfusionMatrix empty_matrix(std::vector<std::string> classes) {
    ConfusionMatrix m;
    m.counts.assign(classes.size() * (classes.size() + 1), 0);
    m.classes = std::move(classes);
    return m;
}

// Class index of a ±1 Factor value: +1 → 0, −1 → 1, 0 → 2 (none).
std::size_t sign_index(int v) { return v > 0 ? 0 : v < 0 ? 1 : 2; }

void count(ConfusionMatrix& m, std::size_t truth, std::size_t predicted) {
    const std::size_t n = m.classes.size();
    if (truth >= n) return;
    m.counts[truth * (n + 1) + std::min(predicted, n)] += 1;
}

void check_label(const EffortLabel& l, std::size_t index, const char* which) {
    for (int v : {l.space, l.time, l.weight})
        if (v < -1 || v > 1) {
            Location location;
            location.where = std::string(which) + " " + std::to_string(index);
            throw Error(location, "Effort values are -1, 0 or 1, found " + std::to_string(v));
        }
}

std::string percent(double accuracy) {
    if (std::isnan(accuracy)) return "n/a";
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.1f%%", 100.0 * accuracy);
    return buffer;
}

void format_matrix(std::ostringstream& out, const std::string& title, const ConfusionMatrix& m) {
    out << "\n"
        << title << " confusion (rows: truth, columns: prediction), accuracy " << percent(m.accuracy()) << " ("
        << m.correct() << "/" << m.total() << ")\n";
    std::size_t width = 4;
    for (const std::string& c : m.classes)
        width = std::max(width, c.size());
    const std::size_t n = m.classes.size();
    auto pad = [&](const std::string& s) { return s + std::string(width + 2 - std::min(width + 2, s.size()), ' '); };
    out << pad("");
    for (const std::string& c : m.classes)
        out << pad(c);
    out << "none\n";
    for (std::size_t r = 0; r < n; ++r) {
        out << pad(m.classes[r]);
        for (std::size_t c = 0; c <= n; ++c)
            out << (c < n ? pad(std::to_string(m.at(r, c))) : std::to_string(m.at(r, c)));
        out << "\n";
    }
}

nlohmann::ordered_json matrix_json(const ConfusionMatrix& m) {
    nlohmann::ordered_json j;
    j["classes"] = m.classes;
    std::vector<std::string> columns = m.classes;
    columns.emplace_back("none");
    j["columns"] = columns;
    nlohmann::ordered_json rows = nlohmann::ordered_json::array();
    const std::size_t n = m.classes.size();
    for (std::size_t r = 0; r < n; ++r)
        rows.push_back(std::vector<std::size_t>(m.counts.begin() + static_cast<std::ptrdiff_t>(r * (n + 1)),
                                                m.counts.begin() + static_cast<std::ptrdiff_t>((r + 1) * (n + 1))));
    j["confusion"] = rows;
    j["total"] = m.total();
    j["correct"] = m.correct();
    const double a = m.accuracy();
    if (std::isnan(a))
        j["accuracy"] = nullptr;
    else
        j["accuracy"] = a;
    return j;
}

} // namespace

const char* element_name(Factor factor, int sign) {
    switch (factor) {
    case Factor::space: return sign > 0 ? "Direct" : "Indirect";
    case Factor::time: return sign > 0 ? "Sudden" : "Sustained";
    case Factor::weight: return sign > 0 ? "Strong" : "Light";
    }
    return "";
}

int factor_value(const EffortLabel& label, Factor factor) {
    switch (factor) {
    case Factor::space: return label.space;
    case Factor::time: return label.time;
    case Factor::weight: return label.weight;
    }
    return 0;
}

const std::array<const char*, kDrives>& drive_names() { return kDriveNames; }
const std::array<const char*, kEffortStates>& state_names() { return kStateNames; }

EffortLabel drive_label(std::size_t drive) {
    if (drive >= kDrives) throw Error("drive index " + std::to_string(drive) + " is not in [0, 8)");
    return {drive & 4u ? -1 : 1, drive & 2u ? -1 : 1, drive & 1u ? -1 : 1};
}

std::string drive_elements(std::size_t drive) {
    const EffortLabel l = drive_label(drive);
    return std::string(element_name(Factor::space, l.space)) + "/" + element_name(Factor::time, l.time) + "/" +
           element_name(Factor::weight, l.weight);
}

std::size_t drive_index(const EffortLabel& l) {
    if (l.space == 0 || l.time == 0 || l.weight == 0) return kDrives;
    return (l.space < 0 ? 4u : 0u) + (l.time < 0 ? 2u : 0u) + (l.weight < 0 ? 1u : 0u);
}

std::size_t state_index(const EffortLabel& l) {
    if (l.time == 0 || l.weight == 0) return kEffortStates;
    return (l.time < 0 ? 2u : 0u) + (l.weight < 0 ? 1u : 0u);
}

std::size_t ConfusionMatrix::total() const {
    std::size_t s = 0;
    for (std::size_t c : counts)
        s += c;
    return s;
}

std::size_t ConfusionMatrix::correct() const {
    std::size_t s = 0;
    for (std::size_t i = 0; i < classes.size(); ++i)
        s += at(i, i);
    return s;
}

double ConfusionMatrix::accuracy() const {
    const std::size_t n = total();
    return n == 0 ? std::numeric_limits<double>::quiet_NaN() : static_cast<double>(correct()) / static_cast<double>(n);
}

Evaluation evaluate(std::span<const EffortLabel> truths, std::span<const EffortLabel> predictions) {
    if (truths.size() != predictions.size())
        throw Error("evaluation: " + std::to_string(truths.size()) + " truths for " +
                    std::to_string(predictions.size()) + " predictions");
    Evaluation e;
    e.examples = truths.size();
    e.space = empty_matrix({"Direct", "Indirect"});
    e.time = empty_matrix({"Sudden", "Sustained"});
    e.weight = empty_matrix({"Strong", "Light"});
    e.drive = empty_matrix(std::vector<std::string>(kDriveNames.begin(), kDriveNames.end()));
    e.state = empty_matrix(std::vector<std::string>(kStateNames.begin(), kStateNames.end()));
    for (std::size_t k = 0; k < truths.size(); ++k) {
        const EffortLabel& t = truths[k];
        const EffortLabel& p = predictions[k];
        check_label(t, k, "truth");
        check_label(p, k, "prediction");
        count(e.space, sign_index(t.space), sign_index(p.space));
        count(e.time, sign_index(t.time), sign_index(p.time));
        count(e.weight, sign_index(t.weight), sign_index(p.weight));
        count(e.drive, drive_index(t), drive_index(p));
        count(e.state, state_index(t), state_index(p));
    }
    return e;
}

std::string format_evaluation(const Evaluation& e, const std::string& title) {
    std::ostringstream out;
    if (!title.empty()) out << title << "\n";
    out << "examples " << e.examples << "\n";
    out << "accuracy: space " << percent(e.space.accuracy()) << ", time " << percent(e.time.accuracy()) << ", weight "
        << percent(e.weight.accuracy()) << ", drive " << percent(e.drive.accuracy()) << ", state (time x weight) "
        << percent(e.state.accuracy()) << "\n";
    format_matrix(out, "Space", e.space);
    format_matrix(out, "Time", e.time);
    format_matrix(out, "Weight", e.weight);
    format_matrix(out, "Drive", e.drive);
    format_matrix(out, "State", e.state);
    return out.str();
}

std::string format_evaluation_json(const Evaluation& e) {
    nlohmann::ordered_json j;
    j["examples"] = e.examples;
    j["space"] = matrix_json(e.space);
    j["time"] = matrix_json(e.time);
    j["weight"] = matrix_json(e.weight);
    j["drive"] = matrix_json(e.drive);
    j["state"] = matrix_json(e.state);
    return j.dump(2) + "\n";
}

} // namespace smd::laban
