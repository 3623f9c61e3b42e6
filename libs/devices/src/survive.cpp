// The libsurvive import (survive.hpp) and the survive-rec:FILE device, which plays the imported take
// like a replay (replay.cpp's player, at OpenOptions::speed). zlib's gzread reads plain and gzip'd
// files alike; the file is read in chunks and only the poses are kept, so that recordings of
// hundreds of megabytes (light and IMU data are most of them) need little memory.
#include <smd/devices/survive.hpp>

#include "drivers.hpp"

#include <smd/devices/recorder.hpp>
#include <smd/validate.hpp>

#include <zlib.h>

#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <memory>
#include <optional>
#include <string_view>
#include <utility>

namespace smd::devices {

namespace {

constexpr std::size_t kChunk = 1 << 16;
constexpr std::size_t kMaxLine = 1 << 20; // longer lines (none libsurvive writes) are skipped unread
constexpr double kHalfSqrt2 = 0.70710678118654752440;

struct GzCloser {
    void operator()(gzFile_s* file) const noexcept { gzclose(file); }
};

// A number as libsurvive prints it: "%0.6f" (decimal) or, built with SURVIVE_HEX_FLOATS, "%0.6a"
// ("-0x1.8p+0"). Non-finite values (nan, inf) are refused.
std::optional<double> parse_number(std::string_view text) {
    bool negative = false;
    std::string_view digits = text;
    if (!digits.empty() && (digits.front() == '-' || digits.front() == '+')) {
        negative = digits.front() == '-';
        digits.remove_prefix(1);
    }
    double value = 0.0;
    std::from_chars_result result{};
    if (digits.size() > 2 && digits[0] == '0' && (digits[1] == 'x' || digits[1] == 'X')) {
        digits.remove_prefix(2);
        result = std::from_chars(digits.data(), digits.data() + digits.size(), value, std::chars_format::hex);
    } else {
        if (!digits.empty() && (digits.front() == '-' || digits.front() == '+')) return std::nullopt;
        result = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    }
    if (digits.empty() || result.ec != std::errc() || result.ptr != digits.data() + digits.size() ||
        !std::isfinite(value))
        return std::nullopt;
    return negative ? -value : value;
}

// libsurvive's Z-up world → ours (+Y up): −90° about X (survive.hpp).
glm::dvec3 to_world(double x, double y, double z) { return {x, z, -y}; }
glm::dquat to_world(double w, double x, double y, double z) {
    // r ⊗ q with r = (√½, −√½, 0, 0), written out.
    return {kHalfSqrt2 * (w + x), kHalfSqrt2 * (x - w), kHalfSqrt2 * (y + z), kHalfSqrt2 * (z - y)};
}

class Importer {
public:
    Importer(const std::string& path, SurviveImportReport& report) : m_path(path), m_report(report) {}

    // A line past kMaxLine, skipped unread (none libsurvive writes: a damaged or hostile file).
    void overlong_line() {
        ++m_report.lines;
        ++m_report.malformed;
        warn("a line longer than " + std::to_string(kMaxLine) + " bytes (skipped unread)");
    }

    void line(std::string_view text) {
        ++m_report.lines;
        if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
        std::array<std::string_view, 11> fields{};
        std::size_t n = 0;
        std::size_t start = text.find_first_not_of(" \t");
        while (start != std::string_view::npos) {
            const std::size_t end = text.find_first_of(" \t", start);
            if (n < fields.size()) fields[n] = text.substr(start, end - start);
            ++n;
            start = end == std::string_view::npos ? end : text.find_first_not_of(" \t", end);
        }
        if (n == 0) return; // an empty line
        // "TIME CODENAME POSE ..."; a POSE one field early (no time) is a POSE line too, malformed.
        if (!(n >= 3 && fields[2] == "POSE") && !(n >= 2 && fields[1] == "POSE")) {
            ++m_report.skipped;
            return;
        }
        if (n != 10 || fields[2] != "POSE")
            return reject("POSE line of " + std::to_string(n) +
                          " fields (expected 10: t codename POSE x y z qw qx qy qz)");
        std::array<double, 8> v{}; // t, x, y, z, qw, qx, qy, qz
        static constexpr std::array<const char*, 8> kNames = {"t", "x", "y", "z", "qw", "qx", "qy", "qz"};
        for (std::size_t i = 0; i < v.size(); ++i) {
            const std::optional<double> value = parse_number(fields[i == 0 ? 0 : i + 2]);
            if (!value) return reject(std::string("POSE: ") + kNames[i] + " is not a finite number");
            v[i] = *value;
        }
        const double norm = std::sqrt(v[4] * v[4] + v[5] * v[5] + v[6] * v[6] + v[7] * v[7]);
        if (!(std::abs(norm - 1.0) <= kQuaternionNormTolerance))
            return reject("POSE: quaternion norm " + std::to_string(norm) + " is not within 0.05 of 1");
        Track& track = track_of(fields[1]);
        if (!track.samples.empty() && !(v[0] > track.samples.back().t)) {
            ++m_report.out_of_order;
            return warn(std::string(fields[1]) + ": time " + std::to_string(v[0]) + " does not increase over " +
                        std::to_string(track.samples.back().t) + " (pose dropped)");
        }
        Sample s;
        s.t = v[0];
        s.p = to_world(v[1], v[2], v[3]);
        s.q = to_world(v[4], v[5], v[6], v[7]);
        track.samples.push_back(s);
        ++m_report.poses;
    }

