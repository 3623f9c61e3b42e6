// The development set of human-like doodles (../shared/data/doodles: drawn by a generator written
// independently of the project, with truth.json per set) scored with the default tokenizer, parse
// and library: action accuracy 1 − edit distance / length over the action sequence (Idle left out),
// averaged over the doodles, each clamped at 0. A regression guard at the levels reached, not the
// acceptance (which uses other doodles of the same kind); skipped when the data is absent.
#include <smd/io.hpp>
#include <smd/resample.hpp>
#include <smd/recognition/recognize.hpp>

#include "test_support.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace {

std::size_t edit_distance(const std::vector<std::string>& a, const std::vector<std::string>& b) {
    std::vector<std::size_t> d(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) d[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diagonal = d[0];
        d[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t up = d[j];
            d[j] = std::min({d[j] + 1, d[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
            diagonal = up;
        }
    }
    return d[b.size()];
}

double score(const std::string& dir, const smd::Library& library, const smd::recognition::RecognizeOptions& options) {
    std::ifstream in(dir + "/truth.json");
    const nlohmann::json truth = nlohmann::json::parse(in);
    double total = 0.0;
    std::size_t count = 0;
    for (const auto& entry : truth.at("truth")) {
        std::vector<std::string> want;
        for (const auto& a : entry.at("actions")) want.push_back(a.get<std::string>());
        const smd::Take take = smd::read_take(dir + "/" + entry.at("file").get<std::string>());
        std::vector<std::string> got;
        const smd::ActionList list = smd::recognition::recognize(take, library, options);
        for (const smd::ActionSegment& s : list.tracks.at(0).actions)
            if (s.action != "Idle") got.push_back(s.action);
        const double e = static_cast<double>(edit_distance(want, got));
        total += std::max(0.0, 1.0 - e / static_cast<double>(want.size()));
        ++count;
    }
    REQUIRE(count > 0);
    return total / static_cast<double>(count);
}

} // namespace

TEST_CASE("doodle set: human-like doodles are read at the accuracy reached", "[doodles]") {
    const smd::Library library = smd::read_library(SMD_TEST_DATA_DIR "/../../data/actions/default.library.json");
    struct Set {
        const char* name;
        double at_least;  // reached: 1.00, 0.97, 1.00 (greedy, per sample: 0.55, 0.19, 0.27)
    };
    int checked = 0;
    for (const Set& set : {Set{"pauses", 0.98}, Set{"no-pauses", 0.95}, Set{"tracker-noise", 0.98}}) {
        const auto dir = smd::test::shared_data_path(std::string("doodles/") + set.name);
        if (!dir || !std::filesystem::exists(*dir + "/truth.json")) {
            WARN("not checked: ../shared/data/doodles/" << set.name << " is not present");
            continue;
        }
        ++checked;
        const double accuracy = score(*dir, library, {});
        WARN("doodles/" << set.name << ": action accuracy " << accuracy);
        CHECK(accuracy >= set.at_least);
        if (std::string(set.name) == "tracker-noise") {
            // The thesis's reading (longest match, per-sample velocities) on the same doodles, for
            // comparison: far below.
            smd::recognition::RecognizeOptions thesis;
            thesis.matcher.mode = smd::recognition::MatchMode::greedy;
            thesis.segmenter.velocity_window_seconds = 0.0;
            const double greedy = score(*dir, library, thesis);
            WARN("doodles/" << set.name << ": the thesis's reading " << greedy);
            CHECK(greedy < accuracy);
        }
    }
    if (checked == 0) SMD_SKIP("../shared/data/doodles is not present");
}

namespace {

std::vector<std::string> action_names(const smd::TrackActions& track) {
    std::vector<std::string> out;
    for (const smd::ActionSegment& s : track.actions) out.push_back(s.action);
    return out;
}

smd::Track scaled_by(smd::Track track, double s) {
    for (smd::Sample& sample : track.samples) sample.p *= s;
    return track;
}

// The default tokenizer and parse keep a doodle's actions (Idle included) under a random rigid
// motion, scales 0.25× and 4×, and resampling to 60 and 250 Hz: the variants are tracks of one take
// (each resampled one with its own measured rate), so the library compiles once per doodle.
void check_invariant(const smd::Track& track, double rate, const smd::Library& library, std::mt19937_64& rng) {
    smd::Take take;
    take.rate_hz = rate;
    const auto add = [&](smd::Track variant, const std::string& id, double variant_rate) {
        variant.id = id;
        variant.extra_json = "{\"measured_rate_hz\":" + std::to_string(variant_rate) + "}";
        take.tracks.push_back(std::move(variant));
    };
    add(track, "as drawn", rate);
    add(smd::test::transformed(track, smd::test::random_rigid(rng)), "rigid motion", rate);
    add(scaled_by(track, 0.25), "scale 0.25", rate);
    add(scaled_by(track, 4.0), "scale 4", rate);
    add(smd::resample_rate(track, 60.0), "60 Hz", 60.0);
    add(smd::resample_rate(track, 250.0), "250 Hz", 250.0);
    const smd::ActionList list = smd::recognition::recognize(take, library);
    const auto reference = action_names(list.tracks.at(0));
    REQUIRE(reference.size() >= 2);
    // Every doodle here starts at rest: the pause before the first action is read (issue: with
    // tracker noise it used to be lost).
    CHECK(reference.front() == "Idle");
    for (std::size_t k = 1; k < list.tracks.size(); ++k) {
        INFO(list.tracks[k].id);
        CHECK(action_names(list.tracks[k]) == reference);
    }
}

} // namespace

TEST_CASE("doodle set: rigid motion, scale and rate keep every action list", "[doodles]") {
    const smd::Library library = smd::read_library(SMD_TEST_DATA_DIR "/../../data/actions/default.library.json");
    std::mt19937_64 rng(15);
    {
        // Always present: the bundled example, performed with --human.
        const smd::Take take = smd::read_take(SMD_TEST_DATA_DIR "/../../data/examples/main.smd.json");
        INFO("data/examples/main.smd.json");
        check_invariant(take.tracks.at(0), take.rate_hz, library, rng);
    }
    for (const char* set : {"pauses", "no-pauses", "tracker-noise"}) {
        const auto dir = smd::test::shared_data_path(std::string("doodles/") + set);
        if (!dir) {
            WARN("not checked: ../shared/data/doodles/" << set << " is not present");
            continue;
        }
        for (int k = 0; k < 30; ++k) {
            const std::string file = *dir + "/doodle_" + (k < 10 ? "00" : "0") + std::to_string(k) + ".smd.json";
            if (!std::filesystem::exists(file)) continue;
            INFO(file);
            const smd::Take take = smd::read_take(file);
            check_invariant(take.tracks.at(0), take.rate_hz, library, rng);
        }
    }
}
