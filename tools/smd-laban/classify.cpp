// smd-laban classify: the Effort of every action segment of an action list, written into the list
// (§5.5), by a Laban model (the bundled one by default).
#include "commands.hpp"
#include "tool_support.hpp"

#include <smd/action_times.hpp>
#include <smd/io.hpp>
#include <smd/laban/model.hpp>

#include <iostream>
#include <memory>
#include <utility>

namespace smd::laban_tool {

namespace {

using namespace smd::laban;

struct ClassifyCommand {
    std::string model = "default", take, actions, output = "-";
    bool keep = false, quiet = false, space = false, no_per_action = false;
};

int classify_take(const ClassifyCommand& o) {
    const LabanModel model = read_laban_model(smd::tools::laban_model_file("--model", o.model, {"default"}));
    const smd::Take take = smd::read_any_take(o.take);
    // Segments are their samples: stale t0 / t1 are corrected, with a warning, in the list written.
    smd::AlignedActions aligned = smd::align_action_times(smd::read_actions(o.actions), take,
                                                          smd::display_name(o.actions), smd::display_name(o.take));
    for (const std::string& w : aligned.warnings)
        std::cerr << "smd-laban: warning: " << w << "\n";
    smd::ActionList actions = std::move(aligned.actions);
    smd::laban::ClassifyOptions options;
    options.overwrite = !o.keep;
    options.space = o.space;
    options.per_action = !o.no_per_action;
    const ClassifyReport report = smd::tools::within_file(
        smd::display_name(o.actions), [&] { return classify_actions(model, take, actions, options); });
    smd::write_actions(actions, o.output);
    if (!o.quiet)
        std::cerr << "smd-laban: " << report.classified << " segments classified, " << report.skipped
                  << " left as they were (Idle, unknown, or already with an effort)";
    if (!o.quiet && report.per_action > 0)
        std::cerr << "; " << report.per_action << " read with the model's per-action reading";
    if (!o.quiet) std::cerr << "\n";
    return smd::tools::kExitOk;
}

} // namespace

Subcommand add_classify(CLI::App& app) {
    auto o = std::make_shared<ClassifyCommand>();
    CLI::App* cmd = app.add_subcommand("classify", "write the Effort of every action segment into an action list");
    cmd->add_option("TAKE", o->take, "take or stream the action list was recognized from")->required();
    cmd->add_option("--actions", o->actions, "action list (smd-recognize's output); - reads stdin")->required();
    cmd->add_option("--model", o->model, "Laban model, or 'default': the bundled data/laban/default.laban.json")
        ->capture_default_str();
    cmd->add_flag("--keep", o->keep, "keep efforts already in the list");
    cmd->add_flag("--space", o->space,
                  "also write Space (left out by default: §4.4.3, drawing an action Direct or Indirect "
                  "changes its tokens)");
    cmd->add_flag("--no-per-action", o->no_per_action,
                  "read every segment with the model's general reading, not its per-action reading of the actions "
                  "it was trained on");
    cmd->add_option("-o,--output", o->output, "action list to write; - is standard output")->capture_default_str();
    cmd->add_flag("-q,--quiet", o->quiet, "no summary on stderr");
    return {cmd, [o] { return classify_take(*o); }};
}

} // namespace smd::laban_tool
