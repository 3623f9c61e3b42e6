// The recorder: every sample journalled as it arrives (a smd-stream/1 capture that recovers to the
// take), a cut last line tolerated on recovery, an existing journal never overwritten, the time
// bases, out-of-order samples and dropouts counted, measured rates, track naming, and the ways a
// recording ends (sources, duration, stop request, device failure).
#include <smd/devices/recorder.hpp>
#include <smd/io.hpp>

#include "device_fixtures.hpp"

#include <filesystem>
#include <fstream>

using Catch::Matchers::Contains;
using namespace smd::devices;
using smd::devices::test::at;
using smd::devices::test::random_take;
using smd::devices::test::require_same_samples;
using smd::devices::test::ScriptedDevice;

TEST_CASE("recorder: the journal holds every sample and recovers to the take") {
    const std::string dir = smd::test::scratch_dir("recorder_journal");
    const smd::Take take = random_take(21, 2, 400, 1000.0);
    smd::write_take(take, dir + "/in.smd.json");
    DeviceSet devices;
    devices.add(open_device("replay:" + dir + "/in.smd.json", {0.0}));
    RecorderOptions options;
    options.journal_path = journal_path_for(dir + "/out.smd.json");
    CHECK(options.journal_path == dir + "/out.smd.jsonl");
    Recorder recorder(options);
    const RecordOutcome outcome = record(devices, recorder, {});
    CHECK(outcome.end == RecordEnd::sources_ended);
    CHECK(recorder.latency().batches > 0);
    const smd::Take finished = recorder.finish(devices);
    const smd::Take input = smd::read_take(dir + "/in.smd.json");
    require_same_samples(finished, input);

    // The journal is a capture of the same samples (what a crash would have left).
    REQUIRE(std::filesystem::exists(options.journal_path));
    CHECK(smd::detect_format(smd::test::slurp(options.journal_path)) == smd::Format::stream);
    const Recovery recovered = recover_journal(options.journal_path);
    require_same_samples(recovered.take, input);
    CHECK(recovered.samples == 800);
    CHECK_FALSE(recovered.truncated_last_line);
    CHECK(recovered.take.rate_hz == finished.rate_hz);
    CHECK(recovered.take.device == "test-device");

    SECTION("a cut last line is tolerated and reported") {
        std::string text = smd::test::slurp(options.journal_path);
        text.resize(text.size() - 20);
        std::ofstream(dir + "/cut.smd.jsonl") << text;
        const Recovery cut = recover_journal(dir + "/cut.smd.jsonl");
        CHECK(cut.truncated_last_line);
        CHECK(cut.samples == 799);
        REQUIRE(cut.warnings.size() == 1);
        CHECK_THAT(cut.warnings[0], Contains("truncated"));
        CHECK(take_path_for_journal(dir + "/cut.smd.jsonl") == dir + "/cut.smd.json");
    }
    SECTION("reset starts a new journal") {
        recorder.reset();
        CHECK(recorder.samples() == 0);
        CHECK(recorder.stats().empty());
        CHECK(smd::test::slurp(options.journal_path).empty());
        recorder.remove_journal();
    }
    SECTION("an existing journal is never overwritten") {
        CHECK_THAT(smd::test::error_of([&] { Recorder again(options); }),
                   Contains("out.smd.jsonl") && Contains("--recover"));
        recorder.remove_journal();
        CHECK_FALSE(std::filesystem::exists(options.journal_path));
    }
}

TEST_CASE("recorder: device time keeps stamps and drops what does not increase, host time nudges") {
    const auto run = [](TimeBase base) {
        DeviceSet devices;
        devices.add(
            std::make_unique<ScriptedDevice>(std::vector<TrackInfo>{{"a", "", ""}},
                                             std::vector<std::vector<DeviceSample>>{
                                                 {at(0, 0.0), at(0, 0.01), at(0, 0.01), at(0, 0.005)}, {at(0, 0.02)}}));
        RecorderOptions options;
        options.time_base = base;
        Recorder recorder(options);
        record(devices, recorder, {});
        return std::make_pair(recorder.finish(devices), recorder.stats()[0]);
    };
    const auto [device_take, device_stats] = run(TimeBase::device);
    REQUIRE(device_take.tracks[0].samples.size() == 3);
    CHECK(device_take.tracks[0].samples[2].t == 0.02);
    CHECK(device_stats.out_of_order == 2);
    const auto [host_take, host_stats] = run(TimeBase::host);
    REQUIRE(host_take.tracks[0].samples.size() == 5); // one arrival time a batch: nudged by 1 µs
    CHECK(host_stats.out_of_order == 0);
    CHECK(host_take.tracks[0].samples[1].t == Approx(host_take.tracks[0].samples[0].t + 1e-6));
}

