// Gaussian naive Bayes with relevance feature selection, thesis §4.4.1: MAP classification over
// products of per-class normal densities (eq. 4.10, 4.12) with a uniform prior (eq. 4.11) or the
// class frequencies, the relevance factor of Pink and Ramanathan (eq. 4.13–4.17) on min-max
// normalised features, and the incremental training that keeps the M most relevant features with
// the best stratified k-fold cross-validated accuracy. Variances are population variances plus
// var_smoothing × the largest variance of one feature over all data. Decisions (variance smoothing,
// relevance): docs/decisions.md#441-naive-bayesian-classification
//
// Means are accumulated around the first value of each column (shifted sums): a column of equal
// values then has exactly that mean and a variance of exactly 0, so a perfectly separating feature
// gets Rel = +inf rather than a huge ratio of rounding errors.

#include <smd/laban/hmm.hpp>
#include <smd/laban/naive_bayes.hpp>

#include <smd/error.hpp>

#include "labelled_rows.hpp"
#include "messages.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <sstream>

namespace smd::laban {

namespace {

using detail::fail;
using detail::num;

std::string plural(std::size_t n, const char* word) { return std::to_string(n) + " " + word + (n == 1 ? "" : "s"); }

void check_size(std::span<const double> x, std::size_t features, const char* what) {
    if (x.size() != features)
        throw Error(std::string(what) + ": the input has " + plural(x.size(), "feature") + ", expected " +
                    std::to_string(features));
}

// Class labels in increasing order and, for each row, its class index.
struct ClassIndex {
    std::vector<int> classes;
    std::vector<std::size_t> of_row;
    std::vector<std::size_t> count;
};

ClassIndex index_classes(const std::vector<int>& labels) {
    ClassIndex index;
    const std::set<int> distinct(labels.begin(), labels.end());
    index.classes.assign(distinct.begin(), distinct.end());
    std::map<int, std::size_t> position;
    for (std::size_t k = 0; k < index.classes.size(); ++k)
        position[index.classes[k]] = k;
    index.count.assign(index.classes.size(), 0);
    index.of_row.reserve(labels.size());
    for (const int label : labels) {
        const std::size_t k = position[label];
        index.of_row.push_back(k);
        ++index.count[k];
    }
    return index;
}

// Per-class means and population variances (K × F each), shifted sums around each class's first row.
void class_moments(const Examples& data, const ClassIndex& index, std::vector<double>& means,
                   std::vector<double>& vars) {
    const std::size_t nk = index.classes.size(), nf = data.features, n = data.rows();
    std::vector<double> shift(nk * nf), sum(nk * nf, 0.0);
    std::vector<bool> seen(nk, false);
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t k = index.of_row[i];
        if (!seen[k]) {
            std::copy(data.row(i), data.row(i) + nf, shift.begin() + static_cast<std::ptrdiff_t>(k * nf));
            seen[k] = true;
        }
        for (std::size_t f = 0; f < nf; ++f)
            sum[k * nf + f] += data.at(i, f) - shift[k * nf + f];
    }
    means.assign(nk * nf, 0.0);
    for (std::size_t k = 0; k < nk; ++k)
        for (std::size_t f = 0; f < nf; ++f)
            means[k * nf + f] = shift[k * nf + f] + sum[k * nf + f] / static_cast<double>(index.count[k]);
    vars.assign(nk * nf, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t k = index.of_row[i];
        for (std::size_t f = 0; f < nf; ++f) {
            const double d = data.at(i, f) - means[k * nf + f];
            vars[k * nf + f] += d * d;
        }
    }
    for (std::size_t k = 0; k < nk; ++k)
        for (std::size_t f = 0; f < nf; ++f)
            vars[k * nf + f] /= static_cast<double>(index.count[k]);
}

// Mean and population variance of every column (F each).
void column_moments(const Examples& data, std::vector<double>& mean, std::vector<double>& var) {
    const std::size_t nf = data.features, n = data.rows();
    mean.assign(nf, 0.0);
    var.assign(nf, 0.0);
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t f = 0; f < nf; ++f)
            mean[f] += data.at(i, f) - data.at(0, f);
    for (std::size_t f = 0; f < nf; ++f)
        mean[f] = data.at(0, f) + mean[f] / static_cast<double>(n);
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t f = 0; f < nf; ++f) {
            const double d = data.at(i, f) - mean[f];
            var[f] += d * d;
        }
    for (std::size_t f = 0; f < nf; ++f)
        var[f] /= static_cast<double>(n);
}

