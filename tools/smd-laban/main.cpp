// smd-laban: Laban Effort analysis (thesis §4.3–§4.4). `features` writes a take segment's per-sample
// signals or its 50 statistics (§4.3, §4.4.1); `train` and `eval` train and evaluate the naive Bayes
// (§4.4.1) or the Drive / Element HMM classifiers (§4.4.2) on a dataset manifest
// (smd-laban-dataset/1); `classify` writes the Effort of every segment into an action list (§5.5);
// `fit-hmm` trains one Gaussian HMM by Baum–Welch on a sequence file.
#include "tool_support.hpp"

#include <smd/io.hpp>
#include <smd/laban/dataset.hpp>
#include <smd/laban/features.hpp>
#include <smd/laban/hmm.hpp>
#include <smd/laban/hmm_classifier.hpp>
#include <smd/laban/hmm_io.hpp>
#include <smd/laban/model.hpp>

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <iostream>
#include <optional>

namespace {

using namespace smd::laban;

// A model whose transitions only go i → i and i → i + 1 and that starts in state 0.
bool is_left_right(const GaussianHmm& m) {
    for (std::size_t i = 0; i < m.states; ++i) {
        if (i > 0 && m.start[i] != 0.0) return false;
        for (std::size_t j = 0; j < m.states; ++j)
            if (j != i && j != i + 1 && m.trans[i * m.states + j] != 0.0) return false;
    }
    return true;
}

struct FitOptions {
    std::string data, init, output;
    std::optional<std::size_t> states, iterations;
    std::optional<std::string> topology, covariance;
    double tolerance = 1e-4, min_var = 1e-6;
    bool quiet = false;
};

int usage(const std::string& message) {
    std::cerr << "smd-laban: error: " << message << " (see --help)\n";
    return smd::tools::kExitUsage;
}

int fit_hmm(const FitOptions& o) {
    if (!o.iterations) return usage("fit-hmm needs --iterations");
    if (o.init.empty() && (!o.states || !o.topology))
        return usage("fit-hmm needs --states and --topology, or --init MODEL.json");
    const std::vector<Sequence> data = read_sequences(o.data);
    const std::string data_name = smd::display_name(o.data);
    GaussianHmm model;
    if (!o.init.empty()) {
        model = read_hmm(o.init);
        const std::string init_name = smd::display_name(o.init);
        const char* topology = is_left_right(model) ? "left-right" : "ergodic";
        const char* covariance = model.covariance == Covariance::diag ? "diag" : "full";
        if (o.states && *o.states != model.states)
            return usage("--states " + std::to_string(*o.states) + " disagrees with " + init_name + ", which has " +
                         std::to_string(model.states) + " states; omit --states with --init");
        if (o.topology && *o.topology != topology)
            return usage("--topology " + *o.topology + " disagrees with " + init_name + ", whose transitions are " +
                         topology + "; omit --topology with --init");
        if (o.covariance && *o.covariance != covariance)
            return usage("--covariance " + *o.covariance + " disagrees with " + init_name + ", whose covariances are " +
                         covariance + "; omit --covariance with --init");
    } else {
        const HmmParams params{o.covariance == "full" ? Covariance::full : Covariance::diag, o.min_var};
        const Topology topology = *o.topology == "ergodic" ? Topology::ergodic : Topology::left_right;
        model = smd::tools::within_file(data_name, [&] { return initialize(data, *o.states, topology, params); });
    }
    const bool progress = !o.quiet && isatty(STDERR_FILENO) != 0;
    FitParams params;
    params.max_iterations = *o.iterations;
    params.tolerance = o.tolerance;
    params.min_var = o.min_var;
    if (progress)
        params.progress = [&](std::size_t k, double ll) {
            std::cerr << "\rsmd-laban: iteration " << k << " of " << *o.iterations << ", log-likelihood " << ll
                      << "   " << std::flush;
        };
    const FitResult result = smd::tools::within_file(data_name, [&] { return fit(model, data, params); });
    if (progress) std::cerr << (result.converged ? "\nsmd-laban: converged\n" : "\n");
    write_hmm(result.model, o.output, result.log_likelihood_history);
    return smd::tools::kExitOk;
}

struct FeatureOptions {
    std::string take, track, sets = "all", output = "-";
    std::optional<std::size_t> first, last;
    bool stats = false;
};

int features(const FeatureOptions& o) {
    if (o.first.has_value() != o.last.has_value()) return usage("features needs both --first and --last, or neither");
    const smd::Take take = smd::read_any_take(o.take);
    const std::string name = smd::display_name(o.take);
    const smd::Track& track = smd::select_track(take, o.track, name);
    const unsigned sets = parse_feature_sets(o.sets);
    const std::size_t first = o.first.value_or(0), last = o.last.value_or(track.empty() ? 0 : track.size() - 1);
    nlohmann::ordered_json j;
    j["take"] = name;
    j["track"] = track.id;
    j["first"] = first;
    j["last"] = last;
    if (o.stats) {
        const std::vector<double> values =
            smd::tools::within_file(name, [&] { return segment_statistics(track, first, last, sets); });
        j["sets"] = format_feature_sets(sets);
        j["names"] = statistic_names(sets);
        j["statistics"] = values;
    } else {
        const Sequence s = smd::tools::within_file(name, [&] { return feature_sequence(track, first, last, sets); });
        j["sets"] = format_feature_sets(sets);
        j["names"] = signal_names(sets);
        // The {"sequences": ...} data format of fit-hmm: one sequence, frames × signals.
        nlohmann::ordered_json frames = nlohmann::ordered_json::array();
        for (std::size_t t = 0; t < s.frames; ++t)
            frames.push_back(std::vector<double>(s.frame(t), s.frame(t) + s.dimension));
        j["sequences"] = nlohmann::ordered_json::array({frames});
    }
    smd::write_text_atomic(o.output, j.dump() + "\n");
    return smd::tools::kExitOk;
}

struct TrainOptions {
    std::string dataset, method, features = "all", output;
    LabanTrainParams params;
    bool quiet = false;
};

int train(TrainOptions o) {
    const LabanDataset dataset = read_laban_dataset(o.dataset);
    const std::string name = smd::display_name(o.dataset);
    o.params.method = parse_laban_method(o.method);
    o.params.feature_sets = parse_feature_sets(o.features);
    o.params.dataset_name = name;
    const bool progress = !o.quiet && isatty(STDERR_FILENO) != 0;
    if (progress) {
        std::cerr << "smd-laban: training " << o.method << " on " << dataset.examples.size() << " examples of " << name
                  << "\n";
        o.params.hmm.progress = [](std::size_t done, std::size_t total) {
            std::cerr << "\rsmd-laban: trained " << done << " of " << total << " HMMs" << (done == total ? "\n" : "")
                      << std::flush;
        };
    }
    const LabanModel model = train_laban_model(dataset, name, o.params);
    write_laban_model(model, o.output);
    if (!o.quiet && model.method == LabanMethod::naive_bayes) {
        const auto& nb = std::get<DriveNaiveBayes>(model.classifier);
        auto list = [&](const char* axis, const AxisNaiveBayes& a) {
            std::cerr << "smd-laban: " << axis << ": " << a.features.size() << " features kept:";
            for (const std::string& f : kept_feature_names(a, nb.feature_names)) std::cerr << ' ' << f;
            std::cerr << "\n";
        };
        list("space", nb.space);
        list("time", nb.time);
        list("weight", nb.weight);
    }
    return smd::tools::kExitOk;
}

struct EvalOptions {
    std::string model, dataset, output = "-";
    bool json = false;
};

int eval(const EvalOptions& o) {
    const LabanModel model = read_laban_model(o.model);
    const LabanDataset dataset = read_laban_dataset(o.dataset);
    const std::string name = smd::display_name(o.dataset);
    const LabanEvaluation e = evaluate_laban_model(model, dataset, name);
    const std::string title = std::string(to_string(model.method)) + " (" + format_feature_sets(model.feature_sets) +
                              ") on " + name;
    smd::write_text_atomic(o.output, o.json ? format_evaluation_json(e.evaluation) : format_evaluation(e.evaluation, title));
    return smd::tools::kExitOk;
}

struct ClassifyCommand {
    std::string model, take, actions, output = "-";
    bool keep = false, quiet = false, space = false;
};

int classify_take(const ClassifyCommand& o) {
    const std::string model_path = o.model.empty() ? smd::tools::bundled_data("laban/default.laban.json") : o.model;
    const LabanModel model = read_laban_model(model_path);
    const smd::Take take = smd::read_any_take(o.take);
    smd::ActionList actions = smd::read_actions(o.actions);
    smd::laban::ClassifyOptions options;
    options.overwrite = !o.keep;
    options.space = o.space;
    const ClassifyReport report = smd::tools::within_file(smd::display_name(o.actions), [&] {
        return classify_actions(model, take, actions, options);
    });
    smd::write_actions(actions, o.output);
    if (!o.quiet)
        std::cerr << "smd-laban: " << report.classified << " segments classified, " << report.skipped
                  << " left as they were (Idle, unknown, or already with an effort)\n";
    return smd::tools::kExitOk;
}

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"Laban Effort analysis: features, classifier training and evaluation, classification of action lists, "
                 "plain HMM training. Exit 0 ok, 1 bad input, 2 usage.",
                 "smd-laban"};
    smd::tools::add_common_flags(app, SMD_VERSION);
    app.require_subcommand(1);

    FitOptions fit;
    CLI::App* fit_cmd = app.add_subcommand("fit-hmm", "train one Gaussian HMM by Baum–Welch (smd-hmm/1 out)");
    fit_cmd->add_option("DATA", fit.data, "sequences: {\"sequences\": [[[f1..fD], ...], ...]}; - reads stdin")
        ->required();
    fit_cmd->add_option("--init", fit.init, "smd-hmm/1 model to start from (default: equal-length segmentation)");
    fit_cmd->add_option("--states", fit.states, "number of states")->check(CLI::Range(1, 1000));
    fit_cmd->add_option("--topology", fit.topology, "transitions")->check(CLI::IsMember({"left-right", "ergodic"}));
    fit_cmd->add_option("--covariance", fit.covariance, "emission covariances (default diag)")
        ->check(CLI::IsMember({"diag", "full"}));
    fit_cmd->add_option("--iterations", fit.iterations, "at most K Baum–Welch iterations (0: the initial model)");
    fit_cmd->add_option("--tol", fit.tolerance, "stop when the log-likelihood gains less; negative runs all K")
        ->capture_default_str();
    fit_cmd->add_option("--min-var", fit.min_var, "variance floor")->capture_default_str()->check(CLI::PositiveNumber);
    fit_cmd->add_option("-o,--output", fit.output, "model to write (with its log_likelihood_history); - is stdout")
        ->required();
    fit_cmd->add_flag("-q,--quiet", fit.quiet, "no progress output");

    FeatureOptions feat;
    CLI::App* feat_cmd = app.add_subcommand("features", "per-sample Laban signals (or the 50 statistics) of a take");
    feat_cmd->add_option("TAKE", feat.take, "take or stream; - reads standard input")->required();
    feat_cmd->add_option("--track", feat.track, "track (default: the only one)");
    feat_cmd->add_option("--first", feat.first, "first sample of the segment (inclusive)");
    feat_cmd->add_option("--last", feat.last, "last sample of the segment (inclusive)");
    feat_cmd->add_option("--sets", feat.sets, "feature sets: euclidean, equi-affine, moving-frame joined by +, or all")
        ->capture_default_str();
    feat_cmd->add_flag("--stats", feat.stats, "write the segment statistics (mean, std) of the --sets signals instead (50 with all)");
    feat_cmd->add_option("-o,--output", feat.output, "file to write; - is standard output")->capture_default_str();

    TrainOptions tr;
    CLI::App* train_cmd = app.add_subcommand("train", "train an Effort classifier on a labelled dataset (*.laban.json out)");
    train_cmd->add_option("DATASET", tr.dataset, "labelled examples (smd-laban-dataset/1)")->required();
    train_cmd->add_option("--method", tr.method, "nb (naive Bayes, §4.4.1), hmm-drive or hmm-element (§4.4.2)")
        ->required()
        ->check(CLI::IsMember({"nb", "hmm-drive", "hmm-element"}));
    train_cmd->add_option("--features", tr.features, "feature sets: euclidean, equi-affine, moving-frame joined by +, or all")
        ->capture_default_str();
    train_cmd->add_option("--states", tr.params.hmm.states, "HMMs: left-to-right states")
        ->capture_default_str()
        ->check(CLI::Range(1, 100));
    train_cmd->add_option("--variants", tr.params.hmm.augment.variants, "HMMs: sub-sampled copies of each training curve")
        ->capture_default_str()
        ->check(CLI::Range(1, 1000));
    train_cmd->add_option("--iterations", tr.params.hmm.max_iterations, "HMMs: at most K Baum–Welch iterations each")
        ->capture_default_str();
    train_cmd->add_option("--folds", tr.params.naive_bayes.folds, "nb: cross-validation folds of the feature selection")
        ->capture_default_str()
        ->check(CLI::Range(2, 100));
    train_cmd->add_option("--seed", tr.params.hmm.seed, "seed of the sub-sampling (HMMs) and of the folds (nb)")
        ->capture_default_str()
        ->each([&](const std::string&) { tr.params.naive_bayes.seed = tr.params.hmm.seed; });
    train_cmd->add_option("--note", tr.params.note, "a line on where the data came from, kept in the model's provenance");
    train_cmd->add_option("-o,--output", tr.output, "model to write; - is standard output")->required();
    train_cmd->add_flag("-q,--quiet", tr.quiet, "no progress output");

    EvalOptions ev;
    CLI::App* eval_cmd = app.add_subcommand("eval", "accuracies and confusion matrices of a model on a dataset");
    eval_cmd->add_option("DATASET", ev.dataset, "labelled examples (smd-laban-dataset/1)")->required();
    eval_cmd->add_option("--model", ev.model, "model from train (*.laban.json)")->required();
    eval_cmd->add_flag("--json", ev.json, "write the evaluation as JSON");
    eval_cmd->add_option("-o,--output", ev.output, "report to write; - is standard output")->capture_default_str();

    ClassifyCommand cl;
    CLI::App* classify_cmd =
        app.add_subcommand("classify", "write the Effort of every action segment into an action list");
    classify_cmd->add_option("TAKE", cl.take, "take or stream the action list was recognized from")->required();
    classify_cmd->add_option("--actions", cl.actions, "action list (smd-recognize's output); - reads stdin")->required();
    classify_cmd->add_option("--model", cl.model, "Laban model (default: the bundled data/laban/default.laban.json)");
    classify_cmd->add_flag("--keep", cl.keep, "keep efforts already in the list");
    classify_cmd->add_flag("--space", cl.space,
                           "also write Space (left out by default: §4.4.3, drawing an action Direct or Indirect "
                           "changes its tokens)");
    classify_cmd->add_option("-o,--output", cl.output, "action list to write; - is standard output")->capture_default_str();
    classify_cmd->add_flag("-q,--quiet", cl.quiet, "no summary on stderr");

    return smd::tools::run(app, argc, argv, [&] {
        if (fit_cmd->parsed()) return fit_hmm(fit);
        if (train_cmd->parsed()) return train(tr);
        if (eval_cmd->parsed()) return eval(ev);
        if (classify_cmd->parsed()) return classify_take(cl);
        return features(feat);
    });
}
