// suggest.hpp: the edit distance of typing slips (case-insensitive, adjacent swaps cost one) and the
// "did you mean" the tools add to messages about unknown names.
#include <smd/suggest.hpp>

#include <catch2/catch.hpp>

#include <string>
#include <vector>

TEST_CASE("edit distance counts typing slips, ignoring case") {
    CHECK(smd::edit_distance("Walk", "Walk") == 0);
    CHECK(smd::edit_distance("walk", "WALK") == 0);
    CHECK(smd::edit_distance("Wlak", "Walk") == 1);  // a swap of two neighbours
    CHECK(smd::edit_distance("Jmp", "Jump") == 1);   // a letter missing
    CHECK(smd::edit_distance("Jumpp", "Jump") == 1); // one too many
    CHECK(smd::edit_distance("Jimp", "Jump") == 1);  // one wrong
    CHECK(smd::edit_distance("defualt", "default") == 1);
    CHECK(smd::edit_distance("", "Idle") == 4);
    CHECK(smd::edit_distance("Idle", "") == 4);
    CHECK(smd::edit_distance("ca", "abc") == 3); // restricted: a swapped pair is not edited again
    CHECK(smd::edit_distance("kitten", "sitting") == 3);
    CHECK(smd::edit_distance("T_X_NZ", "T_X_N_Z") == 1);
}

TEST_CASE("near names are suggested nearest first, within a third of the name") {
    const std::vector<std::string> actions{"Walk", "Walk Back", "Jump", "Idle", "Side Walk Left", "Stomp"};
    CHECK(smd::nearest_names("Jmup", actions) == std::vector<std::string>{"Jump"});
    CHECK(smd::nearest_names("walk", actions) == std::vector<std::string>{"Walk"});
    CHECK(smd::nearest_names("Walk Bakc", actions) == std::vector<std::string>{"Walk Back"});
    CHECK(smd::nearest_names("Fly", actions).empty());
    CHECK(smd::nearest_names("Walk", actions).empty()); // the name itself is not a suggestion
    CHECK(smd::nearest_names("Stamp", actions) == std::vector<std::string>{"Stomp"});
    // Ties keep the order of the known names; at most max_count.
    const std::vector<std::string> tokens{"T_X", "T_Y", "T_Z", "R_X"};
    CHECK(smd::nearest_names("T_Q", tokens) == std::vector<std::string>{"T_X", "T_Y", "T_Z"});
    CHECK(smd::nearest_names("T_Q", tokens, 2) == std::vector<std::string>{"T_X", "T_Y"});
}

TEST_CASE("did you mean and the list of known names read as a sentence") {
    const std::vector<std::string> names{"default", "none"};
    CHECK(smd::did_you_mean("defualt", names) == "did you mean 'default'?");
    CHECK(smd::did_you_mean("nosuch", names).empty());
    CHECK(smd::did_you_mean("T_Q", std::vector<std::string>{"T_X", "T_Y"}) == "did you mean 'T_X' or 'T_Y'?");
    CHECK(smd::did_you_mean("T_Q", std::vector<std::string>{"T_X", "T_Y", "T_Z"}) ==
          "did you mean 'T_X', 'T_Y' or 'T_Z'?");
    CHECK(smd::quoted_list(names) == "'default', 'none'");
    CHECK(smd::quoted_list(std::vector<std::string>{}).empty());
    CHECK(smd::quoted_list(std::vector<std::string>{"a", "b", "c", "d"}, 2) == "'a', 'b' and 2 more");
}
