// Live sources under hostile input: a stream header nested 100,000 levels on standard input (it once
// overflowed the stack) and over UDP, OSC datagrams cut short or declaring sizes they do not hold,
// too many trackers: each is counted as malformed with a located warning, and the recording goes on.
// A recording whose device fails to start, or that ends before its first sample, leaves no journal:
// the next one with the same path starts; a journal with samples is never touched.
#include <smd/devices/device_set.hpp>
#include <smd/devices/journal.hpp>
#include <smd/devices/osc_decoder.hpp>
#include <smd/devices/recorder.hpp>
#include <smd/devices/stream_parser.hpp>
#include <smd/io.hpp>

#include "device_fixtures.hpp"

#include <lo/lo.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using namespace smd::devices;
using smd::devices::test::receive;
using smd::devices::test::record_stdin;
using smd::devices::test::send_raw;
using smd::devices::test::at;
using smd::devices::test::ScriptedDevice;

namespace {

std::string deep_header(std::size_t depth) {
    return R"({"format":"smd-stream/1","rate_hz":90,"tracks":[{"id":"a","extra":)" + std::string(depth, '[') +
           std::string(depth, ']') + "}]}\n";
}

std::string record_line(const std::string& track, double t) {
    smd::Sample s;
    s.t = t;
    s.p = {0.0, 1.0, 0.0};
    return smd::format_stream_record(track, s);
}

// An OSC string: the text, a NUL, zero padding to 4 bytes.
std::string osc_string(const std::string& text) {
    std::string out = text;
    out.push_back('\0');
    while (out.size() % 4 != 0)
        out.push_back('\0');
    return out;
}

std::string big_endian(std::uint32_t v) {
    return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8), static_cast<char>(v)};
}

// A device whose start fails (a device unplugged between open and start).
class UnstartableDevice final : public Device {
public:
    UnstartableDevice() : Device("unstartable") {}
    std::string describe() const override { return "unstartable"; }

protected:
    void on_start(Clock::time_point) override { throw smd::Error("unstartable: the device is gone"); }
    bool on_read(std::vector<DeviceSample>&, Clock::time_point) override { return false; }
};

} // namespace

TEST_CASE("stdin: a header nested 100,000 levels is counted as malformed, located, and the recording goes on") {
    const std::string dir = smd::test::scratch_dir("hostile_stdin");
    RecorderOptions options;
    options.journal_path = dir + "/deep.smd.jsonl";
    DeviceSet devices;
    Recorder recorder(options);
    const RecordOutcome outcome =
        record_stdin(deep_header(100000) + record_line("a", 0.0) + record_line("a", 0.01), devices, recorder);
    CHECK(outcome.end == RecordEnd::sources_ended);
    const DeviceCounters& counters = devices[0].counters();
    CHECK(counters.malformed_lines == 1);
    REQUIRE(counters.warnings.size() == 1);
    CHECK_THAT(counters.warnings[0], StartsWith("<stdin>: line 1: nesting deeper than 128 levels (at column "));
    const smd::Take take = recorder.finish(devices);
    REQUIRE(take.tracks.size() == 1);
    CHECK(take.tracks[0].id == "a");
    CHECK(take.tracks[0].samples.size() == 2);
    // The journal holds the samples and reads back (its header is bounded like what it came from).
    CHECK(recover_journal(options.journal_path).samples == 2);
    recorder.remove_journal();
}

TEST_CASE("stdin: a stream of nothing but hostile lines leaves no journal, and the next recording starts") {
    const std::string dir = smd::test::scratch_dir("hostile_stdin_only");
    RecorderOptions options;
    options.journal_path = dir + "/none.smd.jsonl";
    {
        DeviceSet devices;
        Recorder recorder(options);
        record_stdin(deep_header(100000) + std::string(StreamParser::kMaxLineBytes + 10, ' ') + "x\n", devices,
                     recorder);
        CHECK(devices[0].counters().malformed_lines == 2);
        CHECK(recorder.samples() == 0);
        CHECK_THAT(smd::test::error_of([&] { recorder.finish(devices); }),
                   Contains("no sample was recorded (2 malformed lines or messages skipped)"));
    }
    CHECK_FALSE(std::filesystem::exists(options.journal_path));
    Recorder again(options);
    CHECK(std::filesystem::exists(options.journal_path));
}

