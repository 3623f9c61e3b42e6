#pragma once
// Runs one of the scikit-learn oracle scripts of tests/laban (Debian python3-sklearn, with
// /usr/bin/python3) on a JSON input: its JSON output, or nullopt when scikit-learn is not there
// (the script exits 77, or no python3) — the caller then skips. A failed run is a failed REQUIRE.
#include "test_support.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <fstream>
#include <optional>
#include <string>
#include <sys/wait.h>

namespace smd::test {

inline std::optional<nlohmann::json> run_sklearn_oracle(const std::string& script, const nlohmann::json& in,
                                                        const std::string& scratch) {
    if (!std::ifstream("/usr/bin/python3").good()) return std::nullopt;
    const std::string dir = scratch_dir(scratch);
    const std::string in_path = dir + "/in.json", out_path = dir + "/out.json";
    std::ofstream(in_path) << in.dump();
    const std::string command =
        "/usr/bin/python3 '" + std::string(SMD_LABAN_TEST_DIR) + "/" + script + "' '" + in_path + "' '" + out_path + "'";
    const int status = std::system(command.c_str());
    if (WIFEXITED(status) && (WEXITSTATUS(status) == 77 || WEXITSTATUS(status) == 127)) return std::nullopt;
    REQUIRE(status == 0);
    return nlohmann::json::parse(slurp(out_path));
}

} // namespace smd::test
