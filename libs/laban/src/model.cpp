// Laban model files (smd-laban/1, model.hpp) and classification with them: an action segment's
// Effort by naive Bayes over its segment statistics (thesis §4.4.1) or by the HMM classifiers over its
// resampled feature curve (§4.4.2), and every segment of an action list (§5.5: each recognized action
// gets a motion quality that the animation stage turns into style).
#include <smd/laban/model.hpp>

#include <smd/error.hpp>
#include <smd/io.hpp>
#include <smd/validate.hpp>

#include "hmm_classifier_json.hpp"
#include "labelled_rows.hpp"
#include "naive_bayes_json.hpp"

#include <smd/internal/json.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace smd::laban {

namespace {

constexpr const char* kFormat = "smd-laban/1";

// A Location naming the manifest and a place in the training (no line: what went wrong is the data,
// not the text).
Location at(const std::string& source, const std::string& where) {
    Location l;
    l.file = source;
    l.where = where;
    return l;
}

// Each Factor's Element from its margin: the positive one (Direct, Sudden, Strong) at 0 and above.
Effort signs_of(const EffortMargins& m) {
    Effort e;
    e.space = m.space >= 0.0 ? 1.0 : -1.0;
    e.time = m.time >= 0.0 ? 1.0 : -1.0;
    e.weight = m.weight >= 0.0 ? 1.0 : -1.0;
    return e;
}

Effort to_effort(const EffortLabel& label) {
    Effort e;
    if (label.space != 0) e.space = label.space;
    if (label.time != 0) e.time = label.time;
    if (label.weight != 0) e.weight = label.weight;
    return e;
}

const nlohmann::json& member(const nlohmann::json& j, const char* name, const detail::LocatedJson& ctx) {
    const nlohmann::json* value = detail::find(j, name);
    if (!value) ctx.fail_at(j, name, "missing member");
    return *value;
}

// The provenance kept as text, as a value of the (unordered) document the writer builds.
nlohmann::json provenance_value(const std::string& text) {
    json::Reader reader(text, "provenance", {}, json::Limits{json::kMaxDepth});
    nlohmann::json value = json::build<nlohmann::json>(reader);
    reader.finish();
    return value;
}

} // namespace

const char* to_string(LabanMethod method) {
    switch (method) {
    case LabanMethod::naive_bayes: return "nb";
    case LabanMethod::hmm_drive: return "hmm-drive";
    case LabanMethod::hmm_element: return "hmm-element";
    case LabanMethod::logistic: return "logistic";
    }
    return "nb";
}

LabanMethod parse_laban_method(std::string_view text) {
    if (text == "nb") return LabanMethod::naive_bayes;
    if (text == "hmm-drive") return LabanMethod::hmm_drive;
    if (text == "hmm-element") return LabanMethod::hmm_element;
    if (text == "logistic") return LabanMethod::logistic;
    throw Error("Laban method '" + std::string(text) + "': use nb, hmm-drive, hmm-element or logistic");
}

