// smd-info: validates a take, stream, action library or action list and prints a summary; an action
// list with --take is shown as smd-transfer reads it (times from the take's samples).
#include "tool_support.hpp"

#include <smd/action_times.hpp>
#include <smd/error.hpp>
#include <smd/file_kind.hpp>
#include <smd/io.hpp>
#include <smd/summary.hpp>

#include <iostream>
#include <utility>

int main(int argc, char** argv) {
    CLI::App app{"Validate an smd file (take, stream, library or action list) and summarize it.\n"
                 "Exits 0 when valid, 1 with a located message when not, 2 on a usage error.",
                 "smd-info"};
    smd::tools::add_common_flags(app, SMD_VERSION);
    std::string path, take_path;
    bool json = false;
    bool quiet = false;
    app.add_option("FILE", path, "file to check; - reads standard input")->required();
    app.add_flag("--json", json, "print the summary as JSON (format smd-info/1)");
    app.add_flag("-q,--quiet", quiet, "print nothing; only the exit code tells");
    app.add_option("--take", take_path,
                   "an action list's take: check the list against it and show the segments' times as smd-transfer "
                   "reads them, from the samples (a t0 / t1 that disagrees is a warning)");

    return smd::tools::run(app, argc, argv, [&] {
        const std::string source = smd::display_name(path);
        const std::string text = smd::read_text(path);
        smd::reject_foreign_file(text, source, "an smd file (a JSON take, stream, library or action list)");
        const smd::Format format = smd::detect_format(text);
        if (!take_path.empty() && format != smd::Format::actions)
            throw smd::Error(smd::Location{source, {}, {}, {}},
                             "--take goes with an action list (smd-actions/1), and this is not one");
        std::string report;
        switch (format) {
        case smd::Format::take: {
            const smd::TakeSummary summary = smd::summarize(smd::parse_take(text, source));
            report = json ? smd::report_json(summary) : smd::report_text(summary);
            break;
        }
        case smd::Format::stream: {
            const smd::StreamReadResult stream = smd::parse_stream(text, source);
            for (const std::string& warning : stream.warnings) std::cerr << "smd-info: warning: " << warning << "\n";
            const smd::TakeSummary summary = smd::summarize(stream.take);
            report = json ? smd::report_json(summary) : smd::report_text(summary);
            break;
        }
        case smd::Format::library: {
            const smd::Library library = smd::parse_library(text, source);
            report = json ? smd::report_json(library) : smd::report_text(library);
            break;
        }
        case smd::Format::actions: {
            smd::ActionList actions = smd::parse_actions(text, source);
            if (!take_path.empty()) {
                smd::AlignedActions aligned = smd::align_action_times(actions, smd::read_any_take(take_path), source,
                                                                      smd::display_name(take_path));
                for (const std::string& warning : aligned.warnings)
                    std::cerr << "smd-info: warning: " << warning << "\n";
                actions = std::move(aligned.actions);
            }
            report = json ? smd::report_json(actions) : smd::report_text(actions);
            break;
        }
        case smd::Format::unknown:
            // Not JSON, no "format", or a version this build does not read: the take reader gives
            // the located reason (JSON line and column, or the unknown version).
            smd::parse_take(text, source);
            throw smd::Error(smd::Location{source, {}, {}, {}},
                             "not an smd file: expected a JSON document whose \"format\" is smd-take/1, "
                             "smd-stream/1, smd-library/1 or smd-actions/1");
        }
        if (!quiet) std::cout << report;
        return smd::tools::kExitOk;
    });
}
