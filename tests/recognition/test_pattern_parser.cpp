// The pattern parser (DESIGN §4 syntax): each syntax feature, glued tokens, the thesis tables' `\|`,
// canonical re-printing, and each error class with its exact column and the action named.
#include <smd/error.hpp>
#include <smd/recognition/pattern.hpp>

#include <catch2/catch.hpp>

#include <string>

using namespace smd::recognition;

namespace {

bool accepts(const Pattern& pattern, std::string_view tokens) { return pattern.matches(parse_tokens(tokens)); }

// The error a pattern raises, checked for the action name and column; returns the message.
std::string error_of(std::string_view text, std::size_t column, std::string_view action = "Walk",
                     const PatternLimits& limits = {}) {
    try {
        (void)Pattern::compile(text, action, limits);
    } catch (const smd::Error& error) {
        INFO("pattern: " << text << "\nwhat(): " << error.what());
        CHECK(error.location().where == "action '" + std::string(action) + "'");
        REQUIRE(error.location().column.has_value());
        CHECK(*error.location().column == column);
        CHECK(std::string(error.what()).find("action '" + std::string(action) + "'") != std::string::npos);
        CHECK(std::string(error.what()).find("column " + std::to_string(column)) != std::string::npos);
        return error.message();
    }
    FAIL("no error for pattern: " << text);
    return {};
}

} // namespace

TEST_CASE("a single token matches exactly itself") {
    const Pattern p = Pattern::compile("T_Z", "Forward");
    CHECK(accepts(p, "T_Z"));
    CHECK_FALSE(accepts(p, ""));
    CHECK_FALSE(accepts(p, "T_Z T_Z"));
    CHECK_FALSE(accepts(p, "T_N_Z"));
    CHECK(p.text() == "T_Z");
    CHECK(p.action() == "Forward");
    CHECK(p.to_string() == "T_Z");
}

TEST_CASE("juxtaposition, alternation and the three repetitions") {
    const Pattern seq = Pattern::compile("T_Z T_X_Z T_N_X_Z", "Step");
    CHECK(accepts(seq, "T_Z T_X_Z T_N_X_Z"));
    CHECK_FALSE(accepts(seq, "T_Z T_X_Z"));

    const Pattern alt = Pattern::compile("T_Y|T_Y_Z", "Up");
    CHECK(accepts(alt, "T_Y"));
    CHECK(accepts(alt, "T_Y_Z"));
    CHECK_FALSE(accepts(alt, "T_Y T_Y_Z"));

    const Pattern star = Pattern::compile("T_Z*", "S");
    CHECK(accepts(star, ""));
    CHECK(accepts(star, "T_Z T_Z T_Z"));
    CHECK_FALSE(accepts(star, "T_Z T_X"));

    const Pattern plus = Pattern::compile("T_Z+", "P");
    CHECK_FALSE(accepts(plus, ""));
    CHECK(accepts(plus, "T_Z"));
    CHECK(accepts(plus, "T_Z T_Z"));

    const Pattern quest = Pattern::compile("T_Z? T_X", "Q");
    CHECK(accepts(quest, "T_X"));
    CHECK(accepts(quest, "T_Z T_X"));
    CHECK_FALSE(accepts(quest, "T_Z T_Z T_X"));
}

TEST_CASE("precedence: repetition binds tighter than juxtaposition, juxtaposition than |") {
    const Pattern p = Pattern::compile("T_X T_Y+ | T_Z", "Prec");
    CHECK(accepts(p, "T_X T_Y T_Y"));
    CHECK(accepts(p, "T_Z"));
    CHECK_FALSE(accepts(p, "T_X T_Y T_X T_Y"));
    CHECK_FALSE(accepts(p, "T_X T_Z"));
    CHECK_FALSE(accepts(p, "T_X"));
}

