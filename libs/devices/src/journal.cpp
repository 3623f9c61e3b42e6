// The recorder's journal (journal.hpp): an append-only smd-stream/1 file written with write(2) as
// samples arrive and fdatasync(2)ed by a background thread on a bounded interval, and its recovery
// after a crash through smd::parse_stream, which ignores a cut last line. A journal that never
// received a byte holds nothing to recover: it is removed when closed, and one left empty by a
// process that died (no one holds its lock) is taken over instead of blocking the next recording.
#include <smd/devices/journal.hpp>

#include <smd/devices/recorder.hpp>
#include <smd/io.hpp>

#include <atomic>
#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <thread>
#include <utility>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

namespace smd::devices {

namespace {

bool ends_with(const std::string& text, std::string_view suffix) {
    return text.size() >= suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

} // namespace

// The background fdatasync: wakes every half interval, syncs when bytes were written since the last
// sync. write(2) and fdatasync(2) on one descriptor from two threads are safe; the descriptor is
// closed only after the thread has been joined.
struct Journal::Syncer {
    Syncer(int fd, Clock::duration interval) : m_fd(fd), m_period(interval / 2), m_thread([this] { run(); }) {}
    ~Syncer() {
        {
            const std::lock_guard<std::mutex> lock(m_mutex);
            m_stopping = true;
        }
        m_wake.notify_one();
        m_thread.join();
    }
    Syncer(const Syncer&) = delete;
    Syncer& operator=(const Syncer&) = delete;

    void run() {
        std::unique_lock<std::mutex> lock(m_mutex);
        while (!m_stopping) {
            m_wake.wait_for(lock, m_period);
            if (m_stopping) break;
            const std::uint64_t written = m_written.load();
            if (written == m_synced) continue;
            lock.unlock();
            const int rc = ::fdatasync(m_fd);
            const int error = rc == 0 ? 0 : errno;
            lock.lock();
            if (error != 0 && error != EINVAL) m_error.store(error); // EINVAL: not syncable (a pipe)
            m_synced = written;
            m_syncs.fetch_add(1);
        }
    }

