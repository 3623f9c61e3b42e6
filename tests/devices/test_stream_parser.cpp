// The incremental smd-stream/1 parser: the lines smd::format_stream writes read back bit for bit,
// whatever the split of the bytes into pushes; malformed lines counted, located and skipped; strict
// mode throws; units converted as smd::parse_stream does.
#include <smd/devices/stream_parser.hpp>
#include <smd/io.hpp>

#include "device_fixtures.hpp"

#include <nlohmann/json.hpp>

using Catch::Matchers::Contains;
using Catch::Matchers::EndsWith;
using Catch::Matchers::StartsWith;
using namespace smd::devices;
using smd::devices::test::random_take;
using smd::devices::test::require_same_samples;

namespace {

// The take the parser's records make, tracks named by the parser.
smd::Take collect(const StreamParser& parser, const std::vector<DeviceSample>& records) {
    smd::Take take;
    for (const TrackInfo& info : parser.tracks())
        take.tracks.push_back({info.id, info.character, {}, {}});
    for (const DeviceSample& s : records)
        take.tracks.at(s.track).samples.push_back(s.sample);
    return take;
}

} // namespace

TEST_CASE("stream parser: format_stream's lines read back exactly, whatever the chunking") {
    const smd::Take take = random_take(7, 3, 200, 250.0);
    const std::string text = smd::format_stream(take);
    for (const std::size_t chunk : {std::size_t{1}, std::size_t{7}, std::size_t{100}, text.size()}) {
        INFO("chunk " << chunk);
        StreamParser parser("test");
        std::vector<DeviceSample> out;
        for (std::size_t at = 0; at < text.size(); at += chunk)
            parser.push(std::string_view(text).substr(at, chunk), Clock::now(), out);
        parser.finish(Clock::now(), out);
        CHECK(parser.malformed() == 0);
        CHECK(parser.records() == 600);
        CHECK(parser.rate_hz() == 250.0);
        CHECK(parser.device() == "test-device");
        REQUIRE(parser.tracks().size() == 3);
        CHECK(parser.tracks()[0].character == "knight");
        require_same_samples(collect(parser, out), take);
    }
}

TEST_CASE("stream parser: malformed lines are counted, located and skipped") {
    const std::string text = R"({"format":"smd-stream/1","rate_hz":100})"
                             "\n"
                             R"({"track":"a","t":0.0,"p":[0,1,0],"q":[1,0,0,0]})"
                             "\n"
                             "not json at all\n"
                             R"({"track":"a","t":0.01,"p":[0,1],"q":[1,0,0,0]})"
                             "\n"
                             R"({"track":"a","t":0.02,"p":[0,1,0],"q":[2,0,0,0]})"
                             "\n"
                             R"({"t":0.03,"p":[0,1,0],"q":[1,0,0,0]})"
                             "\n"
                             R"([1,2,3])"
                             "\n"
                             R"({"format":"smd-take/1"})"
                             "\n"
                             "\n"
                             R"({"track":"a","t":0.04,"p":[0,1,0],"q":[1,0,0,0],"extra":true})"
                             "\r\n"
                             R"({"track":"b","t":0.05,"p":[0,1,0],"q":[1,0,0,0]})"; // no '\n'
    StreamParser parser("<stdin>");
    std::vector<DeviceSample> out;
    parser.push(text, Clock::now(), out);
    CHECK(out.size() == 2);
    parser.finish(Clock::now(), out);
    CHECK(out.size() == 3);
    CHECK(parser.malformed() == 6);
    REQUIRE(parser.warnings().size() == 6);
    CHECK_THAT(parser.warnings()[0], StartsWith("<stdin>: line 3: not JSON") && EndsWith("(line skipped)"));
    CHECK_THAT(parser.warnings()[1], Contains("line 4") && Contains("[x, y, z]"));
    CHECK_THAT(parser.warnings()[2], Contains("line 5") && Contains("quaternion norm"));
    CHECK_THAT(parser.warnings()[3], Contains("line 6") && Contains("track"));
    CHECK_THAT(parser.warnings()[5], Contains("line 8") && Contains("unknown format"));
    REQUIRE(parser.tracks().size() == 2);
    CHECK(parser.tracks()[1].id == "b");
    CHECK(out[1].sample.t == 0.04);
}

