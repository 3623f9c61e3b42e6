// Gaussian naive Bayes and relevance feature selection (naive_bayes.hpp, thesis §4.4.1): hand-worked
// means, variances and joints; eq. 4.16–4.17 on a hand-made example; selection of the informative
// features on random data; properties (posteriors sum to 1, invariance to per-feature affine maps);
// errors; the JSON round trip; and a differential test against scikit-learn's GaussianNB
// (tests/laban/sklearn_gnb.py, run with /usr/bin/python3 when python3-sklearn is installed).

#include <smd/laban/naive_bayes.hpp>

#include "naive_bayes_json.hpp"
#include "sklearn_oracle.hpp"
#include "test_support.hpp"

#include <smd/error.hpp>

#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>
#include <set>
#include <string>
#include <sys/wait.h>
#include <vector>

using namespace smd::laban;

namespace {

// Portable draws (the standard distributions differ between standard libraries; the selection
// tests depend on the exact data).
double uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }
double normal(std::mt19937_64& rng) {
    const double u = 1.0 - uniform(rng), v = uniform(rng);
    return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * std::numbers::pi * v);
}

Examples make_examples(std::size_t features, const std::vector<std::vector<double>>& rows,
                       const std::vector<int>& labels) {
    Examples e;
    e.features = features;
    for (const auto& r : rows)
        e.values.insert(e.values.end(), r.begin(), r.end());
    e.labels = labels;
    return e;
}

// n rows of `features` values; labels alternate −1 / +1; feature f has mean label × shift[f] and
// standard deviation 1 (shift 0: noise).
Examples binary_data(std::mt19937_64& rng, std::size_t n, const std::vector<double>& shift) {
    Examples e;
    e.features = shift.size();
    for (std::size_t i = 0; i < n; ++i) {
        const int label = i % 2 == 0 ? -1 : 1;
        for (const double s : shift)
            e.values.push_back(label * s + normal(rng));
        e.labels.push_back(label);
    }
    return e;
}

std::span<const double> row_of(const Examples& e, std::size_t i) { return {e.row(i), e.features}; }

double relative(double a, double b) { return std::abs(a - b) / std::max(1.0, std::abs(b)); }

} // namespace

