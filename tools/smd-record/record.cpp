// smd-record's modes (record.hpp): the listing of devices, --recover, and a recording, which
// journals every sample as it arrives and, woken by SIGINT or SIGTERM through a pipe, writes the take
// atomically.
#include "record.hpp"

#include "tool_support.hpp"

#include <smd/devices/recorder.hpp>
#include <smd/devices/spacemouse.hpp>
#include <smd/io.hpp>

#include <atomic>
#include <csignal>
#include <iostream>

#include <fcntl.h>
#include <unistd.h>

namespace smd::record_tool {

namespace {

namespace dev = smd::devices;

std::atomic<bool> g_stop{false};
int g_wake[2] = {-1, -1};

extern "C" void on_signal(int) {
    g_stop.store(true);
    const char byte = 1;
    [[maybe_unused]] const ssize_t ignored = ::write(g_wake[1], &byte, 1);
}

int usage(const std::string& message) {
    std::cerr << "smd-record: error: " << message << " (see --help)\n";
    return smd::tools::kExitUsage;
}

} // namespace

int list_devices() {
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

int recover(const std::string& journal, const std::string& output, bool quiet) {
    const dev::Recovery r = dev::recover_journal(journal);
    const std::string out = output.empty() ? dev::take_path_for_journal(journal) : output;
    smd::write_take(r.take, out);
    if (!quiet) {
        for (const std::string& w : r.warnings)
            std::cerr << "smd-record: warning: " << w << "\n";
        std::cerr << "smd-record: recovered " << r.samples << " samples on " << r.take.tracks.size()
                  << " track(s) into " << out << " (the journal is kept)\n";
    }
    return smd::tools::kExitOk;
}

int record(const RecordCommand& c) {
    const std::string& output = c.output;
    const bool quiet = c.quiet;
    if (output.empty() || output == "-" || (c.device_specs.empty() && c.track_specs.empty()))
        return usage("--device SPEC (or --track ID=SPEC) and -o TAKE.smd.json are required");
    dev::RecorderOptions recorder_options;
    recorder_options.time_base = c.clock == "host" ? dev::TimeBase::host : dev::TimeBase::device;
    std::vector<std::string> specs = c.device_specs;
    try {
        for (const std::string& spec : specs)
            dev::parse_spec(spec);
        for (const std::string& t : c.track_specs) {
            const dev::TrackSpec track = dev::parse_track_spec(t);
            recorder_options.track_names[specs.size()] = track.id;
            specs.push_back(track.device.text);
        }
    } catch (const dev::SpecError& e) {
        return usage(e.what());
    }
    dev::DeviceSet devices;
    for (const std::string& spec : specs)
        devices.add(dev::open_device(spec, {c.speed}));
    if (::pipe2(g_wake, O_CLOEXEC | O_NONBLOCK) != 0) throw smd::Error("cannot create the signal pipe");
    struct sigaction action {};
    action.sa_handler = on_signal;
    sigemptyset(&action.sa_mask);
    ::sigaction(SIGINT, &action, nullptr);
    ::sigaction(SIGTERM, &action, nullptr);
    recorder_options.journal_path = dev::journal_path_for(output);
    dev::Recorder recorder(recorder_options);

    dev::RecordOptions options;
    if (c.duration) options.duration = std::chrono::duration<double>(*c.duration);
    options.wake_fd = g_wake[0];
    options.stop_requested = &g_stop;
    const bool live = smd::tools::progress_wanted(quiet);
    if (live)
        options.on_status = [](const dev::Recorder& r, const dev::DeviceSet& d) {
            std::cerr << "\r\033[K" << dev::status_line(r, d) << std::flush;
        };
    for (std::size_t i = 0; i < devices.size() && !quiet; ++i)
        std::cerr << "smd-record: recording from " << devices[i].spec() << " (" << devices[i].describe() << ") into "
                  << output << "\n";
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
                  << " track(s), " << take.rate_hz << " Hz measured; " << dev::status_line(recorder, devices) << "\n";
    for (const std::string& e : outcome.device_errors)
        std::cerr << "smd-record: error: device failed: " << e << "; the take keeps what was captured before\n";
    return outcome.device_errors.empty() ? smd::tools::kExitOk : smd::tools::kExitBadInput;
}

} // namespace smd::record_tool
