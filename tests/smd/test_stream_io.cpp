// smd-stream/1 (JSON Lines captures, DESIGN §4): golden round trip, random takes round trip exactly,
// interleaved tracks, a cut last line ignored and reported, a malformed line elsewhere located.
#include <smd/io.hpp>

#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <fstream>
#include <random>
#include <sstream>

using Catch::Matchers::Contains;

namespace {

using smd::test::slurp;

const std::string kHeader = R"({"format":"smd-stream/1","rate_hz":90})"
                            "\n";

std::string record(const std::string& track, double t, double x = 0.0) {
    smd::Sample s;
    s.t = t;
    s.p = glm::dvec3(x, 1.0, 0.0);
    return smd::format_stream_record(track, s);
}

smd::Take random_take(std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> coordinate(-5.0, 5.0);
    std::uniform_real_distribution<double> step(1e-4, 0.03);
    smd::Take take;
    take.rate_hz = 60.0 + static_cast<double>(seed);
    take.device = seed % 2 ? "tracker" : "";
    if (seed % 3 == 0) take.extra_json = R"({"session":"s1","operator":{"name":"ana"}})";
    const int tracks = 1 + static_cast<int>(seed % 3);
    for (int i = 0; i < tracks; ++i) {
        smd::Track track;
        track.id = "t" + std::to_string(i);
        if (i == 1) track.character = "princess";
        if (i == 2) track.extra_json = R"({"serial":"LHR-0042"})";
        double t = step(rng);
        for (int k = 0; k < 30; ++k, t += step(rng)) {
            smd::Sample s;
            s.t = t;
            s.p = glm::dvec3(coordinate(rng), coordinate(rng), coordinate(rng));
            s.q = smd::test::random_rotation(rng);
            track.samples.push_back(s);
        }
        take.tracks.push_back(std::move(track));
    }
    return take;
}

} // namespace

TEST_CASE("golden stream: parse then format gives the file back exactly") {
    const std::string path = smd::test::data_path("golden/stream.smd.jsonl");
    const std::string text = slurp(path);
    const smd::StreamReadResult result = smd::parse_stream(text, path);
    CHECK(result.records == 5);
    CHECK(!result.truncated_last_line);
    CHECK(result.warnings.empty());
    REQUIRE(result.take.tracks.size() == 2);
    CHECK(result.take.tracks[0].character == "knight");
    CHECK(result.take.tracks[0].samples.size() == 3);
    CHECK(result.take.tracks[1].samples.size() == 2);
    CHECK(result.take.device == "htc-vive-tracker");
    CHECK(smd::format_stream(result.take) == text);
}

TEST_CASE("random takes round trip through a stream exactly") {
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
        INFO("seed " << seed);
        const smd::Take take = random_take(seed);
        const std::string text = smd::format_stream(take);
        const smd::StreamReadResult back = smd::parse_stream(text, "random.jsonl");
        CHECK(back.records == 30 * take.tracks.size());
        REQUIRE(back.take.tracks.size() == take.tracks.size());
        CHECK(back.take.rate_hz == take.rate_hz);
        CHECK(back.take.device == take.device);
        CHECK(back.take.extra_json == take.extra_json);
        for (std::size_t i = 0; i < take.tracks.size(); ++i) {
            CHECK(back.take.tracks[i].id == take.tracks[i].id);
            CHECK(back.take.tracks[i].character == take.tracks[i].character);
            CHECK(back.take.tracks[i].extra_json == take.tracks[i].extra_json);
            REQUIRE(back.take.tracks[i].samples.size() == take.tracks[i].samples.size());
            for (std::size_t k = 0; k < take.tracks[i].samples.size(); ++k) {
                CHECK(back.take.tracks[i].samples[k].t == take.tracks[i].samples[k].t);
                CHECK(back.take.tracks[i].samples[k].p == take.tracks[i].samples[k].p);
                CHECK(back.take.tracks[i].samples[k].q == take.tracks[i].samples[k].q);
            }
        }
        CHECK(smd::format_stream(back.take) == text);
    }
}

