// Whole-take recognition, thesis §4.2.1 (Fig. 4.1): the Segmenter (§4.2.2) and the Matcher (§4.2.3,
// Algorithm 1) chained per track. The Matcher is built once per take and reset between tracks so
// patterns compile once.
#include <smd/recognition/recognize.hpp>

#include <smd/recognition/contexter.hpp>

#include <algorithm>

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

// Whether the Contexter has anything to do: interactions, or behaviour rules on actions.
bool needs_context(const Library& library) {
    if (!library.interactions.empty()) return true;
    return std::any_of(library.actions.begin(), library.actions.end(), [](const ActionSpec& a) {
        return !a.requires_state.empty() || !a.sets_state.empty() || !a.constraints.empty();
    });
}

// Every track through its Segmenter, then the Contexter over all of them (§6.2.1, Fig. 6.6).
ActionList recognize_in_context(const Take& take, const std::vector<const Track*>& tracks, const Library& library,
                                const RecognizeOptions& options) {
    std::vector<std::vector<TokenEvent>> events;
    events.reserve(tracks.size());
    for (const Track* track : tracks)
        events.push_back(segment(*track, track_rate_hz(take, *track), options.segmenter));
    ContextParams params = options.context;
    params.matcher = options.matcher;
    params.limits = options.limits;
    ContextOutput context = recognize_scene(library, tracks, events, params);
    ActionList list;
    for (std::size_t i = 0; i < tracks.size(); ++i) {
        TrackActions out;
        out.id = tracks[i]->id;
        for (MatchedSegment& matched : context.tracks[i]) {
            matched.segment.tokens = format_tokens(matched.tokens);
            out.actions.push_back(std::move(matched.segment));
        }
        apply_templates(*tracks[i], library, out.actions, options.templates, options.matcher.idle_action);
        if (options.record_tokens) {
            out.token_stream.reserve(events[i].size());
            for (const TokenEvent& event : events[i])
                out.token_stream.push_back(
                    TokenSpan{token_name(event.token), event.first, event.last, event.t0, event.t1});
        }
        list.tracks.push_back(std::move(out));
    }
    list.interactions = std::move(context.interactions);
    return list;
}

} // namespace

TrackActions recognize_track(const Track& track, double rate_hz, const Library& library,
                             const RecognizeOptions& options) {
    if (needs_context(library)) {
        Take take;
        take.rate_hz = rate_hz;
        return recognize_in_context(take, {&track}, library, options).tracks.at(0);
    }
    Matcher matcher(library, options.matcher, options.limits);
    return recognize_with(track, rate_hz, library, matcher, options);
}

ActionList recognize(const Take& take, const Library& library, const RecognizeOptions& options) {
    if (needs_context(library)) {
        std::vector<const Track*> tracks;
        for (const Track& track : take.tracks)
            tracks.push_back(&track);
        return recognize_in_context(take, tracks, library, options);
    }
    ActionList list;
    Matcher matcher(library, options.matcher, options.limits);
    list.tracks.reserve(take.tracks.size());
    for (const Track& track : take.tracks)
        list.tracks.push_back(recognize_with(track, track_rate_hz(take, track), library, matcher, options));
    return list;
}

} // namespace smd::recognition
