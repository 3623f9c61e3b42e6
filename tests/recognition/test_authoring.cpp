// Library authoring and few-shot evaluation: shadowed actions (every word taken by an earlier
// action), put_action's add/replace and what it reports, random words of a pattern, the synthetic
// per-user data set, few-shot accuracy on it, and position-only (identity orientation) takes.
#include <smd/error.hpp>
#include <smd/io.hpp>
#include <smd/recognition/authoring.hpp>
#include <smd/recognition/dataset.hpp>
#include <smd/recognition/fewshot.hpp>
#include <smd/recognition/learn.hpp>
#include <smd/recognition/pattern.hpp>
#include <smd/recognition/recognize.hpp>

#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <map>
#include <random>
#include <set>

using namespace smd::recognition;

namespace {
using smd::test::act;
using smd::test::library_of;
} // namespace

TEST_CASE("authoring: an action is shadowed when earlier actions accept all its words", "[authoring]") {
    const auto shadowed = shadowed_actions(library_of(
        {act("Any", "(T_X|T_Y)+"), act("Xs", "T_X+"), act("Both", "T_X T_Y"), act("Z", "T_Z"), act("Mix", "T_X|T_Z")}));
    REQUIRE(shadowed.size() == 3);
    CHECK(shadowed[0].action == "Xs");
    CHECK(shadowed[0].by == std::vector<std::string>{"Any"});
    CHECK(shadowed[1].action == "Both");
    CHECK(shadowed[2].action == "Mix");
    CHECK(shadowed[2].by == std::vector<std::string>{"Any", "Z"}); // covered only by the two together
    // Order matters: the general action last shadows nobody but itself.
    const auto reversed = shadowed_actions(library_of({act("Xs", "T_X+"), act("Any", "(T_X|T_Y)+")}));
    CHECK(reversed.empty());
}

TEST_CASE("authoring: put_action adds last, replaces in place, reports overlaps and shadowing", "[authoring]") {
    smd::Library base = library_of({act("Walk", "(T_Z T_X_Z)+"), act("Side", "T_X+"), act("Up", "T_Y+")});
    base.actions[0].clip = smd::ClipRef{"mannequin.glb", "Walk"};

    const AuthoringResult added = put_action(base, act("Hop", "T_Y T_N_Y"));
    CHECK_FALSE(added.replaced);
    REQUIRE(added.library.actions.size() == 4);
    CHECK(added.library.actions.back().name == "Hop");
    CHECK(added.newly_shadowed.empty());
    bool prefix_of_up = false;
    for (const Finding& f : added.findings) {
        CHECK((f.a == "Hop" || f.b == "Hop"));
        if (f.kind == Finding::Kind::prefix && f.a == "Up" && f.b == "Hop") prefix_of_up = true;
    }
    CHECK(prefix_of_up); // T_Y (Up) is a proper prefix of T_Y T_N_Y

    const AuthoringResult replaced = put_action(base, act("Walk", "(T_X|T_Z)+"));
    CHECK(replaced.replaced);
    CHECK(replaced.library.actions.front().name == "Walk");
    REQUIRE(replaced.library.actions.front().clip.has_value());
    CHECK(replaced.library.actions.front().clip->animation == "Walk");
    REQUIRE(replaced.newly_shadowed.size() == 1);
    CHECK(replaced.newly_shadowed[0].action == "Side");
    CHECK(format_authoring(replaced, replaced.library.actions.front()).find("Unrecognizable: every doodle of Side") !=
          std::string::npos);

    const AuthoringResult useless = put_action(base, act("Right", "T_X"));
    REQUIRE(useless.newly_shadowed.size() == 1);
    CHECK(useless.newly_shadowed[0].action == "Right"); // Side takes every word of it
    CHECK_THROWS_WITH(put_action(base, act("Bad", "(T_X")), Catch::Contains("action 'Bad'"));
}

TEST_CASE("dataset: random words are words of the pattern, and vary", "[dataset]") {
    std::mt19937_64 rng(5);
    for (const char* text : {"(T_Z T_X_Z T_N_X_Z)+", "((T_X_Z)*) (T_N_Z)+ (T_Z)+ (T_N_Z)+", "T_Y (T_X|T_Z)* T_N_Y?"}) {
        const Pattern p = Pattern::compile(text, "p");
        std::set<std::vector<Token>> distinct;
        for (int i = 0; i < 50; ++i) {
            const auto word = random_word(p.dfa(), rng);
            INFO(text << ": " << format_tokens(word));
            CHECK(p.matches(word));
            distinct.insert(word);
        }
        CHECK(distinct.size() > 1);
    }
    CHECK_THROWS_AS(random_word(Pattern::compile("(T_STILL)+", "still").dfa(), rng), smd::Error);
}

