// file_kind.hpp: a file given where JSON was expected says what it is (a .glb, a BVH, compressed or
// binary data) instead of "line 1, column 1: syntax error"; so do the readers built on it.
#include <smd/error.hpp>
#include <smd/file_kind.hpp>
#include <smd/io.hpp>

#include <smd/internal/json.hpp>

#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <string>

using namespace std::string_literals;

TEST_CASE("foreign files are told by their first bytes") {
    CHECK(smd::foreign_file("glTF\x02\0\0\0"s)->what == "a binary glTF (.glb)");
    CHECK(smd::foreign_file("HIERARCHY\nROOT Hips\n")->what == "a BVH motion capture");
    CHECK(smd::foreign_file("\n  HIERARCHY\n")->what == "a BVH motion capture");
    CHECK(smd::foreign_file("\x1f\x8b\x08\0"s)->what == "gzip-compressed");
    CHECK(smd::foreign_file("PK\x03\x04"s)->what == "a zip archive");
    const auto binary = smd::foreign_file("\x89PNG\r\n"s);
    REQUIRE(binary);
    CHECK(binary->what == "binary data");
    CHECK(binary->hint == "byte 0x89 at offset 0 is not UTF-8 text (is this the file you meant?)");
    CHECK(smd::foreign_file("ab\0cd"s)->hint ==
          "byte 0x00 at offset 2 is not UTF-8 text (is this the file you meant?)");
    // Text that starts like JSON, or text that is not JSON for another reason: the JSON reader says where.
    CHECK_FALSE(smd::foreign_file("{\"format\": \"smd-take/1\", \"device\": \"\xE9\"}"));
    CHECK_FALSE(smd::foreign_file("[1, 2]"));
    CHECK_FALSE(smd::foreign_file("format: smd-take/1"));
    CHECK_FALSE(smd::foreign_file("caf\xC3\xA9"));
    CHECK_FALSE(smd::foreign_file(""));
    CHECK_FALSE(smd::foreign_file("\xEF\xBB\xBF{}"));
}

TEST_CASE("readers name what a foreign file is, what they expected and what reads it") {
    const std::string glb = "glTF\x02\0\0\0\x10\0\0\0"s;
    CHECK(smd::test::error_of([&] { smd::parse_take(glb, "main.glb"); }) ==
          "main.glb: is a binary glTF (.glb), not an smd-take/1 take (JSON); a .glb holds characters or an "
          "animated scene (smd-view shows it; smd-stylize, smd-extract and smd-transfer --character read it)");
    CHECK(smd::test::error_of([&] {
              smd::parse_library(glb, "m.glb");
          }).starts_with("m.glb: is a binary glTF (.glb), not an smd-library/1 action library (JSON); "));
    CHECK(smd::test::error_of([&] { smd::parse_actions("HIERARCHY\n", "run.bvh"); }) ==
          "run.bvh: is a BVH motion capture, not an smd-actions/1 action list (JSON); smd-stylize and smd-extract "
          "read BVH (smd-extract FILE --joint NAME writes a joint's path as a take)");
    CHECK(smd::test::error_of([&] { smd::parse_stream("\x1f\x8b\x08"s, "t.jsonl.gz"); }) ==
          "t.jsonl.gz: is gzip-compressed, not an smd-stream/1 capture stream (JSON Lines); decompress it first "
          "(gunzip -k FILE)");
    CHECK(smd::test::error_of([&] { smd::parse_take("x\0y"s, "b.bin"); }) ==
          "b.bin: is binary data, not an smd-take/1 take (JSON); byte 0x00 at offset 1 is not UTF-8 text (is this "
          "the file you meant?)");
    // Any other JSON reader (they share the reading layer) says it too, expecting JSON; detecting a
    // format never throws.
    CHECK(smd::test::error_of([&] {
              (void)smd::json::parse_located(glb, "model.glb");
          }).starts_with("model.glb: is a binary glTF (.glb), not JSON; a .glb holds"));
    CHECK(smd::detect_format(glb) == smd::Format::unknown);
    // Text that is simply not JSON keeps its located syntax error.
    CHECK(
        smd::test::error_of([&] { smd::parse_take("format: x", "t.json"); }).starts_with("t.json: line 1, column 1: "));
}