    int m_fd;
    Clock::duration m_period;
    std::atomic<std::uint64_t> m_written{0};
    std::atomic<int> m_error{0};
    std::atomic<std::uint64_t> m_syncs{0};
    std::uint64_t m_synced = 0; // guarded by m_mutex
    bool m_stopping = false;    // guarded by m_mutex
    std::mutex m_mutex;
    std::condition_variable m_wake;
    std::thread m_thread; // last: starts once the members above exist
};

namespace {

int open_retrying(const char* path, int flags) {
    int fd = -1;
    do {
        fd = ::open(path, flags, 0666);
    } while (fd < 0 && errno == EINTR);
    return fd;
}

// The lock says "a recording is writing this journal"; the kernel drops it when the process ends,
// however it ends.
bool lock(int fd) {
    int rc = 0;
    do {
        rc = ::flock(fd, LOCK_EX | LOCK_NB);
    } while (rc != 0 && errno == EINTR);
    return rc == 0;
}

} // namespace

Journal::Journal(std::string path, Clock::duration sync_interval) : m_path(std::move(path)) {
    const Location at{m_path, {}, {}, {}};
    const auto in_use = [&] { return Error(at, "journal is in use by another recording"); };
    m_fd = open_retrying(m_path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_APPEND | O_CLOEXEC);
    if (m_fd >= 0 && !lock(m_fd)) { // another recording took it over between our open and lock
        ::close(std::exchange(m_fd, -1));
        throw in_use();
    }
    if (m_fd < 0 && errno == EEXIST) {
        // An empty journal left by a recording that ended (or died) before its first sample holds
        // nothing: it is ours unless that recording still runs. One with bytes is never touched.
        m_fd = open_retrying(m_path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC | O_NOFOLLOW);
        struct stat status {};
        const bool empty_file = m_fd >= 0 && ::fstat(m_fd, &status) == 0 && S_ISREG(status.st_mode) && status.st_size == 0;
        if (empty_file && !lock(m_fd)) {
            ::close(std::exchange(m_fd, -1));
            throw in_use();
        }
        // Checked again under the lock: its owner may have written just before dying.
        if (!empty_file || ::fstat(m_fd, &status) != 0 || status.st_size != 0) {
            if (m_fd >= 0) ::close(std::exchange(m_fd, -1));
            throw Error(at, "journal exists (an interrupted recording?): rebuild its take with --recover, or remove it");
        }
    }
    if (m_fd < 0) throw Error(at, std::string("cannot create the journal: ") + std::strerror(errno));
    m_syncer = std::make_unique<Syncer>(m_fd, sync_interval);
}

Journal::~Journal() {
    if (m_fd < 0) return;
    if (m_bytes == 0) { // nothing to recover: it would only block the next recording
        remove();
        return;
    }
    ::fdatasync(m_fd);
    close_file();
}

void Journal::close_file() noexcept {
    m_syncer.reset(); // joins the thread before the descriptor goes
    if (m_fd >= 0) ::close(std::exchange(m_fd, -1));
}

void Journal::append(std::string_view lines) {
    if (m_fd < 0) throw Error(Location{m_path, {}, {}, {}}, "journal is closed");
    if (const int error = m_syncer->m_error.load(); error != 0)
        throw Error(Location{m_path, {}, {}, {}}, std::string("cannot sync the journal: ") + std::strerror(error));
    const char* data = lines.data();
    std::size_t left = lines.size();
    while (left > 0) {
        const ssize_t written = ::write(m_fd, data, left);
        if (written < 0) {
            if (errno == EINTR) continue;
            throw Error(Location{m_path, {}, {}, {}}, std::string("cannot write the journal: ") + std::strerror(errno));
        }
        data += written;
        left -= static_cast<std::size_t>(written);
    }
    m_bytes += lines.size();
    m_syncer->m_written.store(m_bytes);
}

void Journal::sync() {
    if (m_fd < 0) return;
    if (::fdatasync(m_fd) != 0 && errno != EINVAL)
        throw Error(Location{m_path, {}, {}, {}}, std::string("cannot sync the journal: ") + std::strerror(errno));
    m_syncer->m_syncs.fetch_add(1);
}

std::uint64_t Journal::syncs() const noexcept { return m_syncer ? m_syncer->m_syncs.load() : 0; }

void Journal::remove() {
    if (m_fd < 0) return; // removed already (or another recording's by now)
    // Unlinked while still locked, so that no other recording takes it over in between.
    m_syncer.reset();
    ::unlink(m_path.c_str());
    close_file();
}

std::string journal_path_for(const std::string& take_path) {
    if (ends_with(take_path, ".json")) return take_path + "l";
    return take_path + ".jsonl";
}

std::string take_path_for_journal(const std::string& journal_path) {
    if (ends_with(journal_path, ".jsonl")) return journal_path.substr(0, journal_path.size() - 1);
    return journal_path + ".smd.json";
}

Recovery recover_journal(const std::string& path) {
    ValidateOptions options;
    options.allow_empty_tracks = true; // the header names tracks that may not have sampled yet
    StreamReadResult read = read_stream(path, options);
    Recovery out;
    out.truncated_last_line = read.truncated_last_line;
    out.warnings = std::move(read.warnings);
    out.take = std::move(read.take);
    std::erase_if(out.take.tracks, [](const Track& track) { return track.samples.empty(); });
    if (out.take.tracks.empty()) throw Error(Location{display_name(path), {}, {}, {}}, "no sample to recover");
    for (const Track& track : out.take.tracks)
        out.samples += track.samples.size();
    apply_measured_rates(out.take, out.take.rate_hz);
    return out;
}

} // namespace smd::devices