TEST_CASE("naive Bayes: means, variances, smoothing and joints of a worked example", "[naive-bayes]") {
    // Class 3: (1, 2), (3, 6); class 7: (4, 1), (6, 3), (8, 5).
    const Examples data = make_examples(2, {{1, 2}, {3, 6}, {4, 1}, {6, 3}, {8, 5}}, {3, 3, 7, 7, 7});
    NaiveBayesParams params;
    params.var_smoothing = 0.01;
    const GaussianNaiveBayes m = fit_naive_bayes(data, params);
    REQUIRE(m.classes == std::vector<int>{3, 7});
    REQUIRE(m.features == 2);
    CHECK(m.means == std::vector<double>{2.0, 4.0, 6.0, 3.0});
    // Whole-data variances: 29.2 / 5 = 5.84 and 17.2 / 5 = 3.44; epsilon = 0.01 × 5.84.
    CHECK(m.epsilon == Approx(0.0584).epsilon(1e-14));
    const double e = 0.0584;
    const std::vector<double> vars = {1.0 + e, 4.0 + e, 8.0 / 3.0 + e, 8.0 / 3.0 + e};
    for (std::size_t j = 0; j < 4; ++j)
        CHECK(m.vars[j] == Approx(vars[j]).epsilon(1e-14));
    CHECK(m.prior == std::vector<double>{0.5, 0.5});

    const std::vector<double> x = {2.0, 3.0};
    const double two_pi = 2.0 * std::numbers::pi;
    const double j3 = std::log(0.5) - 0.5 * (std::log(two_pi * vars[0]) + std::log(two_pi * vars[1])) -
                      0.5 * (0.0 / vars[0] + 1.0 / vars[1]);
    const double j7 = std::log(0.5) - 0.5 * (std::log(two_pi * vars[2]) + std::log(two_pi * vars[3])) -
                      0.5 * (16.0 / vars[2] + 0.0 / vars[3]);
    const std::vector<double> joint = log_joint(m, x);
    CHECK(std::abs(joint[0] - j3) < 1e-12);
    CHECK(std::abs(joint[1] - j7) < 1e-12);
    CHECK(predict(m, x) == 3);
    const std::vector<double> lp = predict_log_proba(m, x);
    const double evidence = std::max(j3, j7) + std::log1p(std::exp(std::min(j3, j7) - std::max(j3, j7)));
    CHECK(std::abs(lp[0] - (j3 - evidence)) < 1e-12);
    CHECK(std::abs(lp[1] - (j7 - evidence)) < 1e-12);

    SECTION("empirical priors are the class frequencies") {
        params.prior = Prior::empirical;
        const GaussianNaiveBayes me = fit_naive_bayes(data, params);
        CHECK(me.prior == std::vector<double>{0.4, 0.6});
        const std::vector<double> je = log_joint(me, x);
        CHECK(std::abs(je[0] - (j3 - std::log(0.5) + std::log(0.4))) < 1e-12);
        CHECK(std::abs(je[1] - (j7 - std::log(0.5) + std::log(0.6))) < 1e-12);
    }
    SECTION("equal joints go to the lowest class index") {
        const Examples mirror = make_examples(1, {{-1}, {-3}, {1}, {3}}, {5, 5, 9, 9});
        const GaussianNaiveBayes mm = fit_naive_bayes(mirror, {});
        CHECK(predict(mm, std::vector<double>{0.0}) == 5);
    }
}

TEST_CASE("naive Bayes: zero-variance features are floored by the smoothing", "[naive-bayes]") {
    // Feature 1 is constant within each class, feature 2 constant everywhere.
    const Examples data = make_examples(3, {{0, 1, 4}, {2, 1, 4}, {5, 2, 4}, {7, 2, 4}}, {0, 0, 1, 1});
    const GaussianNaiveBayes m = fit_naive_bayes(data, {});
    for (const double v : m.vars)
        CHECK(v > 0.0);
    for (const double j : log_joint(m, std::vector<double>{1.0, 1.5, 4.0}))
        CHECK(std::isfinite(j));
    CHECK(predict(m, std::vector<double>{1.0, 1.0, 4.0}) == 0);

    const Examples flat = make_examples(2, {{1, 1}, {1, 1}, {1, 1}, {1, 1}}, {0, 0, 1, 1});
    const GaussianNaiveBayes mf = fit_naive_bayes(flat, {});
    CHECK(mf.epsilon == kFallbackVarianceEpsilon);
    for (const double lp : predict_log_proba(mf, std::vector<double>{1.0, 1.0}))
        CHECK(lp == Approx(std::log(0.5)));
    for (const double j : log_joint(mf, std::vector<double>{1.0, 2.0}))
        CHECK(std::isfinite(j));
}

TEST_CASE("naive Bayes: posteriors sum to 1", "[naive-bayes]") {
    std::mt19937_64 rng(5);
    for (int classes = 2; classes <= 4; ++classes) {
        Examples e;
        e.features = 4;
        for (int i = 0; i < 40; ++i) {
            const int label = i % classes;
            for (int f = 0; f < 4; ++f)
                e.values.push_back(label * 0.7 * (f + 1) + normal(rng) * (f + 1));
            e.labels.push_back(label);
        }
        const GaussianNaiveBayes m = fit_naive_bayes(e, {});
        for (int t = 0; t < 20; ++t) {
            std::vector<double> x(4);
            for (double& v : x)
                v = 6.0 * normal(rng);
            double total = 0.0;
            for (const double lp : predict_log_proba(m, x))
                total += std::exp(lp);
            CHECK(std::abs(total - 1.0) < 1e-12);
        }
    }
}