TEST_CASE("stream parser: strict mode throws at the first bad line, naming it") {
    StreamParser parser("capture.smd.jsonl", /*strict=*/true);
    std::vector<DeviceSample> out;
    const std::string text = R"({"track":"a","t":0.0,"p":[0,1,0],"q":[1,0,0,0]})"
                             "\n{oops\n";
    CHECK_THAT(smd::test::error_of([&] { parser.push(text, Clock::now(), out); }),
               Contains("capture.smd.jsonl: line 2") && Contains("not JSON"));
    CHECK(out.size() == 1);
}

TEST_CASE("stream parser: declared units are converted like smd::parse_stream") {
    const std::string text = R"({"format":"smd-stream/1","rate_hz":90,"units":"cm"})"
                             "\n"
                             R"({"track":"a","t":0.0,"p":[12.3,100.7,-3.3],"q":[1,0,0,0]})"
                             "\n";
    StreamParser parser("test");
    std::vector<DeviceSample> out;
    parser.push(text, Clock::now(), out);
    REQUIRE(out.size() == 1);
    const smd::Take reference = smd::parse_stream(text, "test").take;
    CHECK(smd::devices::test::same_sample(out[0].sample, reference.tracks[0].samples[0]));
    CHECK(out[0].sample.p.y == Approx(1.007));
}

TEST_CASE("stream parser: reset forgets everything") {
    StreamParser parser("test");
    std::vector<DeviceSample> out;
    parser.push("garbage\n{\"track\":\"a\",\"t\":0,\"p\":[0,0,0],\"q\":[1,0,0,0]}\npartial", Clock::now(), out);
    parser.reset();
    CHECK(parser.tracks().empty());
    CHECK(parser.malformed() == 0);
    CHECK(parser.lines() == 0);
    parser.finish(Clock::now(), out);
    CHECK(out.size() == 1);
}

TEST_CASE("stream parser: the fast path and the general path agree, and JSON's number grammar holds") {
    // Canonical records take the fast path; reordered members, escapes and spacing take nlohmann's.
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> value(-1e3, 1e3);
    for (int k = 0; k < 200; ++k) {
        smd::Sample s;
        s.t = std::abs(value(rng));
        s.p = {value(rng), value(rng) * 1e-7, value(rng) * 1e12};
        s.q = smd::test::random_rotation(rng);
        const std::string canonical = smd::format_stream_record("a", s);
        nlohmann::json reordered = nlohmann::json::parse(canonical);
        const std::string general = "{ \"q\" : " + reordered["q"].dump() + ", \"p\":" + reordered["p"].dump() +
                                    ",\"extra\":1, \"t\": " + reordered["t"].dump() + ", \"track\": \"\\u0061\" }\n";
        StreamParser parser("test");
        std::vector<DeviceSample> out;
        parser.push(canonical + general, Clock::now(), out);
        REQUIRE(out.size() == 2);
        CHECK(out[0].track == out[1].track);
        CHECK(smd::devices::test::same_sample(out[0].sample, s));
        CHECK(smd::devices::test::same_sample(out[1].sample, s));
    }
    for (const char* bad : {"01", "1.", ".5", "+1", "1e", "-", "0x10", "1.5.2", "inf", "NaN", "1e999"}) {
        INFO(bad);
        StreamParser parser("test");
        std::vector<DeviceSample> out;
        parser.push(std::string(R"({"track":"a","t":)") + bad +
                        R"(,"p":[0,0,0],"q":[1,0,0,0]})"
                        "\n",
                    Clock::now(), out);
        CHECK(out.empty());
        CHECK(parser.malformed() == 1);
    }
    StreamParser parser("test");
    std::vector<DeviceSample> out;
    parser.push(" {\"track\" :\"a\",\t\"t\":-0.0e+0 ,\"p\":[ 1E2,2,3 ],\"q\":[1,0,0,0] } \n", Clock::now(), out);
    REQUIRE(out.size() == 1);
    CHECK(out[0].sample.p.x == 100.0);
}

namespace {

// A header whose one track's extras nest `depth` arrays deep.
std::string deep_header(std::size_t depth) {
    return R"({"format":"smd-stream/1","rate_hz":90,"tracks":[{"id":"a","extra":)" + std::string(depth, '[') +
           std::string(depth, ']') + "}]}";
}

std::string record_line(const std::string& track, double t) {
    smd::Sample s;
    s.t = t;
    return smd::format_stream_record(track, s);
}

} // namespace

