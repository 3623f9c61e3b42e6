// smd-take/1 reader and writer (io.hpp, DESIGN §4): golden files round trip to the byte, random
// takes round trip to the bit, every bad-input class is rejected naming the file and the place; and
// the file helpers: read_text, write_text_atomic, detect_format, read_any_take.
#include <smd/io.hpp>
#include <smd/internal/file_text.hpp>
#include <smd/internal/json.hpp>
#include <smd/internal/take_rows.hpp>
#include <smd/rotation.hpp>

#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

using smd::test::slurp;

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

bool same_sample(const smd::Sample& a, const smd::Sample& b) {
    return same_bits(a.t, b.t) && same_bits(a.p.x, b.p.x) && same_bits(a.p.y, b.p.y) && same_bits(a.p.z, b.p.z) &&
           same_bits(a.q.w, b.q.w) && same_bits(a.q.x, b.q.x) && same_bits(a.q.y, b.q.y) && same_bits(a.q.z, b.q.z);
}

void require_same_take(const smd::Take& a, const smd::Take& b) {
    REQUIRE(same_bits(a.rate_hz, b.rate_hz));
    REQUIRE(a.device == b.device);
    REQUIRE(a.extra_json == b.extra_json);
    REQUIRE(a.tracks.size() == b.tracks.size());
    for (std::size_t i = 0; i < a.tracks.size(); ++i) {
        INFO("track " << i);
        REQUIRE(a.tracks[i].id == b.tracks[i].id);
        REQUIRE(a.tracks[i].character == b.tracks[i].character);
        REQUIRE(a.tracks[i].extra_json == b.tracks[i].extra_json);
        REQUIRE(a.tracks[i].samples.size() == b.tracks[i].samples.size());
        for (std::size_t k = 0; k < a.tracks[i].samples.size(); ++k) {
            INFO("sample " << k);
            REQUIRE(same_sample(a.tracks[i].samples[k], b.tracks[i].samples[k]));
        }
    }
}

// Values of every magnitude, including the awkward ones for a decimal writer.
double random_value(std::mt19937_64& rng) {
    std::uniform_int_distribution<int> pick(0, 9);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    switch (pick(rng)) {
    case 0: return std::ldexp(unit(rng), std::uniform_int_distribution<int>(-1074, 1023)(rng));
    case 1: return std::numeric_limits<double>::denorm_min();
    case 2: return -0.0;
    case 3: return std::round(unit(rng) * 1e6);
    case 4: return 1e300 * unit(rng);
    default: return 10.0 * unit(rng);
    }
}

smd::Take random_take(std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    smd::Take take;
    take.rate_hz = std::uniform_real_distribution<double>(1.0, 1000.0)(rng);
    if (seed % 2 == 0) take.device = "device \"" + std::to_string(seed) + "\" \u00e9\t\n";
    if (seed % 3 == 0) take.extra_json = R"({"operator":"ana","gain":1.5,"tags":["a",2,null,true]})";
    const int tracks = std::uniform_int_distribution<int>(1, 4)(rng);
    for (int i = 0; i < tracks; ++i) {
        smd::Track track;
        track.id = "track-" + std::to_string(i);
        if (i % 2 == 1) track.character = "character " + std::to_string(i);
        if (i == 2) track.extra_json = R"({"color":"#ff0000","offset":[0.0,-1e-300]})";
        const int n = std::uniform_int_distribution<int>(1, 60)(rng);
        double t = random_value(rng);
        if (!std::isfinite(t)) t = 0.0;
        for (int k = 0; k < n; ++k) {
            smd::Sample s;
            s.t = t;
            t = std::nextafter(t, 1e308) + std::uniform_real_distribution<double>(0.0, 0.05)(rng);
            s.p = glm::dvec3(random_value(rng), random_value(rng), random_value(rng));
            s.q = smd::test::random_rotation(rng);
            track.samples.push_back(s);
        }
        take.tracks.push_back(std::move(track));
    }
    return take;
}

std::string minimal_take(const std::string& track_body) {
    return "{\"format\": \"smd-take/1\", \"rate_hz\": 90, \"tracks\": [" + track_body + "]}";
}

} // namespace

