// Baum–Welch speed: one iteration (e_step + m_step) on the thesis's augmented training set shape —
// 840 sequences × 512 frames × 16 features, 6 left-to-right states, diagonal covariances (§4.4.2) —
// and on the shape of issue 20's comparison with hmmlearn (the first 240 of those sequences), with
// one thread and with the default (every hardware thread), and on the same 240 with states ten times
// farther apart; in ms per iteration, ns per frame and state (`ns/fs`) and the arithmetic rate
// against the floor below (`GFLOP/s`). The forward log-likelihood of one 512-frame segment
// (classification cost per HMM). Data are sampled from a random left-to-right model.
//
// The arithmetic floor of the diagonal iteration, per frame and state, with D features and P
// predecessors per state (2 left-to-right): the emission (x − μ)² / σ² summed, 4D flops (subtract,
// square, multiply-add); the γ-weighted sums around the means, 5D (subtract, weight, add, multiply-
// add); the scaled forward pass 2P + 2 (predecessor products and sums, the emission, the
// normalisation) and the backward pass with ξ and γ 4P + 4; 9D + 6P + 6 = 162 flops at D = 16,
// P = 2, and one exponential. Counted as flops, a fused multiply-add as two.
//
// Classifying one action segment with the Drive method (§4.4.2: 8 HMMs of 6 states over all 25
// signals, 512 frames), target < 1 ms: from a resampled curve, and from a track segment (features,
// resampling, standardization and the 8 forward passes), with a classifier trained on rendered
// Effort gestures (the cost depends on the data: subnormal intermediates are slow). bench_hmm_ghmm.cpp
// compares Baum–Welch with GHMM; hmmlearn_compare.py with hmmlearn.
#include <smd/laban/effort_synth.hpp>
#include <smd/laban/hmm.hpp>
#include <smd/laban/hmm_classifier.hpp>

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

namespace {

using namespace smd::laban;

constexpr std::size_t sequences = 840, frames = 512, features = 16, states = 6;
constexpr double floor_flops = 9.0 * features + 6.0 * 2 + 6; // per frame and state, see above

// The sequences of a random left-to-right model whose means are `spread` times U(−2, 2).
std::vector<Sequence> make_training_set(double spread) {
    std::mt19937_64 rng(1);
    std::normal_distribution<double> z(0.0, 1.0);
    std::uniform_real_distribution<double> mean(-2.0, 2.0);
    std::vector<double> means(states * features);
    for (double& m : means)
        m = spread * mean(rng);
    std::vector<Sequence> out;
    out.reserve(sequences);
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
}

const std::vector<Sequence>& training_set() {
    static const std::vector<Sequence> data = make_training_set(1.0);
    return data;
}

const std::vector<Sequence>& far_apart_set() {
    static const std::vector<Sequence> data = [] {
        std::vector<Sequence> all = make_training_set(10.0);
        all.resize(240);
        return all;
    }();
    return data;
}

// Args: number of sequences (a prefix of the 840), threads (0: every hardware thread), states far
// apart (1) or not (0).
void BM_BaumWelchIteration(benchmark::State& state) {
    const auto count = static_cast<std::size_t>(state.range(0));
    const auto threads = static_cast<std::size_t>(state.range(1));
    const std::vector<Sequence> data =
        state.range(2) != 0 ? far_apart_set()
                            : std::vector<Sequence>(training_set().begin(),
                                                    training_set().begin() + static_cast<std::ptrdiff_t>(count));
    const GaussianHmm init = initialize(data, states, Topology::left_right, {});
    GaussianHmm model = init;
    std::size_t scaled = 0, total = 0;
    for (auto _ : state) {
        const Statistics st = e_step(model, data, threads);
        model = m_step(model, st, 1e-6);
        benchmark::DoNotOptimize(model.means.data());
        scaled += st.scaled_sequences;
        total += data.size();
    }
    // The share of sequences the scaled recursions served (the others took the log lattice).
    state.counters["scaled"] = total > 0 ? double(scaled) / double(total) : 0.0;
    const double frame_states = double(data.size() * frames * states);
    state.counters["frames/s"] =
        benchmark::Counter(double(data.size() * frames), benchmark::Counter::kIsIterationInvariantRate);
    state.counters["ns/fs"] = benchmark::Counter(frame_states * 1e-9, benchmark::Counter::kIsIterationInvariantRate |
                                                                          benchmark::Counter::kInvert);
    state.counters["GFLOP/s"] =
        benchmark::Counter(frame_states * floor_flops * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_BaumWelchIteration)
    ->ArgNames({"sequences", "threads", "far"})
    ->Args({840, 1, 0})
    ->Args({840, 0, 0})
    ->Args({240, 1, 0})
    ->Args({240, 0, 0})
    ->Args({240, 1, 1})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(1.0)
    ->UseRealTime();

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