TEST_CASE("format_stream orders records by time, ties by track order") {
    smd::Take take;
    take.tracks.resize(2);
    take.tracks[0].id = "a";
    take.tracks[1].id = "b";
    for (double t : {0.0, 0.2})
        take.tracks[0].samples.push_back(smd::Sample{t, {}, {}});
    for (double t : {0.0, 0.1, 0.3})
        take.tracks[1].samples.push_back(smd::Sample{t, {}, {}});
    const std::string text = smd::format_stream(take);
    std::istringstream in(text);
    std::string line;
    std::getline(in, line);
    CHECK(line == R"({"format":"smd-stream/1","rate_hz":90.0,"units":"m","tracks":[{"id":"a"},{"id":"b"}]})");
    std::vector<std::string> order;
    while (std::getline(in, line))
        order.push_back(line.substr(10, 1) + line.substr(17, 3));
    CHECK(order == std::vector<std::string>{"a0.0", "b0.0", "b0.1", "a0.2", "b0.3"});
}

TEST_CASE("format_stream_record writes one compact line") {
    smd::Sample s;
    s.t = 0.011;
    s.p = glm::dvec3(0.1, 1.02, -0.3);
    s.q = glm::dquat(0.5, -0.5, 0.5, 0.5);
    CHECK(smd::format_stream_record("left", s) ==
          "{\"track\":\"left\",\"t\":0.011,\"p\":[0.1,1.02,-0.3],\"q\":[0.5,-0.5,0.5,0.5]}\n");
}

TEST_CASE("interleaved tracks, tracks introduced by their first record, blank lines and CRLF") {
    const std::string text = kHeader + record("right", 0.0) + "\n" + record("left", 0.0, 1.0) + "   \n" +
                             record("left", 0.01, 2.0) + record("right", 0.02) + record("left", 0.02, 3.0) + "\r\n" +
                             "{\"track\":\"right\",\"t\":0.03,\"p\":[0,1,0],\"q\":[1,0,0,0]}\r\n";
    const smd::StreamReadResult result = smd::parse_stream(text, "i.jsonl");
    REQUIRE(result.take.tracks.size() == 2);
    CHECK(result.take.tracks[0].id == "right");
    CHECK(result.take.tracks[1].id == "left");
    CHECK(result.take.tracks[0].samples.size() == 3);
    CHECK(result.take.tracks[1].samples.size() == 3);
    CHECK(result.take.tracks[1].samples[2].p.x == 3.0);
    CHECK(result.records == 6);
}

TEST_CASE("a truncated last line is ignored and reported") {
    const std::string good = kHeader + record("left", 0.0) + record("left", 0.011);
    const std::string text = good + R"({"track":"left","t":0.022,"p":[0.0,1.)";
    const smd::StreamReadResult result = smd::parse_stream(text, "cut.smd.jsonl");
    CHECK(result.truncated_last_line);
    CHECK(result.records == 2);
    REQUIRE(result.warnings.size() == 1);
    CHECK(result.warnings[0] == "cut.smd.jsonl: line 4: truncated last record ignored");
    CHECK(result.take.tracks[0].samples.size() == 2);

    // Without a newline after it, the line was being written: cut. Blank lines before the cut one
    // do not count.
    const smd::StreamReadResult blank_lines = smd::parse_stream(good + "\n\n" + text.substr(good.size()), "c.jsonl");
    CHECK(blank_lines.truncated_last_line);
    CHECK(blank_lines.warnings.at(0) == "c.jsonl: line 6: truncated last record ignored");
    // A line followed by a newline was written completely, even if spaces follow: broken, not cut.
    CHECK_THROWS_WITH(smd::parse_stream(text + "\n  ", "cut.smd.jsonl"), Contains("cut.smd.jsonl: line 4, column"));
}

TEST_CASE("a broken last line that ends with a newline is an error") {
    const std::string text = kHeader + record("left", 0.0) + R"({"track":"left","t":0.022,"p":[0.0,1.)" + "\n";
    CHECK_THROWS_WITH(smd::parse_stream(text, "end.jsonl"), Contains("end.jsonl: line 3, column"));
}

TEST_CASE("a malformed line in the middle is an error with its line number") {
    CHECK_THROWS_WITH(smd::read_stream(smd::test::data_path("bad/truncated_middle.smd.jsonl")),
                      Contains("truncated_middle.smd.jsonl: line 3, column 40: syntax error"));
    const std::string text = kHeader + record("left", 0.0) + "\n" + "{\"track\":\"left\",,}\n" + record("left", 0.1);
    try {
        smd::parse_stream(text, "mid.jsonl");
        FAIL("no error");
    } catch (const smd::Error& e) {
        CHECK(e.location().file == "mid.jsonl");
        CHECK(e.location().line == 4u);
        CHECK(e.location().column == 17u);
    }
}

