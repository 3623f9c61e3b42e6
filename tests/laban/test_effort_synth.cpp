// Effort-labelled gesture synthesis (effort_synth.hpp) and the smd-laban-dataset/1 manifest
// (dataset.hpp): the gestures differ by label the way thesis §4.3 says (Sudden: shorter, larger
// initial jerk; Light: smaller, steadier equi-affine speed; Indirect: more curvature and torsion),
// determinism by seed, and the manifest's round trip and errors.
#include "test_support.hpp"

#include <smd/io.hpp>
#include <smd/kinematics.hpp>
#include <smd/laban/dataset.hpp>
#include <smd/laban/effort_synth.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

using namespace smd::laban;

namespace {

struct Measures {
    double duration = 0.0;
    double initial_jerk = 0.0; // peak ‖jerk‖ over the first 20 % of the motion, m/s³
    double mean_jerk = 0.0;
    double amplitude = 0.0;        // largest distance between two motion samples (bounding-box diagonal), m
    double affine_cv = 0.0;        // coefficient of variation of the equi-affine speed over the motion
    double curvature = 0.0;        // mean κ over the moving samples (speed ≥ 25 % of the peak), 1/m
    double torsion = 0.0;          // mean |τ| over the same samples, 1/m
    double median_torsion = 0.0;   // median |τ| there: robust to the spikes of near-straight stretches
    double median_curvature = 0.0; // median κ there: robust to a free curve's near-cusps
    double peak_speed = 0.0;       // m/s
};

Measures measure(const Gesture& g) {
    const smd::Kinematics k = smd::compute_kinematics(g.track);
    Measures m;
    m.duration = g.track.samples[g.last].t - g.track.samples[g.first].t;
    const std::size_t n = g.last - g.first + 1;
    const std::size_t early = g.first + std::max<std::size_t>(2, n / 5);
    glm::dvec3 lo{1e300}, hi{-1e300};
    double peak_speed = 0.0;
    for (std::size_t i = g.first; i <= g.last; ++i) {
        const double j = glm::length(k.jerk[i]);
        if (i <= early) m.initial_jerk = std::max(m.initial_jerk, j);
        m.mean_jerk += j / static_cast<double>(n);
        lo = glm::min(lo, g.track.samples[i].p);
        hi = glm::max(hi, g.track.samples[i].p);
        peak_speed = std::max(peak_speed, glm::length(k.velocity[i]));
    }
    m.amplitude = glm::length(hi - lo);
    m.peak_speed = peak_speed;
    double sum_a = 0.0, sum_a2 = 0.0;
    for (std::size_t i = g.first; i <= g.last; ++i) {
        sum_a += k.equi_affine_speed[i];
        sum_a2 += k.equi_affine_speed[i] * k.equi_affine_speed[i];
    }
    const double mean_a = sum_a / static_cast<double>(n);
    m.affine_cv = std::sqrt(std::max(0.0, sum_a2 / static_cast<double>(n) - mean_a * mean_a)) / mean_a;
    double count = 0.0;
    std::vector<double> torsions, curvatures;
    for (std::size_t i = g.first; i <= g.last; ++i)
        if (glm::length(k.velocity[i]) >= 0.25 * peak_speed) {
            m.curvature += k.curvature[i];
            m.torsion += std::abs(k.torsion[i]);
            torsions.push_back(std::abs(k.torsion[i]));
            curvatures.push_back(k.curvature[i]);
            count += 1.0;
        }
    m.curvature /= count;
    m.torsion /= count;
    std::nth_element(torsions.begin(), torsions.begin() + static_cast<std::ptrdiff_t>(torsions.size() / 2),
                     torsions.end());
    m.median_torsion = torsions[torsions.size() / 2];
    std::nth_element(curvatures.begin(), curvatures.begin() + static_cast<std::ptrdiff_t>(curvatures.size() / 2),
                     curvatures.end());
    m.median_curvature = curvatures[curvatures.size() / 2];
    return m;
}

using smd::test::effort;

std::vector<GestureShape> all_shapes() {
    std::vector<GestureShape> shapes(pattern_shapes().begin(), pattern_shapes().end());
    shapes.push_back(GestureShape::free);
    return shapes;
}

} // namespace

