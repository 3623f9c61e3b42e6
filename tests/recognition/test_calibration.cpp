// Calibration (thesis §4.2.2): ρ from minimal translation and rotation gestures, the stillness floor
// from a minimal-speed gesture, robustness to noise against the literal minimum, the profile file
// (round trip through a file, located errors on bad profiles) and params_from.
#include <smd/recognition/calibration.hpp>

#include <smd/error.hpp>
#include <smd/io.hpp>
#include <smd/moving_frame.hpp>

#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <string>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

using namespace smd::recognition;
using smd::Sample;
using smd::Track;

namespace {

constexpr double kRate = 90.0;
const glm::dquat kStart = glm::normalize(glm::dquat(0.8, -0.2, 0.5, 0.1));

double min_jerk(double tau) {
    tau = std::clamp(tau, 0.0, 1.0);
    return tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
}

// 0.3 s still, `duration` s of motion, 0.3 s still.
double progress(double t, double duration) { return min_jerk((t - 0.3) / duration); }
std::size_t samples_for(double duration) { return static_cast<std::size_t>((duration + 0.6) * kRate) + 1; }

// Slides `distance` metres along the prop's local +Z.
Track translation_gesture(double distance, double duration = 1.0) {
    return smd::test::make_track("translation", samples_for(duration), 1.0 / kRate, [=](double t) {
        return Sample{t, glm::dvec3(0.1, 1.0, 0.2) + kStart * glm::dvec3(0.0, 0.0, distance * progress(t, duration)),
                      kStart};
    });
}

// Turns `angle` radians about the prop's local +Y, around a wrist `pivot` metres behind the prop.
Track rotation_gesture(double angle, double pivot, double duration = 1.0) {
    const glm::dvec3 arm(0.0, 0.0, pivot);
    const glm::dvec3 wrist = glm::dvec3(0.1, 1.0, 0.2) - kStart * arm;
    return smd::test::make_track("rotation", samples_for(duration), 1.0 / kRate, [=](double t) {
        const glm::dquat q = kStart * glm::angleAxis(angle * progress(t, duration), glm::dvec3(0.0, 1.0, 0.0));
        return Sample{t, wrist + q * arm, q};
    });
}

// Constant `speed` along local +X for two seconds (a ramp-free "as slow as I can").
Track slow_gesture(double speed) {
    return smd::test::make_track("slow", samples_for(2.0), 1.0 / kRate, [=](double t) {
        const double s = std::clamp(t - 0.3, 0.0, 2.0) * speed;
        return Sample{t, glm::dvec3(0.1, 1.0, 0.2) + kStart * glm::dvec3(s, 0.0, 0.0), kStart};
    });
}

Track noisy(Track track, std::uint64_t seed, double position_sigma, double angle_sigma) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> n(0.0, 1.0);
    for (Sample& s : track.samples) {
        s.p += position_sigma * glm::dvec3(n(rng), n(rng), n(rng));
        const glm::dvec3 r = angle_sigma * glm::dvec3(n(rng), n(rng), n(rng));
        s.q = glm::normalize(s.q * glm::angleAxis(glm::length(r), glm::normalize(r)));
    }
    return track;
}

std::set<std::string> token_names(const Track& track, const SegmenterParams& params) {
    std::set<std::string> out;
    for (const TokenEvent& e : segment(track, kRate, params)) out.insert(token_name(e.token));
    return out;
}

smd::Error parse_error(const std::string& text) {
    try {
        parse_profile(text, "me.profile.json");
    } catch (const smd::Error& e) {
        return e;
    }
    FAIL("accepted: " << text);
    throw std::logic_error("unreachable");
}

} // namespace

TEST_CASE("calibration: rho is the ratio of the minimal translation and rotation speeds") {
    // Same duration and profile: |v| = 0.1 m · s'(t) and |ω| = 1 rad · s'(t), so every quantile of the
    // two speed distributions is in the ratio 0.1 m/rad, whatever the pivot.
    const Profile p = calibrate(translation_gesture(0.1), rotation_gesture(1.0, 0.05), slow_gesture(0.05), kRate);
    CHECK(p.rho == Approx(0.1).epsilon(1e-6));
    CHECK(p.rate_hz == kRate);
    // The minimal-speed gesture moves at 0.05 m/s: the floor is half of it, its rotation equivalent / ρ.
    CHECK(p.still_floor_speed == Approx(0.025).epsilon(1e-6));
    CHECK(p.still_floor_angular == Approx(0.25).epsilon(1e-5));
    CHECK(p.still_relative == kDefaultStillRelative);

    // A doubled translation gesture doubles rho; a slower rotation gesture too.
    CHECK(calibrate(translation_gesture(0.2), rotation_gesture(1.0, 0.0), slow_gesture(0.05), kRate).rho ==
          Approx(0.2).epsilon(1e-6));
    CHECK(calibrate(translation_gesture(0.1), rotation_gesture(0.5, 0.0), slow_gesture(0.05), kRate).rho ==
          Approx(0.2).epsilon(1e-6));
}

