// HMM Effort classifiers (hmm_classifier.hpp, thesis §4.4.2) and the method-agnostic evaluation
// (evaluation.hpp): uniform resampling to 512 frames, deterministic 16-variant augmentation, the
// Drive and Element methods on synthetic curves whose Factors show in known signals, exact confusion
// matrices on a hand-made example, a JSON round trip with identical likelihoods, and bad input.

#include <smd/error.hpp>
#include <smd/laban/effort_synth.hpp>
#include <smd/laban/evaluation.hpp>
#include <smd/laban/hmm_classifier.hpp>
#include <smd/laban/hmm_io.hpp>
#include <smd/laban/model.hpp>

#include "hmm_classifier_json.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

using namespace smd::laban;
using smd::test::error_of;

namespace {

// A 3-signal curve (the Euclidean set's count) whose Effort shows in known ways: signal 0 is a
// narrow burst when Sudden and a broad arch when Sustained, signal 1's level is high when Strong and
// low when Light, signal 2 is flat when Direct and oscillates when Indirect. Lengths and sample times
// vary, as recorded curves do.
Curve synthetic_curve(std::mt19937_64& rng, const EffortLabel& e) {
    std::uniform_int_distribution<std::size_t> length(60, 160);
    std::normal_distribution<double> noise(0.0, 0.15);
    std::uniform_real_distribution<double> jitter(0.7, 1.3), shift(-0.08, 0.08);
    const std::size_t n = length(rng);
    const double centre = 0.5 + shift(rng);
    Curve c;
    c.signals = Sequence{n, 3, {}};
    double t = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
        const double u = static_cast<double>(k) / static_cast<double>(n - 1);
        const double burst =
            e.time > 0 ? 3.0 * std::exp(-std::pow((u - centre) / 0.07, 2.0)) : 1.2 * std::sin(std::numbers::pi * u);
        c.signals.values.push_back(burst + noise(rng));
        c.signals.values.push_back((e.weight > 0 ? 2.0 : 0.6) + noise(rng));
        c.signals.values.push_back((e.space > 0 ? 0.0 : std::sin(6.0 * std::numbers::pi * u)) + noise(rng));
        c.times.push_back(t);
        t += jitter(rng) / 90.0;
    }
    return c;
}

std::vector<LabelledCurve> synthetic_set(std::mt19937_64& rng, std::size_t per_drive) {
    std::vector<LabelledCurve> out;
    for (std::size_t d = 0; d < kDrives; ++d)
        for (std::size_t k = 0; k < per_drive; ++k) {
            const EffortLabel e = drive_label(d);
            out.push_back({std::string(drive_names()[d]) + " " + std::to_string(k), synthetic_curve(rng, e), e});
        }
    return out;
}

HmmClassifierParams small_params(HmmMethod method) {
    HmmClassifierParams p;
    p.method = method;
    p.feature_sets = kEuclidean;
    p.augment.variants = 4; // keeps the Debug test quick; the thesis's 16 are the default
    p.max_iterations = 15;
    return p;
}

Evaluation evaluate_on(const HmmClassifier& c, const std::vector<LabelledCurve>& test) {
    std::vector<EffortLabel> truths, predictions;
    for (const LabelledCurve& x : test) {
        truths.push_back(x.effort);
        predictions.push_back(classify(c, resample_uniform(x.curve, c.frames)).effort);
    }
    return evaluate(truths, predictions);
}

} // namespace

