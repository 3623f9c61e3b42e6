// Reader and writer of action lists, format smd-actions/1
// (docs/formats.md#action-list--smd-actions1-actionsjson): what recognition found in a take — per
// track, the recognized actions (sample range, times, exact/approximate match, Laban Effort with the
// signs of docs/decisions.md#conventions) and the interactions between tracks. People edit these files
// before transfer, so the reader rejects unknown members (a misspelt "efort" would otherwise vanish
// silently).
#include <smd/error.hpp>
#include <smd/file_kind.hpp>
#include <smd/io.hpp>

#include <smd/internal/file_text.hpp>
#include <smd/internal/json.hpp>

#include <cmath>
#include <map>

namespace smd {

namespace {

using json::Json;

constexpr std::string_view kActionsFormat = "smd-actions/1";


ActionSegment read_segment(const Json& value, const std::string& at, const json::Context& ctx) {
    json::expect_object(value, ctx, at);
    ActionSegment segment;
    segment.action =
        json::get_nonempty_string(json::require(value, "action", ctx, at), ctx, json::member_where(at, "action"));
    const std::string named = at + " '" + segment.action + "'";
    json::reject_unknown(value, {"action", "first", "last", "t0", "t1", "match", "distance", "effort", "tokens"}, ctx,
                         named);
    segment.first = json::get_index(json::require(value, "first", ctx, named), ctx, json::member_where(named, "first"));
    segment.last = json::get_index(json::require(value, "last", ctx, named), ctx, json::member_where(named, "last"));
    if (segment.first > segment.last)
        ctx.fail(named, "first sample " + std::to_string(segment.first) + " is after last sample " +
                            std::to_string(segment.last));
    segment.t0 = json::get_finite(json::require(value, "t0", ctx, named), ctx, json::member_where(named, "t0"));
    segment.t1 = json::get_finite(json::require(value, "t1", ctx, named), ctx, json::member_where(named, "t1"));
    if (segment.t0 > segment.t1)
        ctx.fail(named, "t0 " + json::number(segment.t0) + " is after t1 " + json::number(segment.t1));
    const std::string match = json::optional_string(value, "match", ctx, named, "exact");
    if (match == "exact")
        segment.match = MatchKind::exact;
    else if (match == "approximate")
        segment.match = MatchKind::approximate;
    else if (match == "unknown")
        segment.match = MatchKind::unknown;
    else
        ctx.fail(json::member_where(named, "match"),
                 "unknown match kind '" + match + "' (expected exact, approximate or unknown)");
    if (const Json* distance = json::find(value, "distance")) {
        const std::string where = json::member_where(named, "distance");
        segment.distance = json::get_finite(*distance, ctx, where);
        if (segment.distance < 0.0) ctx.fail(where, "an edit distance cannot be negative");
    }
    if (const Json* effort = json::find(value, "effort"))
        segment.effort = json::read_effort(*effort, ctx, json::member_where(named, "effort"));
    if (const Json* tokens = json::find(value, "tokens"))
        segment.tokens = json::get_string(*tokens, ctx, json::member_where(named, "tokens"));
    return segment;
}

TokenSpan read_token_span(const Json& value, const std::string& at, const json::Context& ctx) {
    json::expect_object(value, ctx, at);
    json::reject_unknown(value, {"token", "first", "last", "t0", "t1"}, ctx, at);
    TokenSpan span;
    span.token = json::get_nonempty_string(json::require(value, "token", ctx, at), ctx, json::member_where(at, "token"));
    span.first = json::get_index(json::require(value, "first", ctx, at), ctx, json::member_where(at, "first"));
    span.last = json::get_index(json::require(value, "last", ctx, at), ctx, json::member_where(at, "last"));
    if (span.first > span.last)
        ctx.fail(at, "first sample " + std::to_string(span.first) + " is after last sample " +
                         std::to_string(span.last));
    span.t0 = json::get_finite(json::require(value, "t0", ctx, at), ctx, json::member_where(at, "t0"));
    span.t1 = json::get_finite(json::require(value, "t1", ctx, at), ctx, json::member_where(at, "t1"));
    return span;
}

InteractionOccurrence read_occurrence(const Json& value, std::size_t index, const json::Context& ctx) {
    const std::string at = json::indexed("interactions", index);
    json::expect_object(value, ctx, at);
    InteractionOccurrence occurrence;
    occurrence.interaction = json::get_nonempty_string(json::require(value, "interaction", ctx, at), ctx,
                                                       json::member_where(at, "interaction"));
    const std::string named = json::indexed("interactions", index, occurrence.interaction);
    json::reject_unknown(value, {"interaction", "tracks", "t0", "t1"}, ctx, named);
    const Json& tracks = json::require(value, "tracks", ctx, named);
    const std::string tracks_at = json::member_where(named, "tracks");
    json::expect_array(tracks, ctx, tracks_at);
    if (tracks.empty()) ctx.fail(tracks_at, "an interaction involves at least one track");
    for (std::size_t k = 0; k < tracks.size(); ++k)
        occurrence.tracks.push_back(
            json::get_nonempty_string(tracks[k], ctx, tracks_at + "[" + std::to_string(k) + "]"));
    occurrence.t0 = json::get_finite(json::require(value, "t0", ctx, named), ctx, json::member_where(named, "t0"));
    occurrence.t1 = json::get_finite(json::require(value, "t1", ctx, named), ctx, json::member_where(named, "t1"));
    if (occurrence.t0 > occurrence.t1)
        ctx.fail(named, "t0 " + json::number(occurrence.t0) + " is after t1 " + json::number(occurrence.t1));
    return occurrence;
}

Json segment_json(const ActionSegment& segment) {
    Json out = Json::object();
    out["action"] = segment.action;
    out["first"] = segment.first;
    out["last"] = segment.last;
    out["t0"] = segment.t0;
    out["t1"] = segment.t1;
    out["match"] = to_string(segment.match);
    if (segment.match == MatchKind::approximate || segment.distance != 0) out["distance"] = segment.distance;
    if (segment.effort) out["effort"] = json::effort_json(*segment.effort);
    if (!segment.tokens.empty()) out["tokens"] = segment.tokens;
    return out;
}

} // namespace

ActionList parse_actions(std::string_view text, const std::string& source) {
    reject_foreign_file(text, source, "an smd-actions/1 action list (JSON)");
    const json::Document document = json::parse_located(text, source);
    const json::Context ctx(document);
    const Json& doc = document.root;
    json::check_format(doc, ctx, kActionsFormat);
    json::reject_unknown(doc, {"format", "take", "library", "tracks", "interactions"}, ctx, "");
    ActionList list;
    list.take = json::optional_string(doc, "take", ctx, "");
    list.library = json::optional_string(doc, "library", ctx, "");
    const Json& tracks = json::require(doc, "tracks", ctx, "");
    json::expect_array(tracks, ctx, "member 'tracks'");
    std::map<std::string, std::size_t> seen;
    for (std::size_t i = 0; i < tracks.size(); ++i) {
        const std::string at = json::indexed("tracks", i);
        json::expect_object(tracks[i], ctx, at);
        TrackActions track;
        track.id =
            json::get_nonempty_string(json::require(tracks[i], "id", ctx, at), ctx, json::member_where(at, "id"));
        const std::string named = json::indexed("tracks", i, track.id);
        json::reject_unknown(tracks[i], {"id", "actions", "tokens"}, ctx, named);
        const auto [it, inserted] = seen.emplace(track.id, i);
        if (!inserted)
            ctx.fail(named, "duplicate track id '" + track.id + "' (also tracks[" + std::to_string(it->second) + "])");
        const Json& actions = json::require(tracks[i], "actions", ctx, named);
        json::expect_array(actions, ctx, json::member_where(named, "actions"));
        for (std::size_t k = 0; k < actions.size(); ++k)
            track.actions.push_back(read_segment(actions[k], named + ", " + json::indexed("actions", k), ctx));
        if (const Json* tokens = json::find(tracks[i], "tokens")) {
            json::expect_array(*tokens, ctx, json::member_where(named, "tokens"));
            for (std::size_t k = 0; k < tokens->size(); ++k)
                track.token_stream.push_back(
                    read_token_span((*tokens)[k], named + ", " + json::indexed("tokens", k), ctx));
        }
        list.tracks.push_back(std::move(track));
    }
    if (const Json* interactions = json::find(doc, "interactions")) {
        json::expect_array(*interactions, ctx, "member 'interactions'");
        for (std::size_t i = 0; i < interactions->size(); ++i)
            list.interactions.push_back(read_occurrence((*interactions)[i], i, ctx));
    }
    return list;
}

ActionList read_actions(const std::string& path) { return parse_actions(internal::FileText(path).view(), display_name(path)); }

std::string format_actions(const ActionList& list) {
    Json doc = Json::object();
    doc["format"] = kActionsFormat;
    if (!list.take.empty()) doc["take"] = list.take;
    if (!list.library.empty()) doc["library"] = list.library;
    Json tracks = Json::array();
    for (const TrackActions& track : list.tracks) {
        Json actions = Json::array();
        for (const ActionSegment& segment : track.actions)
            actions.push_back(segment_json(segment));
        Json t = Json::object();
        t["id"] = track.id;
        t["actions"] = std::move(actions);
        if (!track.token_stream.empty()) {
            Json tokens = Json::array();
            for (const TokenSpan& span : track.token_stream)
                tokens.push_back(
                    {{"token", span.token}, {"first", span.first}, {"last", span.last}, {"t0", span.t0}, {"t1", span.t1}});
            t["tokens"] = std::move(tokens);
        }
        tracks.push_back(std::move(t));
    }
    doc["tracks"] = std::move(tracks);
    if (!list.interactions.empty()) {
        Json interactions = Json::array();
        for (const InteractionOccurrence& occurrence : list.interactions) {
            Json o = Json::object();
            o["interaction"] = occurrence.interaction;
            o["tracks"] = occurrence.tracks;
            o["t0"] = occurrence.t0;
            o["t1"] = occurrence.t1;
            interactions.push_back(std::move(o));
        }
        doc["interactions"] = std::move(interactions);
    }
    return json::pretty(doc, 0, true) + "\n";
}

void write_actions(const ActionList& list, const std::string& path) { write_text_atomic(path, format_actions(list)); }

} // namespace smd
