#pragma once
// The recorder's journal: a smd-stream/1 capture (header line, then one record a line) appended
// while recording, so that a crash loses at most the last moments. Durability policy
// (docs/devices.md#ending-and-losing-nothing): every batch of samples is handed to the kernel with
// write(2) as soon as it is journalled (no user-space buffer, so a killed process — even kill -9 —
// loses nothing already written); a background thread runs fdatasync(2) every half sync_interval
// (default 100 ms) while anything written is unsynced, so that a power loss or a kernel crash loses
// at most about sync_interval, and so that the recording thread never waits for the disk.
// recover_journal() rebuilds the take, tolerating a cut last line.

#include <smd/devices/device.hpp>
#include <smd/take.hpp>

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace smd::devices {

class Journal {
public:
    // Creates `path` and holds an exclusive flock(2) on it while open. Refuses (Error) when it
    // exists with content: it may be an interrupted recording's (--recover). An existing empty one
    // is taken over, unless a running recording holds it ("in use"): a recording that failed to
    // start or died before its first sample does not block the next one.
    explicit Journal(std::string path, Clock::duration sync_interval = std::chrono::milliseconds(100));
    Journal(const Journal&) = delete;
    Journal& operator=(const Journal&) = delete;
    // Syncs and closes; the file stays when anything was appended, an empty one is removed.
    ~Journal();

    const std::string& path() const noexcept { return m_path; }
    // Writes `lines` (complete lines) to the kernel now. Throws Error when writing failed, or when
    // the background sync did.
    void append(std::string_view lines);
    // fdatasync now, in the calling thread (the end of a recording). Throws Error when it fails.
    void sync();
    std::uint64_t bytes() const noexcept { return m_bytes; }
    std::uint64_t syncs() const noexcept; // fdatasync calls so far
    // Stops syncing, closes and deletes the file (after the take has been written).
    void remove();

private:
    struct Syncer;
    void close_file() noexcept;

    std::string m_path;
    int m_fd = -1;
    std::uint64_t m_bytes = 0;
    std::unique_ptr<Syncer> m_syncer;
};

// The journal of a take written to `take_path`: "x.smd.json" → "x.smd.jsonl", else `take_path` + ".jsonl".
std::string journal_path_for(const std::string& take_path);
// The take a journal is recovered to by default: "x.smd.jsonl" → "x.smd.json", else + ".smd.json".
std::string take_path_for_journal(const std::string& journal_path);

struct Recovery {
    Take take;
    std::size_t samples = 0;
    bool truncated_last_line = false;
    std::vector<std::string> warnings; // located (the cut line)
};
// Rebuilds the take from a journal (or any smd-stream/1 capture): tracks without samples are
// dropped, rate_hz is the measured rate (recorder.hpp, measured_rate). Throws Error for a journal that
// is not a capture or holds no sample.
Recovery recover_journal(const std::string& path);

} // namespace smd::devices
