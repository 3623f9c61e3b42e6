// The SpaceMouse's pure parts (spacemouse.hpp), without a device: the id table, both report layouts
// and their sign conventions, the gains and the dead zone, the device → world axis mapping, and the
// integrator (a constant deflection held for a known time gives the expected displacement and
// rotation; a deflection moves the pose only until max_hold after its report, however finely it is
// sampled). The libusb path is tested under umockdev (tests/devices/usb).
#include <smd/devices/spacemouse.hpp>

#include "spacemouse_fixtures.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace smd::devices::spacemouse;

using smd::devices::test::hid_report;

namespace {

constexpr double kPi = 3.14159265358979323846;

Report translation(int x, int y, int z) {
    Report r;
    r.has_translation = true;
    r.translation = {x, y, z};
    return r;
}

Report rotation(int x, int y, int z) {
    Report r;
    r.has_rotation = true;
    r.rotation = {x, y, z};
    return r;
}

} // namespace

TEST_CASE("spacemouse: the 3Dconnexion ids, and nothing else", "[spacemouse]") {
    for (const unsigned pid :
         {0xc603u, 0xc605u, 0xc606u, 0xc621u, 0xc623u, 0xc625u, 0xc626u, 0xc627u, 0xc628u, 0xc629u, 0xc62bu})
        CHECK(find_model(0x046d, static_cast<std::uint16_t>(pid)) != nullptr);
    for (const unsigned pid : {0xc62eu, 0xc62fu, 0xc631u, 0xc632u, 0xc633u, 0xc635u, 0xc636u, 0xc638u, 0xc652u})
        CHECK(find_model(0x256f, static_cast<std::uint16_t>(pid)) != nullptr);
    CHECK(models().size() == 20);
    CHECK(std::string(find_model(0x046d, 0xc626)->name).find("SpaceNavigator") != std::string::npos);
    CHECK(find_model(0x046d, 0xc31c) == nullptr); // a Logitech keyboard
    CHECK(find_model(0x256f, 0xc626) == nullptr); // the right PID under the other vendor
}

TEST_CASE("spacemouse: the older layout, translation and rotation in reports 1 and 2", "[spacemouse]") {
    const auto t = hid_report(1, {350, -2, -350});
    const auto report1 = decode_report(t.data(), t.size());
    REQUIRE(report1);
    CHECK(report1->has_translation);
    CHECK_FALSE(report1->has_rotation);
    CHECK(report1->translation == std::array<int, 3>{350, -2, -350});

    const auto r = hid_report(2, {-32768, 32767, 1});
    const auto report2 = decode_report(r.data(), r.size());
    REQUIRE(report2);
    CHECK_FALSE(report2->has_translation);
    CHECK(report2->has_rotation);
    CHECK(report2->rotation == std::array<int, 3>{-32768, 32767, 1});

    // Little-endian, signed: 0x01 0xff is -255.
    const std::uint8_t raw[] = {1, 0x01, 0xff, 0x00, 0x01, 0xff, 0x7f};
    const auto decoded = decode_report(raw, sizeof raw);
    REQUIRE(decoded);
    CHECK(decoded->translation == std::array<int, 3>{-255, 256, 32767});
}

TEST_CASE("spacemouse: the Wireless layout, six axes in a 13-byte report 1", "[spacemouse]") {
    const auto bytes = hid_report(1, {10, 20, 30, -40, -50, -60});
    REQUIRE(bytes.size() == 13);
    const auto report = decode_report(bytes.data(), bytes.size());
    REQUIRE(report);
    CHECK(report->has_translation);
    CHECK(report->has_rotation);
    CHECK(report->translation == std::array<int, 3>{10, 20, 30});
    CHECK(report->rotation == std::array<int, 3>{-40, -50, -60});
    // Padded beyond 13 bytes (a 16- or 64-byte packet): still six axes.
    auto padded = bytes;
    padded.resize(64, 0);
    const auto again = decode_report(padded.data(), padded.size());
    REQUIRE(again);
    CHECK(again->rotation == std::array<int, 3>{-40, -50, -60});
}

TEST_CASE("spacemouse: other reports and short ones carry no axes", "[spacemouse]") {
    const std::uint8_t buttons[] = {3, 1, 0, 0, 0, 0, 0};
    CHECK_FALSE(decode_report(buttons, sizeof buttons));
    const std::uint8_t short1[] = {1, 1, 0, 2, 0, 3};
    CHECK_FALSE(decode_report(short1, sizeof short1));
    CHECK_FALSE(decode_report(nullptr, 0));
    // 7 to 12 bytes of report 1: translation only.
    const auto eleven = hid_report(1, {1, 2, 3, 4, 5});
    const auto partial = decode_report(eleven.data(), eleven.size());
    REQUIRE(partial);
    CHECK(partial->has_translation);
    CHECK_FALSE(partial->has_rotation);
}

