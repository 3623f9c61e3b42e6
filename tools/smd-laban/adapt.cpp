// smd-laban adapt: a logistic Laban model calibrated to one performer (issue 20): by a short neutral
// performance (each axis's boundary moved to it), by a few labelled examples (each axis's margin
// recalibrated), or both (model.hpp, adapt_laban_model).
#include "commands.hpp"
#include "tool_support.hpp"

#include <smd/io.hpp>
#include <smd/laban/dataset.hpp>
#include <smd/laban/model.hpp>

#include <iostream>
#include <memory>

namespace smd::laban_tool {

namespace {

using namespace smd::laban;

struct AdaptOptions {
    std::string model = "default", neutral, labelled, output;
    bool quiet = false;
};

int adapt(const AdaptOptions& o) {
    if (o.neutral.empty() && o.labelled.empty())
        return usage("adapt needs --neutral (a neutral performance) or --labelled (labelled examples), or both");
    const LabanModel model = read_laban_model(smd::tools::laban_model_file("--model", o.model, {"default"}));
    std::vector<ExampleTrack> neutral, labelled;
    std::vector<EffortLabel> labels;
    if (!o.neutral.empty()) neutral = load_examples(read_laban_dataset(o.neutral), smd::display_name(o.neutral));
    if (!o.labelled.empty()) {
        const LabanDataset d = read_laban_dataset(o.labelled);
        labelled = load_examples(d, smd::display_name(o.labelled));
        for (const LabelledExample& x : d.examples)
            labels.push_back({x.space, x.time, x.weight});
    }
    AdaptReport report;
    const LabanModel adapted = adapt_laban_model(model, neutral, labelled, labels, &report);
    write_laban_model(adapted, o.output);
    if (!o.quiet)
        std::cerr << "smd-laban: adapted to " << report.neutral << " neutral and " << report.labelled
                  << " labelled examples; intercepts moved by space " << report.shift.space << ", time "
                  << report.shift.time << ", weight " << report.shift.weight << "; margins scaled by "
                  << report.gain.space << ", " << report.gain.time << ", " << report.gain.weight << "\n";
    return smd::tools::kExitOk;
}

} // namespace

Subcommand add_adapt(CLI::App& app) {
    auto o = std::make_shared<AdaptOptions>();
    CLI::App* cmd = app.add_subcommand(
        "adapt", "calibrate a logistic model to a performer: a short neutral performance and/or a few labelled examples");
    cmd->add_option("--model", o->model, "logistic Laban model, or 'default'")->capture_default_str();
    cmd->add_option("--neutral", o->neutral,
                    "the performer moving with no particular Effort (smd-laban-dataset/1; labels ignored): each "
                    "Factor's boundary moves to it");
    cmd->add_option("--labelled", o->labelled,
                    "a few of the performer's labelled examples (smd-laban-dataset/1): each Factor's margin is "
                    "recalibrated on them");
    cmd->add_option("-o,--output", o->output, "adapted model to write; - is standard output")->required();
    cmd->add_flag("-q,--quiet", o->quiet, "no summary on stderr");
    return {cmd, [o] { return adapt(*o); }};
}

} // namespace smd::laban_tool
