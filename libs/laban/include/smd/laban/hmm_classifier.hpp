#pragma once
// HMM Laban Effort classifiers (thesis §4.4.2): the Drive method (8 HMMs, one per Drive, the class
// of the highest forward log-likelihood) and the Element method (6 HMMs, one per Element; per Factor
// the likelier of its two Elements, combined into a Drive). Both use 6 left-to-right states with
// diagonal covariances over the per-sample signals of features.hpp (a union of Table 4.3's sets).
//
// Decisions (curve preparation, sub-sampling, standardization): docs/decisions.md#the-drive-and-element-classifiers

#include <smd/laban/dataset.hpp>
#include <smd/laban/evaluation.hpp>
#include <smd/laban/features.hpp>
#include <smd/laban/hmm.hpp>
#include <smd/track.hpp>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace smd::laban {

inline constexpr std::size_t kCurveFrames = 512;
inline constexpr std::size_t kAugmentVariants = 16;

// The per-sample signals of a curve and their sample times (strictly increasing), before resampling.
struct Curve {
    Sequence signals;
    std::vector<double> times; // one per frame of `signals`
};

// The signals of samples [first, last] of a track (feature_sequence) with their times.
Curve track_curve(const Track& track, std::size_t first, std::size_t last, unsigned sets = kAllFeatures);

// The curve's signals linearly interpolated at `frames` (≥ 2) times equally spaced from its first to
// its last time. A one-frame curve is repeated. Throws smd::Error for no frames, sizes that disagree or
// times that do not increase.
Sequence resample_uniform(const Curve& curve, std::size_t frames = kCurveFrames);

struct AugmentParams {
    std::size_t variants = kAugmentVariants;
    double keep_fraction = 0.5; // of the interior samples, in (0, 1]
    std::size_t frames = kCurveFrames;
};

// The `variants` sub-sampled, resampled copies of a curve: variant k keeps the first and last sample
// and each interior sample with probability keep_fraction, drawn from a generator seeded by (seed,
// example, k) (docs/decisions.md#the-drive-and-element-classifiers).
std::vector<Sequence> augment(const Curve& curve, const AugmentParams& params, std::uint64_t seed,
                              std::uint64_t example = 0);

// A labelled training or test example: a curve, its Effort (+1/−1 per Factor, 0 unlabelled) and a
// name for messages ("example 3 ('p1/circle-press-2.smd.json')").
struct LabelledCurve {
    std::string name;
    Curve curve;
    EffortLabel effort;
};

// The curves of a dataset's examples (load_example, then track_curve with `sets`), named as the
// manifest names its entries and labelled with their Space, Time and Weight (Flow is not classified).
// Throws smd::Error naming `source` (the manifest) and the entry.
std::vector<LabelledCurve> load_labelled_curves(const LabanDataset& dataset, const std::string& source,
                                                unsigned sets = kAllFeatures);

enum class HmmMethod { drive, element };
// "hmm-drive" / "hmm-element"; parse throws smd::Error naming the text.
const char* to_string(HmmMethod method);
HmmMethod parse_hmm_method(const std::string& text);

struct HmmClassifierParams {
    HmmMethod method = HmmMethod::drive;
    unsigned feature_sets = kAllFeatures; // recorded; curves must have signal_names(feature_sets).size() signals
    std::size_t states = 6;
    Topology topology = Topology::left_right;
    Covariance covariance = Covariance::diag;
    AugmentParams augment;
    std::uint64_t seed = 1;
    std::size_t min_examples = 2; // per class, counted before augmentation
    std::size_t max_iterations = 30;
    double tolerance = 1e-3; // on the total log-likelihood of a class's training set
    double min_var = 1e-3;   // variance floor, in standardized units
    // Called after each HMM is trained: (trained, total).
    std::function<void(std::size_t, std::size_t)> progress;
};

struct HmmClassifier {
    HmmMethod method = HmmMethod::drive;
    unsigned feature_sets = kAllFeatures;
    std::size_t frames = kCurveFrames;
    std::vector<double> feature_mean;  // D: subtracted ...
    std::vector<double> feature_scale; // D: ... then divided by
    // Drive: 8 models in drive_names() order. Element: Direct, Indirect, Sudden, Sustained, Strong, Light.
    std::vector<std::string> class_names;
    std::vector<GaussianHmm> models;

    // Throws smd::Error naming the field when sizes, names or models disagree.
    void validate() const;
};

// The class names a method's models carry, in order.
std::vector<std::string> hmm_class_names(HmmMethod method);

// Trains the 8 (Drive) or 6 (Element) HMMs: each initialized by equal-length segmentation
// (`initialize`) and refined by Baum–Welch (`fit`) on its class's augmented, standardized curves.
// The Drive method uses the examples whose three Factors are labelled; the Element method uses each
// labelled Factor of every example (a 0 is skipped). Throws smd::Error naming the class for too few
// examples ("Drive Punch (Direct/Sudden/Strong) has 0 examples; need at least 2") and naming the
// example (its name, else "example k", 1-based) for a curve with fewer samples than states, or
// signals of the wrong count.
HmmClassifier train_hmm_classifier(const std::vector<LabelledCurve>& examples, const HmmClassifierParams& params);

struct HmmClassification {
    EffortLabel effort;                  // all three Factors ±1
    std::vector<double> log_likelihoods; // one per model, in class_names order
};

// Classifies a curve already resampled to the classifier's frames (resample_uniform), in raw units:
// the classifier standardizes it. Throws smd::Error for a signal count that disagrees.
HmmClassification classify(const HmmClassifier& classifier, const Sequence& resampled);
// track_curve + resample_uniform + classify.
HmmClassification classify(const HmmClassifier& classifier, const Track& track, std::size_t first, std::size_t last);

// Classifies every curve (resampled to the classifier's frames) and evaluates against its labels.
Evaluation evaluate_hmm_classifier(const HmmClassifier& classifier, const std::vector<LabelledCurve>& examples);

// Model files holding a classifier are model.hpp's (smd-laban/1).

} // namespace smd::laban
