// Shared wiring of the command-line tools: one place that maps exceptions to exit codes, so no tool
// calls CLI11_PARSE or exits from the middle of its work (DESIGN §5, §6.7).
#include "tool_support.hpp"

#include <smd/error.hpp>

#include <cstdio>
#include <exception>
#include <iostream>
#include <unistd.h>

namespace smd::tools {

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

std::string display_name(const std::string& path) { return path == "-" ? "<stdin>" : path; }

bool stderr_is_terminal() { return ::isatty(STDERR_FILENO) == 1; }

} // namespace smd::tools