std::size_t argmax(const std::vector<double>& v) {
    std::size_t best = 0;
    for (std::size_t k = 1; k < v.size(); ++k)
        if (v[k] > v[best]) best = k;
    return best;
}

// Rows of `data` predicted correctly under the folds (pooled over all folds).
std::size_t cross_validated_correct(const Examples& data, const std::vector<std::size_t>& folds,
                                    const NaiveBayesParams& params) {
    const std::size_t k = folds.empty() ? 0 : *std::max_element(folds.begin(), folds.end()) + 1;
    std::size_t correct = 0;
    for (std::size_t fold = 0; fold < k; ++fold) {
        Examples train;
        train.features = data.features;
        for (std::size_t i = 0; i < data.rows(); ++i)
            if (folds[i] != fold) {
                train.values.insert(train.values.end(), data.row(i), data.row(i) + data.features);
                train.labels.push_back(data.labels[i]);
            }
        if (train.rows() == data.rows()) continue; // an empty fold tests nothing
        const GaussianNaiveBayes model = fit_naive_bayes(train, params);
        for (std::size_t i = 0; i < data.rows(); ++i)
            if (folds[i] == fold &&
                predict(model, std::span<const double>(data.row(i), data.features)) == data.labels[i])
                ++correct;
    }
    return correct;
}

void check_binary_labels(const std::vector<int>& labels) {
    for (std::size_t i = 0; i < labels.size(); ++i)
        if (labels[i] != -1 && labels[i] != 1)
            fail("row " + std::to_string(i), "label " + std::to_string(labels[i]) + " is not -1 or +1");
}

} // namespace

void check_examples(const Examples& data) {
    if (data.features == 0) throw Error("naive Bayes data: no features");
    if (data.rows() == 0) throw Error("naive Bayes data: no examples");
    if (data.values.size() != data.rows() * data.features)
        throw Error("naive Bayes data: " + plural(data.values.size(), "value") + " for " +
                    plural(data.rows(), "label") + " × " + plural(data.features, "feature") + " (expected " +
                    std::to_string(data.rows() * data.features) + ")");
    for (std::size_t k = 0; k < data.values.size(); ++k)
        if (!std::isfinite(data.values[k]))
            fail("row " + std::to_string(k / data.features) + ", feature " + std::to_string(k % data.features),
                 "value is not finite (" + num(data.values[k]) + ")");
}

void GaussianNaiveBayes::validate() const {
    const std::size_t nk = classes.size();
    if (nk < 2) throw Error("naive Bayes model: " + plural(nk, "class") + ", expected at least 2");
    if (features == 0) throw Error("naive Bayes model: no features");
    for (std::size_t k = 1; k < nk; ++k)
        if (!(classes[k - 1] < classes[k])) fail("classes", "are not distinct and increasing");
    if (prior.size() != nk)
        fail("prior", "has " + std::to_string(prior.size()) + " entries, expected " + std::to_string(nk));
    if (means.size() != nk * features)
        fail("means", "has " + std::to_string(means.size()) + " entries, expected " + std::to_string(nk * features));
    if (vars.size() != nk * features)
        fail("vars", "has " + std::to_string(vars.size()) + " entries, expected " + std::to_string(nk * features));
    double total = 0.0;
    for (std::size_t k = 0; k < nk; ++k) {
        if (!(prior[k] > 0.0 && prior[k] <= 1.0))
            fail("prior[" + std::to_string(k) + "]", "is not in (0, 1] (" + num(prior[k]) + ")");
        total += prior[k];
    }
    if (std::abs(total - 1.0) > 1e-9) fail("prior", "sums to " + num(total) + ", not 1");
    for (std::size_t j = 0; j < means.size(); ++j) {
        const std::string where = "[" + std::to_string(j / features) + "][" + std::to_string(j % features) + "]";
        if (!std::isfinite(means[j])) fail("means" + where, "is not finite (" + num(means[j]) + ")");
        if (!(vars[j] > 0.0) || !std::isfinite(vars[j])) fail("vars" + where, "is not positive (" + num(vars[j]) + ")");
    }
    if (!(epsilon >= 0.0) || !std::isfinite(epsilon)) fail("epsilon", "is not a finite non-negative number");
}