void LabanModel::validate() const {
    if (action_reading) {
        if (method != LabanMethod::logistic)
            throw Error(std::string("Laban model: an action reading needs a logistic model; this one is ") +
                        to_string(method));
        if (action_reading->actions.empty()) throw Error("Laban model: the action reading names no action");
        const std::size_t features = statistic_names(feature_sets).size();
        action_reading->time.validate(features);
        action_reading->weight.validate(features);
    }
    if (method == LabanMethod::logistic) {
        const auto* lr = std::get_if<DriveLogistic>(&classifier);
        if (!lr) throw Error("Laban model: method logistic holds another classifier");
        lr->validate();
        if (lr->feature_names != statistic_names(feature_sets))
            throw Error("Laban model: the logistic features are not the statistics of '" +
                        format_feature_sets(feature_sets) + "'");
        return;
    }
    if (method == LabanMethod::naive_bayes) {
        const auto* nb = std::get_if<DriveNaiveBayes>(&classifier);
        if (!nb) throw Error("Laban model: method nb holds an HMM classifier");
        nb->validate();
        if (nb->feature_names != statistic_names(feature_sets))
            throw Error("Laban model: the naive Bayes features are not the statistics of '" +
                        format_feature_sets(feature_sets) + "'");
        return;
    }
    const auto* hmm = std::get_if<HmmClassifier>(&classifier);
    if (!hmm) throw Error(std::string("Laban model: method ") + to_string(method) + " holds no HMM classifier");
    hmm->validate();
    const HmmMethod expected = method == LabanMethod::hmm_drive ? HmmMethod::drive : HmmMethod::element;
    if (hmm->method != expected)
        throw Error(std::string("Laban model: method ") + to_string(method) + " holds a " +
                    laban::to_string(hmm->method) + " classifier");
    if (hmm->feature_sets != feature_sets)
        throw Error("Laban model: the HMMs use '" + format_feature_sets(hmm->feature_sets) + "', the model says '" +
                    format_feature_sets(feature_sets) + "'");
}

Effort classify_segment(const LabanModel& model, const Track& track, std::size_t first, std::size_t last) {
    if (const auto* lr = std::get_if<DriveLogistic>(&model.classifier))
        return classify(*lr, segment_statistics(track, first, last, model.feature_sets));
    if (const auto* nb = std::get_if<DriveNaiveBayes>(&model.classifier))
        return classify(*nb, segment_statistics(track, first, last, model.feature_sets));
    const auto& hmm = std::get<HmmClassifier>(model.classifier);
    return to_effort(classify(hmm, track, first, last).effort);
}

EffortMargins effort_margins(const LabanModel& model, const Track& track, std::size_t first, std::size_t last) {
    // The per-axis classifiers over the statistics (naive Bayes, logistic): each axis's log-odds.
    const auto axes = [&](const auto& drive) {
        const std::vector<double> x = segment_statistics(track, first, last, model.feature_sets);
        return EffortMargins{log_odds(drive.space, x), log_odds(drive.time, x), log_odds(drive.weight, x)};
    };
    if (const auto* lr = std::get_if<DriveLogistic>(&model.classifier)) return axes(*lr);
    if (const auto* nb = std::get_if<DriveNaiveBayes>(&model.classifier)) return axes(*nb);
    EffortMargins m;
    const auto& hmm = std::get<HmmClassifier>(model.classifier);
    const std::vector<double> ll = classify(hmm, track, first, last).log_likelihoods;
    if (hmm.method == HmmMethod::element) {
        m.space = ll[0] - ll[1];
        m.time = ll[2] - ll[3];
        m.weight = ll[4] - ll[5];
        return m;
    }
    // Drives: the likeliest Drive with the positive Element against the likeliest without (the
    // Drives' log-likelihoods differ by hundreds, so a log-sum-exp is its largest term anyway, and
    // the smaller side would underflow to −∞).
    const auto margin = [&](int EffortLabel::*factor) {
        double plus = -std::numeric_limits<double>::infinity(), minus = plus;
        for (std::size_t d = 0; d < ll.size(); ++d)
            (drive_label(d).*factor > 0 ? plus : minus) = std::max(drive_label(d).*factor > 0 ? plus : minus, ll[d]);
        return plus - minus;
    };
    m.space = margin(&EffortLabel::space);
    m.time = margin(&EffortLabel::time);
    m.weight = margin(&EffortLabel::weight);
    return m;
}

EffortMargins effort_margins(const LabanModel& model, const Track& track, std::size_t first, std::size_t last,
                             const std::string& action) {
    if (!model.action_reading || model.action_reading->actions.count(action) == 0)
        return effort_margins(model, track, first, last);
    // validate(): an action reading is on a logistic model, over the same statistics.
    const auto& lr = std::get<DriveLogistic>(model.classifier);
    const ActionReading& ar = *model.action_reading;
    const std::vector<double> x = segment_statistics(track, first, last, model.feature_sets);
    return EffortMargins{log_odds(lr.space, x), log_odds(lr.time, x) + log_odds(ar.time, x),
                         log_odds(lr.weight, x) + log_odds(ar.weight, x)};
}

