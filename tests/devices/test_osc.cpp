// The osc driver: VRChat-layout tracker messages sent with liblo's client API (an independent
// sender) to an ephemeral port on 127.0.0.1 arrive as one track per tracker, positions and Unity
// Euler rotations converted to our right-handed +Y-up frame as documented (checked against an exact
// 90° turn and against rotation matrices built here); position and rotation pair into one sample in
// either order, in bundles (nested too) or separate datagrams; what is not such a message is counted,
// not fatal. Every loop is bounded by a deadline.
#include <smd/devices/device_set.hpp>

#include "device_fixtures.hpp"

#include <lo/lo.h>

#include <glm/gtc/quaternion.hpp>
#include <glm/mat3x3.hpp>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>

using Catch::Matchers::Contains;
using namespace smd::devices;
using smd::devices::test::receive;
using smd::devices::test::send_raw;

namespace {

constexpr double kPi = 3.14159265358979323846;

// liblo's client: one address, messages of three floats, bundles.
class OscSender {
public:
    explicit OscSender(std::uint16_t port) : m_address(lo_address_new("127.0.0.1", std::to_string(port).c_str())) {
        REQUIRE(m_address != nullptr);
    }
    ~OscSender() { lo_address_free(m_address); }
    OscSender(const OscSender&) = delete;
    OscSender& operator=(const OscSender&) = delete;

    void send(const std::string& path, float x, float y, float z) {
        REQUIRE(lo_send(m_address, path.c_str(), "fff", x, y, z) > 0);
    }
    void send_ints(const std::string& path, int x, int y) { REQUIRE(lo_send(m_address, path.c_str(), "ii", x, y) > 0); }
    // A bundle of (path, x, y, z) messages; `nested` puts the second half in an inner bundle.
    void send_bundle(const std::vector<std::pair<std::string, glm::vec3>>& messages, bool nested = false) {
        lo_bundle outer = lo_bundle_new(LO_TT_IMMEDIATE);
        lo_bundle inner = nested ? lo_bundle_new(LO_TT_IMMEDIATE) : nullptr;
        for (std::size_t i = 0; i < messages.size(); ++i) {
            lo_message m = lo_message_new();
            lo_message_add_float(m, messages[i].second.x);
            lo_message_add_float(m, messages[i].second.y);
            lo_message_add_float(m, messages[i].second.z);
            lo_bundle_add_message(inner != nullptr && 2 * i >= messages.size() ? inner : outer,
                                  messages[i].first.c_str(), m);
        }
        if (inner != nullptr) lo_bundle_add_bundle(outer, inner);
        const int sent = lo_send_bundle(m_address, outer);
        lo_bundle_free_recursive(outer);
        REQUIRE(sent > 0);
    }

private:
    lo_address m_address;
};



const TrackInfo& track(const Device& device, const DeviceSample& s) { return device.tracks().at(s.track); }

// Unity's rotation for Euler angles in degrees, as matrices: R = Ry(ey) Rx(ex) Rz(ez) (z first), each
// the textbook rotation matrix, then seen in our frame through the mirror M = diag(1, 1, −1).
glm::dmat3 unity_rotation_in_our_frame(double ex, double ey, double ez) {
    const double a = ex * kPi / 180.0, b = ey * kPi / 180.0, c = ez * kPi / 180.0;
    // glm matrices are column-major: glm::dmat3(col0, col1, col2).
    const glm::dmat3 rx({1, 0, 0}, {0, std::cos(a), std::sin(a)}, {0, -std::sin(a), std::cos(a)});
    const glm::dmat3 ry({std::cos(b), 0, -std::sin(b)}, {0, 1, 0}, {std::sin(b), 0, std::cos(b)});
    const glm::dmat3 rz({std::cos(c), std::sin(c), 0}, {-std::sin(c), std::cos(c), 0}, {0, 0, 1});
    const glm::dmat3 m({1, 0, 0}, {0, 1, 0}, {0, 0, -1});
    return m * (ry * rx * rz) * m;
}

void check_rotation(const glm::dquat& q, const glm::dmat3& expected) {
    const glm::dmat3 got = glm::mat3_cast(q);
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) {
            INFO("column " << c << ", row " << r);
            CHECK(got[c][r] == Approx(expected[c][r]).margin(1e-6)); // the angles were floats
        }
}

} // namespace