TEST_CASE("calibration: the minimal-speed gesture may be a rotation") {
    // 0.25 rad/s held for 2 s, measured as ρ|ω| = 0.025 m/s with ρ = 0.1; the floor is half of it.
    const Track slow_turn = smd::test::make_track("slow-turn", samples_for(2.0), 1.0 / kRate, [](double t) {
        const double angle = std::clamp(t - 0.3, 0.0, 2.0) * 0.25;
        return Sample{t, glm::dvec3(0.0, 1.0, 0.0), kStart * glm::angleAxis(angle, glm::dvec3(1.0, 0.0, 0.0))};
    });
    const Profile p = calibrate(translation_gesture(0.1), rotation_gesture(1.0, 0.0), slow_turn, kRate);
    CHECK(p.still_floor_speed == Approx(0.0125).epsilon(1e-6));
    CHECK(p.still_floor_angular == Approx(0.125).epsilon(1e-6));
}

TEST_CASE("calibration: the calibrated profile recognizes the user's own gestures") {
    const Track tr = translation_gesture(0.1);
    const Track rot = rotation_gesture(1.0, 0.05);
    const Profile p = calibrate(tr, rot, slow_gesture(0.03), kRate);
    const SegmenterParams params = params_from(p);
    CHECK(token_names(tr, params) == std::set<std::string>{"T_STILL", "T_Z"});
    CHECK(token_names(rot, params) == std::set<std::string>{"T_STILL", "R_Y"});
    // The minimal-speed gesture itself is motion; at a third of its speed the prop is still.
    CHECK(token_names(slow_gesture(0.03), params) == std::set<std::string>{"T_STILL", "T_X"});
    CHECK(token_names(slow_gesture(0.01), params) == std::set<std::string>{"T_STILL"});

    // A user who turns about a pivot 0.4 m away (a swinging arm) with fast small slides: the default
    // ρ = 0.3 reads the turn as a translation, the calibrated one as the rotation it is meant to be.
    const Track arm_turn = rotation_gesture(1.0, 0.4);  // |v| = 0.4 |ω|
    const Track quick_slide = translation_gesture(0.6);
    const Profile arm = calibrate(quick_slide, arm_turn, slow_gesture(0.03), kRate);
    CHECK(arm.rho > 0.4);
    CHECK(token_names(arm_turn, SegmenterParams{}).count("R_Y") == 0);
    CHECK(token_names(arm_turn, params_from(arm)).count("R_Y") == 1);
    CHECK(token_names(quick_slide, params_from(arm)).count("T_Z") == 1);
}

TEST_CASE("calibration: low percentiles survive tracker noise, the literal minimum does not") {
    const Track tr = noisy(translation_gesture(0.1), 1, 0.00005, 0.0001);
    const Track rot = noisy(rotation_gesture(1.0, 0.05), 2, 0.00005, 0.0001);
    const Profile p = calibrate(tr, rot, noisy(slow_gesture(0.05), 3, 0.00005, 0.0001), kRate);
    CHECK(p.rho == Approx(0.1).epsilon(0.15));
    CHECK(p.still_floor_speed == Approx(0.025).epsilon(0.25));

    // The thesis's literal min over the moving samples (here: all samples of the motion phase).
    auto literal_min = [](const std::vector<glm::dvec3>& values, const Track& track) {
        double m = INFINITY;
        for (std::size_t i = 1; i < values.size(); ++i)
            if (track.samples[i].t > 0.3 && track.samples[i].t < 1.3) m = std::min(m, glm::length(values[i]));
        return m;
    };
    const double literal = literal_min(smd::local_linear_velocity(tr), tr) /
                           literal_min(smd::local_angular_velocity(rot), rot);
    CHECK(std::abs(literal - 0.1) > 5.0 * std::abs(p.rho - 0.1));
}

TEST_CASE("calibration: gestures that cannot calibrate are named") {
    auto error_of = [](const Track& a, const Track& b, const Track& c) -> smd::Error {
        try {
            calibrate(a, b, c, kRate);
        } catch (const smd::Error& e) {
            return e;
        }
        FAIL("accepted");
        throw std::logic_error("unreachable");
    };
    Track short_one = translation_gesture(0.1);
    short_one.samples.resize(2);
    const smd::Error e1 = error_of(short_one, rotation_gesture(1.0, 0.0), slow_gesture(0.05));
    CHECK(e1.location().where == "translation gesture (track 'translation')");
    CHECK(e1.message().find("at least 3 samples") != std::string::npos);

    const smd::Error e2 = error_of(translation_gesture(0.1), rotation_gesture(0.0, 0.0), slow_gesture(0.05));
    CHECK(e2.location().where == "rotation gesture (track 'rotation')");
    CHECK(e2.message() == "the gesture does not move");

    const smd::Error e3 = error_of(translation_gesture(0.1), rotation_gesture(1.0, 0.0), slow_gesture(0.0));
    CHECK(e3.location().where == "minimal-speed gesture (track 'slow')");

    Track backwards = slow_gesture(0.05);
    backwards.samples[7].t = backwards.samples[6].t;
    try {
        calibrate(translation_gesture(0.1), rotation_gesture(1.0, 0.0), backwards, kRate);
        FAIL("accepted");
    } catch (const smd::Error& e) {
        CHECK(e.location().where.find("track 'slow', sample 7") != std::string::npos);
    }
    CHECK_THROWS_AS(calibrate(translation_gesture(0.1), rotation_gesture(1.0, 0.0), slow_gesture(0.05), 0.0),
                    smd::Error);
}