TEST_CASE("fewshot: actions learned from 3 examples recognize held-out takes of the same user", "[fewshot]") {
    const smd::Library library =
        library_of({act("Stomp", "((T_N_X)*) (T_Y)+ (T_N_Y)+"), act("Punch", "((T_X_Z)*) (T_N_Z)+ (T_Z)+ (T_N_Z)+"),
                    act("Greet", "(T_Y)+ (T_N_X)+ (T_X)+ (T_N_Y)+"), act("Idle", "(T_STILL)+")});
    DatasetParams params;
    params.users = 2;
    params.examples = 5;
    params.seed = 11;
    const auto data = synthesize_dataset(library, params);
    REQUIRE(data.size() == 2 * 3 * 5); // Idle skipped
    std::map<std::string, std::vector<LabelledTake>> by_user;
    for (const DatasetTake& d : data) {
        CHECK(d.take.tracks.size() == 1);
        by_user[d.user].push_back(
            {d.user + "/" + d.action + "/" + std::to_string(d.example), d.take.tracks[0], d.take.rate_hz, d.action});
    }
    for (const auto& [user, takes] : by_user) {
        const FewShotResult r = evaluate_few_shot(takes, FewShotOptions{});
        INFO(format_few_shot(r));
        CHECK(r.labels == std::vector<std::string>{"Greet", "Punch", "Stomp"});
        CHECK(r.total == 3 * 2);
        std::size_t sum = 0;
        for (const auto& row : r.confusion) {
            CHECK(row.size() == 4);
            for (std::size_t n : row)
                sum += n;
        }
        CHECK(sum == r.total);
        CHECK(r.correct <= r.total);
        CHECK(r.accuracy() >= 0.8); // three clearly different gestures
        for (const std::string& p : r.patterns)
            CHECK_NOTHROW(Pattern::compile(p, "learned"));
    }
    FewShotOptions too_many;
    too_many.shots = 5;
    CHECK_THROWS_WITH(evaluate_few_shot(by_user.begin()->second, too_many),
                      Catch::Contains("no action has more than 5"));
    FewShotOptions one;
    one.shots = 1;
    CHECK_THROWS_WITH(evaluate_few_shot(by_user.begin()->second, one), Catch::Contains("at least 2 shots"));
}

TEST_CASE("fewshot: position-only takes (identity orientations) learn and recognize in the world frame",
          "[fewshot][position-only]") {
    const smd::Library library = library_of(
        {act("Up Down", "(T_Y)+ (T_N_Y)+"), act("Right Left", "(T_X)+ (T_N_X)+"), act("Idle", "(T_STILL)+")});
    DatasetParams params;
    params.users = 1;
    params.examples = 4;
    params.seed = 2;
    params.synth.human_params.tremor_angular_amplitude = 0.0;
    std::vector<LabelledTake> takes;
    for (const DatasetTake& d : synthesize_dataset(library, params)) {
        // A pen tracker: the same world-frame displacements as the prop's local ones, no orientation.
        smd::Track pen = d.take.tracks[0];
        for (std::size_t i = 1; i < pen.samples.size(); ++i) {
            const smd::Sample& a = d.take.tracks[0].samples[i - 1];
            const smd::Sample& b = d.take.tracks[0].samples[i];
            pen.samples[i].p = pen.samples[i - 1].p + glm::inverse(b.q) * (b.p - a.p);
        }
        for (smd::Sample& s : pen.samples)
            s.q = glm::dquat(1, 0, 0, 0);
        takes.push_back({d.action + "/" + std::to_string(d.example), pen, d.take.rate_hz, d.action});
    }
    const FewShotResult r = evaluate_few_shot(takes, FewShotOptions{});
    INFO(format_few_shot(r));
    CHECK(r.total == 2);
    CHECK(r.correct == 2);
    // World frame: a pen moved along world +X reads T_X whatever way it "faces".
    smd::Track stroke;
    for (int k = 0; k < 60; ++k) {
        smd::Sample s;
        s.t = k / 90.0;
        s.p = {0.01 * k, 1.0, 0.0};
        stroke.samples.push_back(s);
    }
    const auto actions = recognize_track(stroke, 90.0, library_of({act("Right", "T_X+")}));
    REQUIRE(actions.actions.size() == 1);
    CHECK(actions.actions[0].action == "Right");
}

TEST_CASE("write_dataset writes per user the layout read_labelled_takes reads and refuses action names that are no folder",
          "[fewshot]") {
    const smd::Library library =
        library_of({act("Stomp", "((T_N_X)*) (T_Y)+ (T_N_Y)+"), act("Greet", "(T_Y)+ (T_N_X)+ (T_X)+ (T_N_Y)+")});
    DatasetParams params;
    params.users = 2;
    params.examples = 2;
    params.seed = 5;
    const std::string dir = smd::test::scratch_dir("write_dataset");
    write_dataset(library, "small.library.json", params, dir);
    const std::vector<DatasetTake> expected = synthesize_dataset(library, params);
    std::map<std::string, std::size_t> per_action;
    for (const char* user : {"user1", "user2"}) // each user's folder is a few-shot set: <action>/<k>
        for (const LabelledTake& t : read_labelled_takes(dir + "/" + user))
            ++per_action[t.label];
    CHECK(per_action == std::map<std::string, std::size_t>{{"Greet", 4}, {"Stomp", 4}});
    REQUIRE(expected.size() == 8);
    for (const DatasetTake& t : expected) {
        const std::string path =
            dir + "/" + t.user + "/" + t.action + "/" + std::to_string(t.example) + ".smd.json";
        CHECK(smd::read_take(path).tracks.at(0).samples.size() == t.take.tracks.at(0).samples.size());
    }

    for (const char* bad : {"../up", ".hidden", "a/b", "a\\b", ""}) {
        const std::string target = smd::test::scratch_dir("write_dataset_bad");
        smd::Library named = library;
        named.actions[0].name = bad;
        CHECK_THAT(smd::test::error_of([&] { write_dataset(named, "bad.library.json", params, target); }),
                   Catch::Contains("bad.library.json: action '" + std::string(bad) + "'") &&
                       Catch::Contains("cannot be a folder"));
        CHECK(std::filesystem::is_empty(target)); // nothing written
    }
}