TEST_CASE("naive Bayes: min-max normalisation", "[naive-bayes]") {
    const Examples data = make_examples(3, {{1, 5, 2}, {3, 5, -2}, {2, 5, 0}}, {0, 1, 0});
    const MinMaxNormalization n = fit_min_max(data);
    CHECK(n.min == std::vector<double>{1, 5, -2});
    CHECK(n.range == std::vector<double>{2, 0, 4});
    const Examples u = normalized(n, data);
    CHECK(u.values == std::vector<double>{0, 0, 1, 1, 0, 0, 0.5, 0, 0.5});
    std::vector<double> x = {5, 7, -4};
    normalize(n, x);
    CHECK(x == std::vector<double>{2, 0, -0.5}); // outside the training range: not clipped
}

TEST_CASE("naive Bayes: relevance of a hand-made example (eq. 4.16, 4.17)", "[naive-bayes]") {
    // Classes 0 and 1 of two examples each. Feature 0: 0, 0.2 | 0.8, 1 → means 0.1 | 0.9, overall 0.5:
    // inter = (2·0.16 + 2·0.16)/4 = 0.16, intra = 4·0.01/4 = 0.01, Rel = 16. Feature 1: 0, 1 | 0, 1 →
    // inter 0, Rel 0. Feature 2: 0, 0 | 1, 1 → intra 0, inter 0.25: Rel = +inf. Feature 3 constant: 0.
    const Examples data =
        make_examples(4, {{0, 0, 0, 0.5}, {0.2, 1, 0, 0.5}, {0.8, 0, 1, 0.5}, {1, 1, 1, 0.5}}, {0, 0, 1, 1});
    const Relevance r = relevance(data);
    CHECK(r.inter[0] == Approx(0.16).epsilon(1e-14));
    CHECK(r.intra[0] == Approx(0.01).epsilon(1e-12));
    CHECK(r.relevance[0] == Approx(16.0).epsilon(1e-12));
    CHECK(r.inter[1] == 0.0);
    CHECK(r.intra[1] == Approx(0.25).epsilon(1e-14));
    CHECK(r.relevance[1] == 0.0);
    CHECK(r.intra[2] == 0.0);
    CHECK(r.inter[2] == Approx(0.25).epsilon(1e-14));
    CHECK(r.relevance[2] == std::numeric_limits<double>::infinity());
    CHECK(r.inter[3] == 0.0);
    CHECK(r.intra[3] == 0.0);
    CHECK(r.relevance[3] == 0.0);
    // Features 1 and 3 tie at 0: the lower index first.
    CHECK(rank_features(r.relevance) == std::vector<std::size_t>{2, 0, 1, 3});

    SECTION("unequal class sizes weight the class means") {
        // Class 0: 0, 0, 0.3 (mean 0.1); class 1: 1 (mean 1). Overall mean 1.3 / 4 = 0.325.
        const Examples u = make_examples(1, {{0}, {0}, {0.3}, {1}}, {0, 0, 0, 1});
        const Relevance ru = relevance(u);
        const double inter = (3 * 0.225 * 0.225 + 0.675 * 0.675) / 4;
        const double intra = (0.01 + 0.01 + 0.04) / 4;
        CHECK(ru.inter[0] == Approx(inter).epsilon(1e-13));
        CHECK(ru.intra[0] == Approx(intra).epsilon(1e-13));
    }
}

TEST_CASE("naive Bayes: relevance ranks separating features first and noise last", "[naive-bayes]") {
    std::mt19937_64 rng(11);
    // Decreasing separation, feature 3 pure noise, placed out of order.
    const std::vector<double> shift = {0.6, 2.0, 1.2, 0.0, 0.3};
    const Examples raw = binary_data(rng, 400, shift);
    const Relevance r = relevance(normalized(fit_min_max(raw), raw));
    CHECK(rank_features(r.relevance) == std::vector<std::size_t>{1, 2, 0, 4, 3});
}

