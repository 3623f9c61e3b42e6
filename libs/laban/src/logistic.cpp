// Logistic regression per Factor (logistic.hpp): Newton's method on scikit-learn's objective.
#include <smd/laban/logistic.hpp>

#include <smd/error.hpp>

#include "labelled_rows.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace smd::laban {

namespace {

[[noreturn]] void fail(const std::string& where, const std::string& message) {
    throw Error(Location{{}, {}, {}, where}, message);
}

// log(1 + exp(−t)) without overflow.
double log_loss(double t) { return t > 0.0 ? std::log1p(std::exp(-t)) : -t + std::log1p(std::exp(t)); }
double sigmoid(double t) { return t >= 0.0 ? 1.0 / (1.0 + std::exp(-t)) : std::exp(t) / (1.0 + std::exp(t)); }

// The rows a fit needs: values for every row, labels ±1 of both classes, finite values, C > 0.
void check_training_rows(std::span<const double> values, std::size_t features, std::span<const int> labels,
                         const LogisticParams& params) {
    const std::size_t n = labels.size();
    if (features == 0) fail("", "logistic regression needs at least one feature");
    if (values.size() != n * features)
        fail("", std::to_string(values.size()) + " values for " + std::to_string(n) + " rows of " +
                     std::to_string(features) + " features");
    if (!(params.c > 0.0) || !std::isfinite(params.c)) fail("", "C must be positive");
    bool plus = false, minus = false;
    for (std::size_t i = 0; i < n; ++i) {
        if (labels[i] != 1 && labels[i] != -1)
            fail("row " + std::to_string(i + 1), "label " + std::to_string(labels[i]) + " is not -1 or +1");
        (labels[i] > 0 ? plus : minus) = true;
    }
    if (!plus || !minus) fail("", "logistic regression needs examples of both classes");
    for (const double v : values)
        if (!std::isfinite(v)) fail("", "a feature value is not finite");
}

// Newton's method with a backtracking line search on ½‖w − w₀‖² + C Σ log(1 + exp(−y (w·z + b))),
// z standardized by `out`'s mean and scale; w₀ = 0 (scikit-learn's objective) or the prior's weights,
// starting from w₀ and the prior's intercept. Writes out.weights and out.bias.
void fit_standardized(AxisLogistic& out, std::span<const double> values, std::size_t features,
                      std::span<const int> labels, double C, int max_iterations, const AxisLogistic* prior) {
    const std::size_t n = labels.size();
    const auto F = Eigen::Index(features);
    Eigen::MatrixXd Z(static_cast<Eigen::Index>(n), F + 1); // standardized rows, then 1 for the intercept
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t f = 0; f < features; ++f)
            Z(Eigen::Index(i), Eigen::Index(f)) = (values[i * features + f] - out.mean[f]) / out.scale[f];
        Z(Eigen::Index(i), F) = 1.0;
    }
    Eigen::VectorXd y(static_cast<Eigen::Index>(n));
    for (std::size_t i = 0; i < n; ++i)
        y(Eigen::Index(i)) = double(labels[i]);
    Eigen::VectorXd theta0 = Eigen::VectorXd::Zero(F + 1);
    if (prior) {
        for (std::size_t f = 0; f < features; ++f)
            theta0(Eigen::Index(f)) = prior->weights[f];
        theta0(F) = prior->bias;
    }
    const auto objective = [&](const Eigen::VectorXd& theta) {
        const Eigen::VectorXd m = Z * theta;
        double loss = 0.0;
        for (Eigen::Index i = 0; i < m.size(); ++i)
            loss += log_loss(y(i) * m(i));
        return 0.5 * (theta.head(F) - theta0.head(F)).squaredNorm() + C * loss;
    };
    Eigen::VectorXd theta = theta0;
    double value = objective(theta);
    const double tolerance = 1e-12 * (1.0 + C * double(n));
    for (int it = 0; it < max_iterations; ++it) {
        const Eigen::VectorXd m = Z * theta;
        Eigen::VectorXd r(static_cast<Eigen::Index>(n)), h(static_cast<Eigen::Index>(n));
        for (Eigen::Index i = 0; i < m.size(); ++i) {
            const double p = sigmoid(-y(i) * m(i)); // the loss's slope, −dℓ/dm · y
            r(i) = -C * y(i) * p;
            h(i) = C * p * (1.0 - p);
        }
        Eigen::VectorXd gradient = Z.transpose() * r;
        gradient.head(F) += theta.head(F) - theta0.head(F);
        if (gradient.lpNorm<Eigen::Infinity>() < tolerance) break;
        Eigen::MatrixXd hessian = Z.transpose() * h.asDiagonal() * Z;
        hessian.diagonal().head(F).array() += 1.0;
        hessian.diagonal()(F) += 1e-12 * (1.0 + hessian.diagonal()(F)); // a separable class still solves
        const Eigen::VectorXd step = hessian.ldlt().solve(-gradient);
        double t = 1.0, next = objective(theta + step);
        while (next > value + 1e-4 * t * gradient.dot(step) && t > 1e-12) {
            t *= 0.5;
            next = objective(theta + t * step);
        }
        theta += t * step;
        value = next;
    }
    out.weights.assign(theta.data(), theta.data() + F);
    out.bias = theta(F);
}

} // namespace