TEST_CASE("effort synth: the 8 Drives, 11 patterns and their names", "[effort-synth]") {
    std::set<std::string> names;
    for (const Drive& d : all_drives()) {
        names.insert(drive_name(d));
        const smd::Effort e = to_effort(d);
        CHECK(*e.space == d.space);
        CHECK(*e.time == d.time);
        CHECK(*e.weight == d.weight);
    }
    CHECK(names == std::set<std::string>{"punch", "dab", "press", "glide", "slash", "flick", "wring", "float"});
    CHECK(drive_name({1, 1, 1}) == "punch");
    CHECK(drive_name({-1, -1, -1}) == "float");
    CHECK(drive_name({1, -1, 1}) == "press");
    CHECK_THROWS_AS(drive_name({0, 1, 1}), smd::Error);
    std::set<std::string> shapes;
    for (const GestureShape s : pattern_shapes())
        shapes.insert(shape_name(s));
    CHECK(shapes.size() == 11);
    CHECK(shapes.count("free") == 0);
    // Distinct paths: no two patterns share their samples.
    for (std::size_t a = 0; a < pattern_shapes().size(); ++a)
        for (std::size_t b = a + 1; b < pattern_shapes().size(); ++b) {
            double d = 0.0;
            for (int i = 0; i <= 20; ++i) {
                const double p = i / 20.0;
                d += glm::length(shape_point(pattern_shapes()[a], p).position -
                                 shape_point(pattern_shapes()[b], p).position);
            }
            INFO(shape_name(pattern_shapes()[a]) << " vs " << shape_name(pattern_shapes()[b]));
            CHECK(d > 1.0);
        }
}

TEST_CASE("effort synth: a gesture is still, moves, is still again, with increasing times and right ranges",
          "[effort-synth]") {
    const Performer p = make_performer(1, 7);
    for (const GestureShape s : all_shapes()) {
        const Gesture g = render_gesture(p, s, effort(-1, 1, -1), 11);
        INFO(shape_name(s));
        REQUIRE(g.track.samples.size() > 60);
        CHECK(g.track.id == "prop");
        for (std::size_t i = 1; i < g.track.samples.size(); ++i)
            CHECK(g.track.samples[i].t > g.track.samples[i - 1].t);
        CHECK(g.first > 20); // 0.4 s of padding at 90 Hz is 36 samples
        CHECK(g.last + 20 < g.track.samples.size());
        CHECK(g.track.samples[g.first].t <= 0.4);
        // The padding holds still (tremor only: under a millimetre from the first sample).
        for (std::size_t i = 0; i < g.first; ++i)
            CHECK(glm::length(g.track.samples[i].p - g.track.samples[0].p) < 2e-3);
        for (std::size_t i = g.last; i < g.track.samples.size(); ++i)
            CHECK(glm::length(g.track.samples[i].p - g.track.samples.back().p) < 2e-3);
        // The motion goes somewhere and stays in a hand's reach.
        const Measures m = measure(g);
        CHECK(m.amplitude > 0.05);
        CHECK(m.amplitude < 1.0);
        for (const smd::Sample& sample : g.track.samples)
            CHECK(std::abs(glm::length(sample.q) - 1.0) < 1e-9);
    }
    CHECK_THROWS_AS(render_gesture(p, GestureShape::line, {}, 1, GestureParams{0.0, 0.4, "prop"}), smd::Error);
    CHECK_THROWS_AS(render_gesture(p, GestureShape::line, {}, 1, GestureParams{90.0, -1.0, "prop"}), smd::Error);
}

