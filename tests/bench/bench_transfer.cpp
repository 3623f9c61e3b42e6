// smd-transfer's work on a 3-minute single-track take at 90 Hz (the thesis's main example repeated,
// with simulated human tremor) with the default library and character, stage by stage: recognition,
// loading the character's clips, the sequence transfer, writing the .glb, and all of it together.
// The target (issue: performance transfer) is at most 0.5 s in all on one core, ≥ 360× real time.
#include <smd/animation/action_clips.hpp>
#include <smd/animation/gltf.hpp>
#include <smd/animation/sequence_transfer.hpp>
#include <smd/io.hpp>
#include <smd/recognition/recognize.hpp>
#include <smd/recognition/synth.hpp>

#include <benchmark/benchmark.h>

#include <string>

namespace {

namespace a = smd::animation;
const std::string kRoot = SMD_SOURCE_DIR;
const std::string kLibrary = kRoot + "/data/actions/default.library.json";

struct Fixture {
    smd::Library library = smd::read_library(kLibrary);
    smd::Take take;
    smd::ActionList actions;
    a::ActionClipSet clips;
    Fixture() {
        smd::recognition::Script script = smd::recognition::parse_script(
            smd::read_text(kRoot + "/data/examples/main.script.json"), "main.script.json");
        auto& list = script.tracks.front().actions;
        for (auto& action : list) action.target.reset(); // absolute targets do not repeat
        const auto once = list;
        for (int k = 1; k < 18; ++k) list.insert(list.end(), once.begin(), once.end());
        smd::recognition::SynthParams params;
        params.human = true;
        take = smd::recognition::synthesize_script(script, library, params);
        actions = smd::recognition::recognize(take, library);
        clips = a::load_action_clips(library, kLibrary);
    }
};

const Fixture& fixture() {
    static const Fixture instance;
    return instance;
}

void report(benchmark::State& state, const Fixture& f) {
    state.counters["take_s"] = f.take.tracks.front().duration();
    state.counters["segments"] = double(f.actions.tracks.front().actions.size());
}

void BM_Recognize3min(benchmark::State& state) {
    const Fixture& f = fixture();
    for (auto _ : state)
        benchmark::DoNotOptimize(smd::recognition::recognize(f.take, f.library));
    report(state, f);
}
BENCHMARK(BM_Recognize3min)->Unit(benchmark::kMillisecond);

void BM_LoadClips(benchmark::State& state) {
    const Fixture& f = fixture();
    for (auto _ : state)
        benchmark::DoNotOptimize(a::load_action_clips(f.library, kLibrary));
}
BENCHMARK(BM_LoadClips)->Unit(benchmark::kMillisecond);

void BM_TransferSequence3min(benchmark::State& state) {
    const Fixture& f = fixture();
    const auto& segments = f.actions.tracks.front().actions;
    for (auto _ : state)
        benchmark::DoNotOptimize(
            a::transfer_sequence(f.take.tracks.front(), segments, f.clips.clips, f.clips.rig, a::Ground::plane()));
    report(state, f);
}
BENCHMARK(BM_TransferSequence3min)->Unit(benchmark::kMillisecond);

a::GltfOutput output_of(const Fixture& f, const a::Sequence& sequence) {
    a::GltfOutput gltf;
    gltf.always_scene = true;
    a::GltfOutputCharacter character = a::output_character(f.clips.character);
    character.placement = f.clips.rig.placement;
    character.animations.push_back({sequence.clip, a::segments_extras_json(sequence.segments)});
    gltf.characters.push_back(std::move(character));
    return gltf;
}

void BM_FormatGlb3min(benchmark::State& state) {
    const Fixture& f = fixture();
    const a::Sequence sequence = a::transfer_sequence(f.take.tracks.front(), f.actions.tracks.front().actions,
                                                      f.clips.clips, f.clips.rig, a::Ground::plane());
    const a::GltfOutput gltf = output_of(f, sequence);
    std::size_t bytes = 0;
    for (auto _ : state) {
        const std::string glb = a::format_glb(gltf);
        bytes = glb.size();
        benchmark::DoNotOptimize(glb.data());
    }
    state.counters["glb_MB"] = double(bytes) / 1e6;
}
BENCHMARK(BM_FormatGlb3min)->Unit(benchmark::kMillisecond);

// What smd-transfer does after reading its inputs: recognize, load the clips, transfer, write.
void BM_Pipeline3min(benchmark::State& state) {
    const Fixture& f = fixture();
    for (auto _ : state) {
        const smd::ActionList actions = smd::recognition::recognize(f.take, f.library);
        const a::ActionClipSet clips = a::load_action_clips(f.library, kLibrary);
        const a::Sequence sequence = a::transfer_sequence(f.take.tracks.front(), actions.tracks.front().actions,
                                                          clips.clips, clips.rig, a::Ground::plane());
        benchmark::DoNotOptimize(a::format_glb(output_of(f, sequence)));
    }
    state.counters["x_real_time"] = benchmark::Counter(f.take.tracks.front().duration() * double(state.iterations()),
                                                       benchmark::Counter::kIsRate);
    report(state, f);
}
BENCHMARK(BM_Pipeline3min)->Unit(benchmark::kMillisecond);

} // namespace
