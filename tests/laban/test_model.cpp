// Laban model files (smd-laban/1) and classification with them: both kinds of classifier survive a
// write → read round trip with identical results, an action list gets its efforts (Idle and unknown
// segments skipped), and bad files and inputs are located errors.
#include "test_support.hpp"

#include <smd/error.hpp>
#include <smd/laban/effort_synth.hpp>
#include <smd/laban/model.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <string>

using namespace smd;
using namespace smd::laban;

namespace {

// A small labelled set from the generator: 2 performers × 8 Drives × 2 shapes × 2 repetitions.
const std::vector<Gesture>& gestures() {
    static const std::vector<Gesture> all = [] {
        std::vector<Gesture> out;
        for (std::size_t p = 0; p < 2; ++p) {
            const Performer performer = make_performer(p, 11);
            for (const Drive& d : all_drives())
                for (GestureShape shape : {GestureShape::line, GestureShape::circle})
                    for (std::uint64_t k = 0; k < 2; ++k)
                        out.push_back(render_gesture(performer, shape, to_effort(d),
                                                     1000 * p + 100 * static_cast<std::uint64_t>(shape) + k));
        }
        return out;
    }();
    return all;
}

LabanModel naive_bayes_model(unsigned sets) {
    DriveExamples data;
    data.feature_names = statistic_names(sets);
    for (const Gesture& g : gestures()) {
        const auto stats = segment_statistics(g.track, g.first, g.last, sets);
        data.values.insert(data.values.end(), stats.begin(), stats.end());
        data.space.push_back(static_cast<int>(*g.effort.space));
        data.time.push_back(static_cast<int>(*g.effort.time));
        data.weight.push_back(static_cast<int>(*g.effort.weight));
    }
    LabanModel m;
    m.method = LabanMethod::naive_bayes;
    m.feature_sets = sets;
    m.classifier = train_drive_naive_bayes(data);
    m.provenance_json = R"({"dataset":"test","examples":64})";
    return m;
}

// A logistic model of the gestures; with `half_space`, every other row leaves Space unlabelled.
LabanModel logistic_model(unsigned sets, bool half_space) {
    std::vector<double> values;
    std::vector<int> space, time, weight;
    for (const Gesture& g : gestures()) {
        const auto stats = segment_statistics(g.track, g.first, g.last, sets);
        values.insert(values.end(), stats.begin(), stats.end());
        space.push_back(half_space && space.size() % 2 == 0 ? 0 : static_cast<int>(*g.effort.space));
        time.push_back(static_cast<int>(*g.effort.time));
        weight.push_back(static_cast<int>(*g.effort.weight));
    }
    LabanModel m;
    m.method = LabanMethod::logistic;
    m.feature_sets = sets;
    m.classifier = train_drive_logistic(statistic_names(sets), values, space, time, weight);
    return m;
}

LabanModel hmm_model(HmmMethod method) {
    std::vector<LabelledCurve> curves;
    for (const Gesture& g : gestures()) {
        LabelledCurve c;
        c.name = gesture_stem(g);
        c.curve = track_curve(g.track, g.first, g.last, kEuclidean | kEquiAffine);
        c.effort = {static_cast<int>(*g.effort.space), static_cast<int>(*g.effort.time),
                    static_cast<int>(*g.effort.weight)};
        curves.push_back(std::move(c));
    }
    HmmClassifierParams params;
    params.method = method;
    params.feature_sets = kEuclidean | kEquiAffine;
    params.augment.variants = 2;
    params.augment.frames = 64;
    params.max_iterations = 3;
    LabanModel m;
    m.method = method == HmmMethod::drive ? LabanMethod::hmm_drive : LabanMethod::hmm_element;
    m.feature_sets = params.feature_sets;
    m.classifier = train_hmm_classifier(curves, params);
    return m;
}

void check_round_trip(const LabanModel& model) {
    const std::string text = format_laban_model(model);
    const LabanModel back = parse_laban_model(text, "model.laban.json");
    CHECK(format_laban_model(back) == text);
    CHECK(back.method == model.method);
    CHECK(back.feature_sets == model.feature_sets);
    for (std::size_t i = 0; i < gestures().size(); i += 5) {
        const Gesture& g = gestures()[i];
        CHECK(classify_segment(back, g.track, g.first, g.last) == classify_segment(model, g.track, g.first, g.last));
    }
}

double time_accuracy(const LabanModel& model) {
    std::size_t right = 0;
    for (const Gesture& g : gestures())
        right += classify_segment(model, g.track, g.first, g.last).time == g.effort.time;
    return static_cast<double>(right) / static_cast<double>(gestures().size());
}

} // namespace

