#pragma once
// What every smd tool shares (docs/tools.md#common-contract): --help/--version, exit codes 0 / 1 (bad
// input, located message on stderr) / 2 (usage), "-" for stdin/stdout, atomic output, progress only on
// a terminal.

#include <smd/error.hpp>

#include <CLI/CLI.hpp>

#include <chrono>
#include <functional>
#include <string>
#include <vector>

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

using smd::within_file;

// The Laban model file a model option (`option`: "--laban", "--model") names by `value`: a bundled
// model's name ("default": laban/default.laban.json) or a file. `names` are every name the option
// takes ("default", and "none" where the caller reads it). Throws smd::Error when `value` is neither
// a file nor one of them, listing the names and the near misses (docs/tools.md#messages).
std::string laban_model_file(const std::string& option, const std::string& value,
                             const std::vector<std::string>& names);

// True when progress belongs on stderr: not --quiet, and stderr is a terminal (not a log or a pipe).
bool progress_wanted(bool quiet);

// Prints "<tool>: <what> (<ms since construction> ms)" on stderr at each stamp, when `on`.
class Stopwatch {
public:
    Stopwatch(std::string tool, bool on);
    void stamp(const std::string& what) const;

private:
    std::string m_tool;
    bool m_on;
    std::chrono::steady_clock::time_point m_started;
};

} // namespace smd::tools