TEST_CASE("effort synth: Sudden is shorter and starts with a larger jerk than Sustained", "[effort-synth]") {
    // §4.3: Sudden motions are quicker and begin with a jerk peak; Sustained ones have no impulse.
    for (std::size_t performer = 0; performer < 3; ++performer) {
        const Performer p = make_performer(performer, 3);
        for (const GestureShape s : all_shapes())
            for (const double space : {-1.0, 1.0})
                for (const double weight : {-1.0, 1.0}) {
                    const Measures sudden = measure(render_gesture(p, s, effort(space, 1, weight), 5));
                    const Measures sustained = measure(render_gesture(p, s, effort(space, -1, weight), 5));
                    INFO(p.id << " " << shape_name(s) << " space " << space << " weight " << weight);
                    CHECK(sudden.duration < 0.5 * sustained.duration);
                    CHECK(sudden.initial_jerk > 5.0 * sustained.initial_jerk);
                    CHECK(sudden.mean_jerk > 3.0 * sustained.mean_jerk);
                }
    }
}

TEST_CASE("effort synth: Light is smaller and steadier in equi-affine speed than Strong", "[effort-synth]") {
    // §4.3: Weight is the uniformity of the equi-affine speed (the 1/6 power law) and the amplitude.
    // Always smaller and steadier; clearly steadier (CV under 0.9×) when Sustained — a Sudden motion's
    // own front-loaded speed dominates its CV.
    int steadier = 0, total = 0;
    for (std::size_t performer = 0; performer < 3; ++performer) {
        const Performer p = make_performer(performer, 3);
        for (const GestureShape s : all_shapes())
            for (const double space : {-1.0, 1.0})
                for (const double time : {-1.0, 1.0}) {
                    const Measures light = measure(render_gesture(p, s, effort(space, time, -1), 9));
                    const Measures strong = measure(render_gesture(p, s, effort(space, time, 1), 9));
                    INFO(p.id << " " << shape_name(s) << " space " << space << " time " << time << ": CV "
                              << light.affine_cv << " vs " << strong.affine_cv);
                    CHECK(light.amplitude < 0.75 * strong.amplitude);
                    CHECK(light.affine_cv < strong.affine_cv);
                    if (time < 0.0) {
                        steadier += light.affine_cv < 0.9 * strong.affine_cv ? 1 : 0;
                        ++total;
                    }
                }
    }
    CHECK(steadier >= total * 9 / 10);
}

TEST_CASE("effort synth: Indirect curves and twists more than Direct", "[effort-synth]") {
    // §4.3, Fig. 4.16: the Indirect path takes detours, so its curvature and torsion are larger. Per
    // gesture pair, one of the two is clearly larger (a tightly curved pattern — loop, spiral — gains
    // torsion more than curvature from a detour that coils around it); over all pairs, both are (median
    // of the pairs' ratios: a few near-straight or near-cusp stretches make single means wild).
    std::vector<double> kappa_ratio, tau_ratio;
    for (std::size_t performer = 0; performer < 3; ++performer) {
        const Performer p = make_performer(performer, 3);
        for (const GestureShape s : all_shapes())
            for (const double time : {-1.0, 1.0})
                for (const double weight : {-1.0, 1.0}) {
                    const Measures indirect = measure(render_gesture(p, s, effort(-1, time, weight), 13));
                    const Measures direct = measure(render_gesture(p, s, effort(1, time, weight), 13));
                    INFO(p.id << " " << shape_name(s) << " time " << time << " weight " << weight << ": kappa "
                              << indirect.curvature << " vs " << direct.curvature << ", median tau "
                              << indirect.median_torsion << " vs " << direct.median_torsion << ", median kappa "
                              << indirect.median_curvature << " vs " << direct.median_curvature);
                    CHECK((indirect.curvature > 1.2 * direct.curvature ||
                           indirect.median_curvature > 1.2 * direct.median_curvature ||
                           indirect.median_torsion > 1.2 * direct.median_torsion));
                    kappa_ratio.push_back(indirect.curvature / direct.curvature);
                    tau_ratio.push_back(indirect.median_torsion / direct.median_torsion);
                }
    }
    std::sort(kappa_ratio.begin(), kappa_ratio.end());
    std::sort(tau_ratio.begin(), tau_ratio.end());
    CHECK(kappa_ratio[kappa_ratio.size() / 2] > 1.5);
    CHECK(tau_ratio[tau_ratio.size() / 2] > 1.5);
}

