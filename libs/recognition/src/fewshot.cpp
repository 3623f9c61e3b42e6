// Few-shot evaluation: learn each labelled action from K examples (thesis §4.2.5), recognize the
// held-out takes with the learned library (§4.2.3) and tabulate accuracy and confusions. The thesis
// reports 94% on short doodles and 90% on longer ones for user-trained gestures (§5.1).

#include <smd/recognition/fewshot.hpp>

#include <smd/error.hpp>
#include <smd/io.hpp>
#include <smd/recognition/learn.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <map>
#include <sstream>

namespace smd::recognition {

namespace fs = std::filesystem;

namespace {

bool hidden(const fs::path& p) { return !p.filename().empty() && p.filename().string().front() == '.'; }

bool take_like(const fs::path& p) {
    const std::string name = p.filename().string();
    const auto ends = [&](const std::string& suffix) {
        return name.size() >= suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
    };
    return ends(".json") || ends(".jsonl");
}

std::vector<fs::path> sorted_entries(const fs::path& dir) {
    std::vector<fs::path> out;
    for (const fs::directory_entry& e : fs::directory_iterator(dir))
        if (!hidden(e.path())) out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

} // namespace

std::vector<LabelledTake> read_labelled_takes(const std::string& dir, const std::string& track_id) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) throw Error(Location{dir, {}, {}, {}}, "is not a folder");
    std::vector<LabelledTake> out;
    std::size_t folders = 0;
    for (const fs::path& label_dir : sorted_entries(dir)) {
        if (!fs::is_directory(label_dir, ec)) continue;
        ++folders;
        for (const fs::path& file : sorted_entries(label_dir)) {
            if (!fs::is_regular_file(file, ec) || !take_like(file)) continue;
            const Take take = read_any_take(file.string());
            LabelledTake t;
            t.label = label_dir.filename().string();
            t.file = file.string();
            t.track = select_track(take, track_id, file.string());
            t.rate_hz = take.rate_hz;
            out.push_back(std::move(t));
        }
    }
    if (folders == 0)
        throw Error(Location{dir, {}, {}, {}}, "has no label folder (expected DIR/<action>/<take>.smd.json)");
    return out;
}

FewShotResult evaluate_few_shot(const std::vector<LabelledTake>& takes, const FewShotOptions& options) {
    if (options.shots < 2)
        throw Error("few-shot learning needs at least 2 shots, got " + std::to_string(options.shots));
    std::map<std::string, std::vector<const LabelledTake*>> by_label;
    for (const LabelledTake& t : takes)
        by_label[t.label].push_back(&t);

    FewShotResult result;
    result.shots = options.shots;
    Library library;
    for (const auto& [label, list] : by_label) {
        if (list.size() < options.shots + 1) {
            result.skipped.push_back(label);
            continue;
        }
        result.labels.push_back(label);
    }
    if (result.labels.empty())
        throw Error("no action has more than " + std::to_string(options.shots) + " takes to learn from and test on");

    for (std::size_t i = 0; i < result.labels.size(); ++i) {
        const std::string& label = result.labels[i];
        const auto& list = by_label[label];
        std::vector<Example> examples;
        for (std::size_t k = 0; k < options.shots; ++k)
            examples.push_back(*list[k]);
        const LearnedAction learned = learn_examples(examples, options.recognize.segmenter, nullptr, 2.0,
                                                     options.recognize.templates);
        ActionSpec spec;
        spec.name = label;
        spec.pattern = learned.pattern;
        if (options.recognize.templates.enabled) spec.templates = learned.templates;
        library.actions.push_back(spec);
        result.patterns.push_back(learned.pattern);
        if (options.progress) options.progress(i + 1, result.labels.size());
    }
    const bool has_idle =
        std::find(result.labels.begin(), result.labels.end(), options.idle_action) != result.labels.end();
    if (!has_idle) {
        ActionSpec idle;
        idle.name = options.idle_action;
        idle.pattern = "(T_STILL)+";
        idle.cyclic = true;
        idle.in_place = true;
        library.actions.push_back(idle);
    }

    result.columns = result.labels;
    result.columns.emplace_back("unknown");
    result.confusion.assign(result.labels.size(), std::vector<std::size_t>(result.columns.size(), 0));
    RecognizeOptions recognize = options.recognize;
    recognize.matcher.idle_action = options.idle_action;
    for (std::size_t i = 0; i < result.labels.size(); ++i) {
        const auto& list = by_label[result.labels[i]];
        for (std::size_t k = options.shots; k < list.size(); ++k) {
            const LabelledTake& t = *list[k];
            const TrackActions actions = recognize_track(t.track, t.rate_hz, library, recognize);
            std::string predicted = "unknown";
            std::size_t longest = 0;
            for (const ActionSegment& s : actions.actions) {
                if (s.action == options.idle_action && !has_idle) continue;
                const std::size_t length = s.last - s.first + 1;
                if (length > longest) {
                    longest = length;
                    predicted = s.action;
                }
            }
            const auto column = std::find(result.columns.begin(), result.columns.end(), predicted);
            const auto c = static_cast<std::size_t>(column == result.columns.end() ? result.columns.size() - 1
                                                                                   : column - result.columns.begin());
            ++result.confusion[i][c];
            ++result.total;
            if (c == i) ++result.correct;
            result.predictions.push_back({t.file, t.label, result.columns[c]});
        }
    }
    return result;
}

