// Whole-take recognition, thesis §4.2.1 (Fig. 4.1): the Segmenter (§4.2.2) and the Matcher (§4.2.3,
// Algorithm 1) chained per track. The Matcher is built once per take and reset between tracks so
// patterns compile once.
#include <smd/recognition/recognize.hpp>

namespace smd::recognition {

namespace {

TrackActions recognize_with(const Track& track, double rate_hz, const Library& library, Matcher& matcher,
                            const RecognizeOptions& options) {
    TrackActions out;
    out.id = track.id;
    const std::vector<TokenEvent> tokens = segment(track, rate_hz, options.segmenter);
    matcher.reset();
    for (const TokenEvent& event : tokens)
        matcher.push(event);
    matcher.finish();
    for (MatchedSegment& matched : matcher.take_segments()) {
        matched.segment.tokens = format_tokens(matched.tokens);
        out.actions.push_back(std::move(matched.segment));
    }
    apply_templates(track, library, out.actions, options.templates, options.matcher.idle_action);
    if (options.record_tokens) {
        out.token_stream.reserve(tokens.size());
        for (const TokenEvent& event : tokens)
            out.token_stream.push_back(TokenSpan{token_name(event.token), event.first, event.last, event.t0, event.t1});
    }
    return out;
}

} // namespace

TrackActions recognize_track(const Track& track, double rate_hz, const Library& library,
                             const RecognizeOptions& options) {
    Matcher matcher(library, options.matcher, options.limits);
    return recognize_with(track, rate_hz, library, matcher, options);
}

ActionList recognize(const Take& take, const Library& library, const RecognizeOptions& options) {
    ActionList list;
    Matcher matcher(library, options.matcher, options.limits);
    list.tracks.reserve(take.tracks.size());
    for (const Track& track : take.tracks)
        list.tracks.push_back(recognize_with(track, track_rate_hz(take, track), library, matcher, options));
    return list;
}

} // namespace smd::recognition
