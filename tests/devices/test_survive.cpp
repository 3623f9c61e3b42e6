// The libsurvive import (survive.hpp) and the survive-rec: device: recordings written here, plain and
// gzip'd (with zlib, as libsurvive writes them), with three objects interleaved among the other line
// types libsurvive writes, give one track per codename with the poses rotated from libsurvive's Z-up
// world into ours (+Y up); bad POSE lines and poses out of time order are counted, located and
// skipped; a gzip file cut short keeps what came before the cut; missing, corrupt and pose-less files
// are errors naming the file.
#include <smd/devices/device_set.hpp>
#include <smd/devices/recorder.hpp>
#include <smd/devices/survive.hpp>
#include <smd/validate.hpp>

#include "device_fixtures.hpp"

#include <zlib.h>

#include <filesystem>

#include <glm/gtc/quaternion.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

using Catch::Matchers::Contains;
using namespace smd::devices;
using smd::devices::test::require_same_samples;

namespace {

// One POSE as libsurvive prints it (%0.6f), and the same numbers as they are parsed.
struct Pose {
    double t, x, y, z, qw, qx, qy, qz;
};

std::string number(double v) {
    char text[64];
    std::snprintf(text, sizeof text, "%0.6f", v);
    return text;
}

std::string pose_line(const std::string& codename, const Pose& p) {
    std::string line = number(p.t) + " " + codename + " POSE";
    for (const double v : {p.x, p.y, p.z, p.qw, p.qx, p.qy, p.qz})
        line += " " + number(v);
    return line + "\r\n"; // libsurvive ends its lines with CR LF
}

// The documented change of frame, written out independently: (x, y, z) → (x, z, −y) and
// q → r ⊗ q with r = (√½, −√½, 0, 0) the rotation by −90° about X.
smd::Sample expected_sample(const Pose& p) {
    const double h = std::sqrt(0.5);
    smd::Sample s;
    s.t = std::stod(number(p.t));
    s.p = {std::stod(number(p.x)), std::stod(number(p.z)), -std::stod(number(p.y))};
    const double w = std::stod(number(p.qw)), x = std::stod(number(p.qx)), y = std::stod(number(p.qy)),
                 z = std::stod(number(p.qz));
    s.q = glm::dquat(h * (w + x), h * (x - w), h * (y + z), h * (z - y));
    return s;
}

struct Recording {
    std::string text;
    smd::Take expected; // after the frame change and validate_take's renormalization
    std::uint64_t skipped = 0;
};

// Three objects (T20, WM0, WM1) interleaved with the other line types, four malformed POSE lines
// (lines 10, 11, 12, 13) and one pose out of time order (line 16).
Recording interleaved() {
    const double h = std::sqrt(0.5);
    const std::vector<std::pair<std::string, Pose>> good = {
        {"T20", {0.100, 0.1, 0.2, 0.3, 1, 0, 0, 0}},
        {"WM0", {0.105, -1.25, 2.5, 0.75, h, h, 0, 0}},
        {"T20", {0.150, 0.11, 0.21, 1.31, 0.5, 0.5, 0.5, 0.5}},
        {"WM0", {0.200, -1.2, 2.4, 0.7, h, 0, 0, -h}},
        {"WM1", {0.300, 0.0, 0.0, 1.0, 0.9, 0.1, 0.3, 0.3}},
        {"T20", {0.310, 0.12, 0.22, 1.32, h, 0, h, 0}},
    };
    Recording r;
    std::string& s = r.text;
    s += "0.000000 OPTION record s take.rec.gz\n";                                                // 1
    s += "0.001000 T20 CONFIG {\"mfgName\":\"HTC\", \"lighthouse_config\": [1, 2]}\r\n";          // 2
    s += "0.010000 T20 i 255 123456 0.1 0.2 9.8 0.01 0.02 0.03 0 0 0 0\r\n";                      // 3
    s += pose_line(good[0].first, good[0].second);                                                // 4
    s += pose_line(good[1].first, good[1].second);                                                // 5
    s += "0.110000 0 LH_POSE 1.000000 2.000000 3.000000 1.000000 0.000000 0.000000 0.000000\r\n"; // 6
    s += "0.112000 T20 VELOCITY 0.1 0.2 0.3 0.0 0.0 0.0\r\n";                                     // 7
    s += pose_line(good[2].first, good[2].second);                                                // 8
    s += "# a comment\n";                                                                         // 9
    s += "0.160000 WM0 POSE 0.1 0.2 zero 1 0 0 0\r\n";                                            // 10: not a number
    s += "0.170000 WM1 POSE 1 2 3 1 0 0\r\n";                                                     // 11: 9 fields
    s += "0.180000 WM1 POSE 1 2 3 2 0 0 0\r\n";                                                   // 12: norm 2
    s += "0.190000 WM1 POSE nan 2 3 1 0 0 0\r\n";                                                 // 13: NaN
    s += "\r\n";                                                                                  // 14: empty
    s += pose_line(good[3].first, good[3].second);                                                // 15
    s += pose_line("T20", {0.150, 9, 9, 9, 1, 0, 0, 0});                                          // 16: time repeats
    s += "0.250000 WM1 A 3 1 123 0.001 0.5 1\r\n";                                                // 17
    s += "0.260000 INFO LOG Calibration done\r\n";                                                // 18
    s += pose_line(good[4].first, good[4].second);                                                // 19
    s += "0.305000 WM0 BUTTON 1 2\r\n";                                                           // 20
    s += pose_line(good[5].first, good[5].second);                                                // 21, no CR LF after:
    s.resize(s.size() - 2);

    for (const auto& [codename, pose] : good) {
        smd::Track* track = r.expected.find(codename);
        if (track == nullptr) {
            r.expected.tracks.push_back(smd::Track{codename, {}, {}, {}});
            track = &r.expected.tracks.back();
        }
        track->samples.push_back(expected_sample(pose));
    }
    r.skipped = 9; // lines 1, 2, 3, 6, 7, 9, 17, 18, 20
    smd::validate_take(r.expected, "expected");
    return r;
}

void write_plain(const std::string& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
    REQUIRE(out.good());
}

void write_gzip(const std::string& path, const std::string& text) {
    gzFile file = gzopen(path.c_str(), "wb6");
    REQUIRE(file != nullptr);
    REQUIRE(gzwrite(file, text.data(), static_cast<unsigned>(text.size())) == static_cast<int>(text.size()));
    REQUIRE(gzclose(file) == Z_OK);
}

smd::Take play(const std::string& spec, DeviceSet& devices) {
    devices.add(open_device(spec, {0.0}));
    Recorder recorder(RecorderOptions{});
    RecordOptions run;
    run.duration = std::chrono::seconds(20); // a bound, never reached
    const RecordOutcome outcome = record(devices, recorder, run);
    CHECK(outcome.end == RecordEnd::sources_ended);
    return recorder.finish(devices);
}

} // namespace

