// Logistic regression per Factor (logistic.hpp): the optimum's conditions, scikit-learn's
// LogisticRegression as an independent oracle (tests/laban/sklearn_logistic.py, run with
// /usr/bin/python3 when python3-sklearn is installed), invariance to feature units, the model file
// round trip and its located errors.
#include <smd/laban/logistic.hpp>
#include <smd/laban/model.hpp>

#include "sklearn_oracle.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <random>

using namespace smd::laban;

namespace {

struct Data {
    std::size_t features = 0;
    std::vector<double> x;
    std::vector<int> y;
};

// Two overlapping Gaussian classes in `features` dimensions of very different units.
Data two_classes(std::uint64_t seed, std::size_t rows, std::size_t features) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> n(0.0, 1.0);
    Data d;
    d.features = features;
    for (std::size_t r = 0; r < rows; ++r) {
        const int label = r % 3 == 0 ? -1 : 1;
        d.y.push_back(label);
        for (std::size_t f = 0; f < features; ++f) {
            const double unit = std::pow(10.0, double(f % 5) - 2.0);
            d.x.push_back(unit * (n(rng) + (f % 2 == 0 ? 0.6 * label : 0.0) + double(f)));
        }
    }
    return d;
}

// The loss part of the objective's gradient at axis `a`, C Σ −y σ(−y m) (z, 1), per weight then the
// intercept: the penalty's part is w (training) or w − w_prior (adapting).
std::vector<double> loss_gradient(const AxisLogistic& a, const Data& d, double c) {
    std::vector<double> g(d.features + 1, 0.0);
    for (std::size_t r = 0; r < d.y.size(); ++r) {
        const std::span<const double> x(d.x.data() + r * d.features, d.features);
        const double m = log_odds(a, x), y = d.y[r];
        const double p = 1.0 / (1.0 + std::exp(y * m));
        for (std::size_t f = 0; f < d.features; ++f)
            g[f] += -c * y * p * (x[f] - a.mean[f]) / a.scale[f];
        g[d.features] += -c * y * p;
    }
    return g;
}

} // namespace

TEST_CASE("logistic regression: the gradient vanishes at the solution", "[logistic]") {
    for (const double c : {0.01, 0.1, 1.0, 10.0}) {
        const Data d = two_classes(7, 300, 6);
        const AxisLogistic a = train_axis_logistic(d.x, d.features, d.y, {c, 100});
        // ∂/∂w: w + C Σ −y σ(−y m) z = 0 and ∂/∂b: C Σ −y σ(−y m) = 0.
        const std::vector<double> g = loss_gradient(a, d, c);
        INFO("C = " << c);
        for (std::size_t f = 0; f < d.features; ++f)
            CHECK(std::abs(g[f] + a.weights[f]) < 1e-7);
        CHECK(std::abs(g[d.features]) < 1e-7);
        CHECK(a.rows == 300);
    }
}

TEST_CASE("logistic regression adapted from a prior: a zero prior is plain training; the optimum of its own objective",
          "[logistic]") {
    const Data d = two_classes(11, 240, 5);
    const AxisLogistic plain = train_axis_logistic(d.x, d.features, d.y, {0.3, 100});
    // A prior of zero weights on the rows' own standardization: the same objective, the same answer.
    AxisLogistic zero = plain;
    std::fill(zero.weights.begin(), zero.weights.end(), 0.0);
    zero.bias = 0.0;
    const AxisLogistic same = adapt_axis_logistic(zero, d.x, d.features, d.y, {0.3, 100});
    for (std::size_t f = 0; f < d.features; ++f)
        CHECK(same.weights[f] == Approx(plain.weights[f]).margin(1e-9));
    CHECK(same.bias == Approx(plain.bias).margin(1e-9));
    // From a prior trained on other rows (another seed, shifted classes), refitted on few rows: the
    // gradient of ½‖w − w_prior‖² + C Σ loss vanishes, and the standardization stays the prior's.
    Data other = two_classes(12, 200, 5);
    for (std::size_t r = 0; r < other.y.size(); ++r)
        other.x[r * other.features] += 0.8 * other.y[r];
    const AxisLogistic prior = train_axis_logistic(other.x, other.features, other.y, {0.1, 100});
    const Data few = two_classes(13, 30, 5);
    for (const double c : {0.01, 1.0}) {
        const AxisLogistic a = adapt_axis_logistic(prior, few.x, few.features, few.y, {c, 100});
        CHECK(a.mean == prior.mean);
        CHECK(a.scale == prior.scale);
        CHECK(a.rows == 30);
        const std::vector<double> g = loss_gradient(a, few, c);
        INFO("C = " << c);
        for (std::size_t f = 0; f < few.features; ++f)
            CHECK(std::abs(g[f] + a.weights[f] - prior.weights[f]) < 1e-7);
        CHECK(std::abs(g[few.features]) < 1e-7);
    }
    // Bad rows are refused as in training, and a prior of the wrong size.
    CHECK_THAT(smd::test::error_of([&] { (void)adapt_axis_logistic(prior, few.x, 4, few.y, {1.0, 100}); }),
               Catch::Contains("has 5 weights"));
    std::vector<int> one_class(few.y.size(), 1);
    CHECK_THAT(smd::test::error_of([&] { (void)adapt_axis_logistic(prior, few.x, 5, one_class, {1.0, 100}); }),
               Catch::Contains("needs examples of both classes"));
}

