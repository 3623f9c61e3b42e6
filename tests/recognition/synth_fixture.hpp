#pragma once
// How the recognition tests read synthesized doodles.

#include <smd/recognition/recognize.hpp>

namespace smd::test {

// The synthesizer sizes its strokes for the thesis's per-sample Segmenter (synth.hpp); its doodles
// are read with that tokenizer (velocity window 0) and the default parse.
inline smd::recognition::RecognizeOptions per_sample_tokens() {
    smd::recognition::RecognizeOptions options;
    options.segmenter.velocity_window_seconds = 0.0;
    return options;
}

} // namespace smd::test