GaussianNaiveBayes fit_naive_bayes(const Examples& data, const NaiveBayesParams& params) {
    check_examples(data);
    if (!(params.var_smoothing >= 0.0) || !std::isfinite(params.var_smoothing))
        throw Error("naive Bayes: var_smoothing must be a finite non-negative number (" + num(params.var_smoothing) +
                    ")");
    const ClassIndex index = index_classes(data.labels);
    const std::size_t nk = index.classes.size();
    if (nk < 2)
        throw Error("naive Bayes data: every example is of class " + std::to_string(index.classes[0]) +
                    ", at least 2 classes are needed");
    for (std::size_t k = 0; k < nk; ++k)
        if (index.count[k] < 2)
            fail("class " + std::to_string(index.classes[k]),
                 "has " + plural(index.count[k], "example") + ", naive Bayes needs at least 2 per class");

    GaussianNaiveBayes model;
    model.classes = index.classes;
    model.features = data.features;
    class_moments(data, index, model.means, model.vars);

    std::vector<double> mean, var;
    column_moments(data, mean, var);
    model.epsilon = params.var_smoothing * *std::max_element(var.begin(), var.end());
    if (!(model.epsilon > 0.0)) model.epsilon = kFallbackVarianceEpsilon;
    for (double& v : model.vars)
        v += model.epsilon;

    model.prior.resize(nk);
    for (std::size_t k = 0; k < nk; ++k)
        model.prior[k] = params.prior == Prior::uniform
                             ? 1.0 / static_cast<double>(nk)
                             : static_cast<double>(index.count[k]) / static_cast<double>(data.rows());
    return model;
}

std::vector<double> log_joint(const GaussianNaiveBayes& model, std::span<const double> x) {
    check_size(x, model.features, "naive Bayes");
    for (std::size_t f = 0; f < x.size(); ++f)
        if (!std::isfinite(x[f])) fail("feature " + std::to_string(f), "value is not finite (" + num(x[f]) + ")");
    const std::size_t nf = model.features;
    std::vector<double> out(model.classes.size());
    for (std::size_t k = 0; k < out.size(); ++k) {
        const double* mean = model.means.data() + k * nf;
        const double* var = model.vars.data() + k * nf;
        // Summed as scikit-learn does: the normalising constants, then the squared distances.
        double log_norm = 0.0, distance = 0.0;
        for (std::size_t f = 0; f < nf; ++f) {
            log_norm += std::log(2.0 * std::numbers::pi * var[f]);
            const double d = x[f] - mean[f];
            distance += d * d / var[f];
        }
        out[k] = std::log(model.prior[k]) + (-0.5 * log_norm - 0.5 * distance);
    }
    return out;
}

std::vector<double> predict_log_proba(const GaussianNaiveBayes& model, std::span<const double> x) {
    std::vector<double> joint = log_joint(model, x);
    const double evidence = logsumexp(joint);
    for (double& v : joint)
        v -= evidence;
    return joint;
}

int predict(const GaussianNaiveBayes& model, std::span<const double> x) {
    return model.classes[argmax(log_joint(model, x))];
}