std::string format_few_shot(const FewShotResult& result) {
    std::ostringstream out;
    out << std::fixed << std::setprecision(1);
    out << "Few-shot recognition, " << result.shots << " shots: " << 100.0 * result.accuracy() << "% ("
        << result.correct << " of " << result.total << ")\n\n";
    std::size_t width = 7;
    for (const std::string& l : result.labels)
        width = std::max(width, l.size());
    for (std::size_t i = 0; i < result.labels.size(); ++i) {
        std::size_t total = 0;
        for (std::size_t n : result.confusion[i])
            total += n;
        out << "  " << std::left << std::setw(static_cast<int>(width)) << result.labels[i] << std::right << "  "
            << std::setw(3) << result.confusion[i][i] << "/" << std::left << std::setw(3) << total << std::right << "  "
            << result.patterns[i] << "\n";
    }
    if (!result.skipped.empty()) {
        out << "\nSkipped (fewer than " << result.shots + 1 << " takes):";
        for (const std::string& s : result.skipped)
            out << " " << s;
        out << "\n";
    }
    out << "\nConfusion matrix (rows: true action, columns: recognized as; column k is the k-th row's action, "
           "u = unknown):\n";
    out << std::string(width + 2, ' ');
    for (std::size_t c = 0; c < result.columns.size(); ++c)
        out << std::setw(4) << (c + 1 == result.columns.size() ? std::string("u") : std::to_string(c + 1));
    out << "\n";
    for (std::size_t i = 0; i < result.labels.size(); ++i) {
        out << std::setw(3) << i + 1 << " " << std::left << std::setw(static_cast<int>(width - 2)) << result.labels[i]
            << std::right;
        for (std::size_t n : result.confusion[i])
            out << std::setw(4) << (n == 0 ? std::string(".") : std::to_string(n));
        out << "\n";
    }
    return out.str();
}

std::string format_few_shot_json(const FewShotResult& result) {
    nlohmann::ordered_json j;
    j["shots"] = result.shots;
    j["accuracy"] = result.accuracy();
    j["correct"] = result.correct;
    j["total"] = result.total;
    j["labels"] = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < result.labels.size(); ++i) {
        std::size_t total = 0;
        for (std::size_t n : result.confusion[i])
            total += n;
        j["labels"].push_back({{"label", result.labels[i]},
                               {"pattern", result.patterns[i]},
                               {"correct", result.confusion[i][i]},
                               {"total", total}});
    }
    j["skipped"] = result.skipped;
    j["columns"] = result.columns;
    j["confusion"] = result.confusion;
    j["predictions"] = nlohmann::ordered_json::array();
    for (const FewShotPrediction& p : result.predictions)
        j["predictions"].push_back({{"file", p.file}, {"label", p.label}, {"predicted", p.predicted}});
    return j.dump(2) + "\n";
}

} // namespace smd::recognition
