// smd-record: records a take from devices (libs/devices), journalling every sample to TAKE.smd.jsonl
// as it arrives; on SIGINT, SIGTERM, the end of --duration or of the sources it writes the take
// atomically and removes the journal. --recover rebuilds a take from a journal left by a crash.
#include "tool_support.hpp"

#include <smd/devices/recorder.hpp>
#include <smd/devices/spacemouse.hpp>
#include <smd/io.hpp>

#include <atomic>
#include <csignal>
#include <iostream>

#include <fcntl.h>
#include <unistd.h>

namespace {

std::atomic<bool> g_stop{false};
int g_wake[2] = {-1, -1};

extern "C" void on_signal(int) {
    g_stop.store(true);
    const char byte = 1;
    [[maybe_unused]] const ssize_t ignored = ::write(g_wake[1], &byte, 1);
}

} // namespace

int main(int argc, char** argv) {
    namespace dev = smd::devices;
    CLI::App app{"Record a take (smd-take/1) from devices, losing nothing: every sample is journalled to\n"
                 "TAKE.smd.jsonl as it arrives; Ctrl-C, SIGTERM, --duration or the end of the sources\n"
                 "writes the take. Devices: replay:FILE, stdin, udp:PORT, udp:HOST:PORT (docs/devices.md).\n"
                 "Exit 0 ok, 1 bad input or a device failed (the take keeps what was captured), 2 usage.",
                 "smd-record"};
    smd::tools::add_common_flags(app, SMD_VERSION);
    std::vector<std::string> device_specs, track_specs;
    std::string output, recover, clock = "device";
    double speed = 1.0;
    std::optional<double> duration;
    bool quiet = false, list = false;
    app.add_option("-d,--device", device_specs, "device spec (repeatable)");
    app.add_option("--track", track_specs, "ID=SPEC: a device whose track is named ID (repeatable)");
    app.add_option("--duration", duration, "stop after S seconds")->check(CLI::PositiveNumber);
    app.add_option("--speed", speed, "replay speed: 1 real time, K times faster, 0 as fast as possible")
        ->capture_default_str()
        ->check(CLI::NonNegativeNumber);
    app.add_option("--clock", clock, "sample times: device (the sources' time stamps) or host (arrival)")
        ->capture_default_str()
        ->check(CLI::IsMember({"device", "host"}));
    app.add_option("-o,--output", output, "take to write (its journal: the same name + l, TAKE.smd.jsonl)");
    app.add_option("--recover", recover, "rebuild the take from this journal (default -o: its name without the l)");
    app.add_flag("--list-devices", list, "list the kinds of device and their specs, and the connected SpaceMice");
    app.add_flag("-q,--quiet", quiet, "no status line and no summary");

    const auto usage = [](const std::string& message) {
        std::cerr << "smd-record: error: " << message << " (see --help)\n";
        return smd::tools::kExitUsage;
    };
    return smd::tools::run(app, argc, argv, [&] {
        if (list) {
            for (const dev::DeviceEntry& entry : dev::enumerate())
                std::cout << entry.spec << "\t" << entry.description << "\n";
            // The devices of the kinds that can be enumerated: connected SpaceMice, by their spec.
            try {
                const std::vector<dev::spacemouse::Connected> mice = dev::spacemouse::connected();
                std::cout << "\nconnected: " << mice.size() << " SpaceMouse device(s)\n";
                for (std::size_t i = 0; i < mice.size(); ++i)
                    std::cout << "spacemouse:" << i << "\t" << dev::spacemouse::label(mice[i]) << "\n";
            } catch (const smd::Error& e) {
                std::cout << "\nconnected: cannot list USB devices (" << e.what() << ")\n";
            }
            return smd::tools::kExitOk;
        }
        if (!recover.empty()) {
            const dev::Recovery r = dev::recover_journal(recover);
            const std::string out = output.empty() ? dev::take_path_for_journal(recover) : output;
            smd::write_take(r.take, out);
            if (!quiet) {
                for (const std::string& w : r.warnings)
                    std::cerr << "smd-record: warning: " << w << "\n";
                std::cerr << "smd-record: recovered " << r.samples << " samples on " << r.take.tracks.size()
                          << " track(s) into " << out << " (the journal is kept)\n";
            }
            return smd::tools::kExitOk;
        }
        if (output.empty() || output == "-" || (device_specs.empty() && track_specs.empty()))
            return usage("--device SPEC (or --track ID=SPEC) and -o TAKE.smd.json are required");
        dev::RecorderOptions recorder_options;
        recorder_options.time_base = clock == "host" ? dev::TimeBase::host : dev::TimeBase::device;
        std::vector<std::string> specs = device_specs;
        try {
            for (const std::string& spec : specs)
                dev::parse_spec(spec);
            for (const std::string& t : track_specs) {
                const dev::TrackSpec track = dev::parse_track_spec(t);
                recorder_options.track_names[specs.size()] = track.id;
                specs.push_back(track.device.text);
            }
        } catch (const dev::SpecError& e) {
            return usage(e.what());
        }
        dev::DeviceSet devices;
        for (const std::string& spec : specs)
            devices.add(dev::open_device(spec, {speed}));
        if (::pipe2(g_wake, O_CLOEXEC | O_NONBLOCK) != 0) throw smd::Error("cannot create the signal pipe");
        struct sigaction action {};
        action.sa_handler = on_signal;
        sigemptyset(&action.sa_mask);
        ::sigaction(SIGINT, &action, nullptr);
        ::sigaction(SIGTERM, &action, nullptr);
        recorder_options.journal_path = dev::journal_path_for(output);
        dev::Recorder recorder(recorder_options);

        dev::RecordOptions options;
        if (duration) options.duration = std::chrono::duration<double>(*duration);
        options.wake_fd = g_wake[0];
        options.stop_requested = &g_stop;
        const bool live = !quiet && ::isatty(STDERR_FILENO) != 0;
        if (live)
            options.on_status = [](const dev::Recorder& r, const dev::DeviceSet& d) {
                std::cerr << "\r\033[K" << dev::status_line(r, d) << std::flush;
            };
        for (std::size_t i = 0; i < devices.size() && !quiet; ++i)
            std::cerr << "smd-record: recording from " << devices[i].spec() << " (" << devices[i].describe()
                      << ") into " << output << "\n";
        const dev::RecordOutcome outcome = dev::record(devices, recorder, options);
        if (live) std::cerr << "\r\033[K";
        for (std::size_t i = 0; i < devices.size() && !quiet; ++i)
            for (const std::string& w : devices[i].counters().warnings)
                std::cerr << "smd-record: warning: " << w << "\n";
        if (recorder.samples() == 0) recorder.remove_journal(); // an empty journal keeps nothing
        const smd::Take take = recorder.finish(devices);        // throws when nothing was recorded
        try {
            smd::write_take(take, output);
        } catch (const smd::Error& e) {
            throw smd::Error(e.location(), e.message() + "; every sample is in the journal " +
                                               recorder_options.journal_path + " (smd-record --recover)");
        }
        recorder.remove_journal();
        if (!quiet)
            std::cerr << "smd-record: " << output << ": " << recorder.samples() << " samples, " << take.tracks.size()
                      << " track(s), " << take.rate_hz << " Hz measured; " << dev::status_line(recorder, devices)
                      << "\n";
        for (const std::string& e : outcome.device_errors)
            std::cerr << "smd-record: error: device failed: " << e << "; the take keeps what was captured before\n";
        return outcome.device_errors.empty() ? smd::tools::kExitOk : smd::tools::kExitBadInput;
    });
}