TEST_CASE("curves are resampled uniformly in time to 512 frames", "[hmm-classifier]") {
    // Signal 0 is the sample time itself and signal 1 is linear in it: uneven samples must give an
    // even grid, exactly.
    Curve c;
    c.signals = Sequence{5, 2, {}};
    c.times = {0.0, 0.1, 0.15, 0.7, 1.0};
    for (double t : c.times) {
        c.signals.values.push_back(t);
        c.signals.values.push_back(3.0 - 2.0 * t);
    }
    const Sequence r = resample_uniform(c);
    REQUIRE(r.frames == kCurveFrames);
    REQUIRE(r.dimension == 2);
    for (std::size_t f = 0; f < r.frames; ++f) {
        const double t = static_cast<double>(f) / 511.0;
        CHECK(r.at(f, 0) == Approx(t).margin(1e-12));
        CHECK(r.at(f, 1) == Approx(3.0 - 2.0 * t).margin(1e-12));
    }
    CHECK(r.at(511, 0) == 1.0);
    CHECK(resample_uniform(c, 7).frames == 7);

    Curve one;
    one.signals = Sequence{1, 2, {4.0, 5.0}};
    one.times = {2.0};
    const Sequence r1 = resample_uniform(one, 3);
    CHECK(r1.values == std::vector<double>{4.0, 5.0, 4.0, 5.0, 4.0, 5.0});

    Curve back = c;
    back.times[2] = 0.05;
    CHECK(error_of([&] { resample_uniform(back); }) == "curve, sample 2: time does not increase");
    CHECK(error_of([&] { resample_uniform(c, 1); }).find("at least 2 frames") != std::string::npos);
}

TEST_CASE("augmentation gives 16 deterministic sub-sampled variants of 512 frames", "[hmm-classifier]") {
    std::mt19937_64 rng(3);
    const Curve c = synthetic_curve(rng, {1, 1, 1});
    const std::vector<Sequence> a = augment(c, {}, 42, 7);
    REQUIRE(a.size() == kAugmentVariants);
    const std::vector<Sequence> again = augment(c, {}, 42, 7);
    for (std::size_t v = 0; v < a.size(); ++v) {
        CHECK(a[v].frames == kCurveFrames);
        CHECK(a[v].dimension == 3);
        CHECK(a[v].values == again[v].values);
        // The first and last samples are always kept.
        for (std::size_t d = 0; d < 3; ++d) {
            CHECK(a[v].at(0, d) == c.signals.at(0, d));
            CHECK(a[v].at(kCurveFrames - 1, d) == c.signals.at(c.signals.frames - 1, d));
        }
    }
    for (std::size_t v = 1; v < a.size(); ++v)
        CHECK(a[v].values != a[0].values);
    CHECK(augment(c, {}, 43, 7)[0].values != a[0].values);
    CHECK(augment(c, {}, 42, 8)[0].values != a[0].values);
    // Keeping every sample is plain resampling.
    AugmentParams all;
    all.variants = 2;
    all.keep_fraction = 1.0;
    CHECK(augment(c, all, 1)[1].values == resample_uniform(c).values);
    all.keep_fraction = 0.0;
    CHECK(error_of([&] { augment(c, all, 1); }).find("keep_fraction") != std::string::npos);
}

TEST_CASE("the Drive method separates the 8 Drives of curves whose Factors show", "[hmm-classifier]") {
    std::mt19937_64 rng(11);
    const std::vector<LabelledCurve> train = synthetic_set(rng, 4);
    const std::vector<LabelledCurve> test = synthetic_set(rng, 3);
    std::size_t progress_calls = 0;
    HmmClassifierParams params = small_params(HmmMethod::drive);
    params.progress = [&](std::size_t done, std::size_t total) {
        ++progress_calls;
        CHECK(total == kDrives);
        CHECK(done == progress_calls);
    };
    const HmmClassifier c = train_hmm_classifier(train, params);
    CHECK(progress_calls == kDrives);
    REQUIRE(c.models.size() == kDrives);
    CHECK(c.class_names.front() == "Punch");
    for (const GaussianHmm& m : c.models) {
        CHECK(m.states == 6);
        CHECK(m.covariance == Covariance::diag);
        CHECK(m.start[0] == 1.0);
        for (std::size_t i = 0; i < 6; ++i)
            for (std::size_t j = 0; j < 6; ++j)
                if (j != i && j != i + 1) CHECK(m.trans[i * 6 + j] == 0.0); // left-to-right
    }
    const Evaluation e = evaluate_on(c, test);
    INFO(format_evaluation(e));
    CHECK(e.drive.accuracy() >= 0.9);
    CHECK(e.state.accuracy() >= 0.9);
    CHECK(e.drive.total() == 24);
    // Training curves classify as their Drive, and classify() reports one likelihood per model.
    const HmmClassification one = classify(c, resample_uniform(train[0].curve));
    CHECK(one.log_likelihoods.size() == kDrives);
    CHECK(one.effort == train[0].effort);
}