TEST_CASE("stream parser: a header nested 100,000 levels is refused at the depth limit, located, not fatal") {
    StreamParser parser("<stdin>");
    std::vector<DeviceSample> out;
    parser.push(deep_header(100000) + "\n" + record_line("a", 0.5), Clock::now(), out);
    CHECK(parser.malformed() == 1);
    REQUIRE(parser.warnings().size() == 1);
    // Located where the 129th level opens: the header, its tracks and the entry are three levels,
    // and 66 characters come before the first bracket of the extras.
    CHECK(parser.warnings()[0] == "<stdin>: line 1: nesting deeper than 128 levels (at column " +
                                      std::to_string(66 + 126) + ") (line skipped)");
    CHECK(parser.headers() == 0);
    CHECK(parser.rate_hz() == 0.0); // nothing of the refused header applies
    REQUIRE(out.size() == 1);       // and the stream goes on
    REQUIRE(parser.tracks().size() == 1);
    CHECK(parser.tracks()[0].extra_json.empty());

    SECTION("extras as deep as the limit allows are kept, and written back the same") {
        // The header object, its tracks array and the entry are 3 of the 128 levels.
        StreamParser ok("<stdin>");
        ok.push(deep_header(125) + "\n", Clock::now(), out);
        CHECK(ok.malformed() == 0);
        REQUIRE(ok.tracks().size() == 1);
        CHECK(ok.tracks()[0].extra_json == R"({"extra":)" + std::string(125, '[') + std::string(125, ']') + "}");
        StreamParser deeper("<stdin>");
        deeper.push(deep_header(126) + "\n", Clock::now(), out);
        CHECK(deeper.malformed() == 1);
    }
    SECTION("in strict mode it throws, located") {
        StreamParser strict("capture.smd.jsonl", /*strict=*/true);
        CHECK_THAT(smd::test::error_of([&] { strict.push(deep_header(100000) + "\n", Clock::now(), out); }),
                   Contains("capture.smd.jsonl: line 1") && Contains("nesting deeper than 128 levels"));
    }
}

TEST_CASE("stream parser: a line over 1 MiB is counted and skipped without being held whole") {
    const std::string big = R"({"track":"a","t":0,"p":[0,0,0],"q":[1,0,0,0],"pad":")" +
                            std::string(StreamParser::kMaxLineBytes, 'x') + "\"}";
    const std::string text = record_line("a", 0.0) + big + "\n" + record_line("a", 1.0) + big; // the last unterminated
    // Pieces of a line over the limit (dropped as they come), a line cut just under it and
    // completed over it, the whole text in one push.
    for (const std::size_t chunk : {std::size_t{4096}, big.size() + 1, text.size()}) {
        INFO("chunk " << chunk);
        StreamParser parser("udp 127.0.0.1:9000");
        std::vector<DeviceSample> out;
        for (std::size_t at = 0; at < text.size(); at += chunk)
            parser.push(std::string_view(text).substr(at, chunk), Clock::now(), out);
        parser.finish(Clock::now(), out);
        CHECK(out.size() == 2);
        CHECK(parser.malformed() == 2);
        CHECK(parser.lines() == 4);
        REQUIRE(parser.warnings().size() == 2);
        CHECK_THAT(parser.warnings()[0],
                   StartsWith("udp 127.0.0.1:9000: line 2: line longer than 1048576 bytes") && EndsWith("(line skipped)"));
        CHECK_THAT(parser.warnings()[1], StartsWith("udp 127.0.0.1:9000: line 4: line longer than"));
    }
    // A line of exactly the limit is read.
    StreamParser parser("test");
    std::vector<DeviceSample> out;
    std::string line = record_line("a", 0.0);
    line.pop_back();
    line.insert(line.size() - 1, R"(,"pad":")" + std::string(StreamParser::kMaxLineBytes - line.size() - 9, 'x') + "\"");
    REQUIRE(line.size() == StreamParser::kMaxLineBytes);
    parser.push(line + "\n", Clock::now(), out);
    CHECK(parser.malformed() == 0);
    CHECK(out.size() == 1);
}

