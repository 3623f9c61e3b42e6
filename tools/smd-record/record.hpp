#pragma once
// smd-record's three modes (main.cpp reads the command line): the device listing, a take rebuilt
// from a journal, and a recording.

#include <optional>
#include <string>
#include <vector>

namespace smd::record_tool {

struct RecordCommand {
    std::vector<std::string> device_specs, track_specs; // --device SPEC, --track ID=SPEC
    std::string output, clock = "device";
    double speed = 1.0;
    std::optional<double> duration;
    bool quiet = false;
};

// The kinds of device and their specs, then the connected SpaceMice, on stdout.
int list_devices();
// The take of `journal` written to `output` (default: the journal's name without the l); the
// journal is kept.
int recover(const std::string& journal, const std::string& output, bool quiet);
// Records from the devices until SIGINT, SIGTERM, --duration or the end of the sources, journalling
// every sample, then writes the take and removes the journal. Exit 1 when a device failed (the take
// keeps what was captured), 2 for a missing or bad spec.
int record(const RecordCommand& command);

} // namespace smd::record_tool
