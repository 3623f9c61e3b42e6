#pragma once
// smd-laban's subcommands (thesis §4.3–§4.4), one file each: every add_* puts its subcommand, with
// its options, on the app and returns what runs it once the command line is parsed.

#include <CLI/CLI.hpp>

#include <functional>
#include <string>

namespace smd::laban_tool {

struct Subcommand {
    CLI::App* command = nullptr;
    std::function<int()> run; // the exit code
};

Subcommand add_fit_hmm(CLI::App& app);  // fit_hmm.cpp
Subcommand add_features(CLI::App& app); // features.cpp
Subcommand add_train(CLI::App& app);    // train.cpp
Subcommand add_eval(CLI::App& app);     // eval.cpp
Subcommand add_classify(CLI::App& app); // classify.cpp
Subcommand add_mocap(CLI::App& app);    // mocap.cpp
Subcommand add_adapt(CLI::App& app);    // adapt.cpp

// "smd-laban: error: <message> (see --help)" on stderr; returns the usage exit code (2).
int usage(const std::string& message);

} // namespace smd::laban_tool
