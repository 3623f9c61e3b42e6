#pragma once
// A take (format smd-take/1, docs/formats.md#take--smd-take1-smdjson): several synchronized tracks from
// one recording.

#include <smd/track.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace smd {

struct Take {
    double rate_hz = 90.0;   // nominal device rate; sample-counting algorithms derive from it
    std::string device;      // free text, e.g. "htc-vive-controller"
    std::vector<Track> tracks;
    std::string extra_json;  // unknown top-level members, kept verbatim as a JSON object ("" = none)

    const Track* find(const std::string& id) const noexcept;
    Track* find(const std::string& id) noexcept;
};

// The track a one-gesture tool works on: the one named `id`, or the only track when `id` is empty.
// Throws smd::Error located at `source` (the take's file) when there is no such track, or when the
// take has several and none is named (the message lists their ids).
const Track& select_track(const Take& take, const std::string& id, const std::string& source);

// The rate a track was sampled at: its own "measured_rate_hz" member when it has a positive one
// (smd-record writes it per track, since the devices of one take may run at different rates), else
// the take's rate_hz. What sample-counting algorithms (the segmenter's sensitivity) should use.
double track_rate_hz(const Take& take, const Track& track);

// Every sample of the take as (track index, sample index), merged by time, ties to the earlier
// track: the order of a capture stream (format_stream, replay). A merge, not a sort, so it needs no
// strict weak order and even NaN times are safe.
struct SampleRef {
    std::size_t track = 0;
    std::size_t sample = 0;
};
std::vector<SampleRef> time_order(const Take& take);

} // namespace smd