TEST_CASE("logistic regression: features in other units give the same margins", "[logistic]") {
    const Data d = two_classes(3, 200, 5);
    Data scaled = d;
    for (std::size_t r = 0; r < d.y.size(); ++r)
        for (std::size_t f = 0; f < d.features; ++f)
            scaled.x[r * d.features + f] = d.x[r * d.features + f] * (1000.0 * double(f + 1)) - 3.0;
    const AxisLogistic a = train_axis_logistic(d.x, d.features, d.y), b = train_axis_logistic(scaled.x, d.features, d.y);
    for (std::size_t r = 0; r < d.y.size(); ++r)
        CHECK(log_odds(a, std::span(d.x.data() + r * d.features, d.features)) ==
              Approx(log_odds(b, std::span(scaled.x.data() + r * d.features, d.features))).margin(1e-7));
}

TEST_CASE("logistic regression: equals scikit-learn's LogisticRegression", "[logistic][sklearn]") {
    const char* skip = "scikit-learn not available (Debian python3-sklearn)";
    struct Case {
        Data data;
        double c;
        AxisLogistic ours;
    };
    std::vector<Case> cases;
    nlohmann::json in = {{"cases", nlohmann::json::array()}};
    for (const std::uint64_t seed : {1u, 2u, 3u})
        for (const double c : {0.05, 1.0}) {
            Case k{two_classes(seed, 150 + 50 * seed, 4 + seed), c, {}};
            k.ours = train_axis_logistic(k.data.x, k.data.features, k.data.y, {c, 100});
            nlohmann::json x = nlohmann::json::array();
            for (std::size_t r = 0; r < k.data.y.size(); ++r)
                x.push_back(std::vector<double>(k.data.x.begin() + std::ptrdiff_t(r * k.data.features),
                                                k.data.x.begin() + std::ptrdiff_t((r + 1) * k.data.features)));
            in["cases"].push_back({{"X", x}, {"y", k.data.y}, {"C", c}, {"test", x}});
            cases.push_back(std::move(k));
        }
    const std::optional<nlohmann::json> ran = smd::test::run_sklearn_oracle("sklearn_logistic.py", in, "logistic_sklearn");
    if (!ran) SMD_SKIP(skip);
    const nlohmann::json& out = *ran;
    REQUIRE(out["cases"].size() == cases.size());
    for (std::size_t c = 0; c < cases.size(); ++c) {
        const nlohmann::json& theirs = out["cases"][c];
        const AxisLogistic& ours = cases[c].ours;
        INFO("case " << c + 1 << ", C = " << cases[c].c);
        for (std::size_t f = 0; f < ours.weights.size(); ++f) {
            CHECK(ours.mean[f] == Approx(theirs["mean"][f].get<double>()).epsilon(1e-12));
            CHECK(ours.scale[f] == Approx(theirs["scale"][f].get<double>()).epsilon(1e-12));
            CHECK(ours.weights[f] == Approx(theirs["coef"][f].get<double>()).epsilon(1e-6).margin(1e-8));
        }
        CHECK(ours.bias == Approx(theirs["intercept"].get<double>()).epsilon(1e-6).margin(1e-8));
        const Data& d = cases[c].data;
        for (std::size_t r = 0; r < d.y.size(); ++r)
            CHECK(log_odds(ours, std::span(d.x.data() + r * d.features, d.features)) ==
                  Approx(theirs["decision"][r].get<double>()).epsilon(1e-6).margin(1e-8));
    }
}

TEST_CASE("logistic regression: bad training data is refused", "[logistic]") {
    const std::vector<double> x{1, 2, 3, 4};
    CHECK(smd::test::error_of([&] { (void)train_axis_logistic(x, 1, std::vector<int>{1, 1, 1, 1}); }) ==
          "logistic regression needs examples of both classes");
    CHECK(smd::test::error_of([&] { (void)train_axis_logistic(x, 1, std::vector<int>{1, 0, -1, 1}); }) ==
          "row 2: label 0 is not -1 or +1");
    CHECK(smd::test::error_of([&] { (void)train_axis_logistic(x, 2, std::vector<int>{1, -1, 1}); }) ==
          "4 values for 3 rows of 2 features");
    // A separable axis still trains (the regularization bounds the weights).
    const AxisLogistic a = train_axis_logistic(x, 1, std::vector<int>{-1, -1, 1, 1});
    CHECK(classify(a, std::vector<double>{0.0}) == -1);
    CHECK(classify(a, std::vector<double>{5.0}) == 1);
}