TEST_CASE("parentheses group, and the thesis's Walk and Kiss patterns read as intended") {
    const Pattern walk = Pattern::compile("(T_Z T_X_Z T_N_X_Z)+", "Walk");
    CHECK(accepts(walk, "T_Z T_X_Z T_N_X_Z"));
    CHECK(accepts(walk, "T_Z T_X_Z T_N_X_Z T_Z T_X_Z T_N_X_Z"));
    CHECK_FALSE(accepts(walk, "T_Z T_X_Z T_N_X_Z T_Z"));
    CHECK(walk.to_string() == "(T_Z T_X_Z T_N_X_Z)+");

    const Pattern kiss = Pattern::compile("(T_N_Z)+ (T_Z)+ (T_N_Z)+ (T_Z)+", "Kiss");
    CHECK(accepts(kiss, "T_N_Z T_Z T_N_Z T_Z"));
    CHECK(accepts(kiss, "T_N_Z T_N_Z T_Z T_N_Z T_Z T_Z"));
    CHECK_FALSE(accepts(kiss, "T_N_Z T_Z T_N_Z"));
    CHECK(kiss.to_string() == "T_N_Z+ T_Z+ T_N_Z+ T_Z+");

    const Pattern idle = Pattern::compile("(T_STILL) +", "Idle");
    CHECK(accepts(idle, "T_STILL T_STILL"));
    CHECK(idle.to_string() == "T_STILL+");
}

TEST_CASE("whitespace is optional: glued tokens read longest name first") {
    const Pattern glued = Pattern::compile("T_YT_Z", "Glued");
    CHECK(accepts(glued, "T_Y T_Z"));
    CHECK_FALSE(accepts(glued, "T_Y_Z"));
    CHECK(glued.to_string() == "T_Y T_Z");

    const Pattern longest = Pattern::compile("T_Y_ZT_ZT_N_Y_N_Z", "Longest");
    CHECK(accepts(longest, "T_Y_Z T_Z T_N_Y_N_Z"));

    const Pattern spaced = Pattern::compile("  ( T_Z\tT_X ) *\n", "Spaced");
    CHECK(accepts(spaced, "T_Z T_X T_Z T_X"));
    CHECK(spaced.to_string() == "(T_Z T_X)*");

    CHECK(Pattern::compile("T_STILLR_X_N_Y_Z", "Rot").matches(parse_tokens("T_STILL R_X_N_Y_Z")));
}

TEST_CASE("the thesis tables' escaped \\| reads as |") {
    // Thesis §4.2.3, the Jump expression: (T_Y|T_Y_Z)+ T_Z+ (T_N_Y|T_N_Y_Z)+, escaped as in the text.
    const Pattern jump = Pattern::compile(R"((T_Y\|T_Y_Z)+T_Z+(T_N_Y\|T_N_Y_Z)+)", "Jump");
    CHECK(jump.to_string() == "(T_Y|T_Y_Z)+ T_Z+ (T_N_Y|T_N_Y_Z)+");
    CHECK(accepts(jump, "T_Y T_Y_Z T_Z T_N_Y_Z"));
    CHECK_FALSE(accepts(jump, "T_Y T_N_Y"));
    CHECK(Pattern::compile(R"(T_Z \| T_X)", "Esc").dfa().equivalent(Pattern::compile("T_Z|T_X", "Plain").dfa()));
}

TEST_CASE("stacked repetition operators combine") {
    CHECK(Pattern::compile("T_Z**", "A").to_string() == "T_Z*");
    CHECK(Pattern::compile("T_Z+*", "A").to_string() == "T_Z*");
    CHECK(Pattern::compile("T_Z?+", "A").to_string() == "T_Z*");
    CHECK(Pattern::compile("T_Z++", "A").to_string() == "T_Z+");
    CHECK(Pattern::compile("T_Z??", "A").to_string() == "T_Z?");
    CHECK(Pattern::compile("T_Z+ ?", "A").to_string() == "T_Z*");
}