TEST_CASE("golden take: parse then format gives the file back exactly") {
    const std::string path = smd::test::data_path("golden/take.smd.json");
    const std::string text = slurp(path);
    const smd::Take take = smd::parse_take(text, path);
    CHECK(smd::format_take(take) == text);
    REQUIRE(take.tracks.size() == 2);
    CHECK(take.rate_hz == 90.0);
    CHECK(take.device == "htc-vive-controller");
    CHECK(take.extra_json == R"({"session":{"operator":"ana","notes":[1,2.5,"three"]}})");
    CHECK(take.tracks[0].id == "left");
    CHECK(take.tracks[0].character == "knight");
    CHECK(take.tracks[0].samples.size() == 4);
    CHECK(take.tracks[0].samples[1].p == glm::dvec3(0.105, 1.021, 0.302));
    CHECK(take.tracks[1].extra_json == R"({"color":"#ff8800"})");
    CHECK(take.tracks[1].samples[0].q.y == 0.7071067811865475);
}

TEST_CASE("golden euler take in cm formats as the converted golden, which round trips") {
    const smd::Take euler = smd::read_take(smd::test::data_path("golden/take_euler.smd.json"));
    const std::string converted = slurp(smd::test::data_path("golden/take_euler.converted.smd.json"));
    CHECK(smd::format_take(euler) == converted);
    const smd::Take again = smd::parse_take(converted, "converted");
    require_same_take(euler, again);
    CHECK(smd::format_take(again) == converted);
}

TEST_CASE("random takes round trip exactly (fixed seeds)") {
    for (std::uint64_t seed = 1; seed <= 40; ++seed) {
        INFO("seed " << seed);
        const smd::Take take = random_take(seed);
        const std::string text = smd::format_take(take);
        const smd::Take back = smd::parse_take(text, "random");
        require_same_take(take, back);
        CHECK(smd::format_take(back) == text);
        // The writer's output is ordinary JSON.
        CHECK_NOTHROW(nlohmann::json::parse(text));
    }
}

namespace {

// A take of `sizes[i]` samples a track, values of 4 to 17 digits (rows of 60–120 bytes).
smd::Take large_take(const std::vector<std::size_t>& sizes, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> unit(-2.0, 2.0);
    smd::Take take;
    take.rate_hz = 90.0;
    for (std::size_t i = 0; i < sizes.size(); ++i) {
        smd::Track track;
        track.id = "track-" + std::to_string(i);
        for (std::size_t k = 0; k < sizes[i]; ++k) {
            smd::Sample s;
            s.t = static_cast<double>(k) / 90.0;
            const double v = unit(rng);
            s.p = glm::dvec3(std::round(v * 1e4) / 1e4, v, std::round(v * 1e6) / 1e6);
            s.q = smd::test::random_rotation(rng);
            track.samples.push_back(s);
        }
        take.tracks.push_back(std::move(track));
    }
    return take;
}

std::size_t line_of(const std::string& text, std::size_t offset) {
    return 1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(offset), '\n'));
}

// The offset of sample `k`'s row in track `track` of a take written by format_take (one row a line).
std::size_t row_offset(const std::string& text, const std::string& track, std::size_t k) {
    std::size_t at = text.find("\"id\": \"" + track + "\"");
    at = text.find("\"samples\": [", at);
    at = text.find('[', at + 12);
    for (std::size_t i = 0; i < k; ++i) at = text.find('[', text.find('\n', at));
    return at;
}

} // namespace

