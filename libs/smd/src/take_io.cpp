// Reader and writer of takes, format smd-take/1 (docs/formats.md#take--smd-take1-smdjson): several
// synchronized 6-DoF tracks, rows [t, x, y, z, qw, qx, qy, qz] or, with "orientation": "euler-zyx",
// [t, x, y, z, θ, φ, γ] (thesis eq. 4.3). Positions are converted to metres on load; unknown members
// are kept verbatim.
// The writer emits one sample row a line so that takes stay readable and diffable.
#include <smd/error.hpp>
#include <smd/file_kind.hpp>
#include <smd/io.hpp>
#include <smd/rotation.hpp>
#include <smd/units.hpp>

#include <smd/internal/file_text.hpp>
#include <smd/internal/json.hpp>
#include <smd/internal/take_rows.hpp>

#include <algorithm>
#include <atomic>
#include <exception>
#include <iterator>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

namespace smd {

namespace {

using json::Json;

std::atomic<std::uint64_t> g_rows_read_ahead{0};

constexpr std::string_view kTakeFormat = "smd-take/1";


// Positions are divided by units-per-metre (exactly 100 or 1000) rather than multiplied by 0.01:
// the division is correctly rounded, so "10" cm is exactly 0.1 m.
double units_per_metre(std::string_view unit, const json::Reader& reader, std::size_t at) {
    try {
        return 1.0 / metres_per_unit(std::string(unit));
    } catch (const Error& e) {
        reader.fail_at(at, e.message(), "member 'units'");
    }
}

std::string read_string(json::Reader& reader, const std::string& where) {
    reader.expect(json::Kind::string, where);
    return std::string(reader.string());
}

// Rows are streamed straight into the track's samples (no document tree). The orientation member
// may come after the samples, so a row is stored as read — q holds [qw, qx, qy, qz] or
// [θ, φ, γ, 0] — and converted when the track is complete; the first row of each length that the
// orientation could refuse is remembered with its place.
struct RowShapes {
    struct FirstOther {
        std::optional<std::size_t> sample; // the first row whose length is not the one expected
        std::size_t offset = 0;
        std::size_t length = 0;
    };
    FirstOther not_8, not_7; // for quaternion and euler-zyx rows

    void note(std::size_t sample, std::size_t offset, std::size_t length) {
        if (length != 8 && !not_8.sample) not_8 = {sample, offset, length};
        if (length != 7 && !not_7.sample) not_7 = {sample, offset, length};
    }
    // Adds what `later` noted on rows that follow, its samples counted from `base`.
    void merge(const RowShapes& later, std::size_t base) {
        for (auto [mine, theirs] : {std::pair{&not_8, &later.not_8}, std::pair{&not_7, &later.not_7}})
            if (!mine->sample && theirs->sample) *mine = {base + *theirs->sample, theirs->offset, theirs->length};
    }
};

// The row at the reader's next element, appended to `samples`; `i` is its index in the track (for
// messages and shapes).
void read_row(json::Reader& reader, std::vector<Sample>& samples, std::size_t i, const std::string& name,
              RowShapes& shapes) {
    double row[8] = {};
    const std::size_t row_start = reader.offset();
    if (reader.peek() != json::Kind::array)
        reader.fail(std::string("expected a row of numbers [t, x, y, z, qw, qx, qy, qz], got no array"),
                    name + ", sample " + std::to_string(i));
    const json::Reader::RowResult read = reader.number_row(row, 8);
    if (read.bad_entry) {
        const std::string_view raw = reader.skip();
        reader.fail_at(read.bad_offset,
                       "entry " + std::to_string(*read.bad_entry) + " is not a number (" +
                           std::string(raw.substr(0, 40)) + (raw.size() > 40 ? "…" : "") + ")",
                       name + ", sample " + std::to_string(i));
    }
    const std::size_t k = read.count;
    shapes.note(i, row_start, k);
    Sample& s = samples.emplace_back();
    s.t = row[0];
    s.p = glm::dvec3(row[1], row[2], row[3]);
    s.q = glm::dquat(row[4], row[5], row[6], k >= 8 ? row[7] : 0.0);
}

// Two threads read the rows of a large take (docs/reading.md, Speed). While this thread reads from
// the start, a second one reads from a row boundary ("]" "," "[") near the middle of what is left,
// to the end of that boundary's array. When this thread's reading arrives exactly at that boundary
// inside a samples array, the second thread's rows are the ones it would have read itself (the same
// text read by the same code), so they are appended and reading jumps to the array's end. When it
// passes the boundary otherwise (it lay in other text), or the second thread met anything but
// clean rows, that work is dropped and this thread reads on alone: results and errors are the
// sequential reader's, located as before.
class RowSpeculation {
public:
    static constexpr std::size_t kMinBytes = std::size_t{8} << 20; // below this a thread costs more than it saves

