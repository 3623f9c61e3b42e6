// Baum–Welch speed (issue target): one iteration (e_step + m_step) on the thesis's augmented
// training set shape — 840 sequences × 512 frames × 16 features, 6 left-to-right states, diagonal
// covariances (§4.4.2) — in ms per iteration; and the forward log-likelihood of one 512-frame
// segment (classification cost per HMM). Data are sampled from a random left-to-right model.
// Classifying one action segment with the Drive method (§4.4.2: 8 HMMs of 6 states over all 25
// signals, 512 frames), target < 1 ms: from a resampled curve, and from a track segment (features,
// resampling, standardization and the 8 forward passes), with a classifier trained on rendered
// Effort gestures (the cost depends on the data: subnormal intermediates are slow). bench_hmm_ghmm.cpp
// compares Baum–Welch with GHMM.
#include <smd/laban/effort_synth.hpp>
#include <smd/laban/hmm.hpp>
#include <smd/laban/hmm_classifier.hpp>

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

namespace {

using namespace smd::laban;

constexpr std::size_t sequences = 840, frames = 512, features = 16, states = 6;

const std::vector<Sequence>& training_set() {
    static const std::vector<Sequence> data = [] {
        std::mt19937_64 rng(1);
        std::normal_distribution<double> z(0.0, 1.0);
        std::uniform_real_distribution<double> mean(-2.0, 2.0);
        std::vector<double> means(states * features);
        for (double& m : means)
            m = mean(rng);
        std::vector<Sequence> out;
        for (std::size_t k = 0; k < sequences; ++k) {
            Sequence s{frames, features, {}};
            s.values.reserve(frames * features);
            std::size_t state = 0;
            for (std::size_t t = 0; t < frames; ++t) {
                // Expected stay ≈ frames / states: leave with probability states / frames.
                if (state + 1 < states && std::uniform_real_distribution<double>(0, 1)(rng) < double(states) / frames)
                    ++state;
                for (std::size_t d = 0; d < features; ++d)
                    s.values.push_back(means[state * features + d] + z(rng));
            }
            out.push_back(std::move(s));
        }
        return out;
    }();
    return data;
}

void BM_BaumWelchIteration(benchmark::State& state) {
    const std::vector<Sequence>& data = training_set();
    const GaussianHmm init = initialize(data, states, Topology::left_right, {});
    GaussianHmm model = init;
    std::size_t scaled = 0, total = 0;
    for (auto _ : state) {
        const Statistics st = e_step(model, data);
        model = m_step(model, st, 1e-6);
        benchmark::DoNotOptimize(model.means.data());
        scaled += st.scaled_sequences;
        total += data.size();
    }
    // The share of sequences the scaled recursions served (the others took the log lattice).
    state.counters["scaled"] = total > 0 ? double(scaled) / double(total) : 0.0;
    const double frames_total = double(sequences * frames);
    state.counters["frames/s"] = benchmark::Counter(frames_total, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_BaumWelchIteration)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_ForwardOneSegment(benchmark::State& state) {
    const std::vector<Sequence>& data = training_set();
    const GaussianHmm model = initialize(data, states, Topology::left_right, {});
    for (auto _ : state)
        benchmark::DoNotOptimize(log_likelihood(model, data[0]));
}
BENCHMARK(BM_ForwardOneSegment)->Unit(benchmark::kMicrosecond);

// A Drive classifier trained on rendered Effort gestures (effort_synth.hpp): circles by one
// performer, two per Drive, so the standardization and the models are those of real training.
const std::vector<Gesture>& gestures() {
    static const std::vector<Gesture> g = [] {
        const Performer performer = make_performer(0, 7);
        std::vector<Gesture> out;
        for (const Drive& drive : all_drives())
            for (std::uint64_t k = 0; k < 3; ++k)
                out.push_back(render_gesture(performer, GestureShape::circle, to_effort(drive), 10 * k + 1));
        return out;
    }();
    return g;
}

const HmmClassifier& drive_classifier() {
    static const HmmClassifier c = [] {
        std::vector<LabelledCurve> train;
        for (std::size_t k = 0; k < gestures().size(); ++k) {
            if (k % 3 == 2) continue; // the third of each Drive is for classifying
            const Gesture& g = gestures()[k];
            train.push_back({"",
                             track_curve(g.track, g.first, g.last),
                             {int(*g.effort.space), int(*g.effort.time), int(*g.effort.weight)}});
        }
        HmmClassifierParams params;
        params.augment.variants = 4;
        params.max_iterations = 5;
        return train_hmm_classifier(train, params);
    }();
    return c;
}

void BM_ClassifySegment(benchmark::State& state) {
    const HmmClassifier& c = drive_classifier();
    const Gesture& g = gestures()[2];
    const Sequence curve = resample_uniform(track_curve(g.track, g.first, g.last));
    for (auto _ : state)
        benchmark::DoNotOptimize(classify(c, curve).effort);
}
BENCHMARK(BM_ClassifySegment)->Unit(benchmark::kMicrosecond);

void BM_ClassifyTrackSegment(benchmark::State& state) {
    const HmmClassifier& c = drive_classifier();
    const Gesture& g = gestures()[2];
    for (auto _ : state)
        benchmark::DoNotOptimize(classify(c, g.track, g.first, g.last).effort);
    state.counters["samples"] = double(g.last - g.first + 1);
}
BENCHMARK(BM_ClassifyTrackSegment)->Unit(benchmark::kMicrosecond);

} // namespace