// Above 8 MiB of rows a second thread reads the second half (take_io.cpp). Results and errors must
// be the sequential reader's: exact samples wherever the split lands (a later track too), errors in
// the second half with their sample index, line and column, and a split point inside a string
// dropped without effect.
TEST_CASE("large takes, read on two threads, are read exactly, errors included") {
    const std::uint64_t before = smd::internal::rows_read_ahead();
    const smd::Take take = large_take({40000, 120000, 20000}, 11);
    std::string text = smd::format_take(take);
    REQUIRE(text.size() > (std::size_t{12} << 20));
    require_same_take(take, smd::parse_take(text, "large"));
    const std::uint64_t ahead = smd::internal::rows_read_ahead() - before;
    CHECK(ahead > 40000); // the split fell in track 1's rows, and the second thread's were taken
    CHECK(ahead < 140000);

    // A string entry, then a 7-number row, far in the second half: each the first error there.
    const std::size_t bad = row_offset(text, "track-1", 110000);
    std::string broken = text;
    const std::size_t entry = broken.find(',', bad) + 2; // entry 1
    broken.replace(entry, 1, "\"x");
    broken.insert(broken.find(',', entry) , "\"");
    try {
        (void)smd::parse_take(broken, "broken");
        FAIL("accepted");
    } catch (const smd::Error& e) {
        CHECK(e.location().line == line_of(broken, bad));
        CHECK(e.location().column == entry - broken.rfind('\n', entry));
        CHECK_THAT(e.what(), Contains("track 'track-1', sample 110000: entry 1 is not a number"));
    }
    std::string short_row = text;
    const std::size_t last_entry = short_row.rfind(',', short_row.find(']', bad));
    short_row.erase(last_entry, short_row.find(']', bad) - last_entry);
    try {
        (void)smd::parse_take(short_row, "short");
        FAIL("accepted");
    } catch (const smd::Error& e) {
        CHECK(e.location().line == line_of(short_row, bad));
        CHECK_THAT(e.what(), Contains("track 'track-1', sample 110000: expected a row of 8 numbers") &&
                                 Contains("got 7 values"));
    }

    // The middle of the text inside a track's string member that looks like rows: the second
    // thread's work is dropped, the member and the rows after it read as always.
    std::string rows_in_string;
    while (rows_in_string.size() < (std::size_t{10} << 20)) rows_in_string += "], [0.5, 1, 2, 3, 1, 0, 0, 0";
    smd::Take small = large_take({100, 100}, 12);
    small.tracks[1].extra_json = "{\"notes\":\"" + rows_in_string + "\"}";
    const std::uint64_t start = smd::internal::rows_read_ahead();
    require_same_take(small, smd::parse_take(smd::format_take(small), "string"));
    CHECK(smd::internal::rows_read_ahead() == start);
}

TEST_CASE("the writer puts one sample row a line") {
    const smd::Take take = random_take(5);
    const std::string text = smd::format_take(take);
    std::size_t rows = 0;
    for (const smd::Track& track : take.tracks)
        rows += track.samples.size();
    std::size_t lines_with_rows = 0;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
        if (line.rfind("        [", 0) == 0) ++lines_with_rows;
    CHECK(lines_with_rows == rows);
}

TEST_CASE("format member: missing, other version, other format") {
    CHECK_THROWS_WITH(smd::parse_take(R"({"rate_hz": 90, "tracks": []})", "a.smd.json"),
                      Contains("a.smd.json: missing member 'format'"));
    CHECK_THROWS_WITH(
        smd::read_take(smd::test::data_path("bad/unknown_version.smd.json")),
        Contains("unknown_version.smd.json: line 2, column 13: unknown format version 'smd-take/2' (this build reads smd-take/1)"));
    CHECK_THROWS_WITH(smd::parse_take(R"({"format": "smd-library/1"})", "lib.json"),
                      Contains("lib.json: line 1, column 12: format is 'smd-library/1', expected smd-take/1"));
    CHECK_THROWS_WITH(smd::parse_take("[1, 2]", "arr.json"), Contains("arr.json: line 1, column 1: expected a JSON object"));
}

TEST_CASE("bad input: non-finite values (1e999 in a file)") {
    CHECK_THROWS_WITH(smd::read_take(smd::test::data_path("bad/nan_value.smd.json")),
                      Contains("nan_value.smd.json: line 7, column 18: /tracks/0/samples/1/2: non-finite number '1e999'"));
    try {
        smd::parse_take(minimal_take(R"({"id": "a", "samples": [[0, 0, 0, -1E+400, 1, 0, 0, 0]]})"), "inf.json");
        FAIL("no error");
    } catch (const smd::Error& e) {
        CHECK(e.location().file == "inf.json");
        CHECK(e.location().line == 1u);
        CHECK(e.location().column == 86u);
        CHECK_THAT(e.message(), Contains("non-finite number '-1E+400'"));
    }
}

TEST_CASE("bad input: zero quaternion") {
    CHECK_THROWS_WITH(smd::read_take(smd::test::data_path("bad/zero_quaternion.smd.json")),
                      Contains("zero_quaternion.smd.json: track 'left', sample 1: zero quaternion"));
}

