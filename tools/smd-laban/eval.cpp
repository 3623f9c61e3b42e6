// smd-laban eval: a model's accuracies and confusion matrices on a labelled dataset, as text or JSON.
#include "commands.hpp"
#include "tool_support.hpp"

#include <smd/io.hpp>
#include <smd/laban/dataset.hpp>
#include <smd/laban/evaluation.hpp>
#include <smd/laban/features.hpp>
#include <smd/laban/model.hpp>

#include <memory>

namespace smd::laban_tool {

namespace {

using namespace smd::laban;

struct EvalOptions {
    std::string model, dataset, output = "-";
    bool json = false, no_per_action = false;
};

int eval(const EvalOptions& o) {
    const LabanModel model = read_laban_model(o.model);
    const LabanDataset dataset = read_laban_dataset(o.dataset);
    const std::string name = smd::display_name(o.dataset);
    const bool per_action = model.action_reading && !o.no_per_action;
    const LabanEvaluation e = evaluate_laban_model(model, dataset, name, per_action);
    const std::string title = std::string(to_string(model.method)) + " (" + format_feature_sets(model.feature_sets) +
                              (per_action ? ", per-action reading" : "") + ") on " + name;
    smd::write_text_atomic(o.output,
                           o.json ? format_evaluation_json(e.evaluation) : format_evaluation(e.evaluation, title));
    return smd::tools::kExitOk;
}

} // namespace

Subcommand add_eval(CLI::App& app) {
    auto o = std::make_shared<EvalOptions>();
    CLI::App* cmd = app.add_subcommand("eval", "accuracies and confusion matrices of a model on a dataset");
    cmd->add_option("DATASET", o->dataset, "labelled examples (smd-laban-dataset/1)")->required();
    cmd->add_option("--model", o->model, "model from train (*.laban.json)")->required();
    cmd->add_flag("--json", o->json, "write the evaluation as JSON");
    cmd->add_flag("--no-per-action", o->no_per_action,
                  "read every example with the model's general reading (by default an example whose shape is an "
                  "action of the model's per-action reading is read as that action)");
    cmd->add_option("-o,--output", o->output, "report to write; - is standard output")->capture_default_str();
    return {cmd, [o] { return eval(*o); }};
}

} // namespace smd::laban_tool
