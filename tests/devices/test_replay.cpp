// The replay driver and DeviceSet: takes and captures replay bit for bit (one device, several at
// once on one clock), at the requested speed, and a capture broken midway ends the replay there
// with what came before delivered and a located error. Specs: good ones parse, bad ones say why.
#include <smd/devices/device_set.hpp>
#include <smd/devices/recorder.hpp>
#include <smd/io.hpp>

#include "device_fixtures.hpp"

#include <fstream>

using Catch::Matchers::Contains;
using namespace smd::devices;
using smd::devices::test::random_take;
using smd::devices::test::require_same_samples;

namespace {

// Plays every device of `devices` to its end (bounded) into a recorder without journal.
smd::Take play(DeviceSet& devices, RecorderOptions options = {}) {
    Recorder recorder(std::move(options));
    RecordOptions run;
    run.duration = std::chrono::seconds(20); // a bound, never reached by these tests
    const RecordOutcome outcome = record(devices, recorder, run);
    CHECK(outcome.end == RecordEnd::sources_ended);
    return recorder.finish(devices);
}

smd::Take play(const std::string& spec, double speed = 0.0) {
    DeviceSet devices;
    devices.add(open_device(spec, {speed}));
    return play(devices);
}

} // namespace

TEST_CASE("replay: a take replays exactly, as fast as possible") {
    const std::string dir = smd::test::scratch_dir("replay_take");
    const smd::Take take = random_take(1, 3, 500, 1000.0);
    smd::write_take(take, dir + "/in.smd.json");
    const smd::Take input = smd::read_take(dir + "/in.smd.json");
    const smd::Take got = play("replay:" + dir + "/in.smd.json");
    require_same_samples(got, input);
    CHECK(got.device == "test-device");
    CHECK(got.tracks[0].character == "knight");
    CHECK(got.rate_hz == Approx(1000.0).epsilon(0.01));
}

TEST_CASE("replay: a capture larger than a read chunk replays exactly") {
    const std::string dir = smd::test::scratch_dir("replay_stream");
    const smd::Take take = random_take(2, 2, 2000, 200.0); // ~0.5 MB: many 64 KiB chunks
    smd::write_stream(take, dir + "/in.smd.jsonl");
    const smd::Take input = smd::read_any_take(dir + "/in.smd.jsonl");
    DeviceSet devices;
    devices.add(open_device("replay:" + dir + "/in.smd.jsonl", {0.0}));
    const smd::Take got = play(devices);
    require_same_samples(got, input);
    CHECK(devices[0].nominal_rate_hz() == 200.0);
    CHECK(got.device == "test-device");
}

TEST_CASE("replay: samples arrive at origin + t / speed") {
    const std::string dir = smd::test::scratch_dir("replay_speed");
    smd::write_take(random_take(3, 1, 100, 100.0), dir + "/in.smd.json"); // 1 s of samples
    DeviceSet devices;
    devices.add(open_device("replay:" + dir + "/in.smd.json", {4.0}));
    devices.start();
    std::vector<DeviceSample> all;
    const Clock::time_point bound = devices.origin() + std::chrono::seconds(5);
    while (!devices.all_done() && Clock::now() < bound)
        devices.wait(all, bound);
    REQUIRE(all.size() == 100);
    for (const DeviceSample& s : all) {
        const double due = s.sample.t / 4.0;
        const double arrived = std::chrono::duration<double>(s.arrival - devices.origin()).count();
        CHECK(arrived >= due - 1e-9);
        CHECK(arrived < due + 0.05); // generous: a loaded machine
    }
    const double total = std::chrono::duration<double>(all.back().arrival - devices.origin()).count();
    CHECK(total == Approx(0.25).margin(0.05));
}

