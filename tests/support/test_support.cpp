// Helpers shared by the tests (see test_support.hpp).
#include "test_support.hpp"

#include <smd/error.hpp>

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace smd::test {

std::vector<double> random_probabilities(std::mt19937_64& rng, std::size_t n, double floor) {
    std::uniform_real_distribution<double> u(floor, 1.0);
    std::vector<double> r(n);
    double s = 0.0;
    for (double& v : r)
        s += v = u(rng);
    for (double& v : r)
        v /= s;
    return r;
}

std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const smd::Error& e) {
        return e.what();
    }
    return "(no error)";
}

std::string data_path(const std::string& name) { return std::string(SMD_TEST_DATA_DIR) + "/" + name; }

std::optional<std::string> shared_data_path(const std::string& name) {
    const std::filesystem::path path = std::filesystem::path(SMD_SHARED_DATA_DIR) / name;
    if (std::filesystem::exists(path)) return path.string();
    return std::nullopt;
}

std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream out;
    out << in.rdbuf();
    return out.str();
}

std::string scratch_dir(const std::string& name) {
    const auto dir = std::filesystem::current_path() / "scratch" / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir.string();
}

Track make_track(const std::string& id, std::size_t n, double dt, const std::function<Sample(double)>& f) {
    Track track;
    track.id = id;
    track.samples.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
        const double t = static_cast<double>(i) * dt;
        Sample s = f(t);
        s.t = t;
        track.samples.push_back(s);
    }
    return track;
}

glm::dquat random_rotation(std::mt19937_64& rng) {
    std::normal_distribution<double> normal(0.0, 1.0);
    glm::dquat q(normal(rng), normal(rng), normal(rng), normal(rng));
    return glm::normalize(q);
}

Rigid random_rigid(std::mt19937_64& rng, double max_translation) {
    std::uniform_real_distribution<double> uniform(-max_translation, max_translation);
    return Rigid{random_rotation(rng), glm::dvec3(uniform(rng), uniform(rng), uniform(rng))};
}

Track transformed(const Track& track, const Rigid& rigid) {
    Track out = track;
    for (auto& s : out.samples) {
        s.p = rigid.rotation * s.p + rigid.translation;
        s.q = glm::normalize(rigid.rotation * s.q);
    }
    return out;
}

Effort effort(double space, double time, double weight) {
    Effort e;
    e.space = space;
    e.time = time;
    e.weight = weight;
    return e;
}

ActionSpec act(std::string name, std::string pattern, bool cyclic) {
    ActionSpec spec;
    spec.name = std::move(name);
    spec.pattern = std::move(pattern);
    spec.cyclic = cyclic;
    return spec;
}

Library library_of(std::vector<ActionSpec> actions) {
    Library library;
    library.actions = std::move(actions);
    return library;
}

smd::Error error_from(const std::function<void()>& f) {
    try {
        f();
    } catch (const smd::Error& e) {
        return e;
    }
    FAIL("no smd::Error");
    throw std::logic_error("unreachable");
}

void check_error_at(const smd::Error& e, const std::string& file, std::string_view text, std::size_t offset) {
    INFO(e.what());
    REQUIRE(offset <= text.size());
    std::size_t line = 1;
    std::size_t start = 0;
    for (std::size_t i = 0; i < offset; ++i)
        if (text[i] == '\n') {
            ++line;
            start = i + 1;
        }
    const std::size_t column = offset - start + 1;
    CHECK(e.location().file == file);
    REQUIRE(e.location().line);
    REQUIRE(e.location().column);
    CHECK(*e.location().line == line);
    CHECK(*e.location().column == column);
    CHECK_THAT(e.what(), Catch::StartsWith(file + ": line " + std::to_string(line) + ", column " +
                                           std::to_string(column) + ": "));
}

std::size_t too_deep_at(std::string_view text, std::size_t limit) {
    std::size_t depth = 0;
    for (std::size_t i = 0; i < text.size(); ++i) {
        if (text[i] == '[' || text[i] == '{') {
            if (depth == limit) return i;
            ++depth;
        } else if (text[i] == ']' || text[i] == '}') {
            --depth;
        }
    }
    return std::string::npos;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), to);
    return text;
}

} // namespace smd::test
