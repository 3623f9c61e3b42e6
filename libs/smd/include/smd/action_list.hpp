#pragma once
// The action-list model (format smd-actions/1, docs/formats.md#action-list--smd-actions1-actionsjson):
// output of recognition, input of transfer. Deliberately a readable, editable file.

#include <smd/effort.hpp>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace smd {

enum class MatchKind { exact, approximate, unknown };

struct ActionSegment {
    std::string action;
    std::size_t first = 0;   // sample indices into the take's track, inclusive
    std::size_t last = 0;
    double t0 = 0.0;         // seconds
    double t1 = 0.0;
    MatchKind match = MatchKind::exact;
    double distance = 0.0;   // edit cost of an approximate match (weighted edits, ParseCosts)
    std::optional<Effort> effort;  // absent = neutral
    std::string tokens;            // the motion tokens it covered, space-separated ("" = not recorded)
};

// One motion token of a track's token stream (written with --tokens, for inspection and debugging).
struct TokenSpan {
    std::string token;       // token name, e.g. "T_N_X_Z"
    std::size_t first = 0;   // sample indices, inclusive
    std::size_t last = 0;
    double t0 = 0.0;
    double t1 = 0.0;
};

struct TrackActions {
    std::string id;          // track id in the take
    std::vector<ActionSegment> actions;
    std::vector<TokenSpan> token_stream;  // optional; empty = not recorded
};

struct InteractionOccurrence {
    std::string interaction;
    std::vector<std::string> tracks;  // one track id per role, in role order
    double t0 = 0.0;
    double t1 = 0.0;
};

struct ActionList {
    std::string take;      // the take file it was recognized from (informative)
    std::string library;   // the library file used (informative)
    std::vector<TrackActions> tracks;
    std::vector<InteractionOccurrence> interactions;

    const TrackActions* find(const std::string& id) const noexcept;
};

const char* to_string(MatchKind kind) noexcept;

// The action name of segments no action explains (match "unknown").
inline constexpr const char* kUnknownAction = "unknown";

} // namespace smd
