// The reading layer's lexer (smd/internal/json_reader.hpp): numbers bit-exact against strtod on
// random inputs in every notation, documents identical to nlohmann's own parser on random trees,
// the grammar's refusals, bounds, and errors located by line, column and JSON pointer.
#include <smd/internal/json.hpp>
#include <smd/internal/json_reader.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>

using Catch::Matchers::Contains;
using smd::json::Kind;
using smd::json::Reader;

namespace {

double read_number(const std::string& text) {
    Reader reader(text, "n.json");
    const double value = reader.number();
    reader.finish();
    return value;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

std::string print(const char* format, double value) {
    char buffer[512];
    std::snprintf(buffer, sizeof buffer, format, value);
    return buffer;
}

smd::json::Json random_tree(std::mt19937_64& rng, int depth) {
    std::uniform_int_distribution<int> kind(0, depth > 4 ? 5 : 7);
    switch (kind(rng)) {
    case 0: return nullptr;
    case 1: return std::uniform_int_distribution<int>(0, 1)(rng) == 1;
    case 2: return std::uniform_int_distribution<std::int64_t>(-1'000'000'000'000, 1'000'000'000'000)(rng);
    case 3: return std::uniform_real_distribution<double>(-1e6, 1e6)(rng);
    case 4: {
        std::string text;
        const int length = std::uniform_int_distribution<int>(0, 12)(rng);
        static const char* const pieces[] = {"a", "Z", " ", "\"", "\\", "/", "\n", "\t", "é", "€", "😀", "\x01", "~"};
        for (int i = 0; i < length; ++i)
            text += pieces[std::uniform_int_distribution<int>(0, 12)(rng)];
        return text;
    }
    case 5: return std::uniform_int_distribution<std::uint64_t>(0, UINT64_MAX)(rng);
    case 6: {
        smd::json::Json array = smd::json::Json::array();
        const int n = std::uniform_int_distribution<int>(0, 4)(rng);
        for (int i = 0; i < n; ++i)
            array.push_back(random_tree(rng, depth + 1));
        return array;
    }
    default: {
        smd::json::Json object = smd::json::Json::object();
        const int n = std::uniform_int_distribution<int>(0, 4)(rng);
        for (int i = 0; i < n; ++i)
            object["k" + std::to_string(i) + (i % 2 ? "/~" : "")] = random_tree(rng, depth + 1);
        return object;
    }
    }
}

} // namespace

TEST_CASE("json reader: numbers are bit-exact against strtod in every notation (random)") {
    std::mt19937_64 rng(7);
    std::uniform_int_distribution<std::uint64_t> bits;
    std::uniform_real_distribution<double> unit(-2.0, 2.0);
    std::uniform_int_distribution<int> scale(-30, 30);
    const char* const formats[] = {"%.17g", "%.6f", "%.4f", "%.9f", "%.3e", "%.16e", "%.1f", "%.0f", "%.12g"};
    std::size_t checked = 0;
    for (int i = 0; i < 40000; ++i) {
        double value = unit(rng) * std::pow(10.0, scale(rng));
        if (i % 4 == 0) {
            const std::uint64_t raw = bits(rng);
            std::memcpy(&value, &raw, sizeof value);
            if (!std::isfinite(value)) continue;
        }
        for (const char* format : formats) {
            const std::string text = print(format, value);
            if (text.find_first_of("in") != std::string::npos) continue;
            INFO(text);
            const double expected = std::strtod(text.c_str(), nullptr);
            if (!std::isfinite(expected)) continue;
            REQUIRE(same_bits(read_number(text), expected));
            ++checked;
        }
    }
    CHECK(checked > 300000);
    // Edges: long mantissas, 19/20 significant digits, leading fraction zeros, exponents, signs.
    for (const char* text : {"0", "-0", "0.0", "-0.0", "1", "9007199254740993", "9007199254740992.5", "0.1", "1e22",
                             "1e23", "1.7976931348623157e308", "4.9e-324", "2.2250738585072014e-308", "1e-400",
                             "123456789012345678901234567890", "0.000000000000000000000000001234",
                             "12345678901234567890.123456789", "1E+2", "1e-2", "-1.5e-7", "0.30000000000000004",
                             "18446744073709551615", "18446744073709551616", "1.00000000000000011102230246251565"}) {
        INFO(text);
        CHECK(same_bits(read_number(text), std::strtod(text, nullptr)));
    }
}

TEST_CASE("json reader: documents are the ones nlohmann's parser builds (random trees)") {
    std::mt19937_64 rng(11);
    for (int i = 0; i < 3000; ++i) {
        const smd::json::Json tree = random_tree(rng, 0);
        for (const int indent : {-1, 2}) {
            const std::string text = tree.dump(indent);
            INFO(text);
            const smd::json::Json ours = smd::json::parse_document(text, "r.json");
            const smd::json::Json theirs = smd::json::Json::parse(text);
            REQUIRE(ours == theirs);
            REQUIRE(ours.dump() == theirs.dump());
        }
    }
}

TEST_CASE("json reader: the grammar's refusals are syntax errors at their place") {
    struct Case {
        const char* text;
        std::size_t column;
        const char* message;
    };
    const Case cases[] = {
        {"", 1, "unexpected end of text"},
        {"[1,]", 4, "trailing ','"},
        {"{\"a\":1,}", 8, "trailing ','"},
        {"[1 2]", 4, "expected ',' or ']'"},
        {"{\"a\" 1}", 6, "expected ':'"},
        {"{a:1}", 2, "member name in quotes"},
        {"01", 1, "leading zero"},
        {"1.", 1, "digit must follow '.'"},
        {".5", 1, "unexpected '.'"},
        {"1e", 1, "digit must follow the exponent"},
        {"+1", 1, "unexpected '+'"},
        {"tru", 1, "invalid literal"},
        {"nul", 1, "invalid literal"},
        {"NaN", 1, "unexpected 'N'"},
        {"\"abc", 1, "unterminated string"},
        {"\"a\x01\"", 3, "control character"},
        {"\"\\x\"", 2, "unknown escape"},
        {"\"\\u12\"", 2, "four hex digits"},
        {"\"\\udc00\"", 2, "lone low surrogate"},
        {"\"\\ud800x\"", 2, "high surrogate"},
        {"\"\xff\"", 2, "invalid UTF-8"},
        {"\"\xc0\xaf\"", 2, "invalid UTF-8"},    // overlong '/'
        {"\"\xed\xa0\x80\"", 2, "invalid UTF-8"}, // an encoded surrogate
        {"[1] 2", 5, "unexpected text after"},
    };
    for (const Case& c : cases) {
        INFO(c.text);
        try {
            smd::json::parse_document(c.text, "g.json");
            FAIL("accepted");
        } catch (const smd::Error& e) {
            CHECK(e.location().file == "g.json");
            CHECK(e.location().line == 1u);
            CHECK(e.location().column == c.column);
            CHECK_THAT(e.message(), Contains(c.message));
        }
    }
    CHECK(smd::json::parse_document("\xEF\xBB\xBF{}", "bom.json").is_object()); // a byte order mark is allowed
}

TEST_CASE("json reader: values out of range, depth and string size are bounded with their place") {
    try {
        smd::json::parse_document("{\n  \"a\": [0,\n    1e999]\n}", "o.json");
        FAIL("accepted");
    } catch (const smd::Error& e) {
        CHECK(e.location().line == 3u);
        CHECK(e.location().column == 5u);
        CHECK(e.location().pointer == "/a/1");
        CHECK(std::string(e.what()) == "o.json: line 3, column 5: /a/1: non-finite number '1e999'");
    }
    CHECK(read_number("-1e-999") == 0.0);
    CHECK(std::signbit(read_number("-1e-999")));
    // 100,000 levels: refused at the 129th bracket, without recursion (an ASan build would overflow).
    const std::string deep = std::string(100000, '[') + std::string(100000, ']');
    CHECK_THROWS_WITH(smd::json::parse_document(deep, "d.json"),
                      Contains("d.json: line 1, column 129: nesting deeper than 128 levels"));
    Reader skipper(deep, "d.json");
    CHECK_THROWS_WITH(skipper.skip(), Contains("nesting deeper than"));
    smd::json::Limits small;
    small.max_string_bytes = 8;
    Reader strings("[\"12345678\", \"123456789\"]", "s.json", {}, small);
    strings.begin_array();
    REQUIRE(strings.next_element());
    CHECK(strings.string() == "12345678");
    REQUIRE(strings.next_element());
    CHECK_THROWS_WITH(strings.string(), Contains("s.json: line 1, column 14: /1: string longer than 8 bytes"));
}

TEST_CASE("json reader: the pull interface walks members and rows, and names the pointer of a wrong kind") {
    const std::string text = "{\"rows\": [[1, 2.5, -3e2], []], \"name\": \"a\\/b\", \"x~/y\": [true, null]}";
    Reader reader(text, "p.json");
    reader.begin_object();
    std::string_view key;
    REQUIRE(reader.next_member(key));
    CHECK(key == "rows");
    reader.begin_array();
    double row[4] = {};
    REQUIRE(reader.next_element());
    const Reader::RowResult first = reader.number_row(row, 4);
    CHECK(first.count == 3);
    CHECK(!first.bad_entry);
    CHECK(row[0] == 1.0);
    CHECK(row[1] == 2.5);
    CHECK(row[2] == -300.0);
    REQUIRE(reader.next_element());
    CHECK(reader.number_row(row, 4).count == 0);
    CHECK(!reader.next_element());
    REQUIRE(reader.next_member(key));
    CHECK(key == "name");
    CHECK(reader.string() == "a/b");
    REQUIRE(reader.next_member(key));
    CHECK(key == "x~/y");
    CHECK(reader.skip() == "[true, null]");
    CHECK(!reader.next_member(key));
    reader.finish();

    Reader wrong("{\"a\": {\"b~/\": [0, \"x\"]}}", "w.json");
    wrong.begin_object();
    REQUIRE(wrong.next_member(key));
    wrong.begin_object();
    REQUIRE(wrong.next_member(key));
    wrong.begin_array();
    REQUIRE(wrong.next_element());
    CHECK(wrong.number() == 0.0);
    REQUIRE(wrong.next_element());
    CHECK(wrong.peek() == Kind::string);
    try {
        wrong.number();
        FAIL("accepted");
    } catch (const smd::Error& e) {
        CHECK(e.location().pointer == "/a/b~0~1/1");
        CHECK(std::string(e.what()) == "w.json: line 1, column 19: /a/b~0~1/1: expected a number, got a string");
    }
    // A row with a non-number entry stops there and says which.
    Reader bad_row("[0, 1, \"2\"]", "r.json");
    const Reader::RowResult stopped = bad_row.number_row(row, 4);
    REQUIRE(stopped.bad_entry);
    CHECK(*stopped.bad_entry == 2);
    CHECK(stopped.bad_offset == 7);
}

TEST_CASE("json reader: a JSON Lines record reports the file's line") {
    try {
        smd::json::parse_document("{\"t\": x}", "s.jsonl", std::size_t{42});
        FAIL("accepted");
    } catch (const smd::Error& e) {
        CHECK(e.location().line == 42u);
        CHECK(e.location().column == 7u);
    }
}

TEST_CASE("json reader: a located document names the line of every value, however its objects grew") {
    // Members added after an object's first ones make ordered_json copy its member list: values
    // inside earlier members must still be found at their final addresses.
    std::string text = "{\n  \"stages\": {\"a\": [1, {\"deep\": \"x\"}]},\n";
    for (int i = 0; i < 40; ++i) text += "  \"m" + std::to_string(i) + "\": {\"v\": [" + std::to_string(i) + "]},\n";
    text += "  \"last\": true\n}";
    const smd::json::Document document = smd::json::parse_located(text, "g.json");
    const smd::json::Context ctx(document);
    const smd::json::Json& deep = document.root["stages"]["a"][1]["deep"];
    try {
        smd::json::get_number(deep, ctx, "stages a[1] deep");
        FAIL("accepted");
    } catch (const smd::Error& e) {
        CHECK(std::string(e.what()) == "g.json: line 2, column 32: stages a[1] deep: expected a number, got a string");
    }
    for (int i = 0; i < 40; ++i) {
        const smd::json::Json& v = document.root["m" + std::to_string(i)]["v"][0];
        try {
            smd::json::get_string(v, ctx, "v");
            FAIL("accepted");
        } catch (const smd::Error& e) {
            CHECK(e.location().line == static_cast<std::size_t>(3 + i));
            CHECK(e.location().column == (i < 10 ? 16u : 17u));
        }
    }
    try {
        smd::json::get_number(document.root, ctx, "");
        FAIL("accepted");
    } catch (const smd::Error& e) {
        CHECK(e.location().line == 1u);
        CHECK(e.location().column == 1u);
    }
}
