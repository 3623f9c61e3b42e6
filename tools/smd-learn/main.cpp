// smd-learn: teaches the library a gesture from a few example takes (thesis §4.2.5) and reports its
// overlaps with the other actions (§4.2.4); `eval` measures few-shot recognition on a labelled folder.
#include "tool_support.hpp"

#include <smd/io.hpp>
#include <smd/library_paths.hpp>
#include <smd/recognition/authoring.hpp>
#include <smd/recognition/calibration.hpp>
#include <smd/recognition/fewshot.hpp>

#include <iostream>

namespace {
constexpr int kExitRefused = 3;
}

int main(int argc, char** argv) {
    CLI::App app{"Learn an action's pattern from two or more example takes and put it into an action library\n"
                 "(added last, or replacing the action of that name in place). The library goes to -o, the\n"
                 "report to stderr. Exit 0 ok, 1 bad input, 2 usage, 3 refused: the action would leave another\n"
                 "action unrecognizable (or itself never be recognized); --force writes it anyway.",
                 "smd-learn"};
    smd::tools::add_common_flags(app, SMD_VERSION);
    smd::ActionSpec spec;
    std::vector<std::string> examples;
    std::string track_id, library_path, profile_path, output = "-";
    bool force = false, quiet = false, no_templates = false;
    app.add_option("EXAMPLE", examples, "example takes of the gesture (two or more; - reads standard input)");
    app.add_option("-n,--name", spec.name, "name of the action to add or replace");
    app.add_flag("--cyclic", spec.cyclic, "the action repeats (walk cycles)");
    app.add_flag("--in-place", spec.in_place, "the character does not travel");
    app.add_flag("--jumping", spec.jumping, "the character leaves the ground");
    app.add_flag("--loop", spec.loop, "the gesture may start anywhere along its cycle (a circle, 4.5)");
    app.add_option("--track", track_id, "track of the gesture in each take (default: the only one)");
    app.add_option("-l,--library", library_path, "library to extend (default: the bundled default library)");
    app.add_option("-p,--profile", profile_path, "calibration profile (smd-profile/1)");
    app.add_option("-o,--output", output, "library to write; - is standard output")->capture_default_str();
    app.add_flag("--force", force, "write the library even when an action becomes unrecognizable");
    app.add_flag("--no-templates", no_templates,
                 "keep only the pattern, not the examples' paths (the template check of smd-recognize)");

    std::string dir;
    std::size_t shots = 3;
    bool json = false;
    CLI::App* eval = app.add_subcommand("eval", "few-shot accuracy: DIR/<action>/<take> learned from K each");
    eval->add_option("DIR", dir, "folder of one folder of example takes per action")->required();
    eval->add_option("-k,--shots", shots, "examples learned from per action")
        ->capture_default_str()
        ->check(CLI::Range(2, 1000));
    eval->add_option("--track", track_id, "track of the gesture in each take (default: the only one)");
    eval->add_option("-p,--profile", profile_path, "calibration profile (smd-profile/1)");
    eval->add_flag("--json", json, "write the result as JSON");
    eval->add_flag("--no-templates", no_templates, "recognize by the learned patterns alone (no template check)");
    eval->add_flag("-q,--quiet", quiet, "no progress output");
    eval->add_option("-o,--output", output, "report to write; - is standard output")->capture_default_str();

    return smd::tools::run(app, argc, argv, [&] {
        smd::recognition::SegmenterParams segmenter;
        if (!profile_path.empty())
            segmenter = smd::recognition::params_from(smd::recognition::read_profile(profile_path), segmenter);
        if (eval->parsed()) {
            smd::recognition::FewShotOptions options;
            options.shots = shots;
            options.recognize.segmenter = segmenter;
            options.recognize.templates.enabled = !no_templates;
            if (smd::tools::progress_wanted(quiet))
                options.progress = [](std::size_t i, std::size_t n) {
                    std::cerr << "\rsmd-learn: learned " << i << " of " << n << " actions" << (i == n ? "\n" : "")
                              << std::flush;
                };
            const auto result =
                smd::recognition::evaluate_few_shot(smd::recognition::read_labelled_takes(dir, track_id), options);
            smd::write_text_atomic(output, json ? smd::recognition::format_few_shot_json(result)
                                                : smd::recognition::format_few_shot(result));
            return smd::tools::kExitOk;
        }
        if (spec.name.empty() || examples.size() < 2) {
            std::cerr << "smd-learn: error: --name and at least two EXAMPLE takes are required (got " << examples.size()
                      << "; see --help)\n";
            return smd::tools::kExitUsage;
        }
        std::vector<smd::recognition::Example> learned_from;
        for (const std::string& path : examples) {
            const smd::Take take = smd::read_any_take(path);
            const smd::Track& track = smd::select_track(take, track_id, smd::display_name(path));
            learned_from.push_back({smd::display_name(path), track, smd::track_rate_hz(take, track), spec.name});
        }
        if (library_path.empty()) library_path = smd::tools::bundled_data("actions/default.library.json");
        const smd::Library library = smd::read_library(library_path);
        std::vector<std::string> warnings;
        const auto learned = smd::recognition::learn_examples(learned_from, segmenter, &warnings);
        spec.pattern = learned.pattern;
        if (!no_templates) spec.templates = learned.templates;
        for (const std::string& w : warnings)
            std::cerr << "smd-learn: warning: " << w << "\n";
        const auto result = smd::tools::within_file(smd::display_name(library_path),
                                                    [&] { return smd::recognition::put_action(library, spec); });
        std::cerr << smd::recognition::format_authoring(result, spec);
        if (!result.newly_shadowed.empty() && !force) {
            std::cerr << "smd-learn: refused: nothing written (use --force to write it anyway)\n";
            return kExitRefused;
        }
        // Clip files are relative to the library's folder: written elsewhere, they must still name them.
        smd::write_library(smd::rebase_library_paths(result.library, library_path, output), output);
        return smd::tools::kExitOk;
    });
}