TEST_CASE("osc: two trackers and the head arrive as tracks, converted to our frame") {
    DeviceSet devices;
    devices.add(open_device("osc:0")); // 127.0.0.1, an ephemeral port
    const std::uint16_t port = bound_port(devices[0]);
    REQUIRE(port != 0);
    CHECK(devices[0].describe() == "osc 127.0.0.1:" + std::to_string(port));
    devices.start();
    OscSender sender(port);
    sender.send("/tracking/trackers/1/position", 0.5f, 1.25f, 2.0f);
    sender.send("/tracking/trackers/1/rotation", 0.0f, 90.0f, 0.0f); // 90° about Unity's y
    sender.send("/tracking/trackers/2/position", -1.0f, 0.75f, -0.5f);
    sender.send("/tracking/trackers/2/rotation", 30.0f, 45.0f, 60.0f);
    sender.send("/tracking/trackers/head/rotation", 10.0f, 0.0f, 0.0f); // rotation first: pairs the same
    sender.send("/tracking/trackers/head/position", 0.0f, 1.7f, 0.25f);
    const std::vector<DeviceSample> got = receive(devices, 3);
    REQUIRE(got.size() == 3);
    CHECK(devices[0].counters().malformed_lines == 0);
    REQUIRE(devices[0].tracks().size() == 3);
    CHECK(track(devices[0], got[0]).id == "tracker-1");
    CHECK(track(devices[0], got[1]).id == "tracker-2");
    CHECK(track(devices[0], got[2]).id == "head");

    // Positions: z mirrored, exactly.
    CHECK(got[0].sample.p == glm::dvec3(0.5, 1.25, -2.0));
    CHECK(got[1].sample.p == glm::dvec3(-1.0, 0.75, 0.5));
    CHECK(got[2].sample.p == glm::dvec3(0.0, static_cast<double>(1.7f), -0.25));
    // 90° about Unity's (left-handed) y turns +Z (forward) to +X: in our frame forward is −Z, and the
    // same turn is −90° about +Y, the quaternion (√½, 0, −√½, 0).
    const glm::dquat& q1 = got[0].sample.q;
    CHECK(q1.w == Approx(std::sqrt(0.5)).margin(1e-12));
    CHECK(q1.x == Approx(0.0).margin(1e-12));
    CHECK(q1.y == Approx(-std::sqrt(0.5)).margin(1e-12));
    CHECK(q1.z == Approx(0.0).margin(1e-12));
    const glm::dvec3 forward = q1 * glm::dvec3(0.0, 0.0, -1.0);
    CHECK(forward.x == Approx(1.0).margin(1e-12));
    CHECK(forward.z == Approx(0.0).margin(1e-12));
    check_rotation(got[1].sample.q, unity_rotation_in_our_frame(30.0, 45.0, 60.0));
    check_rotation(got[2].sample.q, unity_rotation_in_our_frame(10.0, 0.0, 0.0));

    // t: the arrival since the origin, increasing.
    for (const DeviceSample& s : got) {
        CHECK(s.sample.t == Approx(std::chrono::duration<double>(s.arrival - devices.origin()).count()).margin(1e-9));
        CHECK(s.sample.t >= 0.0);
        CHECK(s.sample.t < 5.0);
    }
    devices.stop();
}