void MinMaxNormalization::validate() const {
    if (range.size() != min.size())
        fail("range", "has " + std::to_string(range.size()) + " entries, expected " + std::to_string(min.size()));
    for (std::size_t f = 0; f < min.size(); ++f) {
        if (!std::isfinite(min[f])) fail("min[" + std::to_string(f) + "]", "is not finite");
        if (!(range[f] >= 0.0) || !std::isfinite(range[f]))
            fail("range[" + std::to_string(f) + "]", "is not a finite non-negative number");
    }
}

MinMaxNormalization fit_min_max(const Examples& data) {
    check_examples(data);
    MinMaxNormalization n;
    n.min.assign(data.row(0), data.row(0) + data.features);
    std::vector<double> max = n.min;
    for (std::size_t i = 1; i < data.rows(); ++i)
        for (std::size_t f = 0; f < data.features; ++f) {
            n.min[f] = std::min(n.min[f], data.at(i, f));
            max[f] = std::max(max[f], data.at(i, f));
        }
    n.range.resize(data.features);
    for (std::size_t f = 0; f < data.features; ++f)
        n.range[f] = max[f] - n.min[f];
    return n;
}

void normalize(const MinMaxNormalization& normalization, std::span<double> x) {
    check_size(x, normalization.features(), "normalization");
    for (std::size_t f = 0; f < x.size(); ++f)
        x[f] = normalization.range[f] > 0.0 ? (x[f] - normalization.min[f]) / normalization.range[f] : 0.0;
}

Examples normalized(const MinMaxNormalization& normalization, const Examples& data) {
    check_examples(data);
    check_size(std::span<const double>(data.row(0), data.features), normalization.features(), "normalization");
    Examples out = data;
    for (std::size_t i = 0; i < out.rows(); ++i)
        normalize(normalization, std::span<double>(out.values.data() + i * out.features, out.features));
    return out;
}

Relevance relevance(const Examples& data) {
    check_examples(data);
    const ClassIndex index = index_classes(data.labels);
    const std::size_t nk = index.classes.size(), nf = data.features;
    const double n = static_cast<double>(data.rows());
    std::vector<double> class_mean, class_var, mean, var;
    class_moments(data, index, class_mean, class_var);
    column_moments(data, mean, var);

    Relevance r;
    r.inter.assign(nf, 0.0);
    r.intra.assign(nf, 0.0);
    r.relevance.assign(nf, 0.0);
    for (std::size_t f = 0; f < nf; ++f) {
        for (std::size_t k = 0; k < nk; ++k) {
            const double m = static_cast<double>(index.count[k]);
            const double d = class_mean[k * nf + f] - mean[f];
            r.inter[f] += m * d * d;                 // eq. 4.16
            r.intra[f] += m * class_var[k * nf + f]; // eq. 4.17: m_i × (the class's mean squared deviation)
        }
        r.inter[f] /= n;
        r.intra[f] /= n;
        if (r.intra[f] > 0.0)
            r.relevance[f] = r.inter[f] / r.intra[f];
        else
            r.relevance[f] = r.inter[f] > 0.0 ? std::numeric_limits<double>::infinity() : 0.0;
    }
    return r;
}

std::vector<std::size_t> rank_features(const std::vector<double>& relevance) {
    std::vector<std::size_t> order(relevance.size());
    for (std::size_t f = 0; f < order.size(); ++f)
        order[f] = f;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return relevance[a] > relevance[b]; });
    return order;
}

Examples select_columns(const Examples& data, const std::vector<std::size_t>& features) {
    for (std::size_t j = 0; j < features.size(); ++j)
        if (features[j] >= data.features)
            fail("feature " + std::to_string(features[j]),
                 "is out of range (the data has " + plural(data.features, "feature") + ")");
    Examples out;
    out.features = features.size();
    out.labels = data.labels;
    out.values.reserve(data.rows() * features.size());
    for (std::size_t i = 0; i < data.rows(); ++i)
        for (const std::size_t f : features)
            out.values.push_back(data.at(i, f));
    return out;
}