TEST_CASE("spacemouse: gains and dead zone", "[spacemouse]") {
    const Gains gains;
    CHECK(gains.full_scale == 350.0);
    CHECK(gains.dead_zone == 16);
    CHECK(axis_fraction(0, gains) == 0.0);
    CHECK(axis_fraction(16, gains) == 0.0);
    CHECK(axis_fraction(-16, gains) == 0.0);
    CHECK(axis_fraction(17, gains) == Approx(1.0 / 334.0));
    CHECK(axis_fraction(350, gains) == 1.0);
    CHECK(axis_fraction(-350, gains) == -1.0);
    CHECK(axis_fraction(183, gains) == Approx(0.5)); // halfway between the dead zone and full scale
    CHECK(axis_fraction(500, gains) == 1.0);         // clamped beyond full scale
    CHECK(axis_fraction(-32768, gains) == -1.0);
}

TEST_CASE("spacemouse: device axes to the world (+Y up, user looking along -Z)", "[spacemouse]") {
    CHECK(to_world({1, 0, 0}) == glm::dvec3(1, 0, 0));  // right stays right
    CHECK(to_world({0, 1, 0}) == glm::dvec3(0, 0, 1));  // toward the user: +Z
    CHECK(to_world({0, 0, 1}) == glm::dvec3(0, -1, 0)); // pushed down: -Y
    // A proper rotation: x × y = z maps to X × Z = -Y.
    const glm::dvec3 x = to_world({1, 0, 0}), y = to_world({0, 1, 0}), z = to_world({0, 0, 1});
    CHECK(glm::cross(x, y) == z);
}

TEST_CASE("spacemouse: a constant deflection integrated over a known time", "[spacemouse]") {
    Integrator integrator;
    integrator.advance(1.0); // the first call only sets the time
    CHECK(integrator.sample().t == 1.0);
    CHECK(integrator.sample().p == glm::dvec3(0.0));
    integrator.apply(translation(350, 0, -350)); // full right, full up (cap lifted)
    CHECK(integrator.linear_velocity() == glm::dvec3(0.5, 0.5, 0.0));
    integrator.advance(1.1);
    integrator.advance(1.2);
    const auto s = integrator.sample();
    CHECK(s.t == 1.2);
    CHECK(s.p.x == Approx(0.1).margin(1e-12));
    CHECK(s.p.y == Approx(0.1).margin(1e-12));
    CHECK(s.p.z == Approx(0.0).margin(1e-12));
    CHECK(s.q == glm::dquat(1, 0, 0, 0));

    // Twist the cap about its vertical (device -z is world +Y): full deflection is pi rad/s, so a
    // half a second turns a quarter turn about +Y, taking +X to -Z.
    integrator.apply(translation(0, 0, 0));
    integrator.apply(rotation(0, 0, -350));
    CHECK(integrator.angular_velocity().y == Approx(kPi));
    integrator.advance(1.45);
    integrator.apply(rotation(0, 0, -350)); // still held: the device reports again, within max_hold
    integrator.advance(1.7);
    const auto r = integrator.sample();
    CHECK(r.p.x == Approx(0.1).margin(1e-12)); // no translation while only twisting
    const glm::dvec3 turned = r.q * glm::dvec3(1, 0, 0);
    CHECK(turned.x == Approx(0.0).margin(1e-9));
    CHECK(turned.z == Approx(-1.0).margin(1e-9));
    CHECK(r.q.w == Approx(std::cos(kPi / 4)).margin(1e-12)); // scalar first: w = cos(θ/2)
    CHECK(r.q.y == Approx(std::sin(kPi / 4)).margin(1e-12));
    CHECK(glm::length(r.q) == Approx(1.0).margin(1e-12));
}

TEST_CASE("spacemouse: rotations compose in the world frame", "[spacemouse]") {
    Integrator integrator;
    integrator.advance(0.0);
    integrator.apply(rotation(0, 0, -350)); // about world +Y
    integrator.advance(0.25);
    integrator.apply(rotation(0, 0, -350)); // the device keeps reporting while the cap is held
    integrator.advance(0.5);                // a quarter turn about +Y
    integrator.apply(rotation(350, 0, 0));  // now about world +X, not the prop's own x
    integrator.advance(0.75);
    integrator.apply(rotation(350, 0, 0));
    integrator.advance(1.0); // a quarter turn about +X
    const glm::dquat expected =
        glm::angleAxis(kPi / 2, glm::dvec3(1, 0, 0)) * glm::angleAxis(kPi / 2, glm::dvec3(0, 1, 0));
    const glm::dquat q = integrator.sample().q;
    CHECK(std::abs(glm::dot(q, expected)) == Approx(1.0).margin(1e-12));
}