Effort classify_segment(const LabanModel& model, const Track& track, std::size_t first, std::size_t last,
                        const std::string& action) {
    if (!model.action_reading || model.action_reading->actions.count(action) == 0)
        return classify_segment(model, track, first, last);
    return signs_of(effort_margins(model, track, first, last, action));
}

ClassifyReport classify_actions(const LabanModel& model, const Take& take, ActionList& actions,
                                const ClassifyOptions& options) {
    validate_actions(actions, take, {});
    ClassifyReport report;
    for (TrackActions& ta : actions.tracks) {
        const Track& track = *take.find(ta.id);
        for (ActionSegment& s : ta.actions) {
            const bool skip = options.skip_actions.count(s.action) > 0 ||
                              (options.skip_unknown && s.match == MatchKind::unknown) ||
                              (!options.overwrite && s.effort.has_value()) || s.last <= s.first;
            if (skip) {
                ++report.skipped;
                continue;
            }
            std::optional<Track> neutral;
            if (options.neutral) neutral = options.neutral(s, track);
            const std::string action = options.per_action ? s.action : std::string();
            const bool per_action = model.action_reading && model.action_reading->actions.count(action) > 0;
            if (per_action) ++report.per_action;
            Effort e;
            if (neutral && neutral->size() >= 2) {
                const EffortMargins here = effort_margins(model, track, s.first, s.last, action);
                const EffortMargins base = effort_margins(model, *neutral, 0, neutral->size() - 1, action);
                e = signs_of({here.space - base.space, here.time - base.time, here.weight - base.weight});
                ++report.relative;
            } else {
                e = classify_segment(model, track, s.first, s.last, action);
            }
            if (!options.space) e.space.reset();
            s.effort = e;
            ++report.classified;
        }
    }
    return report;
}

namespace {

// Runs f, naming example k of the manifest in any error it throws.
template <class F>
auto for_example(const LabanDataset& dataset, std::size_t k, const std::string& source, F&& f) {
    try {
        return f();
    } catch (const Error& e) {
        const LabelledExample& x = dataset.examples[k];
        Location location = e.location();
        location.file = source;
        location.where = "example " + std::to_string(k + 1) + (x.take.empty() ? "" : " ('" + x.take + "')") +
                         (location.where.empty() ? "" : ", " + location.where);
        throw Error(location, e.message());
    }
}

// The action reading's two axes on the action examples' rows (each on the rows that label it).
ActionReading train_action_reading(const std::vector<double>& values, std::size_t features,
                                   const std::vector<int>& time, const std::vector<int>& weight,
                                   const LogisticParams& params, const std::string& source) {
    ActionReading r;
    r.examples = time.size();
    const auto axis = [&](const std::vector<int>& labels, const char* name) {
        const Examples rows = detail::labelled_rows(values, features, labels);
        try {
            return train_axis_logistic(rows.values, features, rows.labels, params);
        } catch (const Error& e) {
            throw Error(at(source, std::string("action reading, ") + name), e.message());
        }
    };
    r.time = axis(time, "Time");
    r.weight = axis(weight, "Weight");
    return r;
}

} // namespace