TEST_CASE("naive Bayes: incremental training keeps the informative features", "[naive-bayes]") {
    // Features 2, 5 and 6 carry the label (±1 plus a little noise), but in every example one of the
    // three shows the other class, each in a third of every class: one or two of them are right two
    // times in three, all three together always (the majority). The other five features are noise, so the
    // best accuracy is reached exactly with the three informative features.
    const std::vector<std::size_t> informative = {2, 5, 6};
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
        INFO("seed " << seed);
        std::mt19937_64 rng(seed);
        Examples raw;
        raw.features = 8;
        for (int i = 0; i < 240; ++i) {
            const int label = i % 2 == 0 ? -1 : 1;
            const std::size_t wrong = informative[static_cast<std::size_t>(i / 2 % 3)];
            for (std::size_t f = 0; f < 8; ++f) {
                const bool carries = std::count(informative.begin(), informative.end(), f) == 1;
                const double sign = !carries ? 0.0 : f == wrong ? -label : label;
                raw.values.push_back(sign + (carries ? 0.05 : 1.0) * normal(rng));
            }
            raw.labels.push_back(label);
        }
        SelectionParams params;
        params.seed = seed;
        const FeatureSelection s = select_features(raw, params);
        REQUIRE(s.accuracy.size() == 8);
        REQUIRE(s.ranking.size() == 8);
        CHECK(std::set<std::size_t>(s.ranking.begin(), s.ranking.begin() + 3) == std::set<std::size_t>{2, 5, 6});
        CHECK(s.accuracy[0] < 0.8);
        CHECK(s.accuracy[1] < 0.8);
        CHECK(s.accuracy[2] == 1.0);
        CHECK(s.chosen == 3);
        CHECK(std::set<std::size_t>(s.features.begin(), s.features.end()) == std::set<std::size_t>{2, 5, 6});
        CHECK(s.features == std::vector<std::size_t>(s.ranking.begin(), s.ranking.begin() + 3));
    }

    SECTION("equal accuracies keep the smaller M; max_features bounds the search") {
        std::mt19937_64 rng(3);
        const Examples raw = binary_data(rng, 60, {8.0, 0.0, 0.0});
        SelectionParams params;
        const FeatureSelection s = select_features(raw, params);
        CHECK(s.ranking.front() == 0);
        CHECK(s.accuracy[0] == 1.0);
        CHECK(s.chosen == 1);
        params.max_features = 2;
        CHECK(select_features(raw, params).accuracy.size() == 2);
    }
}

TEST_CASE("naive Bayes: stratified folds", "[naive-bayes]") {
    std::vector<int> labels(23, 4);
    std::fill(labels.begin() + 13, labels.end(), 9);
    const std::vector<std::size_t> folds = stratified_folds(labels, 5, 7);
    CHECK(folds == stratified_folds(labels, 5, 7)); // deterministic
    std::vector<std::size_t> size(5, 0), of_four(5, 0);
    for (std::size_t i = 0; i < labels.size(); ++i) {
        REQUIRE(folds[i] < 5);
        ++size[folds[i]];
        if (labels[i] == 4) ++of_four[folds[i]];
    }
    CHECK(*std::max_element(size.begin(), size.end()) - *std::min_element(size.begin(), size.end()) <= 1);
    CHECK(*std::max_element(of_four.begin(), of_four.end()) - *std::min_element(of_four.begin(), of_four.end()) <= 1);
    CHECK(folds != stratified_folds(labels, 5, 8));

    const std::string few = smd::test::error_of([] { stratified_folds({0, 0, 1, 1, 1, 1}, 5, 1); });
    CHECK_THAT(few, Catch::Contains("class 0") && Catch::Contains("2 examples"));
    CHECK_THAT(smd::test::error_of([] { stratified_folds({0, 0, 0, 1, 1, 1}, 1, 1); }), Catch::Contains("folds"));
}