TEST_CASE("effort synth: intermediate Efforts lie between the extremes", "[effort-synth]") {
    const Performer p = make_performer(0, 1);
    const Measures sudden = measure(render_gesture(p, GestureShape::circle, effort(0, 1, 0), 2));
    const Measures half = measure(render_gesture(p, GestureShape::circle, effort(0, 0.5, 0), 2));
    const Measures sustained = measure(render_gesture(p, GestureShape::circle, effort(0, -1, 0), 2));
    CHECK(sudden.duration < half.duration);
    CHECK(half.duration < sustained.duration);
    CHECK(sudden.initial_jerk > half.initial_jerk);
    CHECK(half.initial_jerk > sustained.initial_jerk);
    const Measures light = measure(render_gesture(p, GestureShape::circle, effort(0, 0, -1), 2));
    const Measures neutral = measure(render_gesture(p, GestureShape::circle, {}, 2));
    const Measures strong = measure(render_gesture(p, GestureShape::circle, effort(0, 0, 1), 2));
    CHECK(light.amplitude < neutral.amplitude);
    CHECK(neutral.amplitude < strong.amplitude);
}

TEST_CASE("effort synth: performers differ, and the same seed gives the same dataset", "[effort-synth]") {
    const Performer a = make_performer(0, 5), b = make_performer(1, 5), a2 = make_performer(0, 5);
    CHECK(a.id == "p1");
    CHECK(b.id == "p2");
    CHECK(a.size == a2.size);
    CHECK(a.size != b.size);
    CHECK(a.tempo != b.tempo);
    CHECK(a.grip != b.grip);

    EffortDatasetParams params;
    params.performers = 2;
    params.repetitions = 2;
    params.free_curves = 1;
    params.seed = 4;
    const auto one = synthesize_effort_dataset(params);
    const auto two = synthesize_effort_dataset(params);
    REQUIRE(one.size() == 2 * 8 * (11 * 2 + 1));
    REQUIRE(two.size() == one.size());
    std::set<std::string> stems;
    for (std::size_t i = 0; i < one.size(); ++i) {
        CHECK(smd::format_take(smd::Take{90.0, "x", {one[i].track}, {}}) ==
              smd::format_take(smd::Take{90.0, "x", {two[i].track}, {}}));
        stems.insert(one[i].performer + "/" + gesture_stem(one[i]));
    }
    CHECK(stems.size() == one.size()); // every file name is distinct
    CHECK(stems.count("p1/circle-punch-1") == 1);
    CHECK(stems.count("p2/free-float-1") == 1);
    // Repetitions and free curves are different gestures.
    CHECK(one[0].track.samples[20].p != one[1].track.samples[20].p);
    // Another seed, another dataset; a larger dataset with the same seed contains the smaller one.
    params.seed = 5;
    CHECK(synthesize_effort_dataset(params)[3].track.samples[30].p != one[3].track.samples[30].p);
    params.seed = 4;
    params.repetitions = 3;
    const auto bigger = synthesize_effort_dataset(params);
    CHECK(bigger[0].track.samples[40].p == one[0].track.samples[40].p);
    CHECK(bigger[1].track.samples[40].p == one[1].track.samples[40].p);
}

TEST_CASE("effort synth: the rate is honoured, with jittered sample times", "[effort-synth]") {
    const Performer p = make_performer(2, 8);
    const Gesture g = render_gesture(p, GestureShape::wave, {}, 3, GestureParams{250.0, 0.2, "hand"});
    CHECK(g.track.id == "hand");
    const double span = g.track.samples.back().t - g.track.samples.front().t;
    CHECK(std::abs(static_cast<double>(g.track.samples.size() - 1) / span - 250.0) < 2.0);
}

// ---- the manifest -------------------------------------------------------------------------------