    RowSpeculation(std::string_view text, std::size_t from, double bytes_per_row, const std::string& source) {
        const std::size_t start = boundary_after(text, from);
        if (start == std::string_view::npos) return;
        try {
            m_samples.reserve(static_cast<std::size_t>(static_cast<double>(text.size() - start) / bytes_per_row * 1.02));
            m_thread = std::thread([this, text, start, source] { run(text, start, source); });
            m_start = start;
        } catch (const std::exception&) {
            // No memory or no thread to be had for it: read alone.
            std::vector<Sample>().swap(m_samples);
        }
    }
    ~RowSpeculation() { cancel(); }
    RowSpeculation(const RowSpeculation&) = delete;
    RowSpeculation& operator=(const RowSpeculation&) = delete;

    std::size_t start() const noexcept { return m_start; } // npos: none (any more)

    // Called with a row's start at or past start(): at start() exactly, waits for the second thread
    // and, when it read clean rows, appends them to `samples` and moves `reader` to the array's end.
    bool take_over(std::size_t row_start, json::Reader& reader, std::vector<Sample>& samples, std::size_t index,
                   RowShapes& shapes) {
        if (row_start != m_start) {
            cancel();
            return false;
        }
        m_start = std::string_view::npos;
        m_thread.join();
        if (!m_ok) return false;
        shapes.merge(m_shapes, index);
        samples.insert(samples.end(), m_samples.begin(), m_samples.end());
        g_rows_read_ahead.fetch_add(m_samples.size(), std::memory_order_relaxed);
        std::vector<Sample>().swap(m_samples);
        reader.resume_at(m_end - 1); // at the array's closing bracket
        return true;
    }

private:
    // The first '[' after `from` that follows "]" and "," (white space between): a row's start when
    // `from` lies inside a samples array.
    static std::size_t boundary_after(std::string_view text, std::size_t from) {
        const auto space = [](char c) { return c == ' ' || c == '\n' || c == '\r' || c == '\t'; };
        for (std::size_t at = text.find(']', from); at != std::string_view::npos; at = text.find(']', at + 1)) {
            std::size_t k = at + 1;
            while (k < text.size() && space(text[k])) ++k;
            if (k >= text.size() || text[k] != ',') continue;
            ++k;
            while (k < text.size() && space(text[k])) ++k;
            if (k < text.size() && text[k] == '[') return k;
        }
        return std::string_view::npos;
    }

    void run(std::string_view text, std::size_t start, const std::string& source) noexcept {
        try {
            json::Reader reader = json::Reader::inside_array(text, start, source);
            for (std::size_t i = 0; reader.next_element(); ++i) {
                if ((i & 1023) == 0 && m_stop.load(std::memory_order_relaxed)) return;
                read_row(reader, m_samples, i, source, m_shapes);
            }
            m_end = reader.position();
            m_ok = true;
        } catch (...) {
            // Not clean rows (or no memory): the sequential reader reads them, and says what is wrong.
        }
    }

    void cancel() noexcept {
        m_start = std::string_view::npos;
        if (!m_thread.joinable()) return;
        m_stop.store(true, std::memory_order_relaxed);
        m_thread.join();
    }