TEST_CASE("naive Bayes: predictions are invariant to per-feature affine maps of the raw data", "[naive-bayes]") {
    std::mt19937_64 rng(23);
    const Examples raw = binary_data(rng, 120, {1.2, 0.0, 0.7, 0.4, 0.0, 1.5});
    const Examples test = binary_data(rng, 60, {1.2, 0.0, 0.7, 0.4, 0.0, 1.5});
    std::vector<double> scale(raw.features), offset(raw.features);
    for (std::size_t f = 0; f < raw.features; ++f) {
        scale[f] = (f % 2 == 0 ? 1.0 : -1.0) * std::exp(4.0 * uniform(rng) - 2.0);
        offset[f] = 100.0 * normal(rng);
    }
    const auto mapped = [&](Examples e) {
        for (std::size_t i = 0; i < e.rows(); ++i)
            for (std::size_t f = 0; f < e.features; ++f)
                e.values[i * e.features + f] = scale[f] * e.values[i * e.features + f] + offset[f];
        return e;
    };
    const AxisNaiveBayes a = train_axis_naive_bayes(raw);
    const AxisNaiveBayes b = train_axis_naive_bayes(mapped(raw));
    CHECK(a.features == b.features);
    CHECK(a.accuracy == b.accuracy);
    const Examples test_b = mapped(test);
    for (std::size_t i = 0; i < test.rows(); ++i) {
        CHECK(classify(a, row_of(test, i)) == classify(b, row_of(test_b, i)));
        CHECK(log_odds(a, row_of(test, i)) == Approx(log_odds(b, row_of(test_b, i))).epsilon(1e-9).margin(1e-9));
    }
}

TEST_CASE("naive Bayes: bad input is named", "[naive-bayes]") {
    const Examples one = make_examples(2, {{1, 2}, {3, 6}, {4, 1}}, {3, 3, 7});
    const std::string single = smd::test::error_of([&] { fit_naive_bayes(one); });
    CHECK_THAT(single, Catch::Contains("class 7") && Catch::Contains("1 example"));

    Examples nan = make_examples(2, {{1, 2}, {3, 6}, {4, 1}, {5, 5}}, {0, 0, 1, 1});
    nan.values[3 * 2 + 1] = std::numeric_limits<double>::quiet_NaN();
    CHECK_THAT(smd::test::error_of([&] { fit_naive_bayes(nan); }),
               Catch::Contains("row 3, feature 1") && Catch::Contains("not finite"));
    nan.values[3 * 2 + 1] = std::numeric_limits<double>::infinity();
    CHECK_THAT(smd::test::error_of([&] { select_features(nan); }), Catch::Contains("row 3, feature 1"));

    Examples ragged = make_examples(2, {{1, 2}, {3, 6}, {4, 1}, {5, 5}}, {0, 0, 1, 1});
    ragged.values.pop_back();
    CHECK_THAT(smd::test::error_of([&] { fit_naive_bayes(ragged); }), Catch::Contains("7 values"));

    const GaussianNaiveBayes m = fit_naive_bayes(make_examples(2, {{1, 2}, {3, 6}, {4, 1}, {5, 5}}, {0, 0, 1, 1}));
    CHECK_THAT(smd::test::error_of([&] { log_joint(m, std::vector<double>{1.0}); }),
               Catch::Contains("1 feature, expected 2"));
    CHECK_THAT(smd::test::error_of([&] {
                   predict(m, std::vector<double>{1.0, std::nan("")});
               }),
               Catch::Contains("feature 1") && Catch::Contains("not finite"));
    CHECK_THAT(smd::test::error_of([&] {
                   fit_naive_bayes(make_examples(1, {{1}, {2}}, {0, 0}));
               }),
               Catch::Contains("at least 2 classes"));

    Examples three = make_examples(1, {{1}, {2}, {3}, {4}, {5}, {6}}, {-1, -1, -1, 1, 1, 2});
    CHECK_THAT(smd::test::error_of([&] { train_axis_naive_bayes(three); }),
               Catch::Contains("row 5") && Catch::Contains("not -1 or +1"));
}