TEST_CASE("bad input: far-from-unit quaternion; near-unit ones are normalized on load") {
    CHECK_THROWS_WITH(
        smd::read_take(smd::test::data_path("bad/far_quaternion.smd.json")),
        Contains("far_quaternion.smd.json: track 'left', sample 2: quaternion norm 2 is not within 0.05 of 1"));
    const smd::Take take =
        smd::parse_take(minimal_take(R"({"id": "a", "samples": [[0, 0, 0, 0, 0.7, 0, 0.7, 0]]})"), "near.json");
    const glm::dquat q = take.tracks[0].samples[0].q;
    CHECK(glm::length(q) == Approx(1.0).epsilon(1e-15));
    CHECK(q.w == Approx(std::sqrt(0.5)));
}

TEST_CASE("bad input: non-increasing time") {
    CHECK_THROWS_WITH(
        smd::read_take(smd::test::data_path("bad/nonmonotonic_time.smd.json")),
        Contains("nonmonotonic_time.smd.json: track 'left', sample 2: time does not increase (0.5 after 0.6"));
}

TEST_CASE("bad input: empty track") {
    const std::string path = smd::test::data_path("bad/empty_track.smd.json");
    CHECK_THROWS_WITH(smd::read_take(path), Contains("empty_track.smd.json: track 'right': track has no samples"));
    smd::ValidateOptions allow;
    allow.allow_empty_tracks = true;
    const smd::Take take = smd::read_take(path, allow);
    CHECK(take.tracks[1].empty());
    CHECK(smd::format_take(take).find("\"samples\": []") != std::string::npos);
}

TEST_CASE("bad input: duplicate and empty track ids, no tracks") {
    CHECK_THROWS_WITH(smd::read_take(smd::test::data_path("bad/duplicate_track.smd.json")),
                      Contains("duplicate_track.smd.json: tracks[2]: duplicate track id 'left' (also tracks[0])"));
    CHECK_THROWS_WITH(smd::read_take(smd::test::data_path("bad/empty_id.smd.json")),
                      Contains("empty_id.smd.json: tracks[0]: empty track id"));
    CHECK_THROWS_WITH(smd::read_take(smd::test::data_path("bad/no_tracks.smd.json")),
                      Contains("no_tracks.smd.json: take has no tracks"));
}

TEST_CASE("bad input: missing fields") {
    CHECK_THROWS_WITH(smd::read_take(smd::test::data_path("bad/missing_rate.smd.json")),
                      Contains("missing_rate.smd.json: missing member 'rate_hz'"));
    CHECK_THROWS_WITH(smd::read_take(smd::test::data_path("bad/missing_samples.smd.json")),
                      Contains("missing_samples.smd.json: line 5, column 5: track 'left': missing member 'samples'"));
    CHECK_THROWS_WITH(smd::read_take(smd::test::data_path("bad/missing_id.smd.json")),
                      Contains("missing_id.smd.json: line 6, column 5: tracks[1]: missing member 'id'"));
    CHECK_THROWS_WITH(smd::parse_take(R"({"format": "smd-take/1", "rate_hz": 90})", "nt.json"),
                      Contains("nt.json: missing member 'tracks'"));
    CHECK_THROWS_WITH(smd::read_take(smd::test::data_path("bad/zero_rate.smd.json")),
                      Contains("zero_rate.smd.json: member 'rate_hz': rate must be a positive finite number"));
    CHECK_THROWS_WITH(smd::parse_take(R"({"format": "smd-take/1", "rate_hz": "90", "tracks": []})", "r.json"),
                      Contains("r.json: line 1, column 37: member 'rate_hz': expected a number, got a string"));
}

TEST_CASE("bad input: wrong row length and non-number entries") {
    CHECK_THROWS_WITH(smd::read_take(smd::test::data_path("bad/wrong_row_length.smd.json")),
                      Contains("wrong_row_length.smd.json: line 7, column 7: track 'left', sample 1: expected a row of 8 numbers") &&
                          Contains("got 7 values"));
    CHECK_THROWS_WITH(
        smd::parse_take(
            minimal_take(R"({"id": "e", "orientation": "euler-zyx", "samples": [[0, 0, 0, 0, 1, 0, 0, 0]]})"),
            "e.json"),
        Contains("e.json: line 1, column 104: track 'e', sample 0: expected a row of 7 numbers [t, x, y, z, theta, phi, gamma], got 8"));
    CHECK_THROWS_WITH(smd::parse_take(minimal_take(R"({"id": "a", "samples": [7]})"), "n.json"),
                      Contains("n.json: line 1, column 76: track 'a', sample 0: expected a row of numbers"));
    CHECK_THROWS_WITH(smd::read_take(smd::test::data_path("bad/non_number.smd.json")),
                      Contains("non_number.smd.json: line 6, column 18: track 'left', sample 0: entry 2 is not a number"));
    CHECK_THROWS_WITH(
        smd::parse_take(minimal_take(R"({"id": "a", "samples": [[0, 0, 0, null, 1, 0, 0, 0]]})"), "n.json"),
        Contains("n.json: line 1, column 86: track 'a', sample 0: entry 3 is not a number (null)"));
    CHECK_THROWS_WITH(smd::parse_take(minimal_take(R"({"id": "a", "orientation": "xyz", "samples": []})"), "o.json"),
                      Contains("o.json: line 1, column 79: track 'a', member 'orientation': unknown orientation 'xyz'"));
}