TEST_CASE("the Element method classifies each Factor and skips unlabelled ones", "[hmm-classifier]") {
    std::mt19937_64 rng(12);
    std::vector<LabelledCurve> train = synthetic_set(rng, 4);
    // Space left unlabelled on some examples: they still train Time and Weight.
    for (std::size_t k = 0; k < train.size(); k += 4)
        train[k].effort.space = 0;
    const std::vector<LabelledCurve> test = synthetic_set(rng, 3);
    const HmmClassifier c = train_hmm_classifier(train, small_params(HmmMethod::element));
    REQUIRE(c.models.size() == 6);
    CHECK(c.class_names == std::vector<std::string>{"Direct", "Indirect", "Sudden", "Sustained", "Strong", "Light"});
    const Evaluation e = evaluate_on(c, test);
    INFO(format_evaluation(e));
    CHECK(e.space.accuracy() >= 0.9);
    CHECK(e.time.accuracy() >= 0.9);
    CHECK(e.weight.accuracy() >= 0.9);
    CHECK(e.drive.accuracy() >= 0.85);
}

TEST_CASE("a classifier survives JSON with identical log-likelihoods", "[hmm-classifier]") {
    std::mt19937_64 rng(13);
    const std::vector<LabelledCurve> train = synthetic_set(rng, 2);
    HmmClassifierParams params = small_params(HmmMethod::drive);
    params.augment.variants = 2;
    params.max_iterations = 3;
    const HmmClassifier c = train_hmm_classifier(train, params);
    const nlohmann::json j = to_json(c);
    CHECK(j["classifier"] == "hmm-drive");
    CHECK(j["features"] == "euclidean");
    CHECK(j["models"][0]["class"] == "Punch");
    CHECK(j["models"][0]["format"] == "smd-hmm/1");
    // Read as the model file reader does: a located document of the text.
    auto from_text = [](const nlohmann::json& value) {
        const std::string text = value.dump();
        const smd::laban::detail::LocatedJson document(text, "m.laban.json");
        return hmm_classifier_from_json(document.root(), document);
    };
    // Where `token` starts in the (one-line) text of `value`, as an error shows it.
    auto at = [](const nlohmann::json& value, const std::string& token) {
        const std::size_t offset = value.dump().find(token);
        REQUIRE(offset != std::string::npos);
        return "m.laban.json: line 1, column " + std::to_string(offset + 1) + ": ";
    };
    const HmmClassifier back = from_text(j);
    CHECK(back.feature_mean == c.feature_mean);
    CHECK(back.feature_scale == c.feature_scale);
    for (std::size_t k = 0; k < c.models.size(); ++k) {
        CHECK(back.models[k].trans == c.models[k].trans);
        CHECK(back.models[k].means == c.models[k].means);
        CHECK(back.models[k].vars == c.models[k].vars);
    }
    for (const LabelledCurve& x : train) {
        const Sequence s = resample_uniform(x.curve);
        CHECK(classify(back, s).log_likelihoods == classify(c, s).log_likelihoods);
    }

    // The model file (model.hpp): the same likelihoods again.
    const std::string path = smd::test::scratch_dir("hmm_classifier_file") + "/drive.laban.json";
    LabanModel file_model;
    file_model.method = LabanMethod::hmm_drive;
    file_model.feature_sets = c.feature_sets;
    file_model.classifier = c;
    write_laban_model(file_model, path);
    const nlohmann::json file = nlohmann::json::parse(smd::test::slurp(path));
    CHECK(file["format"] == "smd-laban/1");
    CHECK(file["method"] == "hmm-drive");
    const HmmClassifier read = std::get<HmmClassifier>(read_laban_model(path).classifier);
    const Sequence s0 = resample_uniform(train[0].curve);
    CHECK(classify(read, s0).log_likelihoods == classify(c, s0).log_likelihoods);
    CHECK(evaluate_hmm_classifier(read, train).drive.total() == train.size());

    nlohmann::json bad = j;
    bad["models"][3]["trans"][1] = {1.0, 0.5};
    CHECK(error_of([&] { from_text(bad); }) == at(bad, "[1.0,0.5]") + "models[3].trans[1]: has 2 entries, expected 6");
    bad = j;
    bad["standardization"].erase("scale");
    CHECK(error_of([&] { from_text(bad); }) == at(bad, "{\"mean\"") + "standardization.scale: missing member");
    bad = j;
    bad["classifier"] = "hmm-tree";
    CHECK(error_of([&] { from_text(bad); }).starts_with(at(bad, "\"hmm-tree\"") + "classifier: "));
    bad = j;
    bad["models"].erase(7);
    CHECK(error_of([&] { from_text(bad); }).starts_with(at(bad, "[{\"class\"") + "models: "));
    bad = j;
    bad["features"] = "all";
    CHECK(error_of([&] { from_text(bad); }).starts_with("m.laban.json: line 1, column "));
    CHECK_THAT(error_of([&] { from_text(bad); }), Catch::Contains(": standardization"));
    // A validate() error on a model points at the value it names.
    bad = j;
    bad["models"][2]["trans"][0][0] = 2.0;
    CHECK_THAT(error_of([&] { from_text(bad); }),
               Catch::StartsWith("m.laban.json: line 1, column ") && Catch::Contains(": models[2].trans[0]: sums to"));
}

