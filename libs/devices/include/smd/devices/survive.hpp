#pragma once
// Import of libsurvive recordings (the survive-rec:FILE device,
// docs/devices.md#libsurvive-recordings): the text files libsurvive writes with --record FILE, plain
// or gzip'd (FILE.gz), turned into a take. libsurvive tracks Vive / Index headsets, controllers and
// trackers with the Lighthouse base stations.
//
// Of the lines libsurvive writes, one an event a line ("TIME CODENAME TYPE ...", TIME in seconds since
// libsurvive started), only the poses are read:
//   12.345678 T20 POSE x y z qw qx qy qz
// position in metres, orientation object → world as a unit quaternion scalar first. Every other line
// (IMU "i"/"I", light "A"/"S"/"C", LH_POSE, VELOCITY, EXTERNAL_POSE, CONFIG, OPTION, INFO, BUTTON,
// comments...) is skipped and counted. A POSE line that cannot be read (not 10 fields, a field that
// is not a finite number, a quaternion whose norm is not within 0.05 of 1) is counted and skipped with
// a located warning; so is a pose whose time does not increase over its object's previous one, and
// a line longer than 1 MiB (none libsurvive writes), which is skipped unread. The file is read in
// 64 KiB pieces and only the poses are kept, so that memory follows the take, never the size a
// gzip stream expands to.
//
// One track per codename (T20, WM0, WM1, HMD...), in the order of their first pose, id = codename;
// t = the recording's own time stamps, unchanged. The take's rate_hz is measured (recorder.hpp's
// rule: the mean over tracks of (n − 1) / (t_last − t_first), to 1 mHz).
//
// Frame. libsurvive's world is right-handed with +Z up (up follows gravity); ours is right-handed
// with +Y up. One fixed rotation, −90° about X, maps theirs onto ours: a point (x, y, z) becomes
// (x, z, −y), and an orientation q becomes r ⊗ q with r = (√½, −√½, 0, 0) (w, x, y, z). Only the world
// changes: the object's own axes stay libsurvive's (a tracker's orientation relative to its body).
//
// A gzip file cut short (a crash mid-recording) keeps the complete lines read before the cut, with
// a warning (SurviveImportReport::truncated); corrupt gzip data is an error. A missing file, an
// unreadable one, or one without a single readable pose is an Error naming the file.

#include <smd/take.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace smd::devices {

struct SurviveImportReport {
    std::uint64_t lines = 0;        // lines read (empty ones included)
    std::uint64_t poses = 0;        // POSE lines kept as samples
    std::uint64_t skipped = 0;      // lines of other types, skipped
    std::uint64_t malformed = 0;    // POSE lines that could not be read
    std::uint64_t out_of_order = 0; // poses dropped: time did not increase over the object's previous one
    bool truncated = false;         // a gzip stream cut short: what came before the cut is kept
    // The first DeviceCounters::kMaxWarnings located messages about single lines, then one about the
    // truncation, if any.
    std::vector<std::string> warnings;
};

// Reads the recording at `path` (plain or gzip). Throws smd::Error naming the file when it cannot be
// read or holds no readable pose.
Take read_survive_recording(const std::string& path, SurviveImportReport* report = nullptr);

} // namespace smd::devices