LabanModel train_laban_model(const LabanDataset& dataset, const std::string& source, const LabanTrainParams& params) {
    if ((params.feature_sets & kLogStatistics) &&
        (params.method == LabanMethod::hmm_drive || params.method == LabanMethod::hmm_element))
        throw Error(at(source, ""), std::string("'+log' adds the logarithms of the segment statistics, which ") +
                                        to_string(params.method) +
                                        " does not read (it models the per-sample signals); use nb or logistic");
    if (!params.action_names.empty() && params.method != LabanMethod::logistic)
        throw Error(at(source, ""), std::string("a per-action reading needs the logistic method, not ") +
                                        to_string(params.method));
    LabanModel model;
    model.method = params.method;
    model.feature_sets = params.feature_sets;
    nlohmann::json provenance;
    provenance["trained_by"] = "smd-laban train";
    provenance["dataset"] = params.dataset_name.empty() ? source : params.dataset_name;
    if (!params.note.empty()) provenance["note"] = params.note;
    if (params.method == LabanMethod::naive_bayes || params.method == LabanMethod::logistic) {
        DriveExamples data;
        data.feature_names = statistic_names(params.feature_sets);
        struct {
            std::vector<double> values;
            std::vector<int> time, weight;
            std::set<std::string> actions;
        } action_rows; // the examples of the named actions, for the action reading
        std::size_t unlabelled = 0;
        for (std::size_t k = 0; k < dataset.examples.size(); ++k) {
            const LabelledExample& x = dataset.examples[k];
            if (x.space == 0 && x.time == 0 && x.weight == 0) {
                ++unlabelled;
                continue;
            }
            const std::vector<double> stats = for_example(dataset, k, source, [&] {
                const ExampleTrack e = load_example(dataset, k, source);
                return segment_statistics(e.track, e.first, e.last, params.feature_sets);
            });
            data.values.insert(data.values.end(), stats.begin(), stats.end());
            data.space.push_back(x.space);
            data.time.push_back(x.time);
            data.weight.push_back(x.weight);
            if (params.action_names.count(x.shape) > 0 && (x.time != 0 || x.weight != 0)) {
                action_rows.values.insert(action_rows.values.end(), stats.begin(), stats.end());
                action_rows.time.push_back(x.time);
                action_rows.weight.push_back(x.weight);
                action_rows.actions.insert(x.shape);
            }
        }
        const auto labelled = [](const std::vector<int>& v) {
            return std::count_if(v.begin(), v.end(), [](int l) { return l != 0; });
        };
        for (const auto& [axis, labels] : {std::pair{"Space", &data.space}, std::pair{"Time", &data.time},
                                           std::pair{"Weight", &data.weight}})
            if (labelled(*labels) == 0)
                throw Error(at(source, ""), std::string(params.method == LabanMethod::logistic ? "logistic regression"
                                                                                           : "naive Bayes") +
                                                " needs examples with " + axis +
                                                " labelled; none has (each axis trains on the examples that label it)");
        provenance["examples"] = data.space.size();
        provenance["examples_per_axis"] = {{"space", labelled(data.space)}, {"time", labelled(data.time)},
                                           {"weight", labelled(data.weight)}};
        provenance["examples_skipped_unlabelled"] = unlabelled;
        if (params.method == LabanMethod::logistic) {
            model.classifier = [&] {
                try {
                    return train_drive_logistic(data.feature_names, data.values, data.space, data.time, data.weight,
                                                params.logistic);
                } catch (const Error& e) {
                    throw Error(at(source, e.location().where), e.message());
                }
            }();
            provenance["c"] = params.logistic.c;
            if (!params.action_names.empty()) {
                if (action_rows.actions.empty())
                    throw Error(at(source, ""), "an action reading was asked for, but no example's shape names one of "
                                                "the " + std::to_string(params.action_names.size()) +
                                                " actions (the examples of an action carry its name as their shape)");
                model.action_reading = train_action_reading(action_rows.values, data.feature_names.size(),
                                                            action_rows.time, action_rows.weight, params.logistic,
                                                            source);
                model.action_reading->actions = action_rows.actions;
                provenance["action_reading"] = {{"examples", model.action_reading->examples},
                                                {"actions", action_rows.actions.size()}};
            }
            model.provenance_json = provenance.dump();
            model.validate();
            return model;
        }
        const DriveNaiveBayes nb = [&] {
            try {
                return train_drive_naive_bayes(data, params.naive_bayes);
            } catch (const Error& e) {
                throw Error(at(source, e.location().where), e.message());
            }
        }();
        provenance["folds"] = params.naive_bayes.folds;
        provenance["seed"] = params.naive_bayes.seed;
        nlohmann::json kept;
        kept["space"] = kept_feature_names(nb.space, nb.feature_names);
        kept["time"] = kept_feature_names(nb.time, nb.feature_names);
        kept["weight"] = kept_feature_names(nb.weight, nb.feature_names);
        provenance["kept_features"] = kept;
        model.classifier = nb;
    } else {
        HmmClassifierParams hp = params.hmm;
        hp.method = params.method == LabanMethod::hmm_drive ? HmmMethod::drive : HmmMethod::element;
        hp.feature_sets = params.feature_sets;
        const std::vector<LabelledCurve> curves = load_labelled_curves(dataset, source, params.feature_sets);
        model.classifier = [&] {
            try {
                return train_hmm_classifier(curves, hp);
            } catch (const Error& e) {
                throw Error(at(source, e.location().where), e.message());
            }
        }();
        provenance["examples"] = curves.size();
        provenance["states"] = hp.states;
        provenance["variants"] = hp.augment.variants;
        provenance["keep_fraction"] = hp.augment.keep_fraction;
        provenance["frames"] = hp.augment.frames;
        provenance["seed"] = hp.seed;
        provenance["max_iterations"] = hp.max_iterations;
        provenance["tolerance"] = hp.tolerance;
        provenance["min_var"] = hp.min_var;
    }
    model.provenance_json = provenance.dump();
    model.validate();
    return model;
}

