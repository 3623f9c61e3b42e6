#pragma once
// Gaussian naive Bayes with relevance feature selection (thesis §4.4.1, eq. 4.6–4.17): the
// classifier (MAP over per-class products of normal densities, eq. 4.10 and 4.12), min-max
// normalisation to [0, 1], the relevance factor Rel(f) = σ²_inter / σ²_intra (eq. 4.13–4.17), the
// incremental training that keeps the M most relevant features with the best cross-validated
// accuracy, and the three binary Effort-axis classifiers (Space, Time, Weight) combined into a Drive.

#include <smd/effort.hpp>

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace smd::laban {

// Labelled examples: rows × features values, row-major (row i, feature f at values[i * features + f]),
// and one integer class label per row.
struct Examples {
    std::size_t features = 0;
    std::vector<double> values;
    std::vector<int> labels;

    std::size_t rows() const { return labels.size(); }
    const double* row(std::size_t i) const { return values.data() + i * features; }
    double at(std::size_t i, std::size_t f) const { return values[i * features + f]; }
};

// Checks that values has rows × features entries, all finite, and at least one feature; smd::Error
// naming the row and the feature otherwise.
void check_examples(const Examples& data);

enum class Prior {
    uniform,  // P(C = d) = 1/K (eq. 4.11)
    empirical // the class frequencies of the training data
};

struct NaiveBayesParams {
    Prior prior = Prior::uniform;
    // As scikit-learn's GaussianNB: var_smoothing × (largest variance of one feature over the whole
    // training data) is added to every class variance.
    double var_smoothing = 1e-9;
};

// The smoothing when var_smoothing × (largest variance) is 0 (every feature constant over the
// training data, or var_smoothing 0): an absolute epsilon, so that a class variance is never 0 and
// no density is NaN. Otherwise the model is scikit-learn's.
inline constexpr double kFallbackVarianceEpsilon = 1e-9;

struct GaussianNaiveBayes {
    std::vector<int> classes;  // K distinct labels, increasing; class index k is classes[k]
    std::size_t features = 0;  // F
    std::vector<double> prior; // K, P(C = classes[k]), sums to 1
    std::vector<double> means; // K × F, row-major
    std::vector<double> vars;  // K × F: population variances (ddof 0) plus epsilon
    double epsilon = 0.0;      // the smoothing that was added to every variance

    // Throws smd::Error when sizes disagree, the classes are not increasing, a prior is not in
    // (0, 1] or they do not sum to 1 (1e-9), a mean is not finite or a variance is not positive.
    void validate() const;
};

// Per-class means and variances of `data`. Throws smd::Error for bad data (check_examples), fewer
// than 2 classes, or a class with fewer than 2 examples (naming the class).
GaussianNaiveBayes fit_naive_bayes(const Examples& data, const NaiveBayesParams& params = {});

// log P(C = classes[k]) + Σ_f log N(x_f; mean_kf, var_kf) for each class k (K values). x must have
// the model's F values, all finite (smd::Error naming the feature otherwise).
std::vector<double> log_joint(const GaussianNaiveBayes& model, std::span<const double> x);
// log P(C = classes[k] | x): log_joint normalised with logsumexp.
std::vector<double> predict_log_proba(const GaussianNaiveBayes& model, std::span<const double> x);
// The MAP label (eq. 4.10); equal joints go to the lowest class index.
int predict(const GaussianNaiveBayes& model, std::span<const double> x);

// Min-max normalisation to [0, 1]: x' = (x − min) / range, 0 for a feature constant over the
// training data (range 0). Values outside the training range map outside [0, 1] (not clipped), so
// the map stays affine.
struct MinMaxNormalization {
    std::vector<double> min;   // F
    std::vector<double> range; // F: max − min over the training data, ≥ 0

    std::size_t features() const { return min.size(); }
    // Throws smd::Error when sizes disagree or a value is not finite or a range is negative.
    void validate() const;
};

MinMaxNormalization fit_min_max(const Examples& data);
// Normalises one row in place (x.size() must be features(); smd::Error otherwise).
void normalize(const MinMaxNormalization& normalization, std::span<double> x);
// A copy of data with every row normalised.
Examples normalized(const MinMaxNormalization& normalization, const Examples& data);

// The relevance of every feature (eq. 4.13–4.17), on data that is already normalised.
// σ²_inter (eq. 4.16): variance of the class means weighted by class sizes; σ²_intra (eq. 4.17):
// the pooled within-class squared deviations over all examples. When σ²_intra is 0 the ratio is
// +inf if σ²_inter > 0 (the feature separates the classes perfectly) and 0 otherwise (the feature
// is constant).
struct Relevance {
    std::vector<double> inter;     // F, σ²_inter
    std::vector<double> intra;     // F, σ²_intra
    std::vector<double> relevance; // F, Rel(f)
};
Relevance relevance(const Examples& normalized_data);
// Feature indices by decreasing relevance; equal relevances keep the lower index first.
std::vector<std::size_t> rank_features(const std::vector<double>& relevance);

// The columns `features` of data, in that order.
Examples select_columns(const Examples& data, const std::vector<std::size_t>& features);

struct SelectionParams {
    NaiveBayesParams naive_bayes;
    std::size_t folds = 5;        // k of the stratified k-fold cross-validation
    std::uint64_t seed = 1;       // of the fold assignment
    std::size_t max_features = 0; // largest M tried; 0: every feature
};

// Stratified folds: fold[i] ∈ [0, k) for each row. Each class's rows are shuffled (Fisher–Yates on
// std::mt19937_64(seed), with the same draws on every platform) and dealt round-robin, the deal
// continuing from one class to the next so that fold sizes differ by at most one. Throws smd::Error
// when k < 2, or a class would leave fewer than 2 examples in some training split (naming it).
std::vector<std::size_t> stratified_folds(const std::vector<int>& labels, std::size_t folds, std::uint64_t seed);

// Fraction of rows predicted correctly when each fold is classified by a model fitted on the other
// folds (pooled over all rows).
double cross_validated_accuracy(const Examples& data, const std::vector<std::size_t>& folds,
                                const NaiveBayesParams& params);

struct FeatureSelection {
    MinMaxNormalization normalization; // of every feature, from the training data
    std::vector<double> relevance;     // F, on the normalised data
    std::vector<std::size_t> ranking;  // F feature indices, most relevant first
    std::vector<double> accuracy;      // accuracy[M − 1]: cross-validated accuracy with the M most relevant
    std::size_t chosen = 0;            // the M with the best accuracy (equal accuracies: the smaller M)
    std::vector<std::size_t> features; // ranking[0, chosen): the kept features, most relevant first
};

// The incremental training of §4.4.1 on raw data: normalise, rank by relevance, then for
// M = 1 … F cross-validate a classifier on the M most relevant normalised features (the same
// folds for every M). Throws smd::Error for bad data or folds (see stratified_folds).
FeatureSelection select_features(const Examples& data, const SelectionParams& params = {});

// One binary Effort-axis classifier: labels −1 / +1, its own kept features.
struct AxisNaiveBayes {
    std::vector<std::size_t> features; // indices into the caller's feature vector, most relevant first
    MinMaxNormalization normalization; // of the kept features, in the order of `features`
    GaussianNaiveBayes model;          // on the normalised kept features; classes {−1, +1}
    // Training provenance, not used to classify: relevance of every feature and the
    // cross-validated accuracy per M (accuracy[M − 1]).
    std::vector<double> relevance;
    std::vector<double> accuracy;

    // model.validate(), the classes are {−1, +1}, and features, normalisation and model agree.
    void validate() const;
};

// select_features, then the classifier on the kept features of the whole data. Labels must be −1
// or +1 (smd::Error naming the row otherwise).
AxisNaiveBayes train_axis_naive_bayes(const Examples& data, const SelectionParams& params = {});
// −1 or +1 for a full feature vector (at least max(features) + 1 values; smd::Error otherwise).
int classify(const AxisNaiveBayes& axis, std::span<const double> x);
// log P(+1 | x) − log P(−1 | x).
double log_odds(const AxisNaiveBayes& axis, std::span<const double> x);

// The three classifiers of §4.4.1 over one feature vector whose entries the caller names.
struct DriveNaiveBayes {
    std::vector<std::string> feature_names; // F
    AxisNaiveBayes space, time, weight;

    // Each axis validates and refers only to features < F; names are unique and non-empty.
    void validate() const;
};

// Training data of the three axes: the same rows, one label per axis (−1 / +1, signs:
// docs/decisions.md#conventions; 0: the row does not train that axis).
struct DriveExamples {
    std::vector<std::string> feature_names; // F
    std::vector<double> values;             // rows × F, row-major
    std::vector<int> space, time, weight;   // one label per row each
};

DriveNaiveBayes train_drive_naive_bayes(const DriveExamples& data, const SelectionParams& params = {});
// The Drive: space, time and weight set to −1 or +1, flow absent.
Effort classify(const DriveNaiveBayes& drive, std::span<const double> x);
// The names of an axis's kept features, most relevant first.
std::vector<std::string> kept_feature_names(const AxisNaiveBayes& axis, const std::vector<std::string>& names);

} // namespace smd::laban
