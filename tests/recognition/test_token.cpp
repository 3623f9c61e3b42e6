// The token alphabet: 53 distinct names, round trips, DESIGN §4 naming, glued-token prefixes.
#include <smd/recognition/token.hpp>

#include <catch2/catch.hpp>

#include <set>

using namespace smd::recognition;

TEST_CASE("the alphabet has 26 + 26 + 1 distinct tokens whose names round-trip") {
    std::set<std::string> seen;
    for (int id = 0; id < kTokenCount; ++id) {
        const auto token = static_cast<Token>(id);
        const std::string& name = token_name(token);
        CHECK(seen.insert(name).second);
        REQUIRE(token_from_name(name));
        CHECK(*token_from_name(name) == token);
    }
    CHECK(seen.size() == 53);
    CHECK(token_name(kStill) == "T_STILL");
    CHECK_FALSE(token_from_name("T_W"));
    CHECK_FALSE(token_from_name("T_Z "));
}

TEST_CASE("names follow X, Y, Z order with N_ for negative axes") {
    CHECK(token_name(make_token(TokenKind::translation, 0, 0, 1)) == "T_Z");
    CHECK(token_name(make_token(TokenKind::translation, -1, 0, 1)) == "T_N_X_Z");
    CHECK(token_name(make_token(TokenKind::rotation, 1, -1, 1)) == "R_X_N_Y_Z");
    CHECK(token_name(make_token(TokenKind::rotation, -1, -1, -1)) == "R_N_X_N_Y_N_Z");
    CHECK(kind_of(*token_from_name("R_Y")) == TokenKind::rotation);
    CHECK(kind_of(*token_from_name("T_N_Y")) == TokenKind::translation);
    CHECK(signs_of(*token_from_name("T_N_X_Y")) == std::array<int, 3>{-1, 1, 0});
    CHECK_THROWS(make_token(TokenKind::translation, 0, 0, 0));
}

TEST_CASE("token_prefix reads glued tokens, longest name first") {
    auto first = token_prefix("T_YT_Z");
    REQUIRE(first);
    CHECK(token_name(first->first) == "T_Y");
    CHECK(first->second == 3);
    auto longest = token_prefix("T_X_Z)+");
    REQUIRE(longest);
    CHECK(token_name(longest->first) == "T_X_Z");
    CHECK(token_name(token_prefix("T_STILL T_Z")->first) == "T_STILL");
    CHECK_FALSE(token_prefix("Q_X"));
}