namespace {

DriveExamples drive_data(std::mt19937_64& rng, std::size_t n) {
    // Space is carried by features 0 and 4, time by 3, weight by 7 and by feature 6, which separates
    // it perfectly (relevance +inf); features 1, 2 and 5 are noise.
    DriveExamples d;
    for (int f = 0; f < 8; ++f)
        d.feature_names.push_back("feature_" + std::to_string(f));
    for (std::size_t i = 0; i < n; ++i) {
        const int s = (i % 2) ? 1 : -1, t = ((i / 2) % 2) ? 1 : -1, w = ((i / 4) % 2) ? 1 : -1;
        const double row[8] = {
            1.5 * s + normal(rng), normal(rng),       10.0 * normal(rng), 0.01 * (2.0 * t + normal(rng)),
            s + normal(rng),       normal(rng) + 3.0, w > 0 ? 1.0 : 0.0,  2.0 * w + normal(rng)};
        d.values.insert(d.values.end(), row, row + 8);
        d.space.push_back(s);
        d.time.push_back(t);
        d.weight.push_back(w);
    }
    return d;
}

} // namespace

TEST_CASE("naive Bayes: Drive from three axis classifiers", "[naive-bayes]") {
    std::mt19937_64 rng(31);
    const DriveNaiveBayes drive = train_drive_naive_bayes(drive_data(rng, 160));
    CHECK(kept_feature_names(drive.space, drive.feature_names).front() == "feature_0");
    CHECK(std::count(drive.space.features.begin(), drive.space.features.end(), 4u) == 1);
    CHECK(kept_feature_names(drive.time, drive.feature_names).front() == "feature_3");
    CHECK(drive.weight.features == std::vector<std::size_t>{6}); // perfect: M = 1 reaches accuracy 1
    CHECK(drive.weight.relevance[6] == std::numeric_limits<double>::infinity());
    CHECK(drive.weight.accuracy[0] == 1.0);

    const std::vector<double> x = {3.0, 0.0, 0.0, -0.04, 2.0, 3.0, -0.5, -3.0};
    const smd::Effort e = classify(drive, x);
    CHECK(e.space == 1.0);
    CHECK(e.time == -1.0);
    CHECK(e.weight == -1.0);
    CHECK(!e.flow);
    CHECK_THAT(smd::test::error_of([&] { classify(drive, std::vector<double>(7, 0.0)); }),
               Catch::Contains("7 features, expected 8"));
}

