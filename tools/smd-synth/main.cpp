// smd-synth: a story script (smd-script/1: per track, actions or interaction roles with durations,
// optional targets and Efforts) in, a take that performs it out (thesis §6.4) — for drafting scenes
// and for testing recognition; `--truth` also writes what recognition should find in it. `dataset`
// writes labelled gestures of simulated users for few-shot evaluation; `--effort DIR` writes an
// Effort-labelled gesture set for the Laban classifiers (thesis §4.4.2).
#include "recognition_support.hpp"
#include "tool_support.hpp"

#include <smd/io.hpp>
#include <smd/laban/effort_synth.hpp>
#include <smd/recognition/dataset.hpp>
#include <smd/recognition/synth.hpp>

#include <filesystem>
#include <functional>
#include <iostream>
#include <vector>

int main(int argc, char** argv) {
    CLI::App app{"Synthesize a take (smd-take/1) from a story script (smd-script/1).\n"
                 "Exit 0 ok, 1 bad input, 2 usage.",
                 "smd-synth"};
    smd::tools::add_common_flags(app, SMD_VERSION);
    std::string script_path, library_path, output = "-", truth;
    bool stream = false;
    smd::recognition::SynthParams params;
    app.add_option("SCRIPT", script_path, "story script; - reads standard input");
    app.add_option("-l,--library", library_path,
                   "action library (default: the script's \"library\", else the bundled default library)");
    app.add_option("-o,--output", output, "take to write; - is standard output")->capture_default_str();
    app.add_flag("--human", params.human, "add what a hand does: speed bells, blended corners, tremor, pauses");
    app.add_option("--seed", params.seed, "seed of the --human variations (and of --effort's gestures)")
        ->capture_default_str();
    app.add_option("--speed", params.speed, "translation speed, m/s")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    app.add_option("--angular-speed", params.angular_speed, "rotation speed, rad/s")
        ->capture_default_str()
        ->check(CLI::PositiveNumber);
    app.add_flag("--stream", stream, "write a capture stream (smd-stream/1) instead of a take");
    app.add_option("--truth", truth,
                   "also write the script's actions and interactions as an action list (smd-actions/1): what "
                   "recognition should find in the take")
        ->type_name("ACTIONS");

    std::string effort_dir;
    smd::laban::EffortDatasetParams effort;
    bool quiet = false;
    app.add_option("--effort", effort_dir,
                   "write an Effort-labelled gesture dataset into DIR (DIR/<performer>/<shape>-<drive>-<k>.smd.json "
                   "and DIR/dataset.json) instead of synthesizing a script")
        ->type_name("DIR");
    app.add_option("--performers", effort.performers, "--effort: simulated performers")
        ->capture_default_str()
        ->check(CLI::Range(1, 100));
    app.add_option("--repetitions", effort.repetitions, "--effort: repetitions per performer, pattern and Drive")
        ->capture_default_str()
        ->check(CLI::Range(0, 1000));
    app.add_option("--free", effort.free_curves, "--effort: free curves per performer and Drive")
        ->capture_default_str()
        ->check(CLI::Range(0, 1000));
    app.add_option("--rate", effort.gesture.rate_hz, "--effort: sampling rate, Hz")
        ->capture_default_str()
        ->check(CLI::Range(1.0, 10000.0));
    app.add_flag("-q,--quiet", quiet, "no progress on stderr");

    smd::recognition::DatasetParams data;
    std::string dir;
    CLI::App* dataset =
        app.add_subcommand("dataset", "labelled gestures of simulated users: DIR/<user>/<action>/<k>.smd.json");
    dataset->add_option("-o,--output", dir, "folder to fill")->required();
    dataset->add_option("--users", data.users, "simulated users")->capture_default_str()->check(CLI::Range(1, 100));
    dataset->add_option("--examples", data.examples, "takes per user and action")
        ->capture_default_str()
        ->check(CLI::Range(1, 1000));
    dataset->add_option("--seed", data.seed, "seed of users, words and takes")->capture_default_str();
    dataset->add_option("-l,--library", library_path, "action library (default: the bundled default library)");

    return smd::tools::run(app, argc, argv, [&] {
        if (!truth.empty() && (!effort_dir.empty() || dataset->parsed())) {
            std::cerr << "smd-synth: error: --truth goes with a SCRIPT, not with --effort or dataset\n";
            return smd::tools::kExitUsage;
        }
        if (!effort_dir.empty()) {
            if (!script_path.empty() || dataset->parsed()) {
                std::cerr << "smd-synth: error: --effort writes a dataset: give no SCRIPT and no subcommand\n";
                return smd::tools::kExitUsage;
            }
            if (effort.repetitions == 0 && effort.free_curves == 0) {
                std::cerr << "smd-synth: error: --repetitions and --free are both 0: nothing to write\n";
                return smd::tools::kExitUsage;
            }
            effort.seed = params.seed;
            std::function<void(std::size_t, std::size_t)> progress;
            if (smd::tools::progress_wanted(quiet))
                progress = [](std::size_t i, std::size_t n) {
                    std::cerr << "\rsmd-synth: wrote " << i << " of " << n << " gestures" << (i == n ? "\n" : "")
                              << std::flush;
                };
            smd::laban::write_effort_dataset(effort_dir, effort, progress);
            return smd::tools::kExitOk;
        }
        if (dataset->parsed()) {
            if (library_path.empty()) library_path = smd::tools::bundled_data("actions/default.library.json");
            const smd::Library library = smd::read_library(library_path);
            smd::tools::check_library_patterns(library, library_path);
            smd::recognition::write_dataset(library, smd::display_name(library_path), data, dir);
            return smd::tools::kExitOk;
        }
        if (script_path.empty()) {
            std::cerr << "smd-synth: error: a SCRIPT is required (see --help)\n";
            return smd::tools::kExitUsage;
        }
        const std::string source = smd::display_name(script_path);
        const smd::recognition::Script script = smd::recognition::parse_script(smd::read_text(script_path), source);
        if (library_path.empty() && !script.library.empty()) {
            const std::filesystem::path base =
                script_path == "-" ? std::filesystem::current_path() : std::filesystem::path(script_path).parent_path();
            library_path = (base / script.library).string();
        }
        if (library_path.empty()) library_path = smd::tools::bundled_data("actions/default.library.json");
        params.rate_hz = script.rate_hz;
        const smd::Library library = smd::read_library(library_path);
        smd::tools::check_library_patterns(library, library_path);
        std::vector<smd::recognition::SynthesizedAction> placed;
        const smd::Take take = smd::tools::within_file(
            source, [&] { return smd::recognition::synthesize_script(script, library, params, &placed); });
        stream ? smd::write_stream(take, output) : smd::write_take(take, output);
        if (!truth.empty()) {
            smd::ActionList list = smd::recognition::truth_actions(take, placed, library);
            // File names only: the list is informative, and must not carry this machine's folders.
            if (output != "-") list.take = std::filesystem::path(output).filename().string();
            list.library = std::filesystem::path(library_path).filename().string();
            smd::write_actions(list, truth);
        }
        return smd::tools::kExitOk;
    });
}