TEST_CASE("bad input: malformed JSON is located by line and column") {
    CHECK_THROWS_WITH(smd::read_take(smd::test::data_path("bad/malformed.smd.json")),
                      Contains("malformed.smd.json: line 5, column 19: syntax error: expected ',' or '}'"));
    try {
        smd::parse_take("{\n  \"format\": \"smd-take/1\",\n  \"rate_hz\": tru\n}", "m.json");
        FAIL("no error");
    } catch (const smd::Error& e) {
        CHECK(e.location().file == "m.json");
        CHECK(e.location().line == 3u);
        CHECK(e.location().column == 14u);
        CHECK_THAT(e.message(), Contains("invalid literal"));
    }
    CHECK_THROWS_WITH(smd::parse_take("", "empty.json"), Contains("empty.json: line 1, column 1: syntax error"));
    CHECK_THROWS_WITH(smd::parse_take("{\"a\": 1} x", "trailing.json"), Contains("trailing.json: line 1, column 10"));
    CHECK_THROWS_WITH(smd::parse_take("{\"a\": " + std::string(1000, '['), "deep.json"), Contains("deep.json: line 1, column 134: nesting deeper than 128 levels"));
}

TEST_CASE("unknown members are kept and written back") {
    const std::string text = R"({"format": "smd-take/1", "zeta": [1.0, 2], "rate_hz": 90, "alpha": {"b": null},
        "tracks": [{"id": "a", "samples": [[0, 0, 0, 0, 1, 0, 0, 0]], "gain": 0.5}]})";
    const smd::Take take = smd::parse_take(text, "x.json");
    CHECK(take.extra_json == R"({"zeta":[1.0,2],"alpha":{"b":null}})");
    CHECK(take.tracks[0].extra_json == R"({"gain":0.5})");
    const smd::Take back = smd::parse_take(smd::format_take(take), "y.json");
    CHECK(back.extra_json == take.extra_json);
    CHECK(back.tracks[0].extra_json == take.tracks[0].extra_json);
    smd::Take broken = take;
    broken.extra_json = "not json";
    CHECK_THROWS_WITH(smd::format_take(broken), Contains("take extra_json: extra_json is not a JSON object"));
}

TEST_CASE("read_text: missing files and folders are named") {
    const std::string dir = smd::test::scratch_dir("read_text");
    CHECK_THROWS_WITH(smd::read_text(dir + "/nope.json"),
                      Contains(dir + "/nope.json: cannot open: No such file or directory"));
    CHECK_THROWS_WITH(smd::read_text(dir), Contains(dir + ": cannot read: Is a directory"));
    CHECK_THROWS_WITH(smd::read_take(dir + "/nope.json"), Contains("nope.json: cannot open"));
}

