// smd-check: checks an action library for overlapping patterns (thesis §4.2.4) — words two actions
// (or interaction roles) both accept, a language inside another, and words of one that are proper
// prefixes of another's (which longest match settles in favour of the longer action) — and its
// behaviour constraints (§6.3.3): post-conditions nothing undoes, and actions or roles whose
// pre-conditions never hold. Exit 0 when clean, 3 on overlaps or state problems.
#include "tool_support.hpp"

#include <smd/io.hpp>
#include <smd/recognition/overlap.hpp>
#include <smd/recognition/states.hpp>

#include <algorithm>
#include <iostream>
#include <optional>

namespace {
constexpr int kExitOverlaps = 3;
}

int main(int argc, char** argv) {
    CLI::App app{"Check an action library (smd-library/1) for overlapping patterns and state problems.\n"
                 "Exit 0 when no two actions share a word and every state change can be undone and every\n"
                 "action reached, 3 when not, 1 bad input, 2 usage.\n"
                 "Prefix relations are reported but only fail the check with --strict: the Matcher's\n"
                 "longest match settles them (a pause between actions keeps both readable).",
                 "smd-check"};
    smd::tools::add_common_flags(app, SMD_VERSION);
    std::string library_path, output = "-";
    bool json = false, strict = false, no_prefixes = false, no_roles = false, no_states = false;
    app.add_option("LIBRARY", library_path, "action library; - reads standard input")->required();
    app.add_flag("--json", json, "write the report as JSON");
    app.add_flag("--strict", strict, "prefix relations fail the check too (exit 3)");
    app.add_flag("--no-prefixes", no_prefixes, "do not look for prefix relations");
    app.add_flag("--no-roles", no_roles, "leave interaction roles out of the overlap check");
    app.add_flag("--no-states", no_states,
                 "leave the state analysis out (irreversible changes, unreachable actions and roles)");
    app.add_option("-o,--output", output, "report to write; - is standard output")->capture_default_str();

    return smd::tools::run(app, argc, argv, [&] {
        const smd::Library library = smd::read_library(library_path);
        smd::recognition::OverlapOptions options;
        options.prefixes = !no_prefixes;
        options.roles = !no_roles;
        const auto findings = smd::tools::within_file(smd::display_name(library_path), [&] {
            return smd::recognition::check_library(library, options);
        });
        std::optional<smd::recognition::StateAnalysis> states;
        if (!no_states) states = smd::recognition::check_states(library);

        std::string report;
        if (json)
            report = states ? smd::recognition::format_report_json(findings, *states)
                            : smd::recognition::format_report_json(findings);
        else
            report = smd::recognition::format_report(findings) +
                     (states ? smd::recognition::format_state_report(*states) : std::string());
        smd::write_text_atomic(output, report);
        const bool overlapping = std::any_of(findings.begin(), findings.end(), [&](const auto& f) {
            return strict || f.kind != smd::recognition::Finding::Kind::prefix;
        });
        const bool state_problems = states && !states->findings.empty();
        return overlapping || state_problems ? kExitOverlaps : smd::tools::kExitOk;
    });
}
