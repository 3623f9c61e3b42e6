// smd-laban train: an Effort classifier (naive Bayes §4.4.1, Drive or Element HMMs §4.4.2) trained on
// a labelled dataset (smd-laban-dataset/1), written as a *.laban.json model.
#include "commands.hpp"
#include "tool_support.hpp"

#include <smd/io.hpp>
#include <smd/library.hpp>
#include <smd/laban/dataset.hpp>
#include <smd/laban/features.hpp>
#include <smd/laban/model.hpp>
#include <smd/laban/naive_bayes.hpp>

#include <iostream>
#include <memory>

namespace smd::laban_tool {

namespace {

using namespace smd::laban;

struct TrainOptions {
    std::string dataset, method, features = "all", output, actions;
    LabanTrainParams params;
    bool quiet = false;
};

int train(TrainOptions o) {
    const LabanDataset dataset = read_laban_dataset(o.dataset);
    const std::string name = smd::display_name(o.dataset);
    o.params.method = parse_laban_method(o.method);
    o.params.feature_sets = parse_feature_sets(o.features);
    o.params.dataset_name = name;
    if (!o.actions.empty()) {
        if (o.method != "logistic")
            throw smd::Error("--actions trains a per-action reading, which needs --method logistic (not " + o.method + ")");
        for (const smd::ActionSpec& a : smd::read_library(o.actions).actions) o.params.action_names.insert(a.name);
    }
    if (smd::tools::progress_wanted(o.quiet)) {
        std::cerr << "smd-laban: training " << o.method << " on " << dataset.examples.size() << " examples of " << name
                  << "\n";
        o.params.hmm.progress = [](std::size_t done, std::size_t total) {
            std::cerr << "\rsmd-laban: trained " << done << " of " << total << " HMMs" << (done == total ? "\n" : "")
                      << std::flush;
        };
    }
    const LabanModel model = train_laban_model(dataset, name, o.params);
    write_laban_model(model, o.output);
    if (!o.quiet && model.action_reading)
        std::cerr << "smd-laban: action reading of " << model.action_reading->actions.size() << " actions, trained on "
                  << model.action_reading->examples << " of their examples\n";
    if (!o.quiet && model.method == LabanMethod::naive_bayes) {
        const auto& nb = std::get<DriveNaiveBayes>(model.classifier);
        auto list = [&](const char* axis, const AxisNaiveBayes& a) {
            std::cerr << "smd-laban: " << axis << ": " << a.features.size() << " features kept:";
            for (const std::string& f : kept_feature_names(a, nb.feature_names))
                std::cerr << ' ' << f;
            std::cerr << "\n";
        };
        list("space", nb.space);
        list("time", nb.time);
        list("weight", nb.weight);
    }
    return smd::tools::kExitOk;
}

} // namespace

Subcommand add_train(CLI::App& app) {
    auto o = std::make_shared<TrainOptions>();
    CLI::App* cmd = app.add_subcommand("train", "train an Effort classifier on a labelled dataset (*.laban.json out)");
    cmd->add_option("DATASET", o->dataset, "labelled examples (smd-laban-dataset/1)")->required();
    cmd->add_option("--method", o->method,
                    "nb (naive Bayes, §4.4.1), hmm-drive or hmm-element (§4.4.2), or logistic (logistic regression "
                    "per Factor over the same statistics as nb)")
        ->required()
        ->check(CLI::IsMember({"nb", "hmm-drive", "hmm-element", "logistic"}));
    cmd->add_option("--features", o->features,
                    "feature sets: euclidean, equi-affine, moving-frame joined by +, or all; +per-size normalizes "
                    "them by the segment's size")
        ->capture_default_str();
    cmd->add_option("--c", o->params.logistic.c, "logistic: inverse regularization C")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    cmd->add_option("--states", o->params.hmm.states, "HMMs: left-to-right states")
        ->capture_default_str()
        ->check(CLI::Range(1, 100));
    cmd->add_option("--variants", o->params.hmm.augment.variants, "HMMs: sub-sampled copies of each training curve")
        ->capture_default_str()
        ->check(CLI::Range(1, 1000));
    cmd->add_option("--iterations", o->params.hmm.max_iterations, "HMMs: at most K Baum–Welch iterations each")
        ->capture_default_str();
    cmd->add_option("--folds", o->params.naive_bayes.folds, "nb: cross-validation folds of the feature selection")
        ->capture_default_str()
        ->check(CLI::Range(2, 100));
    TrainOptions* options = o.get();
    cmd->add_option("--seed", o->params.hmm.seed, "seed of the sub-sampling (HMMs) and of the folds (nb)")
        ->capture_default_str()
        ->each([options](const std::string&) { options->params.naive_bayes.seed = options->params.hmm.seed; });
    cmd->add_option("--actions", o->actions,
                    "logistic: a library (smd-library/1) whose actions' examples (their shape is the action's name) "
                    "also train a per-action reading of Time and Weight, used on segments of those actions")
        ->check(CLI::ExistingFile);
    cmd->add_option("--note", o->params.note, "a line on where the data came from, kept in the model's provenance");
    cmd->add_option("-o,--output", o->output, "model to write; - is standard output")->required();
    cmd->add_flag("-q,--quiet", o->quiet, "no progress output");
    return {cmd, [o] { return train(*o); }};
}

} // namespace smd::laban_tool