TEST_CASE("read_text: what is read whole is bounded, for files and endless devices alike") {
    const std::string dir = smd::test::scratch_dir("read_limit");
    const std::uint64_t limit = std::uint64_t{1} << 20;
    { std::ofstream(dir + "/exact.bin", std::ios::binary) << std::string(std::size_t(limit), 'x'); }
    { std::ofstream(dir + "/over.bin", std::ios::binary) << std::string(std::size_t(limit) + 1, 'x'); }
    CHECK(smd::read_text(dir + "/exact.bin", limit).size() == limit);
    CHECK_THROWS_WITH(smd::read_text(dir + "/over.bin", limit),
                      Contains(dir + "/over.bin: more than 1 MiB, the most a reader takes in"));
    CHECK(smd::internal::FileText(dir + "/exact.bin", limit).view().size() == limit); // mapped
    CHECK_THROWS_WITH(smd::internal::FileText(dir + "/over.bin", limit), Contains("over.bin: more than 1 MiB"));
    // A device without end (or a pipe that never closes) stops at the limit instead of filling memory.
    CHECK_THROWS_WITH(smd::read_text("/dev/zero", limit), Contains("/dev/zero: more than 1 MiB"));
    CHECK_THROWS_WITH(smd::internal::FileText("/dev/zero", limit), Contains("/dev/zero: more than 1 MiB"));
    CHECK(smd::kMaxReadBytes == std::uint64_t{4} << 30);
    // A document built whole as a tree has its own, smaller bound (takes stream past it).
    smd::json::Limits small;
    small.max_document_bytes = 16;
    CHECK_THROWS_WITH(smd::json::parse_located("[1, 2, 3, 4, 5, 6, 7, 8]", "big.json", {}, small),
                      Contains("big.json: a document of 24 bytes; one read whole is limited to 16 bytes"));
    CHECK(smd::json::parse_located("[1, 2, 3, 4, 5]", "ok.json", {}, small).root.size() == 5);
}

TEST_CASE("write_text_atomic: replaces the file, leaves no temp files") {
    const std::string dir = smd::test::scratch_dir("atomic_replace");
    const std::string path = dir + "/out.json";
    smd::write_text_atomic(path, "first\n");
    CHECK(slurp(path) == "first\n");
    fs::permissions(path, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
    smd::write_text_atomic(path, "second, longer content\n");
    CHECK(slurp(path) == "second, longer content\n");
    CHECK((fs::status(path).permissions() & fs::perms::all) ==
          (fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read));
    smd::write_text_atomic(path, "");
    CHECK(slurp(path).empty());
    std::size_t entries = 0;
    for (const auto& entry : fs::directory_iterator(dir)) {
        ++entries;
        CHECK(entry.path().filename() == "out.json");
    }
    CHECK(entries == 1);
}

TEST_CASE("write_text_atomic: a missing folder throws and leaves nothing") {
    const std::string dir = smd::test::scratch_dir("atomic_missing");
    const std::string path = dir + "/no/such/folder/out.json";
    CHECK_THROWS_WITH(smd::write_text_atomic(path, "x"), Contains(path) && Contains("No such file or directory"));
    CHECK(!fs::exists(dir + "/no"));
    CHECK(fs::is_empty(dir));
}

TEST_CASE("write_text_atomic: a failed rename removes the temp file") {
    const std::string dir = smd::test::scratch_dir("atomic_rename");
    const std::string path = dir + "/target";
    fs::create_directories(path + "/occupied"); // a non-empty folder cannot be replaced by a file
    CHECK_THROWS_WITH(smd::write_text_atomic(path, "x"), Contains(path + ": cannot write"));
    std::size_t entries = 0;
    for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir))
        ++entries;
    CHECK(entries == 1);
}

TEST_CASE("write_take then read_take round trips through a file") {
    const std::string dir = smd::test::scratch_dir("write_take");
    const smd::Take take = random_take(99);
    smd::write_take(take, dir + "/t.smd.json");
    require_same_take(take, smd::read_take(dir + "/t.smd.json"));
    CHECK(smd::read_any_take(dir + "/t.smd.json").tracks.size() == take.tracks.size());
}

TEST_CASE("large files are read through a mapping: the same take as from the text, streams too") {
    // Files of 64 KiB and more are mapped rather than copied (file_text.hpp); a take of several
    // tracks also exercises the reader's reservation from the first rows.
    const std::string dir = smd::test::scratch_dir("mapped_take");
    smd::Take take = random_take(7);
    std::mt19937_64 rng(7);
    for (int k = 0; take.tracks.size() < 6; ++k) {
        smd::Track copy = take.tracks.front();
        copy.id = "extra-" + std::to_string(k);
        take.tracks.push_back(copy);
    }
    for (smd::Track& track : take.tracks)
        while (track.samples.size() < 500) {
            smd::Sample s = track.samples.back();
            s.t = std::nextafter(s.t, 1e308) + 0.01;
            s.q = smd::test::random_rotation(rng);
            track.samples.push_back(s);
        }
    std::size_t samples = 0;
    for (const smd::Track& track : take.tracks) samples += track.samples.size();
    const std::string text = smd::format_take(take);
    REQUIRE(text.size() >= std::size_t{1} << 16);
    smd::write_take(take, dir + "/big.smd.json");
    require_same_take(take, smd::read_take(dir + "/big.smd.json"));
    require_same_take(take, smd::read_any_take(dir + "/big.smd.json"));
    smd::write_stream(take, dir + "/big.smd.jsonl");
    const smd::StreamReadResult stream = smd::read_stream(dir + "/big.smd.jsonl");
    CHECK(stream.records == samples);
    require_same_take(take, smd::read_any_take(dir + "/big.smd.jsonl"));
    // A mapped file with an error still names itself and the place.
    std::string broken = text;
    broken.replace(broken.rfind("]"), 1, "x");
    {
        std::ofstream out(dir + "/broken.smd.json", std::ios::binary);
        out << broken;
    }
    CHECK_THROWS_WITH(smd::read_take(dir + "/broken.smd.json"), Contains("broken.smd.json: line ") && Contains("syntax error"));
}

