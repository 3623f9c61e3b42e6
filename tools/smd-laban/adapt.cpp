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
    std::string model = "default", neutral, labelled, output, method = "map";
    double prior_c = 0.1;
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
    AdaptParams params;
    params.labelled = o.method == "platt" ? AdaptParams::Labelled::platt : AdaptParams::Labelled::map;
    params.prior_c = o.prior_c;
    const LabanModel adapted = adapt_laban_model(model, neutral, labelled, labels, &report, params);
    write_laban_model(adapted, o.output);
    if (!o.quiet) {
        std::cerr << "smd-laban: adapted to " << report.neutral << " neutral and " << report.labelled
                  << " labelled examples; intercepts moved by space " << report.shift.space << ", time "
                  << report.shift.time << ", weight " << report.shift.weight;
        if (params.labelled == AdaptParams::Labelled::platt)
            std::cerr << "; margins scaled by " << report.gain.space << ", " << report.gain.time << ", "
                      << report.gain.weight;
        else if (report.refitted > 0)
            std::cerr << "; " << report.refitted << " Factors refitted with the model as their prior (C = "
                      << params.prior_c << ")";
        std::cerr << "\n";
    }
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
                    "a few of the performer's labelled examples (smd-laban-dataset/1): each Factor is refitted on "
                    "them (see --method)");
    cmd->add_option("--method", o->method,
                    "with --labelled: map refits each Factor with the model's weights as the prior; platt only "
                    "rescales and shifts each Factor's margin")
        ->capture_default_str()
        ->check(CLI::IsMember({"map", "platt"}));
    cmd->add_option("--prior-c", o->prior_c,
                    "map: inverse strength of the prior (small: stay near the model; large: fit the examples)")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    cmd->add_option("-o,--output", o->output, "adapted model to write; - is standard output")->required();
    cmd->add_flag("-q,--quiet", o->quiet, "no summary on stderr");
    return {cmd, [o] { return adapt(*o); }};
}

} // namespace smd::laban_tool
