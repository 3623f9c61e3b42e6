// HMM Laban Effort classifiers, thesis §4.4.2 ("Data Registration" and the Drive / Element HMM
// classification methods): uniform resampling of every curve to 512 frames, augmentation of the
// training curves by sub-sampling, per-feature standardization, one Gaussian HMM (6 left-to-right
// states, diagonal covariances, equal-segmentation initialisation then Baum–Welch) per Drive or per
// Element, and classification by the maximum forward log-likelihood. The readings of what the thesis
// leaves open: docs/decisions.md#the-drive-and-element-classifiers

#include <smd/laban/hmm_classifier.hpp>

#include <smd/error.hpp>

#include <algorithm>
#include <cmath>

namespace smd::laban {

namespace {

[[noreturn]] void fail(const std::string& where, const std::string& message) {
    Location location;
    location.where = where;
    throw Error(location, message);
}

std::uint64_t splitmix64(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}

// A small deterministic generator (the standard distributions are not the same on every library).
struct Rng {
    std::uint64_t state;
    double uniform() { // [0, 1)
        state = splitmix64(state);
        return static_cast<double>(state >> 11) * 0x1.0p-53;
    }
};

constexpr Factor kFactors[] = {Factor::space, Factor::time, Factor::weight};

std::string plural(std::size_t n, const char* word) { return std::to_string(n) + " " + word + (n == 1 ? "" : "s"); }

void check_curve(const Curve& c, const std::string& where) {
    if (c.signals.frames == 0) fail(where, "the curve has no samples");
    if (c.signals.values.size() != c.signals.frames * c.signals.dimension)
        fail(where, "the curve holds " + std::to_string(c.signals.values.size()) + " values, not frames × signals");
    if (c.times.size() != c.signals.frames)
        fail(where, "the curve has " + plural(c.times.size(), "time") + " for " + plural(c.signals.frames, "sample"));
    for (std::size_t k = 0; k < c.times.size(); ++k) {
        if (!std::isfinite(c.times[k])) fail(where + ", sample " + std::to_string(k), "time is not finite");
        if (k > 0 && !(c.times[k] > c.times[k - 1]))
            fail(where + ", sample " + std::to_string(k), "time does not increase");
    }
}

// Linear interpolation of the frames `keep` (indices into the curve, increasing) at `frames` equally
// spaced times.
Sequence resample_kept(const Curve& c, const std::vector<std::size_t>& keep, std::size_t frames) {
    const std::size_t d = c.signals.dimension;
    Sequence out{frames, d, {}};
    out.values.resize(frames * d);
    if (keep.size() == 1) {
        for (std::size_t t = 0; t < frames; ++t)
            std::copy_n(c.signals.frame(keep[0]), d, out.values.begin() + static_cast<std::ptrdiff_t>(t * d));
        return out;
    }
    const double t0 = c.times[keep.front()], t1 = c.times[keep.back()];
    std::size_t k = 0;
    for (std::size_t f = 0; f < frames; ++f) {
        const double t =
            f + 1 == frames ? t1 : t0 + (t1 - t0) * static_cast<double>(f) / static_cast<double>(frames - 1);
        while (k + 2 < keep.size() && c.times[keep[k + 1]] < t)
            ++k;
        const double ta = c.times[keep[k]], tb = c.times[keep[k + 1]];
        const double u = std::clamp((t - ta) / (tb - ta), 0.0, 1.0);
        const double* a = c.signals.frame(keep[k]);
        const double* b = c.signals.frame(keep[k + 1]);
        double* o = out.values.data() + f * d;
        for (std::size_t j = 0; j < d; ++j)
            o[j] = u == 1.0 ? b[j] : a[j] + u * (b[j] - a[j]); // ends exactly on the samples
    }
    return out;
}

std::string drive_title(std::size_t drive) {
    return std::string("Drive ") + drive_names()[drive] + " (" + drive_elements(drive) + ")";
}

std::string class_title(HmmMethod method, std::size_t k) {
    if (method == HmmMethod::drive) return drive_title(k);
    return std::string("Element ") + element_name(kFactors[k / 2], k % 2 == 0 ? 1 : -1);
}

// The classes an example trains: one Drive, or up to three Elements.
std::vector<std::size_t> classes_of(HmmMethod method, const EffortLabel& e) {
    std::vector<std::size_t> out;
    if (method == HmmMethod::drive) {
        if (const std::size_t d = drive_index(e); d < kDrives) out.push_back(d);
        return out;
    }
    for (std::size_t f = 0; f < 3; ++f)
        if (const int v = factor_value(e, kFactors[f]); v != 0) out.push_back(2 * f + (v > 0 ? 0 : 1));
    return out;
}

Sequence standardized(const HmmClassifier& c, const Sequence& s) {
    Sequence out = s;
    const std::size_t d = s.dimension;
    for (std::size_t t = 0; t < s.frames; ++t)
        for (std::size_t j = 0; j < d; ++j)
            out.values[t * d + j] = (s.values[t * d + j] - c.feature_mean[j]) / c.feature_scale[j];
    return out;
}

} // namespace

Curve track_curve(const Track& track, std::size_t first, std::size_t last, unsigned sets) {
    Curve c;
    c.signals = feature_sequence(track, first, last, sets);
    c.times.reserve(c.signals.frames);
    for (std::size_t i = first; i <= last; ++i)
        c.times.push_back(track.samples[i].t);
    return c;
}

Sequence resample_uniform(const Curve& curve, std::size_t frames) {
    if (frames < 2) throw Error("resampling needs at least 2 frames, asked for " + std::to_string(frames));
    check_curve(curve, "curve");
    std::vector<std::size_t> all(curve.signals.frames);
    for (std::size_t k = 0; k < all.size(); ++k)
        all[k] = k;
    return resample_kept(curve, all, frames);
}

std::vector<Sequence> augment(const Curve& curve, const AugmentParams& params, std::uint64_t seed,
                              std::uint64_t example) {
    if (!(params.keep_fraction > 0.0 && params.keep_fraction <= 1.0))
        throw Error("augmentation: keep_fraction must be in (0, 1], found " + std::to_string(params.keep_fraction));
    if (params.frames < 2) throw Error("augmentation: at least 2 frames, asked for " + std::to_string(params.frames));
    check_curve(curve, "curve");
    const std::size_t n = curve.signals.frames;
    std::vector<Sequence> out;
    out.reserve(params.variants);
    std::vector<std::size_t> keep;
    for (std::size_t v = 0; v < params.variants; ++v) {
        Rng rng{splitmix64(splitmix64(seed) ^ splitmix64(example * 0x100000001b3ull + v))};
        keep.clear();
        keep.push_back(0);
        for (std::size_t k = 1; k + 1 < n; ++k)
            if (rng.uniform() < params.keep_fraction) keep.push_back(k);
        if (n > 1) keep.push_back(n - 1);
        out.push_back(resample_kept(curve, keep, params.frames));
    }
    return out;
}

std::vector<LabelledCurve> load_labelled_curves(const LabanDataset& dataset, const std::string& source, unsigned sets) {
    std::vector<LabelledCurve> out;
    out.reserve(dataset.examples.size());
    for (std::size_t k = 0; k < dataset.examples.size(); ++k) {
        const LabelledExample& x = dataset.examples[k];
        const std::string name = "example " + std::to_string(k + 1) + (x.take.empty() ? "" : " ('" + x.take + "')");
        const ExampleTrack example = load_example(dataset, k, source);
        LabelledCurve c;
        c.name = name;
        c.effort = {x.space, x.time, x.weight};
        try {
            c.curve = track_curve(example.track, example.first, example.last, sets);
        } catch (const Error& e) {
            Location location{source, {}, {}, name + (e.location().where.empty() ? "" : ", " + e.location().where)};
            throw Error(location, e.message());
        }
        out.push_back(std::move(c));
    }
    return out;
}

const char* to_string(HmmMethod method) { return method == HmmMethod::drive ? "hmm-drive" : "hmm-element"; }

HmmMethod parse_hmm_method(const std::string& text) {
    if (text == "hmm-drive") return HmmMethod::drive;
    if (text == "hmm-element") return HmmMethod::element;
    throw Error("HMM method '" + text + "': expected hmm-drive or hmm-element");
}

std::vector<std::string> hmm_class_names(HmmMethod method) {
    if (method == HmmMethod::drive) return {drive_names().begin(), drive_names().end()};
    std::vector<std::string> names;
    for (Factor f : kFactors) {
        names.emplace_back(element_name(f, 1));
        names.emplace_back(element_name(f, -1));
    }
    return names;
}

void HmmClassifier::validate() const {
    const std::size_t d = signal_names(feature_sets).size();
    if (frames < 2) fail("frames", "at least 2 frames, found " + std::to_string(frames));
    if (feature_mean.size() != d || feature_scale.size() != d)
        fail("standardization", "has " + std::to_string(feature_mean.size()) + " means and " +
                                    std::to_string(feature_scale.size()) + " scales for the " + std::to_string(d) +
                                    " signals of " + format_feature_sets(feature_sets));
    for (std::size_t j = 0; j < d; ++j) {
        if (!std::isfinite(feature_mean[j])) fail("standardization.mean[" + std::to_string(j) + "]", "is not finite");
        if (!std::isfinite(feature_scale[j]) || !(feature_scale[j] > 0.0))
            fail("standardization.scale[" + std::to_string(j) + "]", "is not a positive scale");
    }
    const std::vector<std::string> expected = hmm_class_names(method);
    if (class_names != expected || models.size() != expected.size())
        fail("models", std::string("a ") + to_string(method) + " classifier has " + std::to_string(expected.size()) +
                           " models, one per class in the order " +
                           (method == HmmMethod::drive ? "Punch … Float" : "Direct … Light"));
    for (std::size_t k = 0; k < models.size(); ++k) {
        try {
            models[k].validate();
        } catch (const Error& e) {
            fail("models[" + std::to_string(k) + "] (" + class_names[k] + ")." + e.location().where, e.message());
        }
        if (models[k].dimension != d)
            fail("models[" + std::to_string(k) + "] (" + class_names[k] + ")",
                 "has " + std::to_string(models[k].dimension) + " features, the classifier " + std::to_string(d));
    }
}

HmmClassifier train_hmm_classifier(const std::vector<LabelledCurve>& examples, const HmmClassifierParams& params) {
    const std::size_t d = signal_names(params.feature_sets).size();
    if (params.states == 0) throw Error("HMM classifier: at least one state");
    if (params.augment.frames < params.states)
        throw Error("HMM classifier: " + std::to_string(params.augment.frames) + " frames per curve, fewer than the " +
                    std::to_string(params.states) + " states");
    const std::vector<std::string> names = hmm_class_names(params.method);

    // Check everything, and count the examples of every class, before any work.
    std::vector<std::vector<std::size_t>> members(names.size());
    for (std::size_t k = 0; k < examples.size(); ++k) {
        const LabelledCurve& x = examples[k];
        const std::string where = x.name.empty() ? "example " + std::to_string(k + 1) : x.name;
        check_curve(x.curve, where);
        if (x.curve.signals.dimension != d)
            fail(where, "has " + std::to_string(x.curve.signals.dimension) + " signals, " +
                            format_feature_sets(params.feature_sets) + " has " + std::to_string(d));
        for (int v : {x.effort.space, x.effort.time, x.effort.weight})
            if (v < -1 || v > 1) fail(where, "Effort values are -1, 0 or 1, found " + std::to_string(v));
        const std::vector<std::size_t> classes = classes_of(params.method, x.effort);
        if (!classes.empty() && x.curve.signals.frames < params.states)
            fail(where, "has " + plural(x.curve.signals.frames, "sample") + ", fewer than the " +
                            std::to_string(params.states) + " states of the HMMs");
        for (std::size_t c : classes)
            members[c].push_back(k);
    }
    for (std::size_t c = 0; c < names.size(); ++c)
        if (members[c].size() < params.min_examples)
            throw Error(class_title(params.method, c) + " has " + plural(members[c].size(), "example") +
                        "; need at least " + std::to_string(params.min_examples));

    // The resampled (augmented) curves of every example some class uses.
    std::vector<std::vector<Sequence>> prepared(examples.size());
    for (std::size_t c = 0; c < names.size(); ++c)
        for (std::size_t k : members[c]) {
            if (!prepared[k].empty()) continue;
            prepared[k] = params.augment.variants == 0
                              ? std::vector<Sequence>{resample_uniform(examples[k].curve, params.augment.frames)}
                              : augment(examples[k].curve, params.augment, params.seed, k);
        }

    HmmClassifier out;
    out.method = params.method;
    out.feature_sets = params.feature_sets;
    out.frames = params.augment.frames;
    out.class_names = names;
    // Standardization over all frames that train some model (two passes: mean, then spread).
    out.feature_mean.assign(d, 0.0);
    out.feature_scale.assign(d, 0.0);
    double count = 0.0;
    for (const std::vector<Sequence>& variants : prepared)
        for (const Sequence& s : variants) {
            for (std::size_t t = 0; t < s.frames; ++t)
                for (std::size_t j = 0; j < d; ++j)
                    out.feature_mean[j] += s.at(t, j);
            count += static_cast<double>(s.frames);
        }
    for (double& m : out.feature_mean)
        m /= count;
    for (const std::vector<Sequence>& variants : prepared)
        for (const Sequence& s : variants)
            for (std::size_t t = 0; t < s.frames; ++t)
                for (std::size_t j = 0; j < d; ++j) {
                    const double e = s.at(t, j) - out.feature_mean[j];
                    out.feature_scale[j] += e * e;
                }
    for (std::size_t j = 0; j < d; ++j) {
        // A (numerically) constant feature carries no information: scale 1 keeps it finite.
        const double sd = std::sqrt(out.feature_scale[j] / count);
        out.feature_scale[j] = sd > 1e-12 * std::max(1.0, std::abs(out.feature_mean[j])) ? sd : 1.0;
    }
    for (std::vector<Sequence>& variants : prepared)
        for (Sequence& s : variants)
            s = standardized(out, s);

    FitParams fit_params;
    fit_params.max_iterations = params.max_iterations;
    fit_params.tolerance = params.tolerance;
    fit_params.min_var = params.min_var;
    for (std::size_t c = 0; c < names.size(); ++c) {
        std::vector<Sequence> data;
        for (std::size_t k : members[c])
            data.insert(data.end(), prepared[k].begin(), prepared[k].end());
        const GaussianHmm init =
            initialize(data, params.states, params.topology, HmmParams{params.covariance, params.min_var});
        out.models.push_back(fit(init, data, fit_params).model);
        if (params.progress) params.progress(c + 1, names.size());
    }
    return out;
}

HmmClassification classify(const HmmClassifier& classifier, const Sequence& resampled) {
    const std::size_t d = classifier.feature_mean.size();
    if (resampled.dimension != d)
        throw Error("classify: the curve has " + std::to_string(resampled.dimension) + " signals, the classifier " +
                    std::to_string(d) + " (" + format_feature_sets(classifier.feature_sets) + ")");
    if (classifier.models.size() != hmm_class_names(classifier.method).size())
        throw Error("classify: the classifier has " + std::to_string(classifier.models.size()) + " models");
    const Sequence x = standardized(classifier, resampled);
    HmmClassification out;
    out.log_likelihoods.reserve(classifier.models.size());
    for (const GaussianHmm& m : classifier.models)
        out.log_likelihoods.push_back(log_likelihood(m, x));
    const std::vector<double>& ll = out.log_likelihoods;
    if (classifier.method == HmmMethod::drive) {
        const std::size_t best = static_cast<std::size_t>(std::max_element(ll.begin(), ll.end()) - ll.begin());
        out.effort = drive_label(best);
    } else {
        out.effort.space = ll[0] >= ll[1] ? 1 : -1;
        out.effort.time = ll[2] >= ll[3] ? 1 : -1;
        out.effort.weight = ll[4] >= ll[5] ? 1 : -1;
    }
    return out;
}

HmmClassification classify(const HmmClassifier& classifier, const Track& track, std::size_t first, std::size_t last) {
    return classify(classifier,
                    resample_uniform(track_curve(track, first, last, classifier.feature_sets), classifier.frames));
}

Evaluation evaluate_hmm_classifier(const HmmClassifier& classifier, const std::vector<LabelledCurve>& examples) {
    std::vector<EffortLabel> truths, predictions;
    truths.reserve(examples.size());
    predictions.reserve(examples.size());
    for (const LabelledCurve& x : examples) {
        truths.push_back(x.effort);
        try {
            predictions.push_back(classify(classifier, resample_uniform(x.curve, classifier.frames)).effort);
        } catch (const Error& e) {
            Location location = e.location();
            location.where = x.name + (location.where.empty() ? "" : ", " + location.where);
            throw Error(location, e.message());
        }
    }
    return evaluate(truths, predictions);
}

} // namespace smd::laban