TEST_CASE("bad training input names the class or the example", "[hmm-classifier]") {
    std::mt19937_64 rng(14);
    std::vector<LabelledCurve> train = synthetic_set(rng, 2);
    HmmClassifierParams params = small_params(HmmMethod::drive);
    std::vector<LabelledCurve> missing(train.begin() + 2, train.end()); // no Punch
    CHECK(error_of([&] { train_hmm_classifier(missing, params); }) ==
          "Drive Punch (Direct/Sudden/Strong) has 0 examples; need at least 2");
    missing.push_back(train[0]);
    CHECK(error_of([&] { train_hmm_classifier(missing, params); }) ==
          "Drive Punch (Direct/Sudden/Strong) has 1 example; need at least 2");
    // Unlabelled Space: no Drive for the Drive method, still Time and Weight for the Element one.
    std::vector<LabelledCurve> no_space = train;
    for (LabelledCurve& x : no_space)
        if (x.effort.space < 0) x.effort.space = 0;
    CHECK(error_of([&] { train_hmm_classifier(no_space, params); }) ==
          "Drive Slash (Indirect/Sudden/Strong) has 0 examples; need at least 2");
    params.method = HmmMethod::element;
    CHECK(error_of([&] { train_hmm_classifier(no_space, params); }) ==
          "Element Indirect has 0 examples; need at least 2");

    params.method = HmmMethod::drive;
    std::vector<LabelledCurve> shorty = train;
    shorty[5].curve.signals = Sequence{4, 3, std::vector<double>(12, 1.0)};
    shorty[5].curve.times = {0.0, 0.1, 0.2, 0.3};
    CHECK(error_of([&] { train_hmm_classifier(shorty, params); }) ==
          "Press 1: has 4 samples, fewer than the 6 states of the HMMs");
    shorty[5].name.clear();
    CHECK(error_of([&] { train_hmm_classifier(shorty, params); }) ==
          "example 6: has 4 samples, fewer than the 6 states of the HMMs");
    std::vector<LabelledCurve> wide = train;
    wide[2].curve.signals.dimension = 1;
    wide[2].curve.signals.frames *= 3;
    wide[2].curve.times.resize(wide[2].curve.signals.frames);
    for (std::size_t k = 0; k < wide[2].curve.times.size(); ++k)
        wide[2].curve.times[k] = static_cast<double>(k);
    CHECK(error_of([&] { train_hmm_classifier(wide, params); }) == "Dab 0: has 1 signals, euclidean has 3");
    std::vector<LabelledCurve> odd = train;
    odd[1].effort.time = 2;
    CHECK(error_of([&] { train_hmm_classifier(odd, params); }) == "Punch 1: Effort values are -1, 0 or 1, found 2");

    const HmmClassifier c = [&] {
        HmmClassifierParams p = small_params(HmmMethod::drive);
        p.augment.variants = 0;
        p.max_iterations = 1;
        return train_hmm_classifier(train, p);
    }();
    CHECK(error_of([&] {
              classify(c, Sequence{512, 25, std::vector<double>(512 * 25, 0.0)});
          }) == "classify: the curve has 25 signals, the classifier 3 (euclidean)");
}

