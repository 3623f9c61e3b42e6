// Reader and writer of captures, format smd-stream/1 (docs/formats.md#stream--smd-stream1-smdjsonl):
// JSON Lines, a header line then one {"track","t","p","q"} record a line, as devices and the recorder
// write them while capturing. A cut last line: docs/decisions.md#conventions.
// Also read_any_take, which reads either a take or a stream by the format it declares.
#include <smd/error.hpp>
#include <smd/file_kind.hpp>
#include <smd/io.hpp>
#include <smd/units.hpp>

#include <smd/internal/file_text.hpp>
#include <smd/internal/json.hpp>

#include <algorithm>
#include <charconv>
#include <map>
#include <vector>

namespace smd {

namespace {

using json::Json;

constexpr std::string_view kStreamFormat = "smd-stream/1";


struct Line {
    std::size_t number = 0; // 1-based
    std::string_view text;
    bool terminated = false; // followed by '\n': written completely
};

bool blank(std::string_view text) {
    return std::all_of(text.begin(), text.end(), [](char c) { return c == ' ' || c == '\t' || c == '\r'; });
}

std::vector<Line> non_blank_lines(std::string_view text) {
    std::vector<Line> lines;
    std::size_t number = 1;
    std::size_t start = 0;
    while (start < text.size()) {
        std::size_t end = text.find('\n', start);
        if (end == std::string_view::npos) end = text.size();
        std::string_view line = text.substr(start, end - start);
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        if (!blank(line)) lines.push_back({number, line, end < text.size()});
        start = end + 1;
        ++number;
    }
    return lines;
}

// One record line read straight into a sample (no document tree): {"track","t","p","q"}; other
// members are skipped (records carry nothing a take keeps).
struct Record {
    std::string_view track;
    Sample sample;
};

void read_vector(json::Reader& reader, std::string_view key, double* out, std::size_t n, const char* shape) {
    const std::string where = json::member_where("", key);
    const std::size_t at = reader.offset();
    if (reader.peek() != json::Kind::array)
        reader.fail("expected an array of " + std::to_string(n) + " numbers " + shape, where);
    const json::Reader::RowResult row = reader.number_row(out, n);
    if (row.bad_entry) {
        const std::string_view raw = reader.skip();
        reader.fail_at(row.bad_offset,
                       "entry " + std::to_string(*row.bad_entry) + " is not a number (" +
                           std::string(raw.substr(0, 40)) + ")",
                       where);
    }
    if (row.count != n) reader.fail_at(at, "expected an array of " + std::to_string(n) + " numbers " + shape, where);
}

Record read_record(json::Reader& reader, std::string& track_buffer) {
    Record record;
    reader.expect(json::Kind::object, "record");
    const std::size_t start = reader.offset();
    reader.begin_object();
    bool has_track = false;
    bool has_t = false;
    bool has_p = false;
    bool has_q = false;
    double p[3] = {};
    double q[4] = {};
    std::string_view key;
    while (reader.next_member(key)) {
        if (key == "track") {
            reader.expect(json::Kind::string, "member 'track'");
            track_buffer.assign(reader.string());
            has_track = true;
        } else if (key == "t") {
            reader.expect(json::Kind::number, "member 't'");
            record.sample.t = reader.number();
            has_t = true;
        } else if (key == "p") {
            read_vector(reader, "p", p, 3, "[x, y, z]");
            has_p = true;
        } else if (key == "q") {
            read_vector(reader, "q", q, 4, "[w, x, y, z]");
            has_q = true;
        } else {
            reader.skip();
        }
    }
    reader.finish();
    for (const auto& [present, name] : {std::pair{has_track, "track"}, {has_t, "t"}, {has_p, "p"}, {has_q, "q"}})
        if (!present) reader.fail_at(start, std::string("missing member '") + name + "'", "");
    record.track = track_buffer;
    record.sample.p = glm::dvec3(p[0], p[1], p[2]);
    record.sample.q = glm::dquat(q[0], q[1], q[2], q[3]);
    return record;
}

// validate_take names "track 'id', sample i"; in a capture the line of that record is what a person
// looks for, so it is added to the location.
Error with_record_line(const Error& error, const Take& take, const std::vector<std::vector<std::size_t>>& lines) {
    const std::string& where = error.location().where;
    const std::string_view prefix = "track '";
    const std::string_view middle = "', sample ";
    const std::size_t at = where.rfind(middle);
    if (where.rfind(prefix, 0) != 0 || at == std::string::npos || at < prefix.size()) return error;
    const std::string id = where.substr(prefix.size(), at - prefix.size());
    std::size_t sample = 0;
    const char* digits = where.data() + at + middle.size();
    const auto [end, ec] = std::from_chars(digits, where.data() + where.size(), sample);
    if (ec != std::errc() || end != where.data() + where.size()) return error;
    for (std::size_t i = 0; i < take.tracks.size() && i < lines.size(); ++i) {
        if (take.tracks[i].id != id || sample >= lines[i].size()) continue;
        Location location = error.location();
        location.line = lines[i][sample];
        return Error(std::move(location), error.message());
    }
    return error;
}

void append_header_fields(std::string& out, const Take& take) {
    out += "{\"format\":" + json::quote(kStreamFormat);
    out += ",\"rate_hz\":" + json::number(take.rate_hz);
    if (!take.device.empty()) out += ",\"device\":" + json::quote(take.device);
    out += ",\"units\":\"m\"";
    const Json extras = json::parse_extras(take.extra_json, "take extra_json");
    for (const auto& [key, value] : extras.items()) {
        if (key == "format" || key == "rate_hz" || key == "device" || key == "units" || key == "tracks") continue;
        out += ',' + json::quote(key) + ':' + json::compact(value);
    }
}

} // namespace

StreamReadResult parse_stream(std::string_view text, const std::string& source, const ValidateOptions& options) {
    reject_foreign_file(text, source, "an smd-stream/1 capture stream (JSON Lines)");
    const std::vector<Line> lines = non_blank_lines(text);
    if (lines.empty()) throw Error(Location{source, {}, {}, {}}, "empty stream: no header line");

    StreamReadResult result;
    Take& take = result.take;
    const Line& header_line = lines.front();
    const json::Document header_document = json::parse_located(header_line.text, source, header_line.number);
    const json::Context header_ctx(header_document);
    const Json& header = header_document.root;
    json::check_format(header, header_ctx, kStreamFormat);
    take.rate_hz = json::get_number(json::require(header, "rate_hz", header_ctx, ""), header_ctx, "member 'rate_hz'");
    take.device = json::optional_string(header, "device", header_ctx, "");
    double per_metre = 1.0;
    if (const Json* units = json::find(header, "units")) {
        const std::string unit = json::get_string(*units, header_ctx, "member 'units'");
        try {
            per_metre = 1.0 / metres_per_unit(unit); // divide: see take_io.cpp
        } catch (const Error& e) {
            header_ctx.fail("member 'units'", e.message());
        }
    }
    std::map<std::string, std::size_t, std::less<>> index; // track id → position in take.tracks
    if (const Json* tracks = json::find(header, "tracks")) {
        json::expect_array(*tracks, header_ctx, "member 'tracks'");
        for (std::size_t i = 0; i < tracks->size(); ++i) {
            const Json& entry = (*tracks)[i];
            const std::string at = json::indexed("tracks", i);
            json::expect_object(entry, header_ctx, at);
            Track track;
            track.id =
                json::get_string(json::require(entry, "id", header_ctx, at), header_ctx, json::member_where(at, "id"));
            track.character = json::optional_string(entry, "character", header_ctx, at);
            track.extra_json = json::collect_extras(entry, {"id", "character"});
            index.emplace(track.id, take.tracks.size()); // a duplicate id is reported by validate_take
            take.tracks.push_back(std::move(track));
        }
    }
    take.extra_json = json::collect_extras(header, {"format", "rate_hz", "device", "units", "tracks"});

    std::vector<std::vector<std::size_t>> sample_lines; // per track, the line of each sample
    std::string track_buffer;
    for (std::size_t n = 1; n < lines.size(); ++n) {
        const Line& line = lines[n];
        json::Reader reader(line.text, source, line.number, json::Limits{json::kMaxDepth});
        Record record;
        try {
            record = read_record(reader, track_buffer);
        } catch (const Error& e) {
            const bool syntax = e.message().rfind("syntax error", 0) == 0;
            if (syntax && n + 1 == lines.size() && !line.terminated) {
                result.truncated_last_line = true;
                result.warnings.push_back(format_location(Location{source, line.number, {}, {}}) +
                                          ": truncated last record ignored");
                break;
            }
            throw;
        }
        Sample& s = record.sample;
        if (per_metre != 1.0) s.p /= per_metre;
        auto it = index.find(record.track);
        if (it == index.end()) {
            it = index.emplace(std::string(record.track), take.tracks.size()).first;
            Track track;
            track.id = std::string(record.track);
            take.tracks.push_back(std::move(track));
        }
        take.tracks[it->second].samples.push_back(s);
        if (sample_lines.size() < take.tracks.size()) sample_lines.resize(take.tracks.size());
        sample_lines[it->second].push_back(line.number);
        ++result.records;
    }
    try {
        validate_take(take, source, options);
    } catch (const Error& e) {
        throw with_record_line(e, take, sample_lines);
    }
    return result;
}

StreamReadResult read_stream(const std::string& path, const ValidateOptions& options) {
    return parse_stream(internal::FileText(path).view(), display_name(path), options);
}

std::string format_stream_header(const Take& take) {
    std::string out;
    append_header_fields(out, take);
    out += ",\"tracks\":[";
    for (std::size_t i = 0; i < take.tracks.size(); ++i) {
        const Track& track = take.tracks[i];
        if (i > 0) out += ',';
        out += "{\"id\":" + json::quote(track.id);
        if (!track.character.empty()) out += ",\"character\":" + json::quote(track.character);
        const Json extras = json::parse_extras(track.extra_json, "track '" + track.id + "' extra_json");
        for (const auto& [key, value] : extras.items()) {
            if (key == "id" || key == "character") continue;
            out += ',' + json::quote(key) + ':' + json::compact(value);
        }
        out += '}';
    }
    out += "]}\n";
    return out;
}

std::string format_stream_record(const std::string& track_id, const Sample& sample) {
    using json::number;
    std::string out = "{\"track\":" + json::quote(track_id);
    out += ",\"t\":" + number(sample.t);
    out += ",\"p\":[" + number(sample.p.x) + ',' + number(sample.p.y) + ',' + number(sample.p.z) + ']';
    out += ",\"q\":[" + number(sample.q.w) + ',' + number(sample.q.x) + ',' + number(sample.q.y) + ',' +
           number(sample.q.z) + "]}\n";
    return out;
}

std::string format_stream(const Take& take) {
    std::string out = format_stream_header(take);
    for (const SampleRef& r : time_order(take))
        out += format_stream_record(take.tracks[r.track].id, take.tracks[r.track].samples[r.sample]);
    return out;
}

void write_stream(const Take& take, const std::string& path) { write_text_atomic(path, format_stream(take)); }

Take read_any_take(const std::string& path, const ValidateOptions& options) {
    const std::string source = display_name(path);
    const internal::FileText file(path);
    const std::string_view text = file.view();
    reject_foreign_file(text, source, "a take (smd-take/1 or smd-stream/1 JSON)");
    const std::optional<std::string> declared = json::declared_format(text);
    if (declared && declared->rfind("smd-take/", 0) == 0) return parse_take(text, source, options);
    if (declared && declared->rfind("smd-stream/", 0) == 0) return parse_stream(text, source, options).take;
    if (declared)
        throw Error(Location{source, {}, {}, {}},
                    "not a take: its format is '" + *declared + "' (expected smd-take/1 or smd-stream/1)");
    // Not JSON at all, or JSON without "format": the take reader says where and why.
    parse_take(text, source, options);
    throw Error(Location{source, {}, {}, {}}, "not a take: no \"format\" member (expected smd-take/1 or smd-stream/1)");
}

} // namespace smd