TEST_CASE("profile: format, parse and file round trip") {
    Profile p;
    p.user = "ana \"quoted\" ñ";
    p.rate_hz = 120.0;
    p.rho = 0.123456789012345;
    p.still_floor_speed = 0.0456;
    p.still_floor_angular = 1.0 / 3.0;
    p.still_relative = 0.07;
    const std::string text = format_profile(p);
    CHECK(text.find("\"format\": \"smd-profile/1\"") != std::string::npos);
    CHECK(parse_profile(text, "mem") == p);

    const std::string path = smd::test::scratch_dir("calibration_profile") + "/ana.profile.json";
    write_profile(p, path);
    CHECK(read_profile(path) == p);
    CHECK(smd::read_text(path) == text);

    // "user" is optional.
    const Profile q = parse_profile(R"({"format":"smd-profile/1","rate_hz":90,"rho":0.3,"still_floor_speed":0.02,
        "still_floor_angular":0.15,"still_relative":0.1})", "mem");
    CHECK(q.user.empty());
    CHECK(q.rho == 0.3);
}

TEST_CASE("profile: bad profiles give located errors") {
    const std::string good_tail = R"("rate_hz": 90, "rho": 0.3, "still_floor_speed": 0.02, "still_floor_angular": 0.15, "still_relative": 0.1)";

    const smd::Error syntax = parse_error("{\n  \"format\": \"smd-profile/1\",\n  \"rho\": ,\n}");
    CHECK(syntax.location().file == "me.profile.json");
    REQUIRE(syntax.location().line);
    CHECK(*syntax.location().line == 3);
    CHECK(syntax.location().column);

    const smd::Error version = parse_error(R"({"format": "smd-profile/2", )" + good_tail + "}");
    CHECK(version.location().where == "member 'format'");
    CHECK(version.message().find("unsupported version 'smd-profile/2'") != std::string::npos);

    CHECK(parse_error(R"({"format": "smd-take/1", )" + good_tail + "}").message().find("not a profile") !=
          std::string::npos);
    CHECK(parse_error("{" + good_tail + "}").message().find("missing member 'format'") != std::string::npos);
    CHECK(parse_error("[1, 2]").message().find("expected a JSON object") != std::string::npos);

    const smd::Error missing = parse_error(R"({"format": "smd-profile/1", "rate_hz": 90})");
    CHECK(missing.message() == "missing member 'rho'");

    const smd::Error negative =
        parse_error(R"({"format": "smd-profile/1", "rate_hz": 90, "rho": -0.3, "still_floor_speed": 0.02,
                      "still_floor_angular": 0.15, "still_relative": 0.1})");
    CHECK(negative.location().where == "member 'rho'");
    CHECK(negative.location().file == "me.profile.json");

    const smd::Error text_number = parse_error(R"({"format": "smd-profile/1", "rate_hz": "90"})");
    CHECK(text_number.location().where == "member 'rate_hz'");
    CHECK(text_number.message().find("expected a number") != std::string::npos);

    const smd::Error unknown = parse_error(R"({"format": "smd-profile/1", "rhoo": 0.3, )" + good_tail + "}");
    CHECK(unknown.location().where == "member 'rhoo'");

    const smd::Error fraction = parse_error(R"({"format": "smd-profile/1", "rate_hz": 90, "rho": 0.3,
        "still_floor_speed": 0.02, "still_floor_angular": 0.15, "still_relative": 1.5})");
    CHECK(fraction.location().where == "member 'still_relative'");

    CHECK(parse_error(std::string(100000, '[') + std::string(100000, ']')).location().file == "me.profile.json");
    CHECK(parse_error("").location().file == "me.profile.json");
    CHECK_THROWS_AS(read_profile(smd::test::scratch_dir("calibration_missing") + "/none.json"), smd::Error);
}

TEST_CASE("params_from sets the calibrated thresholds and keeps the rest") {
    Profile p;
    p.rho = 0.12;
    p.still_floor_speed = 0.03;
    p.still_floor_angular = 0.25;
    p.still_relative = 0.05;
    SegmenterParams base;
    base.smooth = true;
    base.alpha_seconds = 0.1;
    const SegmenterParams s = params_from(p, base);
    CHECK(s.rho == 0.12);
    CHECK(s.still_floor_speed == 0.03);
    CHECK(s.still_floor_angular == 0.25);
    CHECK(s.still_relative == 0.05);
    CHECK(s.smooth);
    CHECK(s.alpha_seconds == 0.1);
    CHECK_NOTHROW(s.validate());
}