TEST_CASE("simplification is visible in the canonical form") {
    CHECK(Pattern::compile("((T_Z))", "A").to_string() == "T_Z");
    CHECK(Pattern::compile("(T_Z+)*", "A").to_string() == "T_Z*");
    CHECK(Pattern::compile("((T_Z*)?)+", "A").to_string() == "T_Z*");
    CHECK(Pattern::compile("(T_X|(T_Y|T_Z))|T_X", "A").to_string() == "T_X|T_Y|T_Z");
    CHECK(Pattern::compile("T_X (T_Y T_Z)", "A").to_string() == "T_X T_Y T_Z");
    CHECK(Pattern::compile("(T_X*|T_Y)*", "A").to_string() == "(T_X|T_Y)*");
    CHECK(Pattern::compile("(T_X* T_Y?)*", "A").to_string() == "(T_X|T_Y)*");
    CHECK(Pattern::compile("(T_X?)+", "A").to_string() == "T_X*");
    CHECK(Pattern::compile("(T_X*|T_Y)?", "A").to_string() == "T_X*|T_Y");
    CHECK(Pattern::compile("T_Z T_Z*", "A").to_string() == "T_Z+");
    CHECK(Pattern::compile("T_Z* T_Z", "A").to_string() == "T_Z+");
    CHECK(Pattern::compile("T_Z* T_Z* T_Z?", "A").to_string() == "T_Z*");
    CHECK(Pattern::compile("T_Z+ T_Z+", "A").to_string() == "T_Z+ T_Z+");
    CHECK(Pattern::compile("(T_X T_Y)* T_X T_Y", "A").to_string() == "(T_X T_Y)* T_X T_Y"); // not merged
    // Thesis Table 7.1, Jump: redundant groups disappear.
    CHECK(Pattern::compile("((T_Z)*(T_N_Z)*)(T_Y)+", "Jump").to_string() == "T_Z* T_N_Z* T_Y+");
}

TEST_CASE("the canonical form compiles to the same language") {
    for (const char* text : {"(T_Y|T_Y_Z)+ T_Z+ (T_N_Y|T_N_Y_Z)+", "((T_X T_Y)*|T_Z)+ T_X?", "(T_X? T_Y?)+ T_Z",
                             "T_X (T_Y|T_Z T_X)* T_Y"}) {
        const Pattern p = Pattern::compile(text, "A");
        const Pattern again = Pattern::compile(p.to_string(), "A");
        INFO(text << " -> " << p.to_string());
        CHECK(again.dfa() == p.dfa()); // minimal DFAs are numbered canonically
        CHECK(again.to_string() == p.to_string());
    }
}

TEST_CASE("unknown tokens are named with their column") {
    CHECK(error_of("T_Z T_W", 5) == "unknown token 'T_W' at column 5");
    CHECK(error_of("T_W", 1) == "unknown token 'T_W' at column 1");
    // A glued word that does not split into tokens is blamed whole, from its start...
    CHECK(error_of("(T_YT|T_Y_Z)+", 2) == "unknown token 'T_YT' at column 2");
    CHECK(error_of("T_X_W", 1) == "unknown token 'T_X_W' at column 1");
    // ...but the tokens glued before the bad one are fine.
    CHECK(error_of("T_ZT_WT_Y", 4) == "unknown token 'T_W' at column 4");
    CHECK(error_of("t_z", 1) == "unknown token 't_z' at column 1");
}

TEST_CASE("unbalanced parentheses") {
    CHECK(error_of("T_Z)", 4) == "unbalanced ')' at column 4");
    CHECK(error_of(")T_Z", 1) == "unbalanced ')' at column 1");
    CHECK(error_of("(T_Z T_X)) T_Y", 10) == "unbalanced ')' at column 10");
    CHECK(error_of("T_X (T_Z", 5) == "unbalanced '(': missing ')' at column 5");
    CHECK(error_of("((T_Z)", 1) == "unbalanced '(': missing ')' at column 1");
    CHECK(error_of("T_X (", 5) == "unbalanced '(': missing ')' at column 5");
}