TEST_CASE("replay: two devices at once give synchronized tracks on one clock") {
    const std::string dir = smd::test::scratch_dir("replay_two");
    smd::Take a = random_take(4, 1, 50, 100.0);
    smd::Take b = random_take(5, 1, 80, 100.0);
    smd::write_take(a, dir + "/a.smd.json");
    smd::write_take(b, dir + "/b.smd.json");
    DeviceSet devices;
    devices.add(open_device("replay:" + dir + "/a.smd.json", {10.0}));
    devices.add(open_device("replay:" + dir + "/b.smd.json", {10.0}));
    RecorderOptions options;
    options.track_names[0] = "left";
    options.track_names[1] = "right";
    const smd::Take got = play(devices, options);
    REQUIRE(got.tracks.size() == 2);
    a.tracks[0].id = "left";
    b.tracks[0].id = "right";
    smd::Take both;
    both.tracks = {a.tracks[0], b.tracks[0]};
    require_same_samples(got, both);

    SECTION("the host clock: both tracks' times are arrivals since the one origin") {
        DeviceSet again;
        again.add(open_device("replay:" + dir + "/a.smd.json", {10.0}));
        again.add(open_device("replay:" + dir + "/b.smd.json", {10.0}));
        RecorderOptions host;
        host.time_base = TimeBase::host;
        const smd::Take h = play(again, host);
        REQUIRE(h.tracks.size() == 2); // same ids: the second is renamed
        CHECK(h.tracks[1].id == "prop-0-2");
        for (const smd::Track& t : h.tracks)
            CHECK(t.samples.front().t >= 0.0);
        CHECK(h.tracks[0].samples.back().t == Approx(a.tracks[0].samples.back().t / 10.0).margin(0.05));
        CHECK(h.tracks[1].samples.back().t == Approx(b.tracks[0].samples.back().t / 10.0).margin(0.05));
    }
}

TEST_CASE("replay: a capture broken midway delivers what precedes the bad line, then fails naming it") {
    const std::string dir = smd::test::scratch_dir("replay_broken");
    const smd::Take take = random_take(6, 1, 3000, 1000.0);
    std::string text = smd::format_stream(take);
    std::size_t at = 0;
    for (int line = 0; line < 2001; ++line)
        at = text.find('\n', at) + 1; // header + 2000 records
    text.insert(at, "{\"track\": broken\n");
    { std::ofstream(dir + "/broken.smd.jsonl") << text; }
    DeviceSet devices;
    devices.add(open_device("replay:" + dir + "/broken.smd.jsonl", {0.0}));
    Recorder recorder(RecorderOptions{});
    const RecordOutcome outcome = record(devices, recorder, {});
    CHECK(outcome.end == RecordEnd::device_failed);
    REQUIRE(outcome.device_errors.size() == 1);
    CHECK_THAT(outcome.device_errors[0], Contains("broken.smd.jsonl: line 2002"));
    const smd::Take got = recorder.finish(devices);
    REQUIRE(got.tracks.size() == 1);
    CHECK(got.tracks[0].samples.size() == 2000);
}

