// Helpers shared by the tests (see test_support.hpp).
#include "test_support.hpp"

#include <smd/error.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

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

} // namespace smd::test