TEST_CASE("the statistics of a feature set are the named columns of the 50", "[laban-model]") {
    const Gesture& g = gestures().front();
    const auto all = segment_statistics(g.track, g.first, g.last);
    const auto names = laban::statistic_names(kEquiAffine);
    REQUIRE(names.size() == 8);
    CHECK(names.front() == "equi_affine_speed_mean");
    const auto part = segment_statistics(g.track, g.first, g.last, kEquiAffine);
    const auto& all_names = laban::statistic_names();
    for (std::size_t i = 0; i < names.size(); ++i) {
        const auto at = std::find(all_names.begin(), all_names.end(), names[i]) - all_names.begin();
        CHECK(part[i] == all[static_cast<std::size_t>(at)]);
    }
    CHECK(segment_statistics(g.track, g.first, g.last, kAllFeatures) == all);
}

TEST_CASE("a naive Bayes model file round-trips and classifies", "[laban-model]") {
    const LabanModel model = naive_bayes_model(kAllFeatures);
    check_round_trip(model);
    CHECK_THAT(format_laban_model(model), Catch::Contains("\"provenance\"") && Catch::Contains("\"method\": \"nb\""));
    // The generator's Time is what §4.3 says it is (duration and an initial jerk impulse): even on
    // its training data, a model that ignored it would be at chance.
    CHECK(time_accuracy(model) >= 0.9);
}

TEST_CASE("a logistic model file round-trips and classifies; its errors are located", "[laban-model][logistic]") {
    // Space left unlabelled on half the rows: that axis trains on the others.
    const unsigned sets = kAllFeatures | kPerSize;
    const LabanModel model = logistic_model(sets, true);
    CHECK(std::get<DriveLogistic>(model.classifier).space.rows == gestures().size() / 2);
    CHECK(std::get<DriveLogistic>(model.classifier).time.rows == gestures().size());
    check_round_trip(model);
    CHECK_THAT(format_laban_model(model), Catch::Contains("\"method\": \"logistic\"") &&
                                              Catch::Contains("\"features\": \"euclidean+equi-affine+moving-frame+per-size\""));
    CHECK(time_accuracy(model) >= 0.9);
    // The margins are the axes' log-odds; their signs are the classification.
    const Gesture& g = gestures()[5];
    const EffortMargins m = effort_margins(model, g.track, g.first, g.last);
    const Effort e = classify_segment(model, g.track, g.first, g.last);
    CHECK((m.time >= 0.0 ? 1.0 : -1.0) == *e.time);
    CHECK((m.weight >= 0.0 ? 1.0 : -1.0) == *e.weight);
    // A damaged file names the member.
    std::string text = format_laban_model(model);
    const auto at = text.find("\"bias\"");
    REQUIRE(at != std::string::npos);
    text.replace(at, 6, "\"bais\"");
    CHECK_THAT(test::error_of([&] { (void)parse_laban_model(text, "lr.laban.json"); }),
               Catch::Contains("lr.laban.json: line ") && Catch::Contains("space.bias: missing member"));
}