TEST_CASE("recorder: dropouts, measured rates, track names") {
    std::vector<DeviceSample> a, b;
    for (int i = 0; i < 100; ++i)
        a.push_back(at(0, (i < 50 ? i : i + 10) / 100.0)); // one 110 ms gap at 100 Hz
    for (int i = 0; i < 40; ++i)
        b.push_back(at(1, i / 50.0));
    std::vector<DeviceSample> both = a;
    both.insert(both.end(), b.begin(), b.end());
    DeviceSet devices;
    devices.add(std::make_unique<ScriptedDevice>(std::vector<TrackInfo>{{"x", "hero", ""}, {"y", "", ""}},
                                                 std::vector<std::vector<DeviceSample>>{both}, 100.0));
    RecorderOptions options;
    options.track_names[0] = "wand";
    Recorder recorder(options);
    record(devices, recorder, {});
    const smd::Take take = recorder.finish(devices);
    REQUIRE(take.tracks.size() == 2);
    CHECK(take.tracks[0].id == "wand");
    CHECK(take.tracks[0].character == "hero");
    CHECK(take.tracks[1].id == "wand.y");
    CHECK(recorder.stats()[0].dropouts == 1);
    CHECK(recorder.stats()[1].dropouts ==
          0); // 50 Hz is slower than nominal, but no gap > 2.5 periods of 100 Hz? 20 ms < 25 ms
    CHECK(measured_rate(take.tracks[0]) == Approx(99.0 / 1.09));
    CHECK(measured_rate(take.tracks[1]) == Approx(50.0));
    CHECK(take.rate_hz == Approx((99.0 / 1.09 + 50.0) / 2.0).margin(0.001));
    CHECK_THAT(take.tracks[1].extra_json, Contains("\"measured_rate_hz\":50.0"));
    CHECK(take.device == "scripted");
    CHECK_THAT(status_line(recorder, devices), Contains("wand") && Contains("dropouts 1") && Contains("140 samples"));
}

TEST_CASE("record: ends at the duration, on a stop request, on a device failure, and nothing recorded is an error") {
    const std::string dir = smd::test::scratch_dir("record_end");
    smd::write_take(random_take(31, 1, 1000, 100.0), dir + "/in.smd.json"); // 10 s at speed 1
    {
        DeviceSet devices;
        devices.add(open_device("replay:" + dir + "/in.smd.json"));
        Recorder recorder(RecorderOptions{});
        RecordOptions options;
        options.duration = std::chrono::milliseconds(300);
        int statuses = 0;
        options.status_interval = std::chrono::milliseconds(50);
        options.on_status = [&](const Recorder&, const DeviceSet&) { ++statuses; };
        const RecordOutcome outcome = record(devices, recorder, options);
        CHECK(outcome.end == RecordEnd::duration);
        CHECK(outcome.elapsed_s == Approx(0.3).margin(0.1));
        CHECK(recorder.samples() == Approx(30).margin(10));
        CHECK(statuses >= 3);
    }
    {
        DeviceSet devices;
        devices.add(open_device("replay:" + dir + "/in.smd.json"));
        Recorder recorder(RecorderOptions{});
        const std::atomic<bool> stop{true};
        RecordOptions options;
        options.stop_requested = &stop;
        CHECK(record(devices, recorder, options).end == RecordEnd::stopped);
    }
    {
        DeviceSet devices;
        devices.add(std::make_unique<ScriptedDevice>(std::vector<TrackInfo>{{"a", "", ""}},
                                                     std::vector<std::vector<DeviceSample>>{{at(0, 0.0), at(0, 0.1)}},
                                                     0.0, "device unplugged"));
        Recorder recorder(RecorderOptions{});
        const RecordOutcome outcome = record(devices, recorder, {});
        CHECK(outcome.end == RecordEnd::device_failed);
        REQUIRE(outcome.device_errors.size() == 1);
        CHECK(outcome.device_errors[0] == "device unplugged");
        CHECK(recorder.finish(devices).tracks[0].samples.size() == 2);
        CHECK(devices[0].error() == "device unplugged");
    }
    {
        DeviceSet devices;
        devices.add(
            std::make_unique<ScriptedDevice>(std::vector<TrackInfo>{}, std::vector<std::vector<DeviceSample>>{}));
        Recorder recorder(RecorderOptions{});
        record(devices, recorder, {});
        CHECK_THAT(smd::test::error_of([&] { recorder.finish(devices); }), Contains("no sample"));
    }
}