LabanModel adapt_laban_model(const LabanModel& model, std::span<const ExampleTrack> neutral,
                             std::span<const ExampleTrack> labelled, std::span<const EffortLabel> labels,
                             AdaptReport* report, const AdaptParams& params) {
    const auto* original = std::get_if<DriveLogistic>(&model.classifier);
    if (!original)
        throw Error(std::string("adapting a model to a performer needs a logistic model (smd-laban train --method "
                                "logistic); this one is ") +
                    to_string(model.method));
    if (labels.size() != labelled.size()) throw Error("adapt: one label per labelled example");
    if (neutral.empty() && labelled.empty()) throw Error("adapt: no neutral and no labelled example to adapt to");
    LabanModel out = model;
    DriveLogistic& lr = std::get<DriveLogistic>(out.classifier);
    AdaptReport r;
    r.neutral = neutral.size();
    r.labelled = labelled.size();
    AxisLogistic* axes[] = {&lr.space, &lr.time, &lr.weight};
    double EffortMargins::*fields[] = {&EffortMargins::space, &EffortMargins::time, &EffortMargins::weight};
    int EffortLabel::*label_fields[] = {&EffortLabel::space, &EffortLabel::time, &EffortLabel::weight};
    const auto statistics = [&](std::span<const ExampleTrack> examples) {
        std::vector<std::vector<double>> x;
        x.reserve(examples.size());
        for (const ExampleTrack& e : examples)
            x.push_back(segment_statistics(e.track, e.first, e.last, model.feature_sets));
        return x;
    };
    if (!neutral.empty()) {
        const std::vector<std::vector<double>> x = statistics(neutral);
        for (std::size_t a = 0; a < 3; ++a) {
            double mean = 0.0;
            for (const std::vector<double>& row : x)
                mean += log_odds(*axes[a], row);
            mean /= double(neutral.size());
            axes[a]->bias -= mean;
            r.shift.*fields[a] = -mean;
        }
    }
    if (!labelled.empty()) {
        const std::vector<std::vector<double>> x = statistics(labelled);
        const std::size_t features = x.front().size();
        for (std::size_t a = 0; a < 3; ++a) {
            std::vector<double> rows;
            std::vector<int> y;
            for (std::size_t k = 0; k < labelled.size(); ++k)
                if (const int l = labels[k].*label_fields[a]; l != 0) {
                    rows.insert(rows.end(), x[k].begin(), x[k].end());
                    y.push_back(l);
                }
            if (y.empty()) continue;
            const bool both = std::find(y.begin(), y.end(), 1) != y.end() && std::find(y.begin(), y.end(), -1) != y.end();
            if (both && params.labelled == AdaptParams::Labelled::map) {
                *axes[a] = adapt_axis_logistic(*axes[a], rows, features, y, {params.prior_c, 100});
                ++r.refitted;
                continue;
            }
            std::vector<double> m; // the margins, for a shift or Platt scaling
            m.reserve(y.size());
            for (std::size_t i = 0; i < y.size(); ++i)
                m.push_back(log_odds(*axes[a], std::span<const double>(rows.data() + i * features, features)));
            if (!both) {
                double mean = 0.0;
                for (const double v : m)
                    mean += v;
                mean /= double(m.size());
                const double shift = double(y.front()) - mean;
                axes[a]->bias += shift;
                r.shift.*fields[a] += shift;
                continue;
            }
            // m' = a m + b, fitted on the raw margins (one feature; its standardization folded back).
            const AxisLogistic platt = train_axis_logistic(m, 1, y, {1.0, 100});
            const double gain = platt.weights[0] / platt.scale[0];
            const double offset = platt.bias - gain * platt.mean[0];
            for (double& w : axes[a]->weights)
                w *= gain;
            axes[a]->bias = gain * axes[a]->bias + offset;
            r.gain.*fields[a] = gain;
            r.shift.*fields[a] = gain * r.shift.*fields[a] + offset;
        }
    }
    nlohmann::json provenance = out.provenance_json.empty() ? nlohmann::json::object()
                                                           : nlohmann::json::parse(out.provenance_json);
    provenance["adapted"] = {{"neutral_examples", r.neutral},
                             {"labelled_examples", r.labelled},
                             {"labelled_method", params.labelled == AdaptParams::Labelled::map ? "map" : "platt"},
                             {"refitted_axes", r.refitted},
                             {"intercept_shift", {r.shift.space, r.shift.time, r.shift.weight}},
                             {"gain", {r.gain.space, r.gain.time, r.gain.weight}}};
    out.provenance_json = provenance.dump();
    out.validate();
    if (report) *report = r;
    return out;
}