void AxisLogistic::validate(std::size_t features) const {
    if (mean.size() != features || scale.size() != features || weights.size() != features)
        fail("weights", "has " + std::to_string(weights.size()) + " weights, " + std::to_string(mean.size()) +
                            " means and " + std::to_string(scale.size()) + " scales for " + std::to_string(features) +
                            " features");
    for (std::size_t f = 0; f < features; ++f) {
        if (!std::isfinite(mean[f])) fail("mean[" + std::to_string(f) + "]", "is not finite");
        if (!(scale[f] > 0.0) || !std::isfinite(scale[f])) fail("scale[" + std::to_string(f) + "]", "is not a positive scale");
        if (!std::isfinite(weights[f])) fail("weights[" + std::to_string(f) + "]", "is not finite");
    }
    if (!std::isfinite(bias)) fail("bias", "is not finite");
    if (!(c > 0.0) || !std::isfinite(c)) fail("c", "must be positive");
}

AxisLogistic train_axis_logistic(std::span<const double> values, std::size_t features, std::span<const int> labels,
                                 const LogisticParams& params) {
    check_training_rows(values, features, labels, params);
    const std::size_t n = labels.size();
    AxisLogistic out;
    out.c = params.c;
    out.rows = n;
    out.mean.assign(features, 0.0);
    out.scale.assign(features, 0.0);
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t f = 0; f < features; ++f)
            out.mean[f] += values[i * features + f];
    for (double& m : out.mean)
        m /= double(n);
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t f = 0; f < features; ++f) {
            const double d = values[i * features + f] - out.mean[f];
            out.scale[f] += d * d;
        }
    for (double& s : out.scale) {
        s = std::sqrt(s / double(n));
        if (!(s > 1e-300)) s = 1.0;
    }
    fit_standardized(out, values, features, labels, params.c, params.max_iterations, nullptr);
    out.validate(features);
    return out;
}

AxisLogistic adapt_axis_logistic(const AxisLogistic& prior, std::span<const double> values, std::size_t features,
                                 std::span<const int> labels, const LogisticParams& params) {
    prior.validate(features);
    check_training_rows(values, features, labels, params);
    AxisLogistic out = prior;
    out.c = params.c;
    out.rows = labels.size();
    fit_standardized(out, values, features, labels, params.c, params.max_iterations, &prior);
    out.validate(features);
    return out;
}

double log_odds(const AxisLogistic& axis, std::span<const double> x) {
    if (x.size() < axis.weights.size())
        throw Error("logistic regression: " + std::to_string(x.size()) + " features for a model of " +
                    std::to_string(axis.weights.size()));
    double m = axis.bias;
    for (std::size_t f = 0; f < axis.weights.size(); ++f)
        m += axis.weights[f] * (x[f] - axis.mean[f]) / axis.scale[f];
    return m;
}

int classify(const AxisLogistic& axis, std::span<const double> x) { return log_odds(axis, x) >= 0.0 ? 1 : -1; }

void DriveLogistic::validate() const {
    if (feature_names.empty()) fail("feature_names", "is empty");
    const std::pair<const char*, const AxisLogistic*> axes[] = {{"space", &space}, {"time", &time}, {"weight", &weight}};
    for (const auto& [name, axis] : axes) {
        try {
            axis->validate(feature_names.size());
        } catch (const Error& e) {
            fail(std::string(name) + "." + e.location().where, e.message());
        }
    }
}

DriveLogistic train_drive_logistic(const std::vector<std::string>& feature_names, std::span<const double> values,
                                   std::span<const int> space, std::span<const int> time, std::span<const int> weight,
                                   const LogisticParams& params) {
    DriveLogistic out;
    out.feature_names = feature_names;
    const std::size_t F = feature_names.size();
    const std::tuple<const char*, std::span<const int>, AxisLogistic*> axes[] = {
        {"space", space, &out.space}, {"time", time, &out.time}, {"weight", weight, &out.weight}};
    for (const auto& [name, labels, axis] : axes) {
        const Examples rows = detail::labelled_rows(values, F, labels);
        try {
            *axis = train_axis_logistic(rows.values, F, rows.labels, params);
        } catch (const Error& e) {
            fail(std::string(name) + (e.location().where.empty() ? "" : ", " + e.location().where), e.message());
        }
    }
    return out;
}

Effort classify(const DriveLogistic& drive, std::span<const double> x) {
    Effort e;
    e.space = classify(drive.space, x);
    e.time = classify(drive.time, x);
    e.weight = classify(drive.weight, x);
    return e;
}

} // namespace smd::laban
