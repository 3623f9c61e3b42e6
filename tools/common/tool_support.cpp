// Shared wiring of the command-line tools: one place that maps exceptions to exit codes, so no tool
// calls CLI11_PARSE or exits from the middle of its work (docs/tools.md#common-contract;
// DESIGN §6.7).
#include "tool_support.hpp"

#include <smd/error.hpp>
#include <smd/suggest.hpp>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <vector>

#include <unistd.h>

namespace smd::tools {

bool progress_wanted(bool quiet) { return !quiet && isatty(STDERR_FILENO) != 0; }

Stopwatch::Stopwatch(std::string tool, bool on)
    : m_tool(std::move(tool)), m_on(on), m_started(std::chrono::steady_clock::now()) {}

void Stopwatch::stamp(const std::string& what) const {
    if (!m_on) return;
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - m_started).count();
    std::cerr << m_tool << ": " << what << " (" << ms << " ms)\n";
}

void add_common_flags(CLI::App& app, const std::string& version) {
    app.set_version_flag("--version", app.get_name() + " " + version);
}

int run(CLI::App& app, int argc, char** argv, const std::function<int()>& body) {
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        app.exit(e);
        return kExitUsage;
    }
    try {
        return body();
    } catch (const smd::Error& e) {
        std::cerr << app.get_name() << ": error: " << e.what() << "\n";
    } catch (const std::exception& e) {
        std::cerr << app.get_name() << ": error: " << e.what() << "\n";
    }
    return kExitBadInput;
}

std::string bundled_data(const std::string& relative) {
    namespace fs = std::filesystem;
    std::vector<fs::path> candidates;
    if (const char* env = std::getenv("SMD_DATA_DIR"); env && *env) candidates.emplace_back(fs::path(env) / relative);
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) candidates.push_back(exe.parent_path().parent_path() / "share" / "smd" / relative);
    candidates.push_back(fs::path(SMD_SOURCE_DATA_DIR) / relative);
    std::string tried;
    for (const fs::path& candidate : candidates) {
        if (fs::exists(candidate, ec)) return candidate.string();
        tried += (tried.empty() ? "" : ", ") + candidate.string();
    }
    throw smd::Error("bundled data '" + relative + "' not found (looked in " + tried +
                     "); set SMD_DATA_DIR to the data folder");
}

std::string laban_model_file(const std::string& option, const std::string& value,
                             const std::vector<std::string>& names) {
    if (value == "default") return bundled_data("laban/default.laban.json");
    std::error_code ec;
    if (std::filesystem::is_regular_file(value, ec) || value == "-") return value;
    const std::string near = smd::did_you_mean(value, names);
    throw smd::Error(option + " '" + value + "': neither a file nor a model name" + (near.empty() ? "" : "; " + near) +
                     " (the names are " + smd::quoted_list(names) +
                     "; a model file is an smd-laban/1 model, as 'smd-laban train' writes)");
}

} // namespace smd::tools