TEST_CASE("survive-rec: interleaved objects import as tracks, rotated into the +Y-up frame") {
    const std::string dir = smd::test::scratch_dir("survive_plain");
    const Recording rec = interleaved();
    write_plain(dir + "/take.rec", rec.text);
    SurviveImportReport report;
    const smd::Take take = read_survive_recording(dir + "/take.rec", &report);
    REQUIRE(take.tracks.size() == 3);
    CHECK(take.tracks[0].id == "T20");
    CHECK(take.tracks[1].id == "WM0");
    CHECK(take.tracks[2].id == "WM1");
    require_same_samples(take, rec.expected); // bit for bit
    CHECK(report.lines == 21);
    CHECK(report.poses == 6);
    CHECK(report.skipped == rec.skipped);
    CHECK(report.malformed == 4);
    CHECK(report.out_of_order == 1);
    CHECK_FALSE(report.truncated);
    REQUIRE(report.warnings.size() == 5);
    CHECK_THAT(report.warnings[0], Contains(dir + "/take.rec: line 10") && Contains("z is not a finite number"));
    CHECK_THAT(report.warnings[1], Contains("line 11") && Contains("9 fields"));
    CHECK_THAT(report.warnings[2], Contains("line 12") && Contains("quaternion norm 2"));
    CHECK_THAT(report.warnings[3], Contains("line 13") && Contains("x is not a finite number"));
    CHECK_THAT(report.warnings[4], Contains("line 16") && Contains("T20: time 0.150000 does not increase"));
    CHECK(take.device == "libsurvive recording " + dir + "/take.rec");
    // The measured rate, the recorder's rule: the mean of (n − 1) / (t_last − t_first) over the tracks
    // of two samples or more (T20: 2 / 0.21, WM0: 1 / 0.095).
    CHECK(take.rate_hz == Approx((2.0 / 0.21 + 1.0 / 0.095) / 2.0).margin(0.001));
}