TEST_CASE("laban dataset: manifest round trip and example loading", "[effort-synth]") {
    const std::string dir = smd::test::scratch_dir("laban_dataset_roundtrip");
    const Performer p = make_performer(0, 1);
    const Gesture g = render_gesture(p, GestureShape::circle, to_effort({1, -1, 1}), 3);
    std::filesystem::create_directories(dir + "/p1");
    smd::Take take;
    take.rate_hz = 90.0;
    take.tracks.push_back(g.track);
    smd::write_take(take, dir + "/p1/circle-press-1.smd.json");

    LabanDataset d;
    LabelledExample ex;
    ex.take = "p1/circle-press-1.smd.json";
    ex.track = "prop";
    ex.first = g.first;
    ex.last = g.last;
    ex.space = 1;
    ex.time = -1;
    ex.weight = 1;
    ex.performer = "p1";
    ex.shape = "circle";
    d.examples.push_back(ex);
    LabelledExample whole;
    whole.take = "p1/circle-press-1.smd.json";
    whole.time = 1;
    d.examples.push_back(whole);
    write_laban_dataset(d, dir + "/dataset.json");

    const std::string text = smd::test::slurp(dir + "/dataset.json");
    CHECK(text.find("\"format\": \"smd-laban-dataset/1\"") != std::string::npos);
    const LabanDataset back = read_laban_dataset(dir + "/dataset.json");
    REQUIRE(back.examples.size() == 2);
    const LabelledExample& b = back.examples[0];
    CHECK(b.take == ex.take);
    CHECK(std::filesystem::path(b.path) == std::filesystem::path(dir) / "p1/circle-press-1.smd.json");
    CHECK(b.track == "prop");
    CHECK(b.first == ex.first);
    CHECK(b.last == ex.last);
    CHECK(b.space == 1);
    CHECK(b.time == -1);
    CHECK(b.weight == 1);
    CHECK(b.flow == 0);
    CHECK(b.performer == "p1");
    CHECK(b.shape == "circle");
    CHECK(b.effort() == to_effort({1, -1, 1}));
    CHECK(!back.examples[1].first);
    CHECK(back.examples[1].effort().time == 1.0);
    CHECK(!back.examples[1].effort().space);
    CHECK(format_laban_dataset(back) == text); // writing what was read gives the same bytes

    const auto loaded = load_examples(back, dir + "/dataset.json");
    REQUIRE(loaded.size() == 2);
    CHECK(loaded[0].first == g.first);
    CHECK(loaded[0].last == g.last);
    CHECK(loaded[0].track.samples.size() == g.track.samples.size());
    CHECK(loaded[1].first == 0);
    CHECK(loaded[1].last == g.track.samples.size() - 1);
}

