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