TEST_CASE("bad records name their line and member") {
    CHECK_THROWS_WITH(smd::parse_stream(kHeader + R"({"t":0,"p":[0,0,0],"q":[1,0,0,0]})"
                                                  "\n",
                                        "s.jsonl"),
                      Contains("s.jsonl: line 2, column 1: missing member 'track'"));
    CHECK_THROWS_WITH(smd::parse_stream(kHeader + R"({"track":"a","t":0,"p":[0,0],"q":[1,0,0,0]})"
                                                  "\n",
                                        "s.jsonl"),
                      Contains("s.jsonl: line 2, column 24: member 'p': expected an array of 3 numbers"));
    CHECK_THROWS_WITH(smd::parse_stream(kHeader + R"({"track":"a","t":0,"p":[0,0,0],"q":[1,0,"0",0]})"
                                                  "\n",
                                        "s.jsonl"),
                      Contains("s.jsonl: line 2, column 41: member 'q': entry 2 is not a number"));
    CHECK_THROWS_WITH(smd::parse_stream(kHeader + R"({"track":"a","t":"0","p":[0,0,0],"q":[1,0,0,0]})"
                                                  "\n",
                                        "s.jsonl"),
                      Contains("s.jsonl: line 2, column 18: member 't': expected a number"));
    CHECK_THROWS_WITH(smd::parse_stream(kHeader + "[1]\n", "s.jsonl"),
                      Contains("s.jsonl: line 2, column 1: record: expected an object"));
}

TEST_CASE("validation of a stream names the record's line") {
    CHECK_THROWS_WITH(
        smd::read_stream(smd::test::data_path("bad/stream_nonmonotonic.smd.jsonl")),
        Contains("stream_nonmonotonic.smd.jsonl: line 5: track 'right', sample 2: time does not increase"));
    const std::string text = kHeader + record("a", 0.0) +
                             R"({"track":"a","t":1,"p":[0,0,0],"q":[0,0,0,0]})"
                             "\n";
    CHECK_THROWS_WITH(smd::parse_stream(text, "z.jsonl"),
                      Contains("z.jsonl: line 3: track 'a', sample 1: zero quaternion"));
}

TEST_CASE("stream headers: missing, wrong format, missing rate, empty") {
    CHECK_THROWS_WITH(smd::parse_stream("", "e.jsonl"), Contains("e.jsonl: empty stream"));
    CHECK_THROWS_WITH(smd::parse_stream("\n\n", "e.jsonl"), Contains("e.jsonl: empty stream"));
    CHECK_THROWS_WITH(smd::parse_stream(record("a", 0.0), "h.jsonl"),
                      Contains("h.jsonl: line 1, column 1: missing member 'format'"));
    CHECK_THROWS_WITH(
        smd::parse_stream(R"({"format":"smd-stream/9","rate_hz":90})"
                          "\n",
                          "v.jsonl"),
        Contains("v.jsonl: line 1, column 11: unknown format version 'smd-stream/9' (this build reads smd-stream/1)"));
    CHECK_THROWS_WITH(smd::parse_stream(R"({"format":"smd-stream/1"})"
                                        "\n" +
                                            record("a", 0),
                                        "r.jsonl"),
                      Contains("r.jsonl: line 1, column 1: missing member 'rate_hz'"));
    CHECK_THROWS_WITH(smd::parse_stream(R"({"format":"smd-stream/1","rate_hz":90)", "cut.jsonl"),
                      Contains("cut.jsonl: line 1, column"));
    // A header alone declares no track.
    CHECK_THROWS_WITH(smd::parse_stream(kHeader, "n.jsonl"), Contains("n.jsonl: take has no tracks"));
}

TEST_CASE("write_stream then read_stream round trips through a file") {
    const std::string dir = smd::test::scratch_dir("write_stream");
    const smd::Take take = random_take(4);
    smd::write_stream(take, dir + "/s.smd.jsonl");
    const smd::StreamReadResult back = smd::read_stream(dir + "/s.smd.jsonl");
    CHECK(smd::format_stream(back.take) == smd::format_stream(take));
    CHECK(smd::format_take(smd::read_any_take(dir + "/s.smd.jsonl")) == smd::format_take(take));
}