TEST_CASE("stream parser: a stream creates at most 64 tracks, by records or by headers") {
    StreamParser parser("<stdin>");
    std::vector<DeviceSample> out;
    std::string text;
    for (int k = 0; k < 70; ++k)
        text += record_line("t" + std::to_string(k), 0.0);
    text += record_line("t3", 1.0); // a known track still records
    parser.push(text, Clock::now(), out);
    CHECK(parser.tracks().size() == StreamParser::kMaxTracks);
    CHECK(out.size() == 65);
    CHECK(parser.malformed() == 6);
    REQUIRE_FALSE(parser.warnings().empty());
    CHECK_THAT(parser.warnings()[0],
               StartsWith("<stdin>: line 65: record: track 't64' would be track 65 (a live stream has at most 64)"));

    // A header naming more tracks than are left is refused whole.
    StreamParser headed("<stdin>");
    std::string header = R"({"format":"smd-stream/1","rate_hz":50,"tracks":[)";
    for (int k = 0; k < 65; ++k)
        header += std::string(k > 0 ? "," : "") + R"({"id":"h)" + std::to_string(k) + "\"}";
    headed.push(header + "]}\n" + record_line("a", 0.0), Clock::now(), out);
    CHECK(headed.malformed() == 1);
    CHECK_THAT(headed.warnings().at(0), Contains("line 1: header: 65 tracks (a live stream has at most 64)"));
    CHECK(headed.rate_hz() == 0.0);
    REQUIRE(headed.tracks().size() == 1);
    CHECK(headed.tracks()[0].id == "a");

    // Track ids are bounded too: each is written again with every journalled sample.
    StreamParser named("<stdin>");
    named.push(record_line(std::string(StreamParser::kMaxTrackIdBytes + 1, 'n'), 0.0), Clock::now(), out);
    CHECK(named.malformed() == 1);
    CHECK(named.tracks().empty());
    CHECK_THAT(named.warnings().at(0), Contains("is longer than 128 bytes"));
}

TEST_CASE("stream parser: a repeated header is free, a changing one is bounded") {
    StreamParser parser("<stdin>");
    std::vector<DeviceSample> out;
    const std::string header = R"({"format":"smd-stream/1","rate_hz":90,"tracks":[{"id":"a","character":"knight"}]})"
                               "\n";
    for (int k = 0; k < 1000; ++k)
        parser.push(header, Clock::now(), out);
    CHECK(parser.headers() == 1000);
    CHECK(parser.malformed() == 0);
    const std::uint64_t revision = parser.revision();
    parser.push(header, Clock::now(), out);
    CHECK(parser.revision() == revision); // nothing for a device to copy again

    for (std::uint64_t k = 1; k < StreamParser::kMaxHeaderChanges + 3; ++k)
        parser.push(R"({"format":"smd-stream/1","rate_hz":)" + std::to_string(100 + k) + "}\n", Clock::now(), out);
    CHECK(parser.malformed() == 3);
    CHECK(parser.rate_hz() == 100.0 + static_cast<double>(StreamParser::kMaxHeaderChanges) - 1.0);
    CHECK_THAT(parser.warnings().at(0), Contains("changed its header 16 times already"));
    REQUIRE(parser.tracks().size() == 1);
    CHECK(parser.tracks()[0].character == "knight"); // headers without tracks leave them
    parser.push(record_line("a", 0.0), Clock::now(), out);
    CHECK(out.size() == 1);
}

TEST_CASE("stream parser: JSON errors name the column, bad members the place") {
    StreamParser parser("<stdin>");
    std::vector<DeviceSample> out;
    parser.push(R"({"track":"a","t":1e999,"p":[0,0,0],"q":[1,0,0,0]})"
                "\n"
                R"({"track":"a","t":0,"p":[0,0,0],"q":[1,0,0,0]} x)"
                "\n"
                R"({"track":"a","t":0,"p":[0,0,"0"],"q":[1,0,0,0]})"
                "\n"
                "{\"track\":\"\xff\",\"t\":0,\"p\":[0,0,0],\"q\":[1,0,0,0]}\n",
                Clock::now(), out);
    CHECK(out.empty());
    REQUIRE(parser.warnings().size() == 4);
    CHECK_THAT(parser.warnings()[0], Contains("line 1: non-finite number '1e999' (at /t, column 18)"));
    CHECK_THAT(parser.warnings()[1],
               Contains("line 2: not JSON: syntax error: unexpected text after the JSON value (at column 47)"));
    CHECK_THAT(parser.warnings()[2], Contains("line 3: record: \"p\" is not [x, y, z]"));
    CHECK_THAT(parser.warnings()[3], Contains("line 4: invalid UTF-8 in a string (at /track, column 11)"));
}