std::vector<std::size_t> stratified_folds(const std::vector<int>& labels, std::size_t folds, std::uint64_t seed) {
    if (folds < 2) throw Error("cross-validation: " + std::to_string(folds) + " folds, expected at least 2");
    const ClassIndex index = index_classes(labels);
    for (std::size_t k = 0; k < index.classes.size(); ++k) {
        const std::size_t m = index.count[k], largest_fold = (m + folds - 1) / folds;
        if (m - largest_fold < 2)
            fail("class " + std::to_string(index.classes[k]),
                 "has " + plural(m, "example") + ": " + std::to_string(folds) +
                     "-fold cross-validation would leave fewer than 2 in a training split");
    }
    std::mt19937_64 rng(seed);
    std::vector<std::size_t> out(labels.size(), 0);
    std::size_t deal = 0;
    for (std::size_t k = 0; k < index.classes.size(); ++k) {
        std::vector<std::size_t> rows;
        for (std::size_t i = 0; i < labels.size(); ++i)
            if (index.of_row[i] == k) rows.push_back(i);
        // Fisher–Yates with a plain modulo: std::shuffle and the standard distributions are not the
        // same on every standard library, and the folds must be (the bias of the modulo is < 2⁻⁵⁰).
        for (std::size_t i = rows.size(); i-- > 1;)
            std::swap(rows[i], rows[static_cast<std::size_t>(rng() % (i + 1))]);
        for (const std::size_t row : rows)
            out[row] = deal++ % folds;
    }
    return out;
}

double cross_validated_accuracy(const Examples& data, const std::vector<std::size_t>& folds,
                                const NaiveBayesParams& params) {
    check_examples(data);
    if (folds.size() != data.rows())
        throw Error("cross-validation: " + plural(folds.size(), "fold index") + " for " + plural(data.rows(), "row"));
    return static_cast<double>(cross_validated_correct(data, folds, params)) / static_cast<double>(data.rows());
}

FeatureSelection select_features(const Examples& data, const SelectionParams& params) {
    check_examples(data);
    FeatureSelection s;
    s.normalization = fit_min_max(data);
    const Examples unit = normalized(s.normalization, data);
    s.relevance = relevance(unit).relevance;
    s.ranking = rank_features(s.relevance);
    const std::vector<std::size_t> folds = stratified_folds(data.labels, params.folds, params.seed);
    const std::size_t last = params.max_features == 0 ? data.features : std::min(params.max_features, data.features);
    std::size_t best_correct = 0;
    for (std::size_t m = 1; m <= last; ++m) {
        const std::vector<std::size_t> kept(s.ranking.begin(), s.ranking.begin() + static_cast<std::ptrdiff_t>(m));
        const std::size_t correct = cross_validated_correct(select_columns(unit, kept), folds, params.naive_bayes);
        s.accuracy.push_back(static_cast<double>(correct) / static_cast<double>(data.rows()));
        if (m == 1 || correct > best_correct) {
            best_correct = correct;
            s.chosen = m;
        }
    }
    s.features.assign(s.ranking.begin(), s.ranking.begin() + static_cast<std::ptrdiff_t>(s.chosen));
    return s;
}

void AxisNaiveBayes::validate() const {
    model.validate();
    if (model.classes != std::vector<int>{-1, 1}) fail("model.classes", "are not [-1, 1]");
    normalization.validate();
    if (features.size() != model.features)
        fail("features",
             "has " + plural(features.size(), "entry") + ", the model " + plural(model.features, "feature"));
    if (normalization.features() != model.features)
        fail("normalization",
             "has " + plural(normalization.features(), "feature") + ", the model " + plural(model.features, "feature"));
    const std::set<std::size_t> distinct(features.begin(), features.end());
    if (distinct.size() != features.size()) fail("features", "has a feature twice");
}

AxisNaiveBayes train_axis_naive_bayes(const Examples& data, const SelectionParams& params) {
    check_examples(data);
    check_binary_labels(data.labels);
    const FeatureSelection s = select_features(data, params);
    AxisNaiveBayes axis;
    axis.features = s.features;
    for (const std::size_t f : s.features) {
        axis.normalization.min.push_back(s.normalization.min[f]);
        axis.normalization.range.push_back(s.normalization.range[f]);
    }
    axis.model = fit_naive_bayes(normalized(axis.normalization, select_columns(data, s.features)), params.naive_bayes);
    axis.relevance = s.relevance;
    axis.accuracy = s.accuracy;
    return axis;
}

