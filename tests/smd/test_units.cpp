// Length units (DESIGN §3): files may declare cm or mm; readers convert positions to metres.
#include <smd/io.hpp>
#include <smd/units.hpp>

#include "test_support.hpp"

#include <catch2/catch.hpp>

using Catch::Matchers::Contains;

TEST_CASE("metres_per_unit knows m, cm and mm") {
    CHECK(smd::metres_per_unit("m") == 1.0);
    CHECK(smd::metres_per_unit("cm") == 0.01);
    CHECK(smd::metres_per_unit("mm") == 0.001);
}

TEST_CASE("metres_per_unit rejects other units, naming them") {
    CHECK_THROWS_AS(smd::metres_per_unit("ft"), smd::Error);
    CHECK_THROWS_WITH(smd::metres_per_unit("ft"), Contains("'ft'") && Contains("m, cm or mm"));
    CHECK_THROWS_WITH(smd::metres_per_unit(""), Contains("unknown length unit"));
    CHECK_THROWS_WITH(smd::metres_per_unit("M"), Contains("'M'"));
}

namespace {
std::string one_sample_take(const std::string& units, const std::string& position) {
    return "{\"format\": \"smd-take/1\", \"rate_hz\": 90, \"units\": \"" + units +
           "\", \"tracks\": [{\"id\": \"a\", \"samples\": [[0, " + position + ", 1, 0, 0, 0]]}]}";
}
} // namespace

TEST_CASE("takes in cm and mm load in metres, exactly") {
    smd::Take take = smd::parse_take(one_sample_take("cm", "10, 150, -2.5"), "cm.smd.json");
    CHECK(take.tracks[0].samples[0].p == glm::dvec3(0.1, 1.5, -0.025));
    take = smd::parse_take(one_sample_take("mm", "10, 1500, -2.5"), "mm.smd.json");
    CHECK(take.tracks[0].samples[0].p == glm::dvec3(0.01, 1.5, -0.0025));
    take = smd::parse_take(one_sample_take("m", "10, 1500, -2.5"), "m.smd.json");
    CHECK(take.tracks[0].samples[0].p == glm::dvec3(10, 1500, -2.5));
    // Time and orientation are not lengths.
    CHECK(take.tracks[0].samples[0].t == 0.0);
    CHECK(take.tracks[0].samples[0].q == glm::dquat(1, 0, 0, 0));
}

TEST_CASE("the golden euler take in cm is converted to metres") {
    const smd::Take take = smd::read_take(smd::test::data_path("golden/take_euler.smd.json"));
    CHECK(take.tracks[0].samples[2].p == glm::dvec3(0.15, 1.025, 0.31));
    // And the writer says metres.
    CHECK(smd::format_take(take).find("\"units\": \"m\"") != std::string::npos);
}

TEST_CASE("streams in mm load in metres") {
    const std::string text = "{\"format\":\"smd-stream/1\",\"rate_hz\":90,\"units\":\"mm\"}\n"
                             "{\"track\":\"a\",\"t\":0,\"p\":[10,1500,-2.5],\"q\":[1,0,0,0]}\n";
    const smd::StreamReadResult result = smd::parse_stream(text, "mm.smd.jsonl");
    CHECK(result.take.tracks[0].samples[0].p == glm::dvec3(0.01, 1.5, -0.0025));
}

TEST_CASE("an unknown unit in a file is an error naming the file and the member") {
    CHECK_THROWS_WITH(smd::read_take(smd::test::data_path("bad/unknown_units.smd.json")),
                      Contains("unknown_units.smd.json: line 4, column 12: member 'units': unknown length unit 'ft'"));
    CHECK_THROWS_WITH(smd::parse_stream("{\"format\":\"smd-stream/1\",\"rate_hz\":90,\"units\":\"inch\"}\n", "s.jsonl"),
                      Contains("s.jsonl: line 1: member 'units': unknown length unit 'inch'"));
    CHECK_THROWS_WITH(
        smd::parse_take("{\"format\": \"smd-take/1\", \"rate_hz\": 90, \"units\": 5, \"tracks\": []}", "t.json"),
        Contains("t.json: line 1, column 50: member 'units': expected a string, got a number"));
}
