#pragma once
// Incremental parser of smd-stream/1 JSON Lines (docs/formats.md#stream--smd-stream1-smdjsonl), the
// wire format of the stdin and udp devices and of replayed captures. A streaming state machine
// (DESIGN §6.3): push() bytes as they come (lines may span pushes), finish() at the end of the input
// (or of a datagram), reset().
//
// Line format (docs/devices.md#the-line-format-stdin-udp-captures-journals), one JSON object a line
// ('\n' ends a line, a '\r' before it is ignored):
//   header (optional, any time):  {"format":"smd-stream/1","rate_hz":90,"units":"m",
//                                  "tracks":[{"id":"left","character":"knight"}]}
//   record:                       {"track":"left","t":0.011,"p":[x,y,z],"q":[w,x,y,z]}
// t is the sender's time stamp in seconds; p is the position in the header's units (metres unless
// "units" says "cm" or "mm"), world frame +Y up; q is the unit quaternion prop → world in the order
// w, x, y, z (scalar first, as in the take files; not the x, y, z, w order of some engines). Other
// members are ignored. A record's track needs no header entry: a new id adds a track.
//
// A line that is not such a header or record (bad JSON, a missing member, a non-finite number, a
// quaternion whose norm is not within kQuaternionNormTolerance of 1) is counted and skipped, with a
// located warning (line, and column for JSON errors); in strict mode (replayed files) it throws
// smd::Error instead. A rejected line changes nothing (a bad header applies none of its parts).
//
// What a sender can ask for is bounded (docs/reading.md#limits), each excess counted and skipped like
// a malformed line:
// - a line of at most kMaxLineBytes (1 MiB; a record is about 150 bytes, a header with a few tracks'
//   extras a few KiB): a longer one is dropped as it arrives, never held whole;
// - JSON nested at most json::kMaxDepth (128) levels, the depth the file readers accept, so that
//   what is kept (a track's extras) can be written and re-read by recursive writers and readers;
// - at most kMaxTracks (64) distinct track ids: every id becomes a take track with its own samples,
//   stats and journal header entry, and ids are looked up by a linear scan per record. Live props
//   are few (two hands, a head, a dozen VR trackers, the bodies of a motion-capture suit), so 64 is
//   generous for a performance and keeps a stream that invents an id per record from growing the
//   take without bound. A track id is at most kMaxTrackIdBytes (128) bytes: it is written again
//   with every journalled sample;
// - a header repeated byte for byte is free (senders re-send theirs for late listeners); one that
//   differs from the last may come at most kMaxHeaderChanges (16) times, so that the track table
//   and its extras (each header at most a line) are not rebuilt and copied without end.

#include <smd/devices/device.hpp>

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace smd::devices {

class StreamParser {
public:
    static constexpr std::size_t kMaxLineBytes = std::size_t{1} << 20;
    static constexpr std::size_t kMaxTracks = 64;
    static constexpr std::size_t kMaxTrackIdBytes = 128;
    static constexpr std::uint64_t kMaxHeaderChanges = 16;

    // `source` names the input in warnings and errors ("<stdin>", "udp 127.0.0.1:9000", a path).
    explicit StreamParser(std::string source, bool strict = false);

    // Parses the complete lines of `bytes` (the rest waits for the next push), appending records as
    // samples stamped `arrival`, with DeviceSample::track indexing tracks().
    void push(std::string_view bytes, Clock::time_point arrival, std::vector<DeviceSample>& out);
    // Parses a pending unterminated line (end of input, end of a datagram).
    void finish(Clock::time_point arrival, std::vector<DeviceSample>& out);
    void reset();
    // Records whose t exceeds max_t are rejected like malformed lines, with `why` after the time in
    // the message ("t = 9e+05 s " + why). A replay bounds its times so (replay.cpp); unset: no bound.
    void limit_times(double max_t, std::string why);

    const std::vector<TrackInfo>& tracks() const noexcept { return m_tracks; }
    double rate_hz() const noexcept { return m_rate_hz; }           // the last header's, 0 before any
    const std::string& device() const noexcept { return m_device; } // the last header's "device"
    std::uint64_t headers() const noexcept { return m_headers; }    // header lines accepted
    // Changes whenever tracks(), rate_hz() or device() may have changed (a new track, a header that
    // is not a repeat of the last): what a device copies them on.
    std::uint64_t revision() const noexcept { return m_revision; }
    std::uint64_t lines() const noexcept { return m_line; }
    std::uint64_t records() const noexcept { return m_records; }
    std::uint64_t malformed() const noexcept { return m_malformed; }
    const std::vector<std::string>& warnings() const noexcept { return m_warnings; }

private:
    void parse_line(std::string_view line, Clock::time_point arrival, std::vector<DeviceSample>& out);
    void add_record(std::string_view id, double t, const double* p, const double* q, Clock::time_point arrival,
                    std::vector<DeviceSample>& out);
    void parse_header(std::string_view line);
    void hold(std::string_view part);
    void overlong();
    void reject(const std::string& message);
    void reject(const Error& error); // the JSON reader's error, located in the line
    // The index of track `id`, added when new; nullopt when kMaxTracks are taken.
    std::optional<std::uint32_t> track_index(std::string_view id);

    std::string m_source;
    bool m_strict;
    std::string m_pending;     // an incomplete line carried to the next push
    bool m_discarding = false; // the incomplete line is over kMaxLineBytes: dropped up to its end
    std::string m_track_buffer;
    std::string m_last_header; // the last header accepted, as written
    std::vector<TrackInfo> m_tracks;
    double m_rate_hz = 0.0;
    std::string m_device;
    double m_units_per_metre = 1.0;
    double m_max_t = std::numeric_limits<double>::infinity();
    std::string m_max_t_why;
    std::uint64_t m_line = 0;
    std::uint64_t m_headers = 0;
    std::uint64_t m_header_changes = 0;
    std::uint64_t m_revision = 0;
    std::uint64_t m_records = 0;
    std::uint64_t m_malformed = 0;
    std::vector<std::string> m_warnings;
};

} // namespace smd::devices
