#pragma once
// Helpers shared by the tests: paths to test data, random rigid motions, synthetic tracks.

#include <smd/effort.hpp>
#include <smd/error.hpp>
#include <smd/library.hpp>
#include <smd/take.hpp>

#include <functional>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

// Skips the whole test case: it prints "SMD-SKIPPED: why" and returns, and CTest reports the test
// as SKIPPED (SKIP_REGULAR_EXPRESSION in tests/CMakeLists.txt), never as passed. Only where the test
// checks nothing else; a loop over optional files warns about each one it leaves out and skips only
// when it checked none. Needs catch.hpp included first.
#define SMD_SKIP(why)                                                                                         \
    do {                                                                                                       \
        WARN("SMD-SKIPPED: " << why);                                                                          \
        return;                                                                                                \
    } while (false)

namespace smd::test {

// tests/data/<name>
std::string data_path(const std::string& name);
// ../shared/data/<name> when present (third-party data, never copied into the project), else nullopt.
std::optional<std::string> shared_data_path(const std::string& name);
// The whole file as bytes ("" when it cannot be read: the test's comparison then fails visibly).
std::string slurp(const std::string& path);
// A fresh empty folder under the build tree for one test.
std::string scratch_dir(const std::string& name);
// The message of the smd::Error that `f` throws, or "(no error)".
std::string error_of(const std::function<void()>& f);
// The smd::Error that `f` throws; the test fails when it throws none.
smd::Error error_from(const std::function<void()>& f);
// Checks that `e` names `file` and the line and column of byte `offset` of `text`, and that its
// message starts with them ("file: line L, column C: ").
void check_error_at(const smd::Error& e, const std::string& file, std::string_view text, std::size_t offset);
// Where the first opening bracket deeper than `limit` levels is in `text` (npos when none; the
// texts of the tests hold no brackets in strings).
std::size_t too_deep_at(std::string_view text, std::size_t limit);
// `text` with the first `from` replaced by `to` (the test fails when there is none).
std::string replaced(std::string text, const std::string& from, const std::string& to);

// A track sampling f(t) = (position, orientation) at n points from t0 with step dt.
Track make_track(const std::string& id, std::size_t n, double dt,
                 const std::function<Sample(double)>& f);

// An Effort with Space, Time and Weight set (Flow absent).
Effort effort(double space, double time, double weight);

// A random probability vector of n entries (each drawn from [floor, 1), then normalized).
std::vector<double> random_probabilities(std::mt19937_64& rng, std::size_t n, double floor = 0.05);

// Random unit quaternion / rigid transform from a seeded generator.
glm::dquat random_rotation(std::mt19937_64& rng);
struct Rigid {
    glm::dquat rotation{1, 0, 0, 0};
    glm::dvec3 translation{0.0};
};
Rigid random_rigid(std::mt19937_64& rng, double max_translation = 10.0);
// Applies world ← rigid ∘ world to every sample (p' = R p + t, q' = R q).
Track transformed(const Track& track, const Rigid& rigid);

// An action of `pattern` (a library entry with no clip) and a library of such actions.
ActionSpec act(std::string name, std::string pattern, bool cyclic = false);
Library library_of(std::vector<ActionSpec> actions);

} // namespace smd::test