TEST_CASE("repetition with nothing to repeat") {
    CHECK(error_of("*T_Z", 1) == "'*' with nothing to repeat at column 1");
    CHECK(error_of("T_Z (+T_X)", 6) == "'+' with nothing to repeat at column 6");
    CHECK(error_of("T_Z | ?", 7) == "'?' with nothing to repeat at column 7");
}

TEST_CASE("empty patterns, alternatives and groups are rejected") {
    CHECK(error_of("", 1) == "empty pattern at column 1");
    CHECK(error_of("   ", 1) == "empty pattern at column 1");
    CHECK(error_of("(|T_Z)", 2) == "empty alternative (use '?' to make a part optional) at column 2");
    CHECK(error_of("T_Z|", 4) == "empty alternative (use '?' to make a part optional) at column 4");
    CHECK(error_of("|T_Z", 1) == "empty alternative (use '?' to make a part optional) at column 1");
    CHECK(error_of("T_Z||T_X", 4) == "empty alternative (use '?' to make a part optional) at column 4");
    CHECK(error_of("(T_Z|)", 5) == "empty alternative (use '?' to make a part optional) at column 5");
    CHECK(error_of("T_X ( )*", 5) == "empty group '()' at column 5");
}

TEST_CASE("stray characters") {
    CHECK(error_of("T_Z # T_X", 5) == "unexpected '#' (expected a token or '(') at column 5");
    CHECK(error_of("T_Z \\* T_X", 5) == "unexpected '\\' (only '\\|' is an escape) at column 5");
    CHECK(error_of("T_Z \xC3\xA9", 5) == "unexpected byte 0xC3 (expected a token or '(') at column 5");
}

TEST_CASE("nesting is bounded, so deep input cannot exhaust the stack") {
    const auto nested = [](std::size_t depth) { return std::string(depth, '(') + "T_Z" + std::string(depth, ')'); };
    CHECK(Pattern::compile(nested(200), "Deep").to_string() == "T_Z");
    CHECK(error_of(nested(201), 201, "Deep") == "parentheses nested deeper than 200 levels at column 201");
    PatternLimits tight;
    tight.max_nesting = 2;
    CHECK(error_of("((T_Z)(T_X(T_Y)))", 11, "Tight", tight) == "parentheses nested deeper than 2 levels at column 11");
    // A hundred thousand parentheses fail fast instead of recursing.
    CHECK(error_of(nested(100000), 201, "Huge").find("nested deeper") != std::string::npos);
    // Long flat inputs are fine: concatenation and stacked operators do not recurse.
    std::string flat;
    for (int i = 0; i < 1000; ++i)
        flat += "T_Z T_X ";
    CHECK(Pattern::compile(flat, "Long").matches(parse_tokens(flat)));
    CHECK(Pattern::compile("T_Z" + std::string(100000, '*'), "Stars").to_string() == "T_Z*");
}

TEST_CASE("parse_tokens reads token strings, glued or spaced") {
    const auto tokens = parse_tokens(" T_ZT_X_Z\tT_N_X_Z  T_STILL ");
    REQUIRE(tokens.size() == 4);
    CHECK(token_name(tokens[0]) == "T_Z");
    CHECK(token_name(tokens[1]) == "T_X_Z");
    CHECK(token_name(tokens[2]) == "T_N_X_Z");
    CHECK(tokens[3] == kStill);
    CHECK(parse_tokens("").empty());
    CHECK(format_tokens(tokens) == "T_Z T_X_Z T_N_X_Z T_STILL");
    try {
        (void)parse_tokens("T_Z T_W");
        FAIL("no error");
    } catch (const smd::Error& error) {
        REQUIRE(error.location().column);
        CHECK(*error.location().column == 5);
        CHECK(error.message() == "unknown token 'T_W' at column 5");
    }
    CHECK_THROWS_AS(parse_tokens("T_Z (T_X)"), smd::Error);
}