TEST_CASE("osc: bundles, nested bundles and lone positions pair as documented") {
    DeviceSet devices;
    devices.add(open_device("osc:127.0.0.1:0"));
    const std::uint16_t port = bound_port(devices[0]);
    devices.start();
    OscSender sender(port);
    // One bundle, two trackers, both halves each: two samples.
    sender.send_bundle({{"/tracking/trackers/3/position", {1, 2, 3}},
                        {"/tracking/trackers/3/rotation", {0, 0, 90}},
                        {"/tracking/trackers/4/rotation", {0, 0, 0}},
                        {"/tracking/trackers/4/position", {4, 5, 6}}});
    // The halves in a bundle and a bundle inside it.
    sender.send_bundle({{"/tracking/trackers/3/rotation", {0, 0, 0}}, {"/tracking/trackers/3/position", {7, 8, 9}}},
                       /*nested=*/true);
    // Positions only: each one makes the previous one a sample, with the latest rotation.
    sender.send("/tracking/trackers/5/position", 1, 0, 0);
    sender.send("/tracking/trackers/5/position", 2, 0, 0);
    sender.send("/tracking/trackers/5/position", 3, 0, 0); // still waiting for its rotation
    // Two rotations, then the position: the second rotation replaces the first.
    sender.send("/tracking/trackers/4/rotation", 0, 90, 0);
    sender.send("/tracking/trackers/4/rotation", 0, 0, 0);
    sender.send("/tracking/trackers/4/position", 0, 0, 1);
    const std::vector<DeviceSample> got = receive(devices, 6);
    REQUIRE(got.size() == 6);
    CHECK(devices[0].counters().malformed_lines == 0);
    const auto id = [&](std::size_t i) { return track(devices[0], got[i]).id; };
    CHECK(id(0) == "tracker-3");
    CHECK(got[0].sample.p == glm::dvec3(1, 2, -3));
    check_rotation(got[0].sample.q, unity_rotation_in_our_frame(0, 0, 90));
    CHECK(id(1) == "tracker-4");
    CHECK(got[1].sample.p == glm::dvec3(4, 5, -6));
    CHECK(id(2) == "tracker-3");
    CHECK(got[2].sample.p == glm::dvec3(7, 8, -9));
    check_rotation(got[2].sample.q, glm::dmat3(1.0));
    CHECK(id(3) == "tracker-5");
    CHECK(got[3].sample.p == glm::dvec3(1, 0, 0));
    CHECK(got[3].sample.q == glm::dquat(1, 0, 0, 0)); // no rotation yet: identity
    CHECK(id(4) == "tracker-5");
    CHECK(got[4].sample.p == glm::dvec3(2, 0, 0));
    CHECK(id(5) == "tracker-4");
    CHECK(got[5].sample.p == glm::dvec3(0, 0, -1));
    check_rotation(got[5].sample.q, glm::dmat3(1.0));
    // Per track, times increase.
    for (std::size_t i = 0; i < got.size(); ++i)
        for (std::size_t j = i + 1; j < got.size(); ++j)
            if (got[i].track == got[j].track) CHECK(got[j].sample.t > got[i].sample.t);
    devices.stop();
}

TEST_CASE("osc: what is not a tracker message is counted, located and skipped") {
    DeviceSet devices;
    devices.add(open_device("osc:0"));
    const std::uint16_t port = bound_port(devices[0]);
    devices.start();
    OscSender sender(port);
    send_raw(port, "garbage, not OSC");
    sender.send("/avatar/parameters/Smile", 1, 2, 3);
    sender.send_ints("/tracking/trackers/1/position", 1, 2);
    sender.send("/tracking/trackers/01/position", 1, 2, 3);
    sender.send("/tracking/trackers/1/velocity", 1, 2, 3);
    send_raw(port, std::string("#bundle\0\0\0\0\0\0\0\0\1\0\0\0\x40", 20)); // an element larger than the rest
    sender.send("/tracking/trackers/1/position", 1, 2, 3);
    sender.send("/tracking/trackers/1/rotation", 0, 0, 0);
    const std::vector<DeviceSample> got = receive(devices, 1, 6);
    CHECK(got.size() == 1);
    const DeviceCounters& counters = devices[0].counters();
    CHECK(counters.malformed_lines == 6);
    REQUIRE(counters.warnings.size() == 6);
    const std::string where = "osc 127.0.0.1:" + std::to_string(port) + ": datagram ";
    CHECK_THAT(counters.warnings[0], Contains(where + "1: not an OSC message"));
    CHECK_THAT(counters.warnings[1], Contains(where + "2: unknown address '/avatar/parameters/Smile'"));
    CHECK_THAT(counters.warnings[2], Contains(where + "3: '/tracking/trackers/1/position': type tags ,ii"));
    CHECK_THAT(counters.warnings[3], Contains("unknown address '/tracking/trackers/01/position'"));
    CHECK_THAT(counters.warnings[4], Contains("unknown address '/tracking/trackers/1/velocity'"));
    CHECK_THAT(counters.warnings[5], Contains(where + "6: malformed bundle"));
    CHECK(devices[0].state() == DeviceState::running);
    REQUIRE(devices[0].tracks().size() == 1);
    CHECK(devices[0].tracks()[0].id == "tracker-1");
    devices.stop();
}

TEST_CASE("osc: binding an address that is not ours fails to open, naming it") {
    CHECK_THAT(smd::test::error_of([] { open_device("osc:192.0.2.1:0"); }),
               Contains("osc 192.0.2.1:0") && Contains("cannot bind"));
}