TEST_CASE("survive-rec: the frame change maps libsurvive's up (+Z) onto ours (+Y)") {
    const std::string dir = smd::test::scratch_dir("survive_frame");
    write_plain(dir + "/up.rec", pose_line("T20", {0.0, 0.0, 0.0, 1.0, 1, 0, 0, 0}) +
                                     pose_line("T20", {0.1, 0.0, 1.0, 0.0, 1, 0, 0, 0}));
    const smd::Take take = read_survive_recording(dir + "/up.rec");
    const std::vector<smd::Sample>& s = take.tracks[0].samples;
    REQUIRE(s.size() == 2);
    // 1 m above libsurvive's origin is 1 m above ours; libsurvive's +Y is our −Z.
    CHECK(s[0].p == glm::dvec3(0.0, 1.0, 0.0));
    CHECK(s[1].p == glm::dvec3(0.0, 0.0, -1.0));
    // An object aligned with libsurvive's world: its own +Z (up there) points up here, its +Y forward (−Z).
    const glm::dvec3 up = s[0].q * glm::dvec3(0.0, 0.0, 1.0);
    const glm::dvec3 ahead = s[0].q * glm::dvec3(0.0, 1.0, 0.0);
    CHECK(up.x == Approx(0.0).margin(1e-15));
    CHECK(up.y == Approx(1.0).margin(1e-15));
    CHECK(up.z == Approx(0.0).margin(1e-15));
    CHECK(ahead.z == Approx(-1.0).margin(1e-15));
}

TEST_CASE("survive-rec: a gzip'd recording imports like the plain one, and plays as a device") {
    const std::string dir = smd::test::scratch_dir("survive_gzip");
    const Recording rec = interleaved();
    write_gzip(dir + "/take.rec.gz", rec.text);
    SurviveImportReport report;
    require_same_samples(read_survive_recording(dir + "/take.rec.gz", &report), rec.expected);
    CHECK(report.malformed == 4);
    CHECK(report.skipped == rec.skipped);

    DeviceSet devices;
    const smd::Take got = play("survive-rec:" + dir + "/take.rec.gz", devices);
    require_same_samples(got, rec.expected);
    CHECK(devices[0].describe() == "libsurvive recording " + dir + "/take.rec.gz");
    CHECK(devices[0].counters().malformed_lines == 4);
    REQUIRE(devices[0].counters().warnings.size() == 6); // five lines, then the out-of-order summary
    CHECK_THAT(devices[0].counters().warnings[0], Contains("take.rec.gz: line 10"));
    CHECK_THAT(devices[0].counters().warnings[5], Contains("1 pose(s) dropped"));
    CHECK(devices[0].nominal_rate_hz() == 0.0); // libsurvive declares none: the recorder measures
    CHECK(got.tracks[0].id == "T20");
}

TEST_CASE("survive-rec: hexadecimal floats (SURVIVE_HEX_FLOATS builds) are read") {
    const std::string dir = smd::test::scratch_dir("survive_hex");
    write_plain(dir + "/hex.rec", "0x1.99999ap-4 T20 POSE 0x1p-1 -0x1.8p+0 0x0p+0 0x1p+0 0x0p+0 -0x0p+0 0x0p+0\n");
    const smd::Take take = read_survive_recording(dir + "/hex.rec");
    REQUIRE(take.tracks.size() == 1);
    const smd::Sample& s = take.tracks[0].samples[0];
    CHECK(s.t == 0x1.99999ap-4);
    CHECK(s.p == glm::dvec3(0.5, 0.0, 1.5));
}

TEST_CASE("survive-rec: a gzip file cut short keeps the lines before the cut, with a warning") {
    const std::string dir = smd::test::scratch_dir("survive_cut");
    std::string text;
    std::vector<Pose> poses;
    for (int i = 0; i < 3000; ++i) {
        const double a = 0.001 * i;
        poses.push_back({0.01 * i, std::sin(a), 1.0 + std::cos(a), 0.1 * a, std::cos(a), std::sin(a), 0, 0});
        text += pose_line("T20", poses.back());
        text += number(0.01 * i + 0.005) + " T20 i 255 1 0.1 0.2 9.8 0.01 0.02 0.03 0 0 0 0\r\n";
    }
    write_gzip(dir + "/full.rec.gz", text);
    const std::string whole = smd::test::slurp(dir + "/full.rec.gz");
    write_plain(dir + "/cut.rec.gz", whole.substr(0, whole.size() * 2 / 3));
    SurviveImportReport report;
    const smd::Take cut = read_survive_recording(dir + "/cut.rec.gz", &report);
    CHECK(report.truncated);
    REQUIRE_FALSE(report.warnings.empty());
    CHECK_THAT(report.warnings.back(), Contains(dir + "/cut.rec.gz: the gzip stream is truncated after line"));
    CHECK(report.malformed == 0); // the cut line is dropped, not reported as malformed
    const std::vector<smd::Sample>& kept = cut.tracks[0].samples;
    REQUIRE(kept.size() > 100);
    REQUIRE(kept.size() < poses.size());
    const smd::Take full = read_survive_recording(dir + "/full.rec.gz");
    for (std::size_t i = 0; i < kept.size(); ++i) {
        INFO("sample " << i);
        REQUIRE(smd::devices::test::same_sample(kept[i], full.tracks[0].samples[i]));
    }
}