TEST_CASE("a track segment is classified through its feature curve", "[hmm-classifier]") {
    // A doodle-like track: a quick stroke then a slow arc.
    const smd::Track track = smd::test::make_track("pen", 200, 1.0 / 90.0, [](double t) {
        smd::Sample s;
        s.t = t;
        s.p = {0.3 * std::sin(2.0 * t), 1.0 + 0.1 * std::cos(3.0 * t), 0.2 * t};
        s.q = glm::angleAxis(0.5 * t, glm::dvec3(0.0, 1.0, 0.0));
        return s;
    });
    const Curve curve = track_curve(track, 20, 139, kAllFeatures);
    CHECK(curve.signals.frames == 120);
    CHECK(curve.signals.dimension == 25);
    CHECK(curve.times.front() == track.samples[20].t);
    const Sequence r = resample_uniform(curve);
    CHECK(r.frames == 512);

    // Any trained all-feature classifier: examples cut from the same track, labels assigned.
    std::vector<LabelledCurve> train;
    for (std::size_t d = 0; d < kDrives; ++d)
        for (std::size_t k = 0; k < 2; ++k) {
            const std::size_t first = 5 * d + 40 * k;
            train.push_back({"segment", track_curve(track, first, first + 60, kAllFeatures), drive_label(d)});
        }
    HmmClassifierParams p;
    p.augment.variants = 0;
    p.max_iterations = 2;
    const HmmClassifier c = train_hmm_classifier(train, p);
    CHECK(classify(c, track, 20, 139).log_likelihoods == classify(c, r).log_likelihoods);
}

