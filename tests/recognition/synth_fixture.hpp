#pragma once
// How the recognition tests read synthesized doodles.

#include <smd/recognition/recognize.hpp>
#include <smd/recognition/segmenter.hpp>

#include <vector>

namespace smd::test {

// The synthesizer sizes its strokes for the thesis's per-sample Segmenter (synth.hpp); its doodles
// are read with that tokenizer (velocity window 0) and the default parse.
inline smd::recognition::RecognizeOptions per_sample_tokens() {
    smd::recognition::RecognizeOptions options;
    options.segmenter.velocity_window_seconds = 0.0;
    return options;
}

// The tokens the Segmenter emits on a synthesized track, read the way the synthesizer plans them.
inline std::vector<smd::recognition::Token> segment_tokens(const smd::Track& track, double rate) {
    std::vector<smd::recognition::Token> out;
    smd::recognition::SegmenterParams per_sample; // the synthesizer plans for per-sample velocities
    per_sample.velocity_window_seconds = 0.0;
    for (const smd::recognition::TokenEvent& e : smd::recognition::segment(track, rate, per_sample))
        out.push_back(e.token);
    return out;
}

} // namespace smd::test