TEST_CASE("udp: a deeply nested header and too many tracks in datagrams are counted, not fatal") {
    DeviceSet devices;
    devices.add(open_device("udp:0"));
    const std::uint16_t port = bound_port(devices[0]);
    devices.start();
    send_raw(port, deep_header(30000)); // 60 KB: within one datagram
    std::string many;
    for (std::size_t k = 0; k <= StreamParser::kMaxTracks; ++k)
        many += record_line("t" + std::to_string(k), 0.0);
    send_raw(port, many);
    const std::vector<DeviceSample> got = receive(devices, StreamParser::kMaxTracks, 2);
    CHECK(got.size() == StreamParser::kMaxTracks);
    CHECK(devices[0].tracks().size() == StreamParser::kMaxTracks);
    const DeviceCounters& counters = devices[0].counters();
    CHECK(counters.malformed_lines == 2);
    REQUIRE(counters.warnings.size() == 2);
    const std::string name = "udp 127.0.0.1:" + std::to_string(port);
    CHECK_THAT(counters.warnings[0], StartsWith(name + ": line 1: nesting deeper than 128 levels"));
    CHECK_THAT(counters.warnings[1], StartsWith(name + ": line 66: record: track 't64' would be track 65"));
    CHECK(devices[0].state() == DeviceState::running);
    devices.stop();
}

TEST_CASE("osc: datagrams cut short or declaring sizes they do not hold are counted, not read past") {
    DeviceSet devices;
    devices.add(open_device("osc:0"));
    const std::uint16_t port = bound_port(devices[0]);
    devices.start();
    const std::string position = osc_string("/tracking/trackers/1/position");
    const std::string three_floats = std::string(12, '\0');
    const std::vector<std::pair<std::string, std::string>> hostile = {
        {position + osc_string(",fff") + std::string(8, '\0'), "arguments cut"},        // a float missing
        {position + osc_string(",b"), "a blob's size is cut"},                          // no blob at all
        {position + osc_string(",b") + big_endian(0x7FFFFFFF), "a blob of 2147483647 bytes in 0 left"},
        {position + osc_string(",s") + "abcd", "a string argument runs past"},          // no NUL
        {position + ",fff", "type tags not terminated"},                                // tags without NUL
        {position + osc_string(",fff") + three_floats + std::string(4, '\0'), "bytes after the arguments"},
        {"/tracking/trackers/1/position", "not an OSC message"},                        // 29 bytes, no NUL
        {position + osc_string(",fx") + std::string(8, '\0'), "unknown type tag 'x'"},
        {std::string("#bundle\0", 8) + std::string(8, '\0') + big_endian(0xFFFFFFFC), "malformed bundle"},
        {std::string("#bundle\0", 8) + std::string(8, '\0') + big_endian(32) + position, "no type tags"},
    };
    for (const auto& [bytes, why] : hostile)
        send_raw(port, bytes);
    // A well-formed pair still makes its sample afterwards.
    send_raw(port, position + osc_string(",fff") + three_floats);
    send_raw(port, osc_string("/tracking/trackers/1/rotation") + osc_string(",fff") + three_floats);
    const std::vector<DeviceSample> got = receive(devices, 1, hostile.size());
    CHECK(got.size() == 1);
    const DeviceCounters& counters = devices[0].counters();
    CHECK(counters.malformed_lines == hostile.size());
    REQUIRE(counters.warnings.size() == hostile.size());
    for (std::size_t i = 0; i < hostile.size(); ++i) {
        INFO(i);
        CHECK_THAT(counters.warnings[i], Contains("datagram " + std::to_string(i + 1) + ": ") &&
                                             Contains(hostile[i].second) && Contains("(skipped)"));
    }
    CHECK(devices[0].state() == DeviceState::running);
    devices.stop();
}

TEST_CASE("osc decoder: fed without a socket, bad datagrams are skipped and good ones timed from the origin") {
    const auto origin = Clock::now();
    OscDecoder decoder("fed", origin);
    std::vector<DeviceSample> out;
    const auto feed = [&](const std::string& bytes, double at_s) {
        decoder.datagram(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(),
                         origin + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(at_s)), out);
    };
    const std::string position = osc_string("/tracking/trackers/2/position");
    const auto floats = [](float a, float b, float c) {
        std::string bytes;
        for (const float f : {a, b, c}) {
            std::uint32_t bits = 0;
            std::memcpy(&bits, &f, sizeof bits);
            bytes += big_endian(bits);
        }
        return bytes;
    };
    const std::string p_message = position + osc_string(",fff") + floats(1.0f, 2.0f, 3.0f);
    const std::string q_message = osc_string("/tracking/trackers/2/rotation") + osc_string(",fff") + floats(0, 90, 0);
    std::string deep = p_message;
    for (int level = 0; level <= OscDecoder::kMaxBundleDepth; ++level)
        deep = std::string("#bundle\0", 8) + std::string(8, '\0') + big_endian(std::uint32_t(deep.size())) + deep;
    feed(deep, 0.5);                                                   // 9 bundles deep
    feed(std::string(OscDecoder::kMaxDatagramBytes + 4, '/'), 0.75);  // larger than any UDP payload
    feed(position + osc_string(",b") + big_endian(0xFFFFFFF0), 1.0); // a blob it does not hold
    feed(p_message, 2.0);
    feed(q_message, 2.5);
    REQUIRE(out.size() == 1);
    CHECK(out[0].sample.t == Approx(2.5).margin(1e-9)); // the datagram that completed the pair
    CHECK(out[0].sample.p == glm::dvec3(1.0, 2.0, -3.0));       // Unity's z mirrored
    CHECK(std::abs(out[0].sample.q.y) == Approx(std::sqrt(0.5))); // 90° about the vertical
    REQUIRE(decoder.tracks().size() == 1);
    CHECK(decoder.tracks()[0].id == "tracker-2");
    CHECK(decoder.datagrams() == 5);
    CHECK(decoder.malformed() == 3);
    REQUIRE(decoder.warnings().size() == 3);
    CHECK_THAT(decoder.warnings()[0], Contains("fed: datagram 1: bundles nested deeper than 8"));
    CHECK_THAT(decoder.warnings()[1], Contains("fed: datagram 2: a datagram of 65540 bytes (at most 65536)"));
    CHECK_THAT(decoder.warnings()[2], Contains("fed: datagram 3: '/tracking/trackers/2/position': a blob of"));
}