TEST_CASE("evaluation counts a hand-made example exactly", "[hmm-classifier]") {
    // truth → prediction
    const std::vector<EffortLabel> truths = {
        {1, 1, 1},    // Punch → Punch
        {1, 1, 1},    // Punch → Dab (weight wrong)
        {-1, -1, -1}, // Float → Float
        {-1, 1, -1},  // Flick → Wring (time, weight wrong)
        {0, -1, 1},   // space unlabelled: State Sustained/Strong → Sustained/Strong; no Drive
        {1, -1, 0},   // weight unlabelled → prediction has no weight
    };
    const std::vector<EffortLabel> predictions = {
        {1, 1, 1}, {1, 1, -1}, {-1, -1, -1}, {-1, -1, 1}, {1, -1, 1}, {-1, -1, 0},
    };
    const Evaluation e = evaluate(truths, predictions);
    CHECK(e.examples == 6);
    // Space: truths D, D, I, I, D (the fifth is unlabelled); predictions D, D, I, I, I.
    CHECK(e.space.total() == 5);
    CHECK(e.space.correct() == 4);
    CHECK(e.space.at(0, 0) == 2);
    CHECK(e.space.at(0, 1) == 1);
    CHECK(e.space.at(1, 1) == 2);
    CHECK(e.space.accuracy() == Approx(0.8));
    // Time: S S Su S Su Su → S S Su Su Su Su.
    CHECK(e.time.total() == 6);
    CHECK(e.time.correct() == 5);
    CHECK(e.time.at(0, 1) == 1);
    // Weight: St St L L St → St L L St St (the sixth is unlabelled).
    CHECK(e.weight.total() == 5);
    CHECK(e.weight.correct() == 3);
    // Drive: 4 labelled (Punch, Punch, Float, Flick); Punch→Punch, Punch→Dab, Float→Float, Flick→Wring.
    CHECK(e.drive.total() == 4);
    CHECK(e.drive.correct() == 2);
    CHECK(e.drive.at(0, 0) == 1);
    CHECK(e.drive.at(0, 1) == 1);
    CHECK(e.drive.at(7, 7) == 1);
    CHECK(e.drive.at(5, 6) == 1);
    CHECK(e.drive.accuracy() == 0.5);
    // State: 5 labelled; the sixth has no weight. Sudden/Strong ×2 (1 right), Sustained/Light → right,
    // Sudden/Light → Sustained/Strong, Sustained/Strong → right.
    CHECK(e.state.total() == 5);
    CHECK(e.state.correct() == 3);
    CHECK(e.state.at(1, 2) == 1);
    CHECK(e.state.at(0, 1) == 1);

    // A labelled truth with an unanswered prediction goes to "none".
    const std::vector<EffortLabel> t2 = {{1, 1, 1}}, p2 = {{0, 1, 1}};
    const Evaluation e2 = evaluate(t2, p2);
    CHECK(e2.space.at(0, 2) == 1);
    CHECK(e2.drive.at(0, kDrives) == 1);
    CHECK(e2.drive.accuracy() == 0.0);
    CHECK(e2.state.accuracy() == 1.0);
    CHECK(std::isnan(evaluate({}, {}).drive.accuracy()));

    const std::string text = format_evaluation(e, "HMM Drive, all features");
    CHECK(text.starts_with("HMM Drive, all features\nexamples 6\n"));
    CHECK(text.find("drive 50.0%") != std::string::npos);
    CHECK(text.find("Drive confusion (rows: truth, columns: prediction), accuracy 50.0% (2/4)") != std::string::npos);
    const nlohmann::json j = nlohmann::json::parse(format_evaluation_json(e));
    CHECK(j["examples"] == 6);
    CHECK(j["drive"]["accuracy"] == 0.5);
    CHECK(j["drive"]["columns"].size() == 9);
    CHECK(j["drive"]["columns"][8] == "none");
    CHECK(j["drive"]["confusion"][5][6] == 1);
    CHECK(j["state"]["classes"][3] == "Sustained/Light");
    CHECK(nlohmann::json::parse(format_evaluation_json(evaluate({}, {})))["space"]["accuracy"].is_null());

    CHECK(error_of([&] { evaluate(truths, std::vector<EffortLabel>(2)); }) == "evaluation: 6 truths for 2 predictions");
    const std::vector<EffortLabel> bad = {{1, 3, 1}};
    CHECK(error_of([&] { evaluate(bad, bad); }) == "truth 0: Effort values are -1, 0 or 1, found 3");
    CHECK(drive_elements(6) == "Indirect/Sustained/Strong");
    for (std::size_t d = 0; d < kDrives; ++d)
        CHECK(drive_index(drive_label(d)) == d);
}