TEST_CASE("adapting a logistic model to a performer: the neutral on the boundary, margins recalibrated",
          "[laban-model][logistic]") {
    const LabanModel model = logistic_model(kAllFeatures, false);
    const auto example = [](const Gesture& g) { return ExampleTrack{g.track, g.first, g.last}; };
    // "Neutral": three gestures of one performer; afterwards their mean margin is 0 on every axis.
    std::vector<ExampleTrack> neutral;
    for (std::size_t k = 0; k < 3; ++k)
        neutral.push_back(example(gestures()[k * 7]));
    AdaptReport report;
    const LabanModel moved = adapt_laban_model(model, neutral, {}, {}, &report);
    CHECK(report.neutral == 3);
    EffortMargins mean;
    for (const ExampleTrack& e : neutral) {
        const EffortMargins m = effort_margins(moved, e.track, e.first, e.last);
        mean.time += m.time / 3.0;
        mean.weight += m.weight / 3.0;
        const EffortMargins before = effort_margins(model, e.track, e.first, e.last);
        CHECK(m.time - before.time == Approx(report.shift.time).margin(1e-9));
    }
    CHECK(std::abs(mean.time) < 1e-9);
    CHECK(std::abs(mean.weight) < 1e-9);
    CHECK_THAT(moved.provenance_json, Catch::Contains("\"adapted\""));
    // Labelled: each margin becomes a·m + b with a > 0 (the order of the examples is kept).
    std::vector<ExampleTrack> labelled;
    std::vector<EffortLabel> labels;
    for (std::size_t k = 0; k < 12; ++k) {
        const Gesture& g = gestures()[k * 5 + 1];
        labelled.push_back(example(g));
        labels.push_back({0, static_cast<int>(*g.effort.time), static_cast<int>(*g.effort.weight)});
    }
    AdaptParams platt_params;
    platt_params.labelled = AdaptParams::Labelled::platt;
    const LabanModel platt = adapt_laban_model(model, {}, labelled, labels, &report, platt_params);
    CHECK(report.gain.time > 0.0);
    CHECK(report.gain.space == 1.0); // no Space label: unchanged
    for (std::size_t k = 0; k < gestures().size(); k += 9) {
        const Gesture& g = gestures()[k];
        const EffortMargins a = effort_margins(model, g.track, g.first, g.last);
        const EffortMargins b = effort_margins(platt, g.track, g.first, g.last);
        CHECK(b.time == Approx(report.gain.time * a.time + report.shift.time).margin(1e-7));
        CHECK(b.space == Approx(a.space).margin(1e-12));
    }
    // Labelled, map (the default): Time and Weight refitted with the model as their prior, Space
    // (unlabelled) untouched; the refit is the optimum of its objective (gradient 0, computed here).
    AdaptReport map_report;
    AdaptParams map_params;
    map_params.prior_c = 0.5;
    const LabanModel map = adapt_laban_model(model, {}, labelled, labels, &map_report, map_params);
    CHECK(map_report.refitted == 2);
    CHECK_THAT(map.provenance_json, Catch::Contains("\"labelled_method\":\"map\""));
    const auto& before = std::get<DriveLogistic>(model.classifier);
    const auto& after = std::get<DriveLogistic>(map.classifier);
    CHECK(after.space.weights == before.space.weights);
    CHECK(after.time.mean == before.time.mean); // the prior's standardization is kept
    CHECK(after.time.weights != before.time.weights);
    const std::size_t features = before.time.weights.size();
    std::vector<double> gradient(features + 1, 0.0);
    for (std::size_t f = 0; f < features; ++f)
        gradient[f] = after.time.weights[f] - before.time.weights[f];
    for (std::size_t k = 0; k < labelled.size(); ++k) {
        const std::vector<double> x = segment_statistics(labelled[k].track, labelled[k].first, labelled[k].last,
                                                         model.feature_sets);
        const double y = labels[k].time, m = log_odds(after.time, x);
        const double p = 1.0 / (1.0 + std::exp(y * m));
        for (std::size_t f = 0; f < features; ++f)
            gradient[f] -= 0.5 * y * p * (x[f] - after.time.mean[f]) / after.time.scale[f];
        gradient[features] -= 0.5 * y * p;
    }
    CHECK(*std::max_element(gradient.begin(), gradient.end(), [](double a, double b) {
        return std::abs(a) < std::abs(b);
    }) == Approx(0.0).margin(1e-6));
    // A vanishing C keeps the prior; the refit reads its own examples at least as well as the prior.
    map_params.prior_c = 1e-9;
    const LabanModel kept = adapt_laban_model(model, {}, labelled, labels, nullptr, map_params);
    for (std::size_t f = 0; f < features; ++f)
        CHECK(std::get<DriveLogistic>(kept.classifier).time.weights[f] ==
              Approx(before.time.weights[f]).margin(1e-6));
    std::size_t right_before = 0, right_after = 0;
    for (std::size_t k = 0; k < labelled.size(); ++k) {
        right_before += *classify_segment(model, labelled[k].track, labelled[k].first, labelled[k].last).time ==
                        labels[k].time;
        right_after += *classify_segment(map, labelled[k].track, labelled[k].first, labelled[k].last).time ==
                       labels[k].time;
    }
    CHECK(right_after >= right_before);
    // Only logistic models adapt.
    CHECK(test::error_of([&] { (void)adapt_laban_model(naive_bayes_model(kEuclidean), neutral, {}, {}); }) ==
          "adapting a model to a performer needs a logistic model (smd-laban train --method logistic); this one is nb");
    CHECK(test::error_of([&] { (void)adapt_laban_model(model, {}, {}, {}); }) ==
          "adapt: no neutral and no labelled example to adapt to");
}