// A gzip bomb: 64 MiB of one endless line and 2^20 blank lines compress to a few hundred KiB. The
// import never holds more than a line's bound of it: the long line is skipped unread (one warning),
// the blank lines cost nothing, and the one pose after them is the whole take.
TEST_CASE("survive-rec: a gzip bomb costs its poses, not its expanded size") {
    const std::string dir = smd::test::scratch_dir("survive_bomb");
    const std::string pose = pose_line("T20", {0.5, 0.1, 0.2, 0.3, 1, 0, 0, 0});
    {
        gzFile file = gzopen((dir + "/bomb.rec.gz").c_str(), "wb9");
        REQUIRE(file != nullptr);
        const std::string block(1 << 20, 'x');
        for (int i = 0; i < 64; ++i)
            REQUIRE(gzwrite(file, block.data(), static_cast<unsigned>(block.size())) == static_cast<int>(block.size()));
        const std::string blanks(1 << 20, '\n');
        REQUIRE(gzwrite(file, blanks.data(), static_cast<unsigned>(blanks.size())) == static_cast<int>(blanks.size()));
        REQUIRE(gzwrite(file, pose.data(), static_cast<unsigned>(pose.size())) == static_cast<int>(pose.size()));
        REQUIRE(gzclose(file) == Z_OK);
    }
    CHECK(std::filesystem::file_size(dir + "/bomb.rec.gz") < (std::uintmax_t{1} << 20));
    SurviveImportReport report;
    const smd::Take take = read_survive_recording(dir + "/bomb.rec.gz", &report);
    REQUIRE(take.tracks.size() == 1);
    CHECK(take.tracks[0].samples.size() == 1);
    REQUIRE(report.warnings.size() == 1);
    CHECK_THAT(report.warnings[0], Contains("bomb.rec.gz: line 1") && Contains("longer than"));
}

TEST_CASE("survive-rec: missing, corrupt and pose-less recordings are errors naming the file") {
    const std::string dir = smd::test::scratch_dir("survive_errors");
    CHECK_THAT(smd::test::error_of([&] { read_survive_recording(dir + "/missing.rec"); }),
               Contains(dir + "/missing.rec") && Contains("cannot open"));
    CHECK_THAT(smd::test::error_of([&] { open_device("survive-rec:" + dir + "/missing.rec"); }),
               Contains(dir + "/missing.rec"));
    write_plain(dir + "/empty.rec", "");
    CHECK_THAT(smd::test::error_of([&] { read_survive_recording(dir + "/empty.rec"); }),
               Contains(dir + "/empty.rec") && Contains("no readable POSE line"));
    write_gzip(dir + "/imu.rec.gz", "0.1 T20 i 255 1 0 0 0 0 0 0 0 0 0 0\r\n0.2 T20 POSE 1 2 3\r\n");
    CHECK_THAT(smd::test::error_of([&] { read_survive_recording(dir + "/imu.rec.gz"); }),
               Contains(dir + "/imu.rec.gz") && Contains("no readable POSE line in 2 lines (1 malformed, 1 of other"));
    // A flipped byte in the compressed data: zlib reports it (bad data or a bad check sum at the end).
    std::string text;
    for (int i = 0; i < 500; ++i)
        text += pose_line("T20", {0.01 * i, 0.1, 0.2, 0.3, 1, 0, 0, 0});
    write_gzip(dir + "/corrupt.rec.gz", text);
    std::string bytes = smd::test::slurp(dir + "/corrupt.rec.gz");
    bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x55);
    write_plain(dir + "/corrupt.rec.gz", bytes);
    CHECK_THAT(smd::test::error_of([&] { read_survive_recording(dir + "/corrupt.rec.gz"); }),
               Contains(dir + "/corrupt.rec.gz") && Contains("cannot read: corrupt gzip data"));
    write_plain(dir + "/one.rec", pose_line("T20", {0.0, 0.1, 0.2, 0.3, 1, 0, 0, 0}));
    CHECK_THROWS_AS(open_device("survive-rec:" + dir + "/one.rec", {-1.0}), SpecError);
}
