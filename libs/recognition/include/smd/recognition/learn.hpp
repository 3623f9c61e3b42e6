#pragma once
// Learning an action's regular expression from n ≥ 2 example doodles (thesis §4.2.5).
//
// Doodle level (learn_action): the examples are resampled to a common count, aligned to the first one
// by dynamic time warping (l2 on positions relative to each track's first sample) and averaged into a
// mean doodle; the n examples and the mean are tokenized by the Segmenter into n + 1 sequences, which
// the token-level core (learn_pattern) turns into a pattern text.
//
// Token level (learn_pattern); decisions: docs/decisions.md#425-learning-action-expression
//  - runs longer than 2 are compressed to 2 (compress_runs);
//  - a run of 2 (after compression) is ONE mandatory token m; a run of 1 is an optional token o.
//  - M_j = the mandatory tokens of sequence j in order; r_i = (m_i0 | … | m_in) over the sequences that
//    have an i-th mandatory token, written r_i+ for i < min_j |M_j| and r_i* past it;
//  - slot i (0 ≤ i ≤ max_j |M_j|) of sequence j = its optional tokens whose next mandatory token is
//    m_ij (slot |M_j| = its trailing optional tokens). Before each r_i (and after the last one, for the
//    trailing tokens) goes õ_i = (o o … | o o … | …), one alternative per distinct non-empty slot, each
//    optional token written o* as in the worked example's printed result; when every sequence has the
//    same non-empty slot it is a quick intentional gesture and is written as plain tokens (mandatory).
// Every input sequence matches the result, in its compressed form and its run-expanded one, because
// every sequence's own slot stays an alternative of õ_i (o* also accepts it with its tokens dropped or
// repeated), a slot empty in some sequence only leaves alternatives that accept the empty word, each
// mandatory run matches r_i+ (or r_i*), and r_i* / õ_i past a sequence's end accept the empty word.
// A sequence with no run of 2 has no mandatory token; when no sequence has one, every part is optional
// and the pattern also accepts the empty word.

#include <smd/recognition/segmenter.hpp>
#include <smd/recognition/templates.hpp>
#include <smd/recognition/token.hpp>
#include <smd/track.hpp>

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace smd::recognition {

// Runs of one token longer than `max_run` cut to `max_run` tokens.
std::vector<Token> compress_runs(std::span<const Token> tokens, std::size_t max_run = 2);

// The pattern text (accepted by Pattern::compile) learned from ≥ 2 token sequences (raw Segmenter
// output; runs are compressed here). Throws smd::Error for fewer than two sequences or an empty one.
std::string learn_pattern(const std::vector<std::vector<Token>>& sequences);

// The DTW mean of ≥ 2 tracks: each resampled to `count` samples (≥ 2), aligned to the first by DTW
// (l2 on positions relative to the track's first sample); mean sample k averages, over the tracks, the
// samples matched to sample k of the first (positions: mean start + mean relative offset; orientations:
// sign-aligned normalized mean). Times are k · mean duration / (count − 1). Throws smd::Error for
// fewer than two tracks or a track with fewer than two samples.
Track mean_doodle(const std::vector<Track>& tracks, std::size_t count);

struct LearnedAction {
    std::string pattern;                      // learn_pattern(sequences)
    std::vector<std::vector<Token>> sequences; // the n examples' tokens, then the mean's (as segmented)
    Track mean;                               // the mean doodle (id "mean")
    // The examples' template paths (templates.hpp) over the samples of their motion tokens, for
    // ActionSpec::templates; an example whose motion has no extent gives none.
    std::vector<TemplatePath> templates;
};

// §4.2.5 end to end. The mean doodle gets round(mean duration · rate_hz) + 1 samples so that it is
// segmented at the examples' rate. The T_STILL tokens before the first and after the last motion
// token of each sequence are dropped (the prop held before and after the gesture); pauses inside
// stay. Throws smd::Error for fewer than two examples, an example with fewer than two samples or
// without any motion token (only T_STILL or none), or a motionless mean; `sources` (one name per
// example, e.g. its file) locates those errors, else they say "example k".
LearnedAction learn_action(const std::vector<Track>& examples, double rate_hz, const SegmenterParams& params = {},
                           const std::vector<std::string>& sources = {}, const TemplateParams& templates = {});

// An example gesture as read from a file.
struct Example {
    std::string file;   // where it came from (messages)
    Track track;
    double rate_hz = 90.0;
    std::string label;  // the action it shows, when known (few-shot data sets)
};

// learn_action over examples read from files: examples at another rate than the first are resampled
// to it, errors name the example's file, and `warnings` (when given) receives a message when the
// longest example lasts more than `max_duration_ratio` times the shortest (a slip of the recorder, or
// two different gestures).
LearnedAction learn_examples(const std::vector<Example>& examples, const SegmenterParams& params = {},
                             std::vector<std::string>* warnings = nullptr, double max_duration_ratio = 2.0,
                             const TemplateParams& templates = {});

} // namespace smd::recognition