TEST_CASE("HMM model files round-trip and classify", "[laban-model]") {
    for (HmmMethod method : {HmmMethod::drive, HmmMethod::element}) {
        const LabanModel model = hmm_model(method);
        check_round_trip(model);
        CHECK(time_accuracy(model) >= 0.8);
    }
}

TEST_CASE("the per-action reading: each Factor's margin against the action performed neutrally", "[laban-model]") {
    const LabanModel model = naive_bayes_model(kEuclidean | kEquiAffine);
    // Two gestures of opposite Time: each read against the other.
    const Gesture* sudden = nullptr;
    const Gesture* sustained = nullptr;
    for (const Gesture& g : gestures()) {
        if (*g.effort.time > 0 && !sudden) sudden = &g;
        if (*g.effort.time < 0 && !sustained) sustained = &g;
    }
    REQUIRE(sudden);
    REQUIRE(sustained);
    // Each gesture cut out of its take (features near a segment's ends read its neighbours).
    const auto cut = [](const Gesture& g) {
        Track t = g.track;
        t.samples.assign(g.track.samples.begin() + std::ptrdiff_t(g.first),
                         g.track.samples.begin() + std::ptrdiff_t(g.last) + 1);
        return t;
    };
    const Track performed = cut(*sudden), reference = cut(*sustained);
    Take take;
    take.tracks.push_back(performed);
    ActionList list;
    TrackActions ta;
    ta.id = performed.id;
    ta.actions.push_back({"Punch", 0, performed.size() - 1, 0.0, 0.0, MatchKind::exact, 0, std::nullopt, ""});
    list.tracks.push_back(ta);
    const EffortMargins here = effort_margins(model, performed, 0, performed.size() - 1);
    const EffortMargins base = effort_margins(model, reference, 0, reference.size() - 1);
    ClassifyOptions options;
    std::size_t asked = 0;
    options.neutral = [&](const ActionSegment& s, const Track& t) -> std::optional<Track> {
        ++asked;
        CHECK(s.action == "Punch");
        CHECK(t.id == performed.id);
        return reference;
    };
    ActionList relative = list;
    const ClassifyReport report = classify_actions(model, take, relative, options);
    CHECK(asked == 1);
    CHECK(report.relative == 1);
    REQUIRE(relative.tracks[0].actions[0].effort);
    CHECK(*relative.tracks[0].actions[0].effort->time == (here.time - base.time >= 0.0 ? 1.0 : -1.0));
    CHECK(*relative.tracks[0].actions[0].effort->weight == (here.weight - base.weight >= 0.0 ? 1.0 : -1.0));
    // Against itself every Factor reads its positive Element (a margin of 0).
    options.neutral = [&](const ActionSegment&, const Track&) -> std::optional<Track> { return performed; };
    ActionList itself = list;
    classify_actions(model, take, itself, options);
    CHECK(*itself.tracks[0].actions[0].effort->time == 1.0);
    CHECK(*itself.tracks[0].actions[0].effort->weight == 1.0);
    // No neutral performance: the model alone.
    options.neutral = [](const ActionSegment&, const Track&) -> std::optional<Track> { return std::nullopt; };
    ActionList alone = list;
    CHECK(classify_actions(model, take, alone, options).relative == 0);
    Effort expected = classify_segment(model, performed, 0, performed.size() - 1);
    expected.space.reset();
    CHECK(*alone.tracks[0].actions[0].effort == expected);
    // The margins' signs are naive Bayes's own decisions.
    CHECK((here.time >= 0.0 ? 1.0 : -1.0) == *classify_segment(model, performed, 0, performed.size() - 1).time);
}