TEST_CASE("naive Bayes: the JSON form survives a round trip bit for bit", "[naive-bayes]") {
    std::mt19937_64 rng(37);
    const DriveNaiveBayes drive = train_drive_naive_bayes(drive_data(rng, 120));
    const std::string text = to_json(drive).dump();
    const smd::laban::detail::LocatedJson document(text, "model.json");
    const DriveNaiveBayes back = drive_nb_from_json(document.root(), document);
    CHECK(back.feature_names == drive.feature_names);
    const std::pair<const AxisNaiveBayes*, const AxisNaiveBayes*> axes[] = {
        {&drive.space, &back.space}, {&drive.time, &back.time}, {&drive.weight, &back.weight}};
    for (const auto& [a, b] : axes) {
        CHECK(a->features == b->features);
        CHECK(a->normalization.min == b->normalization.min);
        CHECK(a->normalization.range == b->normalization.range);
        CHECK(a->model.classes == b->model.classes);
        CHECK(a->model.prior == b->model.prior);
        CHECK(a->model.means == b->model.means);
        CHECK(a->model.vars == b->model.vars);
        CHECK(a->model.epsilon == b->model.epsilon);
        CHECK(a->relevance == b->relevance);
        CHECK(a->accuracy == b->accuracy);
    }
    CHECK(to_json(back).dump() == text);

    SECTION("errors name the source, the line and column, and the member") {
        // The model is written on one line: the column is the offset of the bad value plus one.
        auto read = [](const nlohmann::json& j) {
            const std::string bad = j.dump();
            const smd::laban::detail::LocatedJson doc(bad, "model.json");
            drive_nb_from_json(doc.root(), doc);
        };
        auto column_of = [](const nlohmann::json& j, const std::string& token) {
            const std::string bad = j.dump();
            return bad.find(token) + 1;
        };
        nlohmann::json j = nlohmann::json::parse(text);
        j["space"]["model"].erase("vars");
        CHECK_THAT(smd::test::error_of([&] { read(j); }), Catch::StartsWith("model.json: line 1, column ") &&
                                                              Catch::Contains("space.model.vars: missing member"));
        j = nlohmann::json::parse(text);
        j["time"]["features"][0] = "no_such_feature";
        CHECK(smd::test::error_of([&] { read(j); }) ==
              "model.json: line 1, column " + std::to_string(column_of(j, "\"no_such_feature\"")) +
                  ": time.features[0]: 'no_such_feature' is not a feature name");
        j = nlohmann::json::parse(text);
        j["weight"]["model"]["vars"][0][0] = -1.0;
        CHECK_THAT(smd::test::error_of([&] { read(j); }), Catch::StartsWith("model.json: line 1, column ") &&
                                                              Catch::Contains("weight.model.vars[0][0]") &&
                                                              Catch::Contains("not positive"));
        j = nlohmann::json::parse(text);
        j["space"]["normalization"]["min"] = nlohmann::json::array();
        CHECK_THAT(smd::test::error_of([&] { read(j); }), Catch::Contains("space.normalization.min"));
        j = nlohmann::json::parse(text);
        j["space"]["model"]["classes"][1] = 1e10;
        CHECK_THAT(smd::test::error_of([&] { read(j); }),
                   Catch::Contains("space.model.classes[1]") && Catch::Contains("expected an integer"));
        j = nlohmann::json::parse(text);
        j["space"]["model"]["classes"][1] = 10000000000LL;
        CHECK_THAT(smd::test::error_of([&] { read(j); }),
                   Catch::Contains("space.model.classes[1]: integer 10000000000 is out of range"));
    }
}

namespace {

struct SklearnCase {
    GaussianNaiveBayes ours;
    std::vector<std::vector<double>> test;
    std::string name;
};

// Random training and test data of `classes` classes (labels −1, 1, 3, …, unequal class sizes):
// features 0, 1 and 5 informative on scales 1, 1000 (seeds 1, 2; else 1) and 0.001, 2 a tiny
// variance around 1 (1e-14, far below the smoothing; from seed 3 1e-8, above it), 3 constant, 4 noise
// around a large offset.
SklearnCase sklearn_case(std::uint64_t seed, int classes, Prior prior, double var_smoothing, nlohmann::json& spec) {
    std::mt19937_64 rng(seed * 100 + static_cast<std::uint64_t>(classes));
    const double wide = seed < 3 ? 1000.0 : 1.0, tiny = seed < 3 ? 1e-7 : 1e-4;
    const auto draw = [&](int label) {
        return std::vector<double>{label * 1.0 + normal(rng), wide * (label * 0.5 + normal(rng)),
                                   1.0 + tiny * normal(rng),  5.0,
                                   1e4 + normal(rng),         1e-3 * (label + normal(rng))};
    };
    Examples train;
    train.features = 6;
    std::vector<std::vector<double>> x;
    const std::size_t n = 30 + 7 * seed;
    for (std::size_t i = 0; i < n; ++i) {
        const int label = static_cast<int>(i % static_cast<std::size_t>(classes + 1)) % classes;
        x.push_back(draw(label));
        train.values.insert(train.values.end(), x.back().begin(), x.back().end());
        train.labels.push_back(label * 2 - 1);
    }
    SklearnCase c;
    for (int t = 0; t < 25; ++t)
        c.test.push_back(draw(t % classes));
    NaiveBayesParams params;
    params.prior = prior;
    params.var_smoothing = var_smoothing;
    c.ours = fit_naive_bayes(train, params);
    c.name = "seed " + std::to_string(seed) + ", " + std::to_string(classes) + " classes, " +
             (prior == Prior::uniform ? "uniform" : "empirical") + " prior, var_smoothing " +
             std::to_string(var_smoothing);
    spec = {{"X", x},
            {"y", train.labels},
            {"test", c.test},
            {"prior", prior == Prior::uniform ? "uniform" : "empirical"},
            {"var_smoothing", var_smoothing}};
    return c;
}

} // namespace