    std::size_t m_start = std::string_view::npos;
    std::thread m_thread;
    std::atomic<bool> m_stop{false};
    bool m_ok = false;
    std::size_t m_end = 0;
    std::vector<Sample> m_samples;
    RowShapes m_shapes;
};

void read_samples(json::Reader& reader, Track& track, const std::string& name, RowShapes& shapes,
                  std::optional<RowSpeculation>& speculation) {
    reader.expect(json::Kind::array, json::member_where(name, "samples"));
    const std::size_t array_start = reader.offset();
    reader.begin_array();
    for (std::size_t i = 0; reader.next_element(); ++i) {
        const std::size_t row_start = reader.offset();
        if (i == 64) {
            // Reserve from the size of the first rows and what is left of the text: one allocation
            // for a single-track take instead of doubling (the peak of the growth is 1.5 times the
            // samples); a take with several tracks gives the spare capacity back below.
            const double per_row = std::max(static_cast<double>(row_start - array_start) / 64.0, 17.0);
            const std::size_t left = reader.text().size() - row_start;
            track.samples.reserve(64 + static_cast<std::size_t>(static_cast<double>(left) / per_row * 1.02));
            // A large rest is read by two threads, split at its middle (first track only).
            if (!speculation && left >= RowSpeculation::kMinBytes && std::thread::hardware_concurrency() > 1)
                speculation.emplace(reader.text(), row_start + left / 2, per_row, reader.source());
        }
        if (speculation && row_start >= speculation->start() &&
            speculation->take_over(row_start, reader, track.samples, i, shapes))
            continue;
        read_row(reader, track.samples, i, name, shapes);
    }
    if (track.samples.capacity() > track.samples.size() + track.samples.size() / 4 + 1024)
        track.samples.shrink_to_fit();
}

Track read_track(json::Reader& reader, std::size_t index, std::optional<RowSpeculation>& speculation) {
    const std::string at = json::indexed("tracks", index);
    reader.expect(json::Kind::object, at);
    const std::size_t track_start = reader.offset();
    reader.begin_object();
    Track track;
    bool has_id = false;
    bool has_samples = false;
    std::string orientation = "quaternion";
    std::size_t orientation_at = 0;
    RowShapes shapes;
    Json extras = Json::object();
    std::string_view key;
    auto name = [&] { return track.id.empty() ? at : "track '" + track.id + "'"; };
    while (reader.next_member(key)) {
        if (key == "id") {
            track.id = read_string(reader, json::member_where(at, "id"));
            has_id = true;
        } else if (key == "character") {
            track.character = read_string(reader, json::member_where(name(), "character"));
        } else if (key == "orientation") {
            orientation_at = reader.offset();
            orientation = read_string(reader, json::member_where(name(), "orientation"));
        } else if (key == "samples") {
            has_samples = true;
            read_samples(reader, track, name(), shapes, speculation);
        } else {
            std::string member(key);
            extras[member] = json::build<Json>(reader);
        }
    }
    if (!has_id) reader.fail_at(track_start, "missing member 'id'", at);
    const bool euler = orientation == "euler-zyx";
    if (!euler && orientation != "quaternion")
        reader.fail_at(orientation_at, "unknown orientation '" + orientation + "' (expected quaternion or euler-zyx)",
                       json::member_where(name(), "orientation"));
    if (!has_samples) reader.fail_at(track_start, "missing member 'samples'", name());
    if (const RowShapes::FirstOther& bad = euler ? shapes.not_7 : shapes.not_8; bad.sample) {
        const std::size_t length = bad.length;
        reader.fail_at(bad.offset,
                       std::string("expected a row of ") + (euler ? "7" : "8") + " numbers " +
                           (euler ? "[t, x, y, z, theta, phi, gamma]" : "[t, x, y, z, qw, qx, qy, qz]") + ", got " +
                           std::to_string(length) + " values",
                       name() + ", sample " + std::to_string(*bad.sample));
    }
    if (euler)
        for (Sample& s : track.samples)
            s.q = quat_from_euler_zyx(s.q.w, s.q.x, s.q.y);
    if (!extras.empty()) track.extra_json = json::compact(extras);
    return track;
}

} // namespace

std::uint64_t internal::rows_read_ahead() noexcept { return g_rows_read_ahead.load(std::memory_order_relaxed); }

Take parse_take(std::string_view text, const std::string& source, const ValidateOptions& options) {
    reject_foreign_file(text, source, "an smd-take/1 take (JSON)");
    json::Reader reader(text, source, {}, json::Limits{json::kMaxDepth});
    std::optional<RowSpeculation> speculation; // a second thread for a large take's rows
    if (reader.peek() != json::Kind::object)
        reader.fail("expected a JSON object with \"format\": \"" + std::string(kTakeFormat) + "\", got " +
                        json::kind_name(reader.peek()),
                    "");
    reader.begin_object();
    Take take;
    bool has_format = false;
    bool has_rate = false;
    bool has_tracks = false;
    double per_metre = 1.0;
    Json extras = Json::object();
    std::string_view key;
    while (reader.next_member(key)) {
        if (key == "format") {
            const std::size_t at = reader.offset();
            const std::string declared = read_string(reader, "member 'format'");
            if (declared != kTakeFormat) {
                if (declared.rfind("smd-take/", 0) == 0)
                    reader.fail_at(at, "unknown format version '" + declared + "' (this build reads " +
                                           std::string(kTakeFormat) + ")", "");
                reader.fail_at(at, "format is '" + declared + "', expected " + std::string(kTakeFormat), "");
            }
            has_format = true;
        } else if (key == "rate_hz") {
            reader.expect(json::Kind::number, "member 'rate_hz'");
            take.rate_hz = reader.number();
            has_rate = true;
        } else if (key == "units") {
            const std::size_t at = reader.offset();
            per_metre = units_per_metre(read_string(reader, "member 'units'"), reader, at);
        } else if (key == "device") {
            take.device = read_string(reader, "member 'device'");
        } else if (key == "tracks") {
            reader.expect(json::Kind::array, "member 'tracks'");
            reader.begin_array();
            has_tracks = true;
            for (std::size_t i = 0; reader.next_element(); ++i)
                take.tracks.push_back(read_track(reader, i, speculation));
        } else {
            std::string member(key);
            extras[member] = json::build<Json>(reader);
        }
    }
    reader.finish();
    const Location top{source, {}, {}, {}};
    if (!has_format) throw Error(top, "missing member 'format'");
    if (!has_rate) throw Error(top, "missing member 'rate_hz'");
    if (!has_tracks) throw Error(top, "missing member 'tracks'");
    if (per_metre != 1.0)
        for (Track& track : take.tracks)
            for (Sample& s : track.samples)
                s.p /= per_metre;
    if (!extras.empty()) take.extra_json = json::compact(extras);
    validate_take(take, source, options);
    return take;
}

Take read_take(const std::string& path, const ValidateOptions& options) {
    return parse_take(internal::FileText(path).view(), display_name(path), options);
}

std::string format_take(const Take& take) {
    using json::number;
    using json::quote;
    std::string out = "{\n";
    out += "  \"format\": " + quote(kTakeFormat) + ",\n";
    out += "  \"rate_hz\": " + number(take.rate_hz) + ",\n";
    out += "  \"units\": \"m\",\n";
    if (!take.device.empty()) out += "  \"device\": " + quote(take.device) + ",\n";
    static constexpr std::string_view known_top[] = {"format", "rate_hz", "units", "device", "tracks"};
    const Json extras = json::parse_extras(take.extra_json, "take extra_json");
    for (const auto& [key, value] : extras.items()) {
        if (std::find(std::begin(known_top), std::end(known_top), key) != std::end(known_top)) continue;
        out += "  " + quote(key) + ": " + json::pretty(value, 2) + ",\n";
    }
    out += "  \"tracks\": [";
    for (std::size_t i = 0; i < take.tracks.size(); ++i) {
        const Track& track = take.tracks[i];
        out += i == 0 ? "\n" : ",\n";
        out += "    {\n";
        out += "      \"id\": " + quote(track.id) + ",\n";
        if (!track.character.empty()) out += "      \"character\": " + quote(track.character) + ",\n";
        static constexpr std::string_view known_track[] = {"id", "character", "orientation", "samples"};
        const Json track_extras = json::parse_extras(track.extra_json, "track '" + track.id + "' extra_json");
        for (const auto& [key, value] : track_extras.items()) {
            if (std::find(std::begin(known_track), std::end(known_track), key) != std::end(known_track)) continue;
            out += "      " + quote(key) + ": " + json::pretty(value, 6) + ",\n";
        }
        out += "      \"samples\": [";
        for (std::size_t k = 0; k < track.samples.size(); ++k) {
            const Sample& s = track.samples[k];
            out += k == 0 ? "\n        [" : ",\n        [";
            const double row[8] = {s.t, s.p.x, s.p.y, s.p.z, s.q.w, s.q.x, s.q.y, s.q.z};
            for (std::size_t c = 0; c < 8; ++c) {
                if (c > 0) out += ", ";
                out += number(row[c]);
            }
            out += ']';
        }
        out += track.samples.empty() ? "]\n" : "\n      ]\n";
        out += "    }";
    }
    out += take.tracks.empty() ? "]\n" : "\n  ]\n";
    out += "}\n";
    return out;
}

void write_take(const Take& take, const std::string& path) { write_text_atomic(path, format_take(take)); }

} // namespace smd