TEST_CASE("the action reading: its axes' log-odds are added on segments of its actions, and only there",
          "[laban-model][logistic]") {
    const unsigned sets = kEuclidean | kEquiAffine;
    LabanModel model = logistic_model(sets, false);
    // An action reading trained on the line gestures as if they were Stomps, with Weight the other
    // way round: where it applies, it must be seen.
    std::vector<double> values;
    std::vector<int> time, weight;
    for (const Gesture& g : gestures()) {
        if (g.shape != GestureShape::line) continue;
        const auto stats = segment_statistics(g.track, g.first, g.last, sets);
        values.insert(values.end(), stats.begin(), stats.end());
        time.push_back(static_cast<int>(*g.effort.time));
        weight.push_back(-static_cast<int>(*g.effort.weight));
    }
    ActionReading reading;
    reading.actions = {"Stomp"};
    reading.examples = time.size();
    reading.time = train_axis_logistic(values, statistic_names(sets).size(), time, {1.0, 100});
    reading.weight = train_axis_logistic(values, statistic_names(sets).size(), weight, {1.0, 100});
    model.action_reading = reading;
    model.validate();

    const Gesture& g = *std::find_if(gestures().begin(), gestures().end(),
                                     [](const Gesture& h) { return h.shape == GestureShape::line; });
    const std::vector<double> x = segment_statistics(g.track, g.first, g.last, sets);
    const EffortMargins general = effort_margins(model, g.track, g.first, g.last);
    const EffortMargins stomp = effort_margins(model, g.track, g.first, g.last, "Stomp");
    const EffortMargins walk = effort_margins(model, g.track, g.first, g.last, "Walk");
    CHECK(stomp.space == general.space);
    CHECK(stomp.time == Approx(general.time + log_odds(reading.time, x)).epsilon(1e-12));
    CHECK(stomp.weight == Approx(general.weight + log_odds(reading.weight, x)).epsilon(1e-12));
    CHECK(walk.time == general.time); // an action it does not know: the general reading
    CHECK(walk.weight == general.weight);
    const Effort read = classify_segment(model, g.track, g.first, g.last, "Stomp");
    CHECK(*read.time == (stomp.time >= 0.0 ? 1.0 : -1.0));
    CHECK(*read.weight == (stomp.weight >= 0.0 ? 1.0 : -1.0));
    CHECK(classify_segment(model, g.track, g.first, g.last, "Walk") == classify_segment(model, g.track, g.first, g.last));
    // The flipped Weight dominates on a Stomp: over the line gestures it reads the other way more
    // often than not, where the general reading is right more often than not.
    std::size_t agree_general = 0, agree_stomp = 0, lines = 0;
    for (const Gesture& h : gestures()) {
        if (h.shape != GestureShape::line) continue;
        ++lines;
        agree_general += *classify_segment(model, h.track, h.first, h.last).weight == *h.effort.weight;
        agree_stomp += *classify_segment(model, h.track, h.first, h.last, "Stomp").weight == *h.effort.weight;
    }
    CHECK(agree_general > lines / 2);
    CHECK(agree_stomp < lines / 2);

    // An action list: the Stomp segment is read with it, unless per_action is off.
    Take take;
    take.tracks.push_back(g.track);
    ActionList list;
    TrackActions ta;
    ta.id = g.track.id;
    ta.actions.push_back({"Stomp", g.first, g.last, 0.0, 0.0, MatchKind::exact, 0, std::nullopt, ""});
    list.tracks.push_back(ta);
    ActionList with = list, without = list;
    CHECK(classify_actions(model, take, with).per_action == 1);
    CHECK(*with.tracks[0].actions[0].effort->weight == *read.weight);
    ClassifyOptions off;
    off.per_action = false;
    CHECK(classify_actions(model, take, without, off).per_action == 0);
    CHECK(*without.tracks[0].actions[0].effort->weight == *classify_segment(model, g.track, g.first, g.last).weight);

    // The file keeps it bit for bit.
    const std::string text = format_laban_model(model);
    const LabanModel back = parse_laban_model(text, "m.laban.json");
    REQUIRE(back.action_reading);
    CHECK(back.action_reading->actions == reading.actions);
    CHECK(back.action_reading->examples == reading.examples);
    CHECK(back.action_reading->weight.weights == reading.weight.weights);
    CHECK(format_laban_model(back) == text);
    const EffortMargins again = effort_margins(back, g.track, g.first, g.last, "Stomp");
    CHECK(again.weight == stomp.weight);

    // Only on logistic models, and naming an action.
    LabanModel nb = naive_bayes_model(sets);
    nb.action_reading = reading;
    CHECK(test::error_of([&] { nb.validate(); }) ==
          "Laban model: an action reading needs a logistic model; this one is nb");
    LabanTrainParams nb_params;
    nb_params.method = LabanMethod::naive_bayes;
    nb_params.action_names = {"Stomp"};
    CHECK(test::error_of([&] { (void)train_laban_model({}, "d.json", nb_params); }) ==
          "d.json: a per-action reading needs the logistic method, not nb");
    LabanModel empty = model;
    empty.action_reading->actions.clear();
    CHECK(test::error_of([&] { empty.validate(); }) == "Laban model: the action reading names no action");
    std::string bad = text;
    bad.replace(bad.find("\"Stomp\""), 7, "3");
    CHECK_THAT(test::error_of([&] { parse_laban_model(bad, "m.laban.json"); }),
               Catch::Contains("m.laban.json: line") && Catch::Contains("action_reading.actions[0]: expected an action name"));
}