TEST_CASE("naive Bayes: equals scikit-learn's GaussianNB", "[naive-bayes][sklearn]") {
    const char* skip = "scikit-learn not available (Debian python3-sklearn)";
    std::vector<SklearnCase> cases;
    nlohmann::json in = {{"cases", nlohmann::json::array()}};
    for (const std::uint64_t seed : {1u, 2u, 3u, 4u})
        for (const int classes : {2, 3})
            for (const Prior prior : {Prior::uniform, Prior::empirical}) {
                nlohmann::json spec;
                cases.push_back(sklearn_case(seed, classes, prior, cases.size() % 4 == 3 ? 1e-3 : 1e-9, spec));
                in["cases"].push_back(spec);
            }
    const std::optional<nlohmann::json> ran = smd::test::run_sklearn_oracle("sklearn_gnb.py", in, "naive_bayes_sklearn");
    if (!ran) SMD_SKIP(skip);
    const nlohmann::json& out = *ran;
    REQUIRE(out["cases"].size() == cases.size());

    double worst = 0.0;
    for (std::size_t c = 0; c < cases.size(); ++c) {
        const GaussianNaiveBayes& ours = cases[c].ours;
        const nlohmann::json& theirs = out["cases"][c];
        INFO(cases[c].name);
        REQUIRE(theirs["classes"].get<std::vector<int>>() == ours.classes);
        CHECK(relative(ours.epsilon, theirs["epsilon"].get<double>()) < 1e-12);
        for (std::size_t k = 0; k < ours.classes.size(); ++k) {
            CHECK(relative(ours.prior[k], theirs["class_prior"][k].get<double>()) < 1e-12);
            for (std::size_t f = 0; f < ours.features; ++f) {
                const double theta = theirs["theta"][k][f].get<double>(), var = theirs["var"][k][f].get<double>();
                CHECK(std::abs(ours.means[k * ours.features + f] - theta) <= 1e-12 * std::max(1.0, std::abs(theta)));
                CHECK(std::abs(ours.vars[k * ours.features + f] - var) <= 1e-9 * var);
            }
        }
        for (std::size_t t = 0; t < cases[c].test.size(); ++t) {
            const std::vector<double>& x = cases[c].test[t];
            CHECK(predict(ours, x) == theirs["predict"][t].get<int>());
            const std::vector<double> joint = log_joint(ours, x), lp = predict_log_proba(ours, x);
            for (std::size_t k = 0; k < joint.size(); ++k) {
                const double ej = relative(joint[k], theirs["joint"][t][k].get<double>());
                const double ep = relative(lp[k], theirs["log_proba"][t][k].get<double>());
                CHECK(ej < 1e-9);
                CHECK(ep < 1e-9);
                worst = std::max({worst, ej, ep});
            }
        }
    }
    CHECK(worst < 1e-9);
}