LabanEvaluation evaluate_laban_model(const LabanModel& model, const LabanDataset& dataset, const std::string& source,
                                     bool per_action) {
    LabanEvaluation out;
    for (std::size_t k = 0; k < dataset.examples.size(); ++k) {
        const LabelledExample& x = dataset.examples[k];
        const Effort e = for_example(dataset, k, source, [&] {
            const ExampleTrack ex = load_example(dataset, k, source);
            return classify_segment(model, ex.track, ex.first, ex.last, per_action ? x.shape : std::string());
        });
        out.truths.push_back({x.space, x.time, x.weight});
        auto sign = [](const std::optional<double>& v) { return !v ? 0 : (*v > 0.0 ? 1 : (*v < 0.0 ? -1 : 0)); };
        out.predictions.push_back({sign(e.space), sign(e.time), sign(e.weight)});
    }
    out.evaluation = evaluate(out.truths, out.predictions);
    return out;
}

LabanModel parse_laban_model(std::string_view text, const std::string& source) {
    const detail::LocatedJson ctx(text, source);
    const nlohmann::json& j = ctx.root();
    if (!j.is_object()) ctx.fail_at(j, "", "a Laban model is a JSON object");
    const nlohmann::json& format = member(j, "format", ctx);
    if (!format.is_string() || format.get_ref<const std::string&>() != kFormat)
        ctx.fail_at(format, "format",
                    std::string("expected \"") + kFormat + "\" (a Laban model file)" +
                        (format.is_string() ? ", got \"" + format.get<std::string>() + "\"" : ""));
    LabanModel m;
    const nlohmann::json& method = member(j, "method", ctx);
    if (!method.is_string())
        ctx.fail_at(method, "method", "expected \"nb\", \"hmm-drive\", \"hmm-element\" or \"logistic\"");
    try {
        m.method = parse_laban_method(method.get_ref<const std::string&>());
    } catch (const Error& e) {
        ctx.fail_at(method, "method", e.message());
    }
    const nlohmann::json& features = member(j, "features", ctx);
    if (!features.is_string()) ctx.fail_at(features, "features", "expected a feature-set name");
    try {
        m.feature_sets = parse_feature_sets(features.get_ref<const std::string&>());
    } catch (const Error& e) {
        ctx.fail_at(features, "features", e.message());
    }
    const nlohmann::json& classifier = member(j, "classifier", ctx);
    if (m.method == LabanMethod::logistic)
        m.classifier = drive_logistic_from_json(classifier, ctx);
    else if (m.method == LabanMethod::naive_bayes)
        m.classifier = drive_nb_from_json(classifier, ctx);
    else
        m.classifier = hmm_classifier_from_json(classifier, ctx);
    if (const nlohmann::json* r = detail::find(j, "action_reading")) {
        if (!r->is_object()) ctx.fail_at(*r, "action_reading", "expected an object");
        if (m.method != LabanMethod::logistic)
            ctx.fail_at(*r, "action_reading", std::string("an action reading needs a logistic model; this one is ") +
                                                  to_string(m.method));
        ActionReading reading;
        const nlohmann::json& names = member(*r, "actions", ctx);
        if (!names.is_array() || names.empty())
            ctx.fail_at(names, "action_reading.actions", "expected a non-empty array of action names");
        for (std::size_t k = 0; k < names.size(); ++k) {
            if (!names[k].is_string() || names[k].get_ref<const std::string&>().empty())
                ctx.fail_at(names[k], "action_reading.actions[" + std::to_string(k) + "]", "expected an action name");
            reading.actions.insert(names[k].get<std::string>());
        }
        const nlohmann::json& examples = member(*r, "examples", ctx);
        if (!examples.is_number_unsigned())
            ctx.fail_at(examples, "action_reading.examples", "expected a count of training examples");
        reading.examples = examples.get<std::size_t>();
        const std::size_t count = statistic_names(m.feature_sets).size();
        reading.time = axis_logistic_from_json(member(*r, "time", ctx), count, ctx, "action_reading.time");
        reading.weight = axis_logistic_from_json(member(*r, "weight", ctx), count, ctx, "action_reading.weight");
        m.action_reading = std::move(reading);
    }
    if (const nlohmann::json* p = detail::find(j, "provenance")) {
        if (!p->is_object()) ctx.fail_at(*p, "provenance", "expected an object");
        m.provenance_json = p->dump();
    }
    try {
        m.validate();
    } catch (const Error& e) {
        ctx.fail_at(classifier, "classifier", e.message());
    }
    return m;
}

LabanModel read_laban_model(const std::string& path) { return parse_laban_model(read_text(path), display_name(path)); }

std::string format_laban_model(const LabanModel& model) {
    model.validate();
    nlohmann::json j;
    j["format"] = kFormat;
    j["method"] = to_string(model.method);
    j["features"] = format_feature_sets(model.feature_sets);
    if (const auto* lr = std::get_if<DriveLogistic>(&model.classifier))
        j["classifier"] = to_json(*lr);
    else if (const auto* nb = std::get_if<DriveNaiveBayes>(&model.classifier))
        j["classifier"] = to_json(*nb);
    else
        j["classifier"] = to_json(std::get<HmmClassifier>(model.classifier));
    if (model.action_reading)
        j["action_reading"] = {{"actions", model.action_reading->actions},
                               {"examples", model.action_reading->examples},
                               {"time", to_json(model.action_reading->time)},
                               {"weight", to_json(model.action_reading->weight)}};
    if (!model.provenance_json.empty()) j["provenance"] = provenance_value(model.provenance_json);
    return j.dump(1) + "\n";
}

void write_laban_model(const LabanModel& model, const std::string& path) {
    write_text_atomic(path, format_laban_model(model));
}

} // namespace smd::laban