TEST_CASE("an action list gets an effort on every segment but Idle and unknown ones", "[laban-model]") {
    const LabanModel model = naive_bayes_model(kEuclidean | kEquiAffine);
    const Gesture& g = gestures()[3];
    Take take;
    take.tracks.push_back(g.track);
    ActionList list;
    TrackActions ta;
    ta.id = g.track.id;
    ta.actions.push_back({"Idle", 0, g.first, 0.0, 0.0, MatchKind::exact, 0, std::nullopt, ""});
    ta.actions.push_back({"Punch", g.first, g.last, 0.0, 0.0, MatchKind::exact, 0, std::nullopt, ""});
    ta.actions.push_back({"?", g.last, g.track.size() - 1, 0.0, 0.0, MatchKind::unknown, 0, std::nullopt, ""});
    list.tracks.push_back(ta);
    const ClassifyReport report = classify_actions(model, take, list);
    CHECK(report.classified == 1);
    CHECK(report.skipped == 2);
    CHECK_FALSE(list.tracks[0].actions[0].effort);
    REQUIRE(list.tracks[0].actions[1].effort);
    Effort expected = classify_segment(model, g.track, g.first, g.last);
    REQUIRE(expected.space);
    expected.space.reset(); // §4.4.3: not read from action segments unless asked
    CHECK(*list.tracks[0].actions[1].effort == expected);
    CHECK_FALSE(list.tracks[0].actions[2].effort);
    ClassifyOptions with_space;
    with_space.space = true;
    ActionList spaced = list;
    classify_actions(model, take, spaced, with_space);
    CHECK(*spaced.tracks[0].actions[1].effort == classify_segment(model, g.track, g.first, g.last));

    ActionList missing = list;
    missing.tracks[0].id = "nobody";
    CHECK_THAT(test::error_of([&] { classify_actions(model, take, missing); }),
               Catch::Contains("track 'nobody'") && Catch::Contains("is not a track of the take"));
    ActionList outside = list;
    outside.tracks[0].actions[1].last = g.track.size() + 5;
    CHECK_THAT(test::error_of([&] { classify_actions(model, take, outside); }),
               Catch::Contains("segment 2 ('Punch')") && Catch::Contains("outside"));
}

TEST_CASE("bad Laban model files are located errors", "[laban-model]") {
    const std::string good = format_laban_model(naive_bayes_model(kEuclidean));
    auto replaced = [&](const std::string& from, const std::string& to) {
        std::string s = good;
        const std::size_t at = s.find(from);
        REQUIRE(at != std::string::npos);
        return s.replace(at, from.size(), to);
    };
    CHECK_THAT(test::error_of([&] { parse_laban_model(replaced("smd-laban/1", "smd-hmm/1"), "m.json"); }),
               Catch::Contains("m.json") && Catch::Contains("format") && Catch::Contains("smd-hmm/1"));
    CHECK_THAT(test::error_of([&] { parse_laban_model(replaced("\"method\": \"nb\"", "\"method\": \"svm\""), "m.json"); }),
               Catch::Contains("method") && Catch::Contains("'svm'"));
    CHECK_THAT(test::error_of([&] { parse_laban_model(replaced("\"method\": \"nb\"", "\"method\": \"hmm-drive\""), "m.json"); }),
               Catch::Contains("m.json"));
    CHECK_THAT(test::error_of([&] {
                   parse_laban_model(replaced("\"features\": \"euclidean\"", "\"features\": \"equi-affine\""), "m.json");
               }),
               Catch::Contains("classifier") && Catch::Contains("equi-affine"));
    CHECK_THAT(test::error_of([&] { parse_laban_model(good.substr(0, good.size() / 2), "m.json"); }),
               Catch::Contains("m.json: line") && Catch::Contains("syntax error"));
    CHECK_THAT(test::error_of([] { read_laban_model(test::data_path("laban/no-such.laban.json")); }),
               Catch::Contains("no-such.laban.json"));
}