TEST_CASE("osc: a stream creates at most 64 trackers") {
    DeviceSet devices;
    devices.add(open_device("osc:0"));
    const std::uint16_t port = bound_port(devices[0]);
    devices.start();
    lo_address address = lo_address_new("127.0.0.1", std::to_string(port).c_str());
    REQUIRE(address != nullptr);
    for (std::size_t k = 1; k <= StreamParser::kMaxTracks + 2; ++k)
        REQUIRE(lo_send(address, ("/tracking/trackers/" + std::to_string(k) + "/position").c_str(), "fff", 1.0f, 2.0f,
                        3.0f) > 0);
    lo_address_free(address);
    receive(devices, 0, 2);
    CHECK(devices[0].tracks().size() == StreamParser::kMaxTracks);
    const DeviceCounters& counters = devices[0].counters();
    CHECK(counters.malformed_lines == 2);
    REQUIRE(counters.warnings.size() == 2);
    CHECK_THAT(counters.warnings[0],
               Contains("datagram 65: '/tracking/trackers/65/position': a tracker beyond the 64 a stream may create"));
    devices.stop();
}

TEST_CASE("journal: a failed start leaves none, and the next recording with the same path works") {
    const std::string dir = smd::test::scratch_dir("journal_failed_start");
    RecorderOptions options;
    options.journal_path = dir + "/take.smd.jsonl";
    {
        DeviceSet devices;
        devices.add(std::make_unique<UnstartableDevice>());
        Recorder recorder(options);
        CHECK(std::filesystem::exists(options.journal_path)); // created up front: refusals come early
        const RecordOutcome outcome = record(devices, recorder, {});
        CHECK(outcome.end == RecordEnd::device_failed);
        REQUIRE(outcome.device_errors.size() == 1);
        CHECK_THAT(outcome.device_errors[0], Contains("the device is gone"));
        CHECK_THAT(smd::test::error_of([&] { recorder.finish(devices); }), Contains("no sample was recorded"));
    }
    CHECK_FALSE(std::filesystem::exists(options.journal_path));
    {
        DeviceSet devices;
        devices.add(std::make_unique<ScriptedDevice>(std::vector<TrackInfo>{{"a", "", ""}},
                                                     std::vector<std::vector<DeviceSample>>{{at(0, 0.0), at(0, 0.1)}}));
        Recorder recorder(options);
        record(devices, recorder, {});
        CHECK(recorder.finish(devices).tracks.at(0).samples.size() == 2);
    }
    // What was captured stays: the journal with samples outlives its recorder, and blocks the next one.
    REQUIRE(std::filesystem::exists(options.journal_path));
    CHECK(recover_journal(options.journal_path).samples == 2);
    CHECK_THAT(smd::test::error_of([&] { Recorder blocked(options); }), Contains("--recover"));
    CHECK(recover_journal(options.journal_path).samples == 2);
}

TEST_CASE("journal: an empty one left by a dead recording is taken over, a live one's is refused") {
    const std::string dir = smd::test::scratch_dir("journal_stale");
    const std::string path = dir + "/take.smd.jsonl";
    std::ofstream(path).close(); // what a recording killed before its first sample leaves
    {
        Journal journal(path);
        CHECK_THAT(smd::test::error_of([&] { Journal second(path); }), Contains("in use by another recording"));
        journal.append("{\"format\":\"smd-stream/1\",\"rate_hz\":90}\n");
    }
    CHECK(smd::test::slurp(path) == "{\"format\":\"smd-stream/1\",\"rate_hz\":90}\n");
    CHECK_THAT(smd::test::error_of([&] { Journal third(path); }), Contains("journal exists"));
    std::filesystem::remove(path);
}
