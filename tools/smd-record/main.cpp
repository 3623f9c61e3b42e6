// smd-record: records a take from devices (libs/devices), journalling every sample to TAKE.smd.jsonl
// as it arrives; on SIGINT, SIGTERM, the end of --duration or of the sources it writes the take
// atomically and removes the journal. --recover rebuilds a take from a journal left by a crash. This
// file reads the command line; record.cpp does the work.
#include "record.hpp"
#include "tool_support.hpp"

int main(int argc, char** argv) {
    namespace rt = smd::record_tool;
    CLI::App app{"Record a take (smd-take/1) from devices, losing nothing: every sample is journalled to\n"
                 "TAKE.smd.jsonl as it arrives; Ctrl-C, SIGTERM, --duration or the end of the sources\n"
                 "writes the take. Devices: replay:FILE, stdin, udp:PORT, udp:HOST:PORT (docs/devices.md).\n"
                 "Exit 0 ok, 1 bad input or a device failed (the take keeps what was captured), 2 usage.",
                 "smd-record"};
    smd::tools::add_common_flags(app, SMD_VERSION);
    rt::RecordCommand command;
    std::string recover;
    bool list = false;
    app.add_option("-d,--device", command.device_specs, "device spec (repeatable)");
    app.add_option("--track", command.track_specs, "ID=SPEC: a device whose track is named ID (repeatable)");
    app.add_option("--duration", command.duration, "stop after S seconds")->check(CLI::PositiveNumber);
    app.add_option("--speed", command.speed, "replay speed: 1 real time, K times faster, 0 as fast as possible")
        ->capture_default_str()
        ->check(CLI::NonNegativeNumber);
    app.add_option("--clock", command.clock, "sample times: device (the sources' time stamps) or host (arrival)")
        ->capture_default_str()
        ->check(CLI::IsMember({"device", "host"}));
    app.add_option("-o,--output", command.output, "take to write (its journal: the same name + l, TAKE.smd.jsonl)");
    app.add_option("--recover", recover, "rebuild the take from this journal (default -o: its name without the l)");
    app.add_flag("--list-devices", list, "list the kinds of device and their specs, and the connected SpaceMice");
    app.add_flag("-q,--quiet", command.quiet, "no status line and no summary");
    return smd::tools::run(app, argc, argv, [&] {
        if (list) return rt::list_devices();
        if (!recover.empty()) return rt::recover(recover, command.output, command.quiet);
        return rt::record(command);
    });
}