namespace {

// Line and column (1-based) of byte `offset` of `text`.
std::pair<std::size_t, std::size_t> line_column(const std::string& text, std::size_t offset) {
    const std::size_t line_start = offset == 0 ? std::string::npos : text.rfind('\n', offset - 1);
    const auto lines = std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(offset), '\n');
    return {static_cast<std::size_t>(lines) + 1, line_start == std::string::npos ? offset + 1 : offset - line_start};
}

} // namespace

TEST_CASE("bad Laban model files are errors at their line and column", "[laban-model]") {
    const std::string good = format_laban_model(naive_bayes_model(kEuclidean));
    // `from` replaced by `to` at its first place after `after`; the offset of `to`.
    auto replaced = [&](const std::string& after, const std::string& from, const std::string& to, std::size_t& at) {
        std::string text = good;
        at = text.find(from, text.find(after));
        REQUIRE(at != std::string::npos);
        return text.replace(at, from.size(), to);
    };
    auto expect_at = [](const std::string& text, std::size_t offset, const std::string& ending) {
        const auto [line, column] = line_column(text, offset);
        try {
            parse_laban_model(text, "m.laban.json");
            FAIL("no error");
        } catch (const Error& e) {
            INFO(e.what());
            CHECK(e.location().file == "m.laban.json");
            CHECK(e.location().line == line);
            CHECK(e.location().column == column);
            CHECK_THAT(std::string(e.what()), Catch::StartsWith("m.laban.json: line " + std::to_string(line) +
                                                                ", column " + std::to_string(column) + ": ") &&
                                                  Catch::EndsWith(ending));
        }
    };
    std::size_t at = 0;
    // 1e999 is refused by the lexer where it is, not turned into a number that is not finite.
    std::string text = replaced("\"time\": {", "\"epsilon\": ", "\"epsilon\": 1e999,\n  \"x\": ", at);
    expect_at(text, at + 11, "non-finite number '1e999'");
    // A wrong type, at the value.
    text = replaced("", "\"method\": \"nb\"", "\"method\": 3", at);
    expect_at(text, at + 10, "method: expected \"nb\", \"hmm-drive\", \"hmm-element\" or \"logistic\"");
    text = replaced("\"weight\": {", "\"normalization\": ", "\"normalization\": \"none\", \"y\": ", at);
    expect_at(text, at + 17, "weight.normalization: expected an object");
    // Out of range: an integer class beyond int, a negative epsilon (validate(), located at it).
    text = replaced("\"space\": {", "\"classes\": [", "\"classes\": [10000000000, ", at);
    expect_at(text, at + 12, "space.model.classes[0]: integer 10000000000 is out of range");
    text = replaced("\"space\": {", "\"epsilon\": ", "\"epsilon\": -1, \"x\": ", at);
    expect_at(text, at + 11, "space.model.epsilon: is not a finite non-negative number");
    // Truncated: at the end of the text, inside an array and after an object's comma.
    text = good.substr(0, good.find("[\n", good.size() / 2) + 1);
    expect_at(text, text.size(), "syntax error: unexpected end of text inside an array");
    text = good.substr(0, good.find("\",\n", good.size() / 2) + 2);
    expect_at(text, text.size(), "syntax error: expected a member name in quotes");
    // Deep nesting: the reading layer's limit, at the first bracket beyond it; no stack overflow.
    expect_at(std::string(100000, '['), 128, "nesting deeper than 128 levels");
    text = replaced("", "\"provenance\": ", "\"provenance\": " + std::string(100000, '[') + " ", at);
    expect_at(text, at + 14 + 127, "nesting deeper than 128 levels");
}
