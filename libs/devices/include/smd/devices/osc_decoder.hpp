#pragma once
// The decoder of Open Sound Control tracker datagrams (the osc: device, osc.cpp): VRChat's OSC
// tracker addresses, which VR applications and tracking bridges send,
//   /tracking/trackers/N/position   3 floats x y z, metres
//   /tracking/trackers/N/rotation   3 floats, Euler angles in degrees
//   /tracking/trackers/head/position, /tracking/trackers/head/rotation
// in Unity's world (left-handed, +Y up, +Z forward, Euler order z, x, y: q = qy ⊗ qx ⊗ qz). One track
// per tracker, "tracker-N" or "head", made on its first message. Like StreamParser for JSON Lines, it
// is the whole of what a sender's bytes reach, so it can be fed datagrams without a socket (the fuzz
// target does). Frame, pairing and time: docs/devices.md#osc-trackers; bounds: docs/reading.md#limits
//
// Frame. Ours is right-handed, +Y up: mirroring Unity's z axis maps one onto the other. A position
// (x, y, z) becomes (x, y, −z); a rotation R becomes M R M (M = diag(1, 1, −1)), which for Unity's
// Euler angles (ex, ey, ez) is q = qy(−ey) ⊗ qx(−ex) ⊗ qz(ez), each q·(θ) the right-handed rotation
// by θ about that axis (equivalently Unity's quaternion (w, x, y, z) becomes (w, −x, −y, z)).
//
// Pairing. A sample is made when a tracker's pair is complete: a position and a rotation, both
// received since its last sample, in either order, in one bundle or in separate datagrams. A second
// position before any rotation (a sender of positions only, or a lost datagram) first makes a sample
// of the waiting one with the tracker's latest rotation (identity before any); a second rotation
// before any position replaces the waiting one. A half still waiting at the end is lost.
//
// Time. OSC messages carry no time stamp, and bundle time tags are the sender's wish of when to act
// (usually "immediately"), so a sample's t is the arrival time of the datagram that completed it, in
// seconds since `origin`; two samples of a tracker completed by one datagram are 1 µs apart.
//
// Bad input. liblo decodes the messages (lo_message_deserialise); bundles, nested too, are unpacked
// here. A datagram or message that is not such a tracker message (not OSC, a malformed bundle, an
// unknown address, type tags other than three floats or doubles, a non-finite value) is counted as
// malformed and skipped with a located warning (the first DeviceCounters::kMaxWarnings), never
// fatal. Before liblo sees a message, its whole layout is checked against the bytes received
// (OSC 1.0): a size that is a multiple of 4, the address and the type tags NUL-terminated and
// zero-padded inside the message, and every argument's size — fixed, a padded string, or a blob's
// declared size — inside what is left, the arguments ending exactly at the message's end. liblo
// 0.31 reads a blob's size before checking that its 4 bytes are there; a sender must not be able to
// make us read past a datagram. Bundle elements are checked the same way (size, alignment, nesting
// at most kMaxBundleDepth). A stream can create at most StreamParser::kMaxTracks (64) trackers, the
// bound of every live source: a message for a 65th is counted and skipped.

#include <smd/devices/device.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace smd::devices {

class OscDecoder {
public:
    static constexpr std::size_t kMaxDatagramBytes = 1 << 16; // the largest UDP payload
    static constexpr int kMaxBundleDepth = 8;
    static constexpr std::size_t kMaxTrackerDigits = 4; // /tracking/trackers/N: N up to 9999

    // `source` names the input in warnings ("osc 127.0.0.1:9000"); sample times count from `origin`.
    explicit OscDecoder(std::string source, Clock::time_point origin = {});

    void set_origin(Clock::time_point origin) noexcept { m_origin = origin; }
    // Decodes one datagram (at most kMaxDatagramBytes: longer ones are counted and skipped) that
    // arrived at `arrival`, appending the samples it completes, DeviceSample::track indexing tracks().
    void datagram(const unsigned char* data, std::size_t size, Clock::time_point arrival,
                  std::vector<DeviceSample>& out);

    const std::vector<TrackInfo>& tracks() const noexcept { return m_tracks; }
    std::uint64_t datagrams() const noexcept { return m_datagrams; }
    std::uint64_t malformed() const noexcept { return m_malformed; }
    const std::vector<std::string>& warnings() const noexcept { return m_warnings; }

private:
    // What a tracker has received since its last sample, and what it last had.
    struct Tracker {
        std::string name; // "1", "head"
        std::uint32_t track = 0;
        bool position_waiting = false;
        bool rotation_waiting = false;
        glm::dvec3 p{0.0};
        glm::dquat q{1.0, 0.0, 0.0, 0.0}; // the latest rotation (identity before any)
        glm::dquat waiting_q{1.0, 0.0, 0.0, 0.0};
        Clock::time_point position_arrival{};
        Clock::time_point rotation_arrival{};
        double last_t = -1.0;
    };

    void reject(const std::string& message);
    void packet(unsigned char* data, std::size_t size, int depth, std::vector<DeviceSample>& out);
    void bundle(unsigned char* data, std::size_t size, int depth, std::vector<DeviceSample>& out);
    void message(unsigned char* data, std::size_t size, std::vector<DeviceSample>& out);
    void emit(Tracker& tracker, const glm::dquat& q, Clock::time_point arrival, std::vector<DeviceSample>& out);
    Tracker* tracker_of(std::string_view name); // nullptr when the tracker is new and kMaxTracks exist

    std::string m_source;
    Clock::time_point m_origin{};
    Clock::time_point m_arrival{}; // of the datagram being decoded
    std::uint64_t m_datagrams = 0;
    std::uint64_t m_malformed = 0;
    std::vector<std::string> m_warnings;
    std::vector<unsigned char> m_buffer; // the datagram being decoded (liblo takes a mutable pointer)
    std::vector<Tracker> m_trackers;
    std::vector<TrackInfo> m_tracks;
};

} // namespace smd::devices
