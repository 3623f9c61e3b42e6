#pragma once
// What every smd tool shares (DESIGN §5): --help/--version, exit codes 0 / 1 (bad input, located
// message on stderr) / 2 (usage), "-" for stdin/stdout, atomic output, progress only on a terminal.

#include <smd/error.hpp>

#include <CLI/CLI.hpp>

#include <functional>
#include <string>

namespace smd::tools {

inline constexpr int kExitOk = 0;
inline constexpr int kExitBadInput = 1;
inline constexpr int kExitUsage = 2;

// Adds --version to `app`. Call before adding the tool's own options.
void add_common_flags(CLI::App& app, const std::string& version);

// Parses the command line, then runs `body`, catching errors once: CLI11 usage errors → 2 (help and
// version → 0), smd::Error and other exceptions → "<tool>: error: <message>" on stderr and 1.
int run(CLI::App& app, int argc, char** argv, const std::function<int()>& body);

// A file of the bundled data (e.g. "actions/default.library.json"): from $SMD_DATA_DIR when set, else
// the installed share/smd next to the executable, else the source tree's data/ the tool was built
// from. Throws smd::Error naming the places looked in when none has it.
std::string bundled_data(const std::string& relative);

// Runs `work`; an smd::Error it throws without a file is thrown again naming `file`, for library
// calls that check a document they did not read themselves (a script's actions against a library).
template <class Work>
auto within_file(const std::string& file, Work&& work) -> decltype(work());

template <class Work>
auto within_file(const std::string& file, Work&& work) -> decltype(work()) {
    try {
        return work();
    } catch (const smd::Error& e) {
        if (!e.location().file.empty()) throw;
        smd::Location location = e.location();
        location.file = file;
        throw smd::Error(location, e.message());
    }
}

} // namespace smd::tools
