// smd-check: checks an action library for overlapping patterns (thesis §4.2.4) — words two actions
// both accept, a language inside another, and words of one that are proper prefixes of another's
// (which longest match settles in favour of the longer action). Exit 0 when clean, 3 on overlaps.
#include "tool_support.hpp"

#include <smd/io.hpp>
#include <smd/recognition/overlap.hpp>

#include <algorithm>
#include <iostream>

namespace {
constexpr int kExitOverlaps = 3;
}

int main(int argc, char** argv) {
    CLI::App app{"Check an action library (smd-library/1) for overlapping patterns.\n"
                 "Exit 0 when no two actions share a word, 3 when some do, 1 bad input, 2 usage.\n"
                 "Prefix relations are reported but only fail the check with --strict: the Matcher's\n"
                 "longest match settles them (a pause between actions keeps both readable).",
                 "smd-check"};
    smd::tools::add_common_flags(app, SMD_VERSION);
    std::string library_path, output = "-";
    bool json = false, strict = false, no_prefixes = false, no_roles = false;
    app.add_option("LIBRARY", library_path, "action library; - reads standard input")->required();
    app.add_flag("--json", json, "write the report as JSON");
    app.add_flag("--strict", strict, "prefix relations fail the check too (exit 3)");
    app.add_flag("--no-prefixes", no_prefixes, "do not look for prefix relations");
    app.add_flag("--no-roles", no_roles, "leave interaction roles out");
    app.add_option("-o,--output", output, "report to write; - is standard output")->capture_default_str();

    return smd::tools::run(app, argc, argv, [&] {
        const smd::Library library = smd::read_library(library_path);
        smd::recognition::OverlapOptions options;
        options.prefixes = !no_prefixes;
        options.roles = !no_roles;
        const auto findings = smd::tools::within_file(smd::display_name(library_path), [&] {
            return smd::recognition::check_library(library, options);
        });
        smd::write_text_atomic(output, json ? smd::recognition::format_report_json(findings)
                                            : smd::recognition::format_report(findings));
        const bool failing = std::any_of(findings.begin(), findings.end(), [&](const auto& f) {
            return strict || f.kind != smd::recognition::Finding::Kind::prefix;
        });
        return failing ? kExitOverlaps : smd::tools::kExitOk;
    });
}