TEST_CASE("laban dataset: bad manifests and examples are located errors", "[effort-synth]") {
    const auto parse = [](const std::string& text) { return parse_laban_dataset(text, "m.json", "/nowhere"); };
    const auto entry = [](const std::string& fields) {
        return R"({"format": "smd-laban-dataset/1", "examples": [{"take": "a.smd.json"}, {"take": "b.smd.json")" +
               (fields.empty() ? "" : ", " + fields) + "}]}";
    };
    // The texts are one line: an error's column is where `token` starts, plus one.
    const auto at = [](const std::string& text, const std::string& token) {
        const std::size_t offset = text.find(token);
        REQUIRE(offset != std::string::npos);
        return "m.json: line 1, column " + std::to_string(offset + 1) + ": ";
    };
    const auto fails = [&](const std::string& text) { return smd::test::error_of([&] { parse(text); }); };
    CHECK_NOTHROW(parse(entry(R"("space": -1, "time": 0, "weight": 1, "flow": -1)")));
    std::string text = entry(R"("time": 2)");
    CHECK(fails(text) == at(text, "2}") + "example 2 ('b.smd.json'): 'time' must be -1, 0 or 1 (got 2)");
    CHECK(fails(entry(R"("weight": 0.5)")).find("'weight' must be -1, 0 or 1 (got 0.5)") != std::string::npos);
    // Beyond int64: refused, not wrapped round to -1.
    text = entry(R"("time": 18446744073709551615)");
    CHECK(fails(text) ==
          at(text, "1844") + "example 2 ('b.smd.json'): 'time' must be -1, 0 or 1 (got " + "18446744073709551615)");
    text = entry(R"("first": 3)");
    CHECK(fails(text) ==
          at(text, "{\"take\": \"b") + "example 2 ('b.smd.json'): give both 'first' and 'last', or neither");
    text = entry(R"("first": 9, "last": 3)");
    CHECK(fails(text) == at(text, "9") + "example 2 ('b.smd.json'): 'first' (9) is after 'last' (3)");
    CHECK(fails(entry(R"("first": -1, "last": 3)")).find("non-negative") != std::string::npos);
    text = entry(R"("time": 1e999)");
    CHECK(fails(text) == at(text, "1e999") + "/examples/1/time: non-finite number '1e999'");
    text = R"({"format": "smd-dataset/1", "examples": []})";
    CHECK(fails(text) == at(text, "\"smd-dataset") + "format must be \"smd-laban-dataset/1\" (got \"smd-dataset/1\")");
    CHECK(fails(R"({"examples": []})") == "m.json: line 1, column 1: format must be \"smd-laban-dataset/1\"");
    text = R"({"format": "smd-laban-dataset/1", "examples": [{"time": 1}]})";
    CHECK(fails(text) == at(text, "{\"time") + "example 1: 'take' must be a non-empty string (the take's path)");
    CHECK(fails("{\"format\": ") == "m.json: line 1, column 12: syntax error: unexpected end of text");
    CHECK(fails(std::string(100000, '{')) ==
          "m.json: line 1, column 2: syntax error: expected a member name in quotes");
    CHECK(fails("{\"x\": " + std::string(100000, '[')) ==
          "m.json: line 1, column " + std::to_string(7 + 127) + ": nesting deeper than 128 levels");
    CHECK(parse(entry("")).examples[1].path == "/nowhere/b.smd.json");

    // Loading: a missing take, a range past the end, a track that is not there.
    const std::string dir = smd::test::scratch_dir("laban_dataset_errors");
    smd::Take take;
    take.tracks.push_back(render_gesture(make_performer(0, 1), GestureShape::line, {}, 1).track);
    const std::size_t n = take.tracks[0].samples.size();
    smd::write_take(take, dir + "/t.smd.json");
    const std::string manifest = dir + "/dataset.json";
    smd::write_text_atomic(manifest, R"({"format": "smd-laban-dataset/1", "examples": [
        {"take": "t.smd.json", "first": 0, "last": 10, "time": 1},
        {"take": "gone.smd.json", "time": 1},
        {"take": "t.smd.json", "first": 5, "last": )" +
                                         std::to_string(n) + R"(},
        {"take": "t.smd.json", "track": "left"}]})");
    const LabanDataset d = read_laban_dataset(manifest);
    CHECK_NOTHROW(load_example(d, 0, manifest));
    const std::string missing = smd::test::error_of([&] { load_example(d, 1, manifest); });
    CHECK(missing.find(manifest + ": example 2 ('gone.smd.json'): ") == 0);
    CHECK(missing.find("gone.smd.json") != std::string::npos);
    CHECK(smd::test::error_of([&] { load_example(d, 2, manifest); }) ==
          manifest + ": example 3 ('t.smd.json'): range [5, " + std::to_string(n) +
              "] is out of bounds: track 'prop' has " + std::to_string(n) + " samples");
    CHECK(smd::test::error_of([&] { load_example(d, 3, manifest); }).find("no track 'left'") != std::string::npos);
    CHECK_THROWS_AS(load_examples(d, manifest), smd::Error);
}

