#pragma once
// Whole-take recognition (thesis §4.2.1): each track's samples → Segmenter → tokens → Matcher →
// action segments, written as the smd-actions/1 model. What smd-recognize does, as one call.

#include <smd/action_list.hpp>
#include <smd/library.hpp>
#include <smd/recognition/contexter.hpp>
#include <smd/recognition/matcher.hpp>
#include <smd/recognition/segmenter.hpp>
#include <smd/recognition/templates.hpp>
#include <smd/take.hpp>

#include <string>
#include <vector>

namespace smd::recognition {

struct RecognizeOptions {
    SegmenterParams segmenter;
    MatcherParams matcher;
    PatternLimits limits;
    TemplateParams templates;    // the check of learned actions' templates (templates.hpp)
    bool record_tokens = false;  // also fill each track's token stream (smd-recognize --tokens)
    // The Contexter's scene (scale, characters' radii, cut pause); its matcher and limits are the
    // two above. Used when the library has interactions or behaviour rules (contexter.hpp).
    ContextParams context;
};

// One entry per track, in take order. With interactions or behaviour rules in the library the tracks
// are read together by the Contexter (contexter.hpp), which also fills the list's interactions. Segments carry the tokens they covered; when the library's
// actions have templates, the template check (templates.hpp) re-reads the segments it applies to. A track too short to
// hold a token gives an empty action list. Throws smd::Error for a pattern that does not compile
// (naming the action) or a track whose times do not increase.
ActionList recognize(const Take& take, const Library& library, const RecognizeOptions& options = {});

// The action list of one track (same rules), for callers that hold a single track.
TrackActions recognize_track(const Track& track, double rate_hz, const Library& library,
                             const RecognizeOptions& options = {});

} // namespace smd::recognition