TEST_CASE("spacemouse: the dead zone holds still", "[spacemouse]") {
    Integrator integrator;
    integrator.advance(0.0);
    integrator.apply(translation(16, -16, 10));
    integrator.apply(rotation(-5, 16, 0));
    CHECK(integrator.at_rest() == false);
    integrator.advance(0.1);
    integrator.advance(10.0);
    CHECK(integrator.sample().p == glm::dvec3(0.0));
    CHECK(integrator.sample().q == glm::dquat(1, 0, 0, 0));
    integrator.apply(translation(0, 0, 0));
    integrator.apply(rotation(0, 0, 0));
    CHECK(integrator.at_rest());
}

TEST_CASE("spacemouse: a deflection moves the pose for at most max_hold after its report", "[spacemouse]") {
    Integrator integrator;
    integrator.advance(0.0);
    integrator.apply(translation(-350, 0, 0)); // full left, -0.5 m/s, at t = 0
    integrator.apply(rotation(0, 0, -350));    // and twisting about +Y at pi rad/s
    // Sampled every 10 ms for a second, no report after: only the first 0.25 s move the pose.
    for (int k = 1; k <= 100; ++k) {
        integrator.advance(k / 100.0);
        const double moving = std::min(k / 100.0, 0.25);
        CHECK(integrator.sample().p.x == Approx(-0.5 * moving).margin(1e-12));
    }
    CHECK(integrator.sample().t == 1.0);
    CHECK(integrator.sample().p.x == Approx(-0.5 * 0.25).margin(1e-12));
    CHECK(glm::angle(integrator.sample().q) == Approx(kPi * 0.25).margin(1e-12));
    CHECK_FALSE(integrator.at_rest()); // the deflection is kept: only its motion has ended

    // A time that does not increase changes nothing.
    integrator.advance(1.0);
    integrator.advance(0.5);
    CHECK(integrator.sample().t == 1.0);
    CHECK(integrator.sample().p.x == Approx(-0.125).margin(1e-12));

    // A report renews the hold from the time it is applied (not retroactively): one at t = 1 s
    // moves the pose from 1 s to 1.25 s, one step across the hold's end moves only up to it.
    integrator.apply(translation(-350, 0, 0));
    integrator.apply(rotation(0, 0, 0));
    integrator.advance(1.1);
    CHECK(integrator.sample().p.x == Approx(-0.5 * 0.35).margin(1e-12));
    integrator.advance(3.0);
    CHECK(integrator.sample().t == 3.0);
    CHECK(integrator.sample().p.x == Approx(-0.5 * 0.5).margin(1e-12));
    CHECK(glm::angle(integrator.sample().q) == Approx(kPi * 0.25).margin(1e-12));

    // Reports every 10 ms keep it moving for as long as they come.
    for (int k = 1; k <= 100; ++k) {
        integrator.apply(translation(-350, 0, 0));
        integrator.advance(3.0 + k / 100.0);
    }
    CHECK(integrator.sample().p.x == Approx(-0.5 * 1.5).margin(1e-12));
}

TEST_CASE("spacemouse: a report applied before the first advance counts from it", "[spacemouse]") {
    Integrator integrator;
    integrator.apply(translation(350, 0, 0));
    integrator.advance(2.0); // sets the time: the hold ends at 2.25
    CHECK(integrator.sample().p == glm::dvec3(0.0));
    integrator.advance(2.1);
    CHECK(integrator.sample().p.x == Approx(0.05).margin(1e-12));
    integrator.advance(5.0);
    CHECK(integrator.sample().p.x == Approx(0.125).margin(1e-12));
}

TEST_CASE("spacemouse: custom gains", "[spacemouse]") {
    Gains gains;
    gains.full_scale = 100;
    gains.dead_zone = 0;
    gains.max_speed = 2.0;
    gains.max_angular_speed = 1.0;
    Integrator integrator(gains);
    integrator.advance(0.0);
    integrator.apply(translation(50, 0, 0));
    integrator.apply(rotation(0, 100, 0));
    CHECK(integrator.linear_velocity() == glm::dvec3(1.0, 0, 0));
    CHECK(integrator.angular_velocity() == glm::dvec3(0, 0, 1.0));
    integrator.advance(0.2);
    CHECK(integrator.sample().p.x == Approx(0.2));
    CHECK(glm::angle(integrator.sample().q) == Approx(0.2));
}
