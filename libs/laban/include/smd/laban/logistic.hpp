#pragma once
// L2-regularized logistic regression over the segment statistics (issue 20): one linear classifier
// per Factor on standardized features, a discriminative alternative to §4.4.1's Gaussian naive
// Bayes. Measured on held-out real-motion examples (stylized motion capture of other performers and
// clips), it reads Time and Weight better than naive Bayes and the Drive HMMs, which model every
// feature's distribution and are thrown by features that differ between people's motion and the
// generator's (docs/decisions.md#reading-efforts-of-real-motion).
//
// Per axis: z = (x − mean) / scale (the training rows' mean and population standard deviation, 1
// where it vanishes), margin m = w·z + b, +1 when m ≥ 0. Training minimizes
//   ½ ‖w‖² + C Σ_i log(1 + exp(−y_i m_i))   (the intercept b not penalized)
// — scikit-learn's LogisticRegression objective — by Newton's method with a backtracking line
// search, to a gradient below 1e-12 × (1 + C · rows) (or 100 steps).

#include <smd/effort.hpp>

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace smd::laban {

struct AxisLogistic {
    std::vector<double> mean, scale, weights; // one per feature
    double bias = 0.0;
    double c = 0.1;        // the inverse regularization it was trained with
    std::size_t rows = 0;  // training rows
    // Sizes agree, values finite, scales positive; smd::Error naming the field otherwise.
    void validate(std::size_t features) const;
};

struct LogisticParams {
    double c = 0.1;
    int max_iterations = 100;
};

// Rows × features, row-major; labels −1 or +1 (smd::Error naming the row otherwise). Needs both
// classes.
AxisLogistic train_axis_logistic(std::span<const double> values, std::size_t features, std::span<const int> labels,
                                 const LogisticParams& params = {});
// Adapts a trained axis to new rows (a performer's labelled examples): the maximum a posteriori fit
// with the prior's weights as the centre of the penalty, ½ ‖w − w_prior‖² + C Σ_i log(1 + exp(−y_i
// m_i)), on the prior's standardization (its mean and scale kept), from the prior's weights and
// intercept. Small C stays near the prior; large C fits the rows. Checks the rows as
// train_axis_logistic does, and the prior against `features`.
AxisLogistic adapt_axis_logistic(const AxisLogistic& prior, std::span<const double> values, std::size_t features,
                                 std::span<const int> labels, const LogisticParams& params);
double log_odds(const AxisLogistic& axis, std::span<const double> x); // the margin w·z + b
int classify(const AxisLogistic& axis, std::span<const double> x);    // +1 when the margin ≥ 0

struct DriveLogistic {
    std::vector<std::string> feature_names;
    AxisLogistic space, time, weight;
    void validate() const;
};
// Rows × F values; per axis a label per row, 0 where the row does not label that axis.
DriveLogistic train_drive_logistic(const std::vector<std::string>& feature_names, std::span<const double> values,
                                   std::span<const int> space, std::span<const int> time, std::span<const int> weight,
                                   const LogisticParams& params = {});
Effort classify(const DriveLogistic& drive, std::span<const double> x);

} // namespace smd::laban