TEST_CASE("replay: a sample due more than 7 days after the start is a located error, not a wait") {
    const std::string dir = smd::test::scratch_dir("replay_far");
    smd::Take take = random_take(7, 2, 50, 100.0);
    take.tracks[1].samples[40].t = 1e300;
    for (std::size_t i = 41; i < take.tracks[1].samples.size(); ++i)
        take.tracks[1].samples[i].t = 1e300 * (1.0 + double(i) * 1e-3);
    smd::write_take(take, dir + "/far.smd.json");
    const std::string id = take.tracks[1].id;
    // A take is checked whole at open: nothing plays, the track and the sample are named.
    CHECK_THROWS_WITH(open_device("replay:" + dir + "/far.smd.json", {1.0}),
                      Contains("far.smd.json: track '" + id + "', sample 40: t = 1e+300 s would fall due more than 7 days"));
    // As fast as possible there is no due time to bound: the take plays whole.
    CHECK(play("replay:" + dir + "/far.smd.json", 0.0).tracks.at(1).samples.size() == 50);
    // A speed that stretches an ordinary take past the bound is refused the same way, and says so.
    const smd::Take ordinary = random_take(8, 1, 50, 100.0);
    smd::write_take(ordinary, dir + "/ordinary.smd.json");
    CHECK_THROWS_WITH(open_device("replay:" + dir + "/ordinary.smd.json", {1e-9}),
                      Contains("after the replay starts at speed 1e-09"));

    // A capture is checked as it is read: what precedes the far record is delivered, then the
    // replay fails at its line.
    const smd::Take capture = random_take(9, 1, 3000, 1000.0);
    std::string text = smd::format_stream(capture);
    std::size_t at = 0;
    for (int line = 0; line < 2001; ++line)
        at = text.find('\n', at) + 1; // header + 2000 records, past the first read
    text.insert(at, "{\"track\":\"" + capture.tracks[0].id + "\",\"t\":1e12,\"p\":[0,0,0],\"q\":[1,0,0,0]}\n");
    { std::ofstream(dir + "/far.smd.jsonl") << text; }
    DeviceSet devices;
    devices.add(open_device("replay:" + dir + "/far.smd.jsonl", {1000.0})); // 3 s of take in 3 ms
    Recorder recorder(RecorderOptions{});
    const RecordOutcome outcome = record(devices, recorder, {});
    CHECK(outcome.end == RecordEnd::device_failed);
    REQUIRE(outcome.device_errors.size() == 1);
    CHECK_THAT(outcome.device_errors[0], Contains("far.smd.jsonl: line 2002: record: t = 1e+12 s would fall due"));
    CHECK(recorder.finish(devices).tracks.at(0).samples.size() == 2000);
}

TEST_CASE("specs: the forms parse, bad ones are SpecErrors that say what is expected") {
    CHECK(parse_spec("replay:x.smd.json").path == "x.smd.json");
    CHECK(parse_spec("stdin").kind == DeviceKind::stdin_stream);
    const DeviceSpec u = parse_spec("udp:9000");
    CHECK((u.kind == DeviceKind::udp && u.host == "127.0.0.1" && u.port == 9000));
    const DeviceSpec v = parse_spec("udp:0.0.0.0:1234");
    CHECK((v.host == "0.0.0.0" && v.port == 1234));
    CHECK(parse_spec("udp:[::1]:5").host == "::1");
    const DeviceSpec o = parse_spec("osc:9001");
    CHECK((o.kind == DeviceKind::osc && o.host == "127.0.0.1" && o.port == 9001));
    CHECK(parse_spec("osc:0.0.0.0:7").host == "0.0.0.0");
    CHECK((parse_spec("spacemouse").kind == DeviceKind::spacemouse && parse_spec("spacemouse").index == 0));
    CHECK(parse_spec("spacemouse:2").index == 2);
    const DeviceSpec s = parse_spec("survive-rec:vive.rec.gz");
    CHECK((s.kind == DeviceKind::survive_rec && s.path == "vive.rec.gz"));
    for (const char* bad : {"", "replay:", "udp:", "udp:70000", "udp:host:x", "udp::5", "usb:1", "stdinx",
                            "osc:", "osc:x", "spacemouse:", "spacemouse:-1", "spacemouse:a", "survive-rec:"}) {
        INFO(bad);
        CHECK_THROWS_AS(parse_spec(bad), SpecError);
        CHECK_THAT(smd::test::error_of([&] { parse_spec(bad); }), Contains("expected replay:FILE"));
    }
    const TrackSpec track = parse_track_spec("left=udp:9000");
    CHECK((track.id == "left" && track.device.port == 9000));
    for (const char* bad : {"left", "=udp:9000", "left=usb"}) {
        INFO(bad);
        CHECK_THROWS_AS(parse_track_spec(bad), SpecError);
    }
    CHECK(enumerate().size() == 6);
    CHECK_THAT(smd::test::error_of([] { open_device("replay:/no/such/file.smd.json"); }),
               Contains("/no/such/file.smd.json") && Contains("cannot open"));
    CHECK_THROWS_AS(open_device("replay:x", {-1.0}), SpecError);
}
