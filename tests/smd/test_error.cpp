// smd::Error formats its location in front of the message.
#include <smd/error.hpp>

#include <catch2/catch.hpp>

TEST_CASE("Error names file, line and place before the message") {
    const smd::Error error(smd::Location{"take.smd.json", 3, 7, "track 'left', sample 12"}, "time does not increase");
    CHECK(std::string(error.what()) == "take.smd.json: line 3, column 7: track 'left', sample 12: time does not increase");
    CHECK(error.message() == "time does not increase");
    CHECK(error.location().line == 3u);
}

TEST_CASE("Error without a location is just the message") {
    const smd::Error error("no input");
    CHECK(std::string(error.what()) == "no input");
    const smd::Error file_only(smd::Location{"a.json", {}, {}, {}}, "cannot open");
    CHECK(std::string(file_only.what()) == "a.json: cannot open");
}