    Take take() && {
        Take take;
        take.device = "libsurvive recording " + m_path;
        take.tracks = std::move(m_tracks);
        return take;
    }

private:
    Track& track_of(std::string_view codename) {
        // Few objects: a linear scan.
        for (Track& track : m_tracks)
            if (track.id == codename) return track;
        m_tracks.push_back(Track{std::string(codename), {}, {}, {}});
        return m_tracks.back();
    }

    void warn(const std::string& message) {
        if (m_report.warnings.size() < DeviceCounters::kMaxWarnings)
            m_report.warnings.push_back(format_location(Location{m_path, m_report.lines, {}, {}}) + ": " + message);
    }
    void reject(const std::string& message) {
        ++m_report.malformed;
        warn(message + " (line skipped)");
    }

    const std::string& m_path;
    SurviveImportReport& m_report;
    std::vector<Track> m_tracks;
};

} // namespace

Take read_survive_recording(const std::string& path, SurviveImportReport* report) {
    SurviveImportReport local;
    SurviveImportReport& r = report != nullptr ? *report : local;
    r = SurviveImportReport{};
    errno = 0;
    const std::unique_ptr<gzFile_s, GzCloser> file(gzopen(path.c_str(), "rb"));
    if (!file)
        throw Error(Location{path, {}, {}, {}},
                    std::string("cannot open: ") + (errno != 0 ? std::strerror(errno) : "out of memory"));
    gzbuffer(file.get(), kChunk);
    Importer importer(path, r);
    std::string pending;   // a line that spans chunks
    bool overlong = false; // skipping the rest of a line longer than kMaxLine
    std::vector<char> buffer(kChunk);
    for (;;) {
        const int got = gzread(file.get(), buffer.data(), static_cast<unsigned>(buffer.size()));
        if (got < 0) {
            const int error = errno;
            int code = Z_OK;
            const char* zlib_message = gzerror(file.get(), &code);
            // zlib's message starts with the path: the Location names it already.
            std::string message = code == Z_ERRNO ? std::strerror(error) : zlib_message;
            if (code != Z_ERRNO && message.rfind(path + ": ", 0) == 0) message.erase(0, path.size() + 2);
            if (code == Z_DATA_ERROR)
                message = "corrupt gzip data after line " + std::to_string(r.lines) + " (" + message + ")";
            throw Error(Location{path, {}, {}, {}}, "cannot read: " + message);
        }
        if (got == 0) break;
        const std::string_view chunk(buffer.data(), static_cast<std::size_t>(got));
        std::size_t start = 0;
        while (start < chunk.size()) {
            const std::size_t end = chunk.find('\n', start);
            const std::string_view piece = chunk.substr(start, end == std::string_view::npos ? end : end - start);
            if (end == std::string_view::npos) {
                if (!overlong) pending.append(piece);
                if (pending.size() > kMaxLine) {
                    pending.clear();
                    overlong = true;
                }
                break;
            }
            if (overlong) {
                importer.overlong_line();
                overlong = false;
            } else if (pending.empty()) {
                importer.line(piece);
            } else {
                pending.append(piece);
                importer.line(std::exchange(pending, std::string()));
            }
            start = end + 1;
        }
    }
    int code = Z_OK;
    gzerror(file.get(), &code);
    if (code == Z_BUF_ERROR) {
        // zlib's "unexpected end of file": the gzip stream was cut (a crash). The last, unterminated line
        // is likely cut too: it is dropped with the rest.
        r.truncated = true;
        r.warnings.push_back(path + ": the gzip stream is truncated after line " + std::to_string(r.lines) +
                             ": kept the " + std::to_string(r.lines) + " complete lines before the cut" +
                             (pending.empty() && !overlong ? "" : ", dropped the cut line"));
    } else if (overlong) {
        importer.overlong_line();
    } else if (!pending.empty()) {
        importer.line(pending); // a last line without '\n'
    }
    Take take = std::move(importer).take();
    if (take.tracks.empty())
        throw Error(Location{path, {}, {}, {}}, "not a libsurvive recording with poses: no readable POSE line in " +
                                                    std::to_string(r.lines) + " lines (" + std::to_string(r.malformed) +
                                                    " malformed, " + std::to_string(r.skipped) + " of other types)");
    apply_measured_rates(take, 90.0); // a fallback for a take of single poses, as the recorder's
    validate_take(take, path);        // renormalizes quaternions off by rounding (6 decimals)
    return take;
}

namespace detail {

std::unique_ptr<Device> open_survive_rec(const DeviceSpec& spec, const OpenOptions& options) {
    SurviveImportReport report;
    const Take take = read_survive_recording(spec.path, &report);
    TakeSource source;
    source.description = take.device;
    source.nominal_rate_hz = 0.0; // libsurvive declares none: the recorder judges dropouts by the measured rate
    source.counters.malformed_lines = report.malformed;
    source.counters.warnings = report.warnings;
    if (report.out_of_order > 0)
        source.counters.warnings.push_back(spec.path + ": " + std::to_string(report.out_of_order) +
                                           " pose(s) dropped: time did not increase over the object's previous pose");
    return play_take(spec.text, take, std::move(source), options);
}

} // namespace detail

} // namespace smd::devices
