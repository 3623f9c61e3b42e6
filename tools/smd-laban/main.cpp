// smd-laban: Laban Effort analysis (thesis §4.3–§4.4). `features` writes a take segment's per-sample
// signals or its 50 statistics (§4.3, §4.4.1); `train` and `eval` train and evaluate the naive Bayes
// (§4.4.1) or the Drive / Element HMM classifiers (§4.4.2) on a dataset manifest
// (smd-laban-dataset/1); `classify` writes the Effort of every segment into an action list (§5.5);
// `fit-hmm` trains one Gaussian HMM by Baum–Welch on a sequence file; `mocap` makes Effort-labelled
// gestures from motion capture; `adapt` calibrates a logistic model to a performer. Each subcommand is in its own
// file (commands.hpp); this one puts them on the command line.
#include "commands.hpp"
#include "tool_support.hpp"

#include <iostream>
#include <vector>

namespace smd::laban_tool {

int usage(const std::string& message) {
    std::cerr << "smd-laban: error: " << message << " (see --help)\n";
    return smd::tools::kExitUsage;
}

} // namespace smd::laban_tool

int main(int argc, char** argv) {
    namespace lt = smd::laban_tool;
    CLI::App app{"Laban Effort analysis: features, classifier training and evaluation, classification of action lists, "
                 "plain HMM training. Exit 0 ok, 1 bad input, 2 usage.",
                 "smd-laban"};
    smd::tools::add_common_flags(app, SMD_VERSION);
    app.require_subcommand(1);
    const std::vector<lt::Subcommand> subcommands{lt::add_fit_hmm(app), lt::add_features(app), lt::add_train(app),
                                                  lt::add_eval(app), lt::add_classify(app), lt::add_mocap(app), lt::add_adapt(app)};
    return smd::tools::run(app, argc, argv, [&] {
        for (const lt::Subcommand& s : subcommands)
            if (s.command->parsed()) return s.run();
        return smd::tools::kExitUsage; // not reached: exactly one subcommand is required
    });
}