TEST_CASE("effort synth: separations over a generated dataset", "[effort-synth-measure]") {
    // The generator separates each Effort pole on the signals that define it (§4.3), by the margins
    // the documentation quotes; the numbers are printed for it. Measured: jerk 5282 vs 21 m/s^3,
    // peak speed 3.03 vs 0.87 m/s, duration 1.40 vs 4.17 s, CV 0.77 vs 1.00, amplitude 0.30 vs
    // 0.58 m, median curvature 7.5 vs 18.8 1/m, median |torsion| 10.5 vs 17.0 1/m.
    EffortDatasetParams params;
    const auto data = synthesize_effort_dataset(params);
    double jerk[2] = {0, 0}, dur[2] = {0, 0}, cv[2] = {0, 0}, amp[2] = {0, 0}, kappa[2] = {0, 0}, tau[2] = {0, 0};
    double speed[2] = {0, 0}, mtau[2] = {0, 0}, mkappa[2] = {0, 0}, nt[2] = {0, 0}, nw[2] = {0, 0}, ns[2] = {0, 0};
    for (const Gesture& g : data) {
        const Measures m = measure(g);
        const int t = *g.effort.time > 0 ? 0 : 1, w = *g.effort.weight < 0 ? 0 : 1, s = *g.effort.space > 0 ? 0 : 1;
        jerk[t] += m.initial_jerk;
        speed[t] += m.peak_speed;
        dur[t] += m.duration;
        nt[t] += 1;
        cv[w] += m.affine_cv;
        amp[w] += m.amplitude;
        nw[w] += 1;
        kappa[s] += m.curvature;
        tau[s] += m.torsion;
        mtau[s] += m.median_torsion;
        mkappa[s] += m.median_curvature;
        ns[s] += 1;
    }
    std::printf("gestures %zu\n", data.size());
    std::printf("initial jerk peak: Sudden %.1f, Sustained %.1f m/s^3\n", jerk[0] / nt[0], jerk[1] / nt[1]);
    std::printf("peak speed: Sudden %.2f, Sustained %.2f m/s\n", speed[0] / nt[0], speed[1] / nt[1]);
    std::printf("duration: Sudden %.3f, Sustained %.3f s\n", dur[0] / nt[0], dur[1] / nt[1]);
    std::printf("CV of V_a: Light %.3f, Strong %.3f\n", cv[0] / nw[0], cv[1] / nw[1]);
    std::printf("amplitude: Light %.3f, Strong %.3f m\n", amp[0] / nw[0], amp[1] / nw[1]);
    std::printf("mean curvature: Direct %.2f, Indirect %.2f 1/m\n", kappa[0] / ns[0], kappa[1] / ns[1]);
    std::printf("mean |torsion|: Direct %.2f, Indirect %.2f 1/m\n", tau[0] / ns[0], tau[1] / ns[1]);
    std::printf("median curvature: Direct %.2f, Indirect %.2f 1/m\n", mkappa[0] / ns[0], mkappa[1] / ns[1]);
    std::printf("median |torsion|: Direct %.2f, Indirect %.2f 1/m\n", mtau[0] / ns[0], mtau[1] / ns[1]);
    CHECK(data.size() == 3 * 8 * 57);
    // Time: Sudden starts harder, moves faster and is over sooner than Sustained.
    CHECK(jerk[0] / nt[0] > 20.0 * jerk[1] / nt[1]);
    CHECK(speed[0] / nt[0] > 2.0 * speed[1] / nt[1]);
    CHECK(dur[0] / nt[0] < 0.5 * dur[1] / nt[1]);
    // Weight: Strong varies its equi-affine speed more, over a larger gesture, than Light.
    CHECK(cv[1] / nw[1] > 1.15 * cv[0] / nw[0]);
    CHECK(amp[1] / nw[1] > 1.5 * amp[0] / nw[0]);
    // Space: Indirect bends and twists more than Direct.
    CHECK(mkappa[1] / ns[1] > 2.0 * mkappa[0] / ns[0]);
    CHECK(mtau[1] / ns[1] > 1.3 * mtau[0] / ns[0]);
    CHECK(kappa[1] / ns[1] > kappa[0] / ns[0]);
    CHECK(tau[1] / ns[1] > tau[0] / ns[0]);
}