TEST_CASE("detect_format reads the declared format and never throws") {
    CHECK(smd::detect_format(slurp(smd::test::data_path("golden/take.smd.json"))) == smd::Format::take);
    CHECK(smd::detect_format(slurp(smd::test::data_path("golden/stream.smd.jsonl"))) == smd::Format::stream);
    CHECK(smd::detect_format(slurp(smd::test::data_path("golden/library.library.json"))) == smd::Format::library);
    CHECK(smd::detect_format(slurp(smd::test::data_path("golden/actions.actions.json"))) == smd::Format::actions);
    CHECK(smd::detect_format(R"({"tracks": [{"format": "smd-take/1"}], "format": "smd-actions/1"})") ==
          smd::Format::actions);
    CHECK(smd::detect_format(R"({"format": "smd-take/2"})") == smd::Format::unknown);
    CHECK(smd::detect_format(R"({"format": 1})") == smd::Format::unknown);
    CHECK(smd::detect_format(R"(["format", "smd-take/1"])") == smd::Format::unknown);
    CHECK(smd::detect_format("not json") == smd::Format::unknown);
    CHECK(smd::detect_format("") == smd::Format::unknown);
    CHECK(smd::detect_format(std::string(100000, '{')) == smd::Format::unknown);
    CHECK(std::string(smd::to_string(smd::Format::take)) == "smd-take/1");
}

TEST_CASE("read_any_take reads takes and streams, and names what else it found") {
    const smd::Take a = smd::read_any_take(smd::test::data_path("golden/take.smd.json"));
    const smd::Take b = smd::read_any_take(smd::test::data_path("golden/stream.smd.jsonl"));
    CHECK(a.tracks.size() == 2);
    CHECK(b.tracks.size() == 2);
    CHECK_THROWS_WITH(smd::read_any_take(smd::test::data_path("golden/library.library.json")),
                      Contains("library.library.json: not a take: its format is 'smd-library/1'"));
    CHECK_THROWS_WITH(smd::read_any_take(smd::test::data_path("bad/unknown_version.smd.json")),
                      Contains("unknown_version.smd.json: line 2, column 13: unknown format version 'smd-take/2'"));
    CHECK_THROWS_WITH(smd::read_any_take(smd::test::data_path("bad/malformed.smd.json")),
                      Contains("malformed.smd.json: line 5, column 19"));
}

TEST_CASE("every file in tests/data/bad fails with the message its README promises") {
    std::ifstream manifest(smd::test::data_path("bad/README.md"));
    REQUIRE(manifest);
    std::size_t checked = 0;
    for (std::string line; std::getline(manifest, line);) {
        const auto tab = line.find('\t');
        if (tab == std::string::npos || line.empty() || line[0] == '#') continue;
        const std::string name = line.substr(0, tab);
        const std::string expected = line.substr(tab + 1);
        INFO(name);
        const std::string path = smd::test::data_path("bad/" + name);
        REQUIRE(fs::exists(path));
        const std::string text = slurp(path);
        auto read = [&] {
            switch (smd::detect_format(text)) {
            case smd::Format::stream: smd::parse_stream(text, name); break;
            case smd::Format::library: smd::parse_library(text, name); break;
            case smd::Format::actions: smd::parse_actions(text, name); break;
            default: smd::parse_take(text, name); break;
            }
        };
        CHECK_THROWS_WITH(read(), Contains(name + ": ") && Contains(expected));
        ++checked;
    }
    CHECK(checked >= 20);
}