namespace {

std::vector<double> kept_normalized(const AxisNaiveBayes& axis, std::span<const double> x) {
    std::vector<double> z;
    z.reserve(axis.features.size());
    for (const std::size_t f : axis.features) {
        if (f >= x.size())
            throw Error("naive Bayes axis: feature " + std::to_string(f) + " is out of range (the input has " +
                        plural(x.size(), "feature") + ")");
        z.push_back(x[f]);
    }
    normalize(axis.normalization, z);
    return z;
}

} // namespace

int classify(const AxisNaiveBayes& axis, std::span<const double> x) {
    return predict(axis.model, kept_normalized(axis, x));
}

double log_odds(const AxisNaiveBayes& axis, std::span<const double> x) {
    const std::vector<double> joint = log_joint(axis.model, kept_normalized(axis, x));
    return joint[1] - joint[0];
}

void DriveNaiveBayes::validate() const {
    const std::size_t nf = feature_names.size();
    if (nf == 0) fail("feature_names", "is empty");
    std::set<std::string> seen;
    for (std::size_t f = 0; f < nf; ++f) {
        if (feature_names[f].empty()) fail("feature_names[" + std::to_string(f) + "]", "is empty");
        if (!seen.insert(feature_names[f]).second)
            fail("feature_names[" + std::to_string(f) + "]", "'" + feature_names[f] + "' appears twice");
    }
    const std::pair<const char*, const AxisNaiveBayes*> axes[] = {
        {"space", &space}, {"time", &time}, {"weight", &weight}};
    for (const auto& [name, axis] : axes) {
        try {
            axis->validate();
        } catch (const Error& e) {
            fail(std::string(name) + (e.location().where.empty() ? "" : "." + e.location().where), e.message());
        }
        for (const std::size_t f : axis->features)
            if (f >= nf)
                fail(std::string(name) + ".features",
                     "feature " + std::to_string(f) + " is out of range (" + plural(nf, "feature name") + ")");
        if (!axis->relevance.empty() && axis->relevance.size() != nf)
            fail(std::string(name) + ".relevance",
                 "has " + plural(axis->relevance.size(), "entry") + ", expected " + std::to_string(nf));
    }
}

DriveNaiveBayes train_drive_naive_bayes(const DriveExamples& data, const SelectionParams& params) {
    DriveNaiveBayes drive;
    drive.feature_names = data.feature_names;
    const std::pair<const std::vector<int>*, AxisNaiveBayes*> axes[] = {
        {&data.space, &drive.space}, {&data.time, &drive.time}, {&data.weight, &drive.weight}};
    const char* names[] = {"space", "time", "weight"};
    for (std::size_t a = 0; a < 3; ++a) {
        // An axis trains on the rows that label it (0 = not labelled on this axis).
        const Examples e = detail::labelled_rows(data.values, data.feature_names.size(), *axes[a].first);
        try {
            *axes[a].second = train_axis_naive_bayes(e, params);
        } catch (const Error& err) {
            fail(std::string(names[a]) + (err.location().where.empty() ? "" : ", " + err.location().where),
                 err.message());
        }
    }
    drive.validate();
    return drive;
}

Effort classify(const DriveNaiveBayes& drive, std::span<const double> x) {
    check_size(x, drive.feature_names.size(), "naive Bayes Drive");
    Effort effort;
    effort.space = classify(drive.space, x);
    effort.time = classify(drive.time, x);
    effort.weight = classify(drive.weight, x);
    return effort;
}

std::vector<std::string> kept_feature_names(const AxisNaiveBayes& axis, const std::vector<std::string>& names) {
    std::vector<std::string> out;
    for (const std::size_t f : axis.features)
        out.push_back(f < names.size() ? names[f] : "feature " + std::to_string(f));
    return out;
}

} // namespace smd::laban