TEST_CASE("the library's fit equals the golden model smd-laban fit-hmm is checked against", "[hmm-classifier]") {
    // tests/tools/test_smd_laban.sh checks `smd-laban fit-hmm DATA --states 3 --topology ergodic
    // --iterations 8 --tol -1` against the same file: together, the tool trains as the library does.
    const std::vector<Sequence> data = read_sequences(smd::test::data_path("laban/fit_hmm_data.json"));
    FitParams params;
    params.max_iterations = 8;
    params.tolerance = -1.0;
    const FitResult fitted = fit(initialize(data, 3, Topology::ergodic, {}), data, params);
    const std::string expected_path = smd::test::data_path("laban/fit_hmm_expected.json");
    const GaussianHmm expected = read_hmm(expected_path);
    const nlohmann::json j = nlohmann::json::parse(smd::test::slurp(expected_path));
    auto close = [](const std::vector<double>& a, const std::vector<double>& b) {
        if (a.size() != b.size()) return false;
        for (std::size_t k = 0; k < a.size(); ++k)
            if (std::abs(a[k] - b[k]) > 1e-9 * std::max(1.0, std::abs(b[k]))) return false;
        return true;
    };
    CHECK(fitted.iterations == 8);
    CHECK(close(fitted.model.start, expected.start));
    CHECK(close(fitted.model.trans, expected.trans));
    CHECK(close(fitted.model.means, expected.means));
    CHECK(close(fitted.model.vars, expected.vars));
    CHECK(close(fitted.log_likelihood_history, j["log_likelihood_history"].get<std::vector<double>>()));
}

TEST_CASE("synthetic Effort gestures: a dataset manifest to curves, trained and evaluated", "[hmm-classifier]") {
    // Performer p1 trains, p2 tests (§4.4.2 trains and tests on different curves). The rendered
    // Efforts show most in Time and Space; the bounds are below what the methods reach, so they check
    // the pipeline (features, standardization, 25-D HMMs over long curves), not the rendering.
    const std::string dir = smd::test::scratch_dir("hmm_classifier_synth");
    EffortDatasetParams synth;
    synth.performers = 2;
    synth.repetitions = 1;
    synth.free_curves = 1;
    write_effort_dataset(dir, synth);
    const LabanDataset dataset = read_laban_dataset(dir + "/dataset.json");
    const std::vector<LabelledCurve> curves = load_labelled_curves(dataset, "dataset.json");
    REQUIRE(curves.size() == dataset.examples.size());
    CHECK(curves[0].name.starts_with("example 1 ('p1/"));
    CHECK(curves[0].curve.signals.dimension == 25);
    std::vector<LabelledCurve> train, test;
    for (std::size_t k = 0; k < curves.size(); ++k)
        (dataset.examples[k].performer == "p1" ? train : test).push_back(curves[k]);
    for (HmmMethod method : {HmmMethod::drive, HmmMethod::element}) {
        HmmClassifierParams params;
        params.method = method;
        params.augment.variants = 2;
        params.max_iterations = 10;
        const HmmClassifier c = train_hmm_classifier(train, params);
        std::vector<EffortLabel> truths, predictions;
        for (const LabelledCurve& x : test) {
            truths.push_back(x.effort);
            predictions.push_back(classify(c, resample_uniform(x.curve)).effort);
        }
        const Evaluation e = evaluate(truths, predictions);
        INFO(format_evaluation(e, to_string(method)));
        CHECK(e.drive.total() == test.size());
        // Chance is 1/2 per Factor and 1/8 per Drive; the Element method is the weaker (as in §4.4.2).
        CHECK(e.time.accuracy() >= 0.9);
        CHECK(e.space.accuracy() >= (method == HmmMethod::drive ? 0.7 : 0.65));
        CHECK(e.drive.accuracy() >= (method == HmmMethod::drive ? 0.4 : 0.25));
    }
    // A manifest entry whose range leaves the track names the manifest and the entry.
    LabanDataset one = dataset;
    one.examples.resize(1);
    one.examples[0].first = 3;
    one.examples[0].last = 100000;
    const std::string message = error_of([&] { load_labelled_curves(one, "dataset.json"); });
    INFO(message);
    CHECK(message.starts_with("dataset.json: example 1 ('p1/"));
}
