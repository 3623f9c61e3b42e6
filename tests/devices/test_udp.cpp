// The udp and stdin drivers: a capture sent over UDP on 127.0.0.1 (an ephemeral port, several lines
// a datagram) is received bit for bit; malformed datagram lines are counted and skipped; a stream on
// standard input is read to its end. Every loop is bounded by a deadline.
#include <smd/devices/device_set.hpp>
#include <smd/devices/recorder.hpp>
#include <smd/io.hpp>

#include "device_fixtures.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

using Catch::Matchers::Contains;
using namespace smd::devices;
using smd::devices::test::random_take;
using smd::devices::test::require_same_samples;

namespace {

class Sender {
public:
    explicit Sender(std::uint16_t port) : m_fd(::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0)) {
        REQUIRE(m_fd >= 0);
        m_to.sin_family = AF_INET;
        m_to.sin_port = htons(port);
        m_to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    }
    ~Sender() { ::close(m_fd); }
    Sender(const Sender&) = delete;
    Sender& operator=(const Sender&) = delete;
    void send(const std::string& datagram) {
        REQUIRE(::sendto(m_fd, datagram.data(), datagram.size(), 0, reinterpret_cast<const sockaddr*>(&m_to),
                         sizeof m_to) == static_cast<ssize_t>(datagram.size()));
    }

private:
    int m_fd;
    sockaddr_in m_to{};
};

// Splits a capture's text into datagrams of up to `lines` lines (the last line of each without '\n').
std::vector<std::string> datagrams(const std::string& text, std::size_t lines) {
    std::vector<std::string> out;
    std::string current;
    std::size_t count = 0;
    std::size_t start = 0;
    while (start < text.size()) {
        const std::size_t end = text.find('\n', start);
        current += text.substr(start, end - start + 1);
        start = end + 1;
        if (++count == lines) {
            current.pop_back();
            out.push_back(current);
            current.clear();
            count = 0;
        }
    }
    if (!current.empty()) out.push_back(current);
    return out;
}

// Sends `grams`, a few at a time, while receiving, until `expected` samples or the deadline.
smd::Take send_and_record(DeviceSet& devices, const std::vector<std::string>& grams, std::uint64_t expected) {
    Sender sender(bound_port(devices[0]));
    Recorder recorder(RecorderOptions{});
    devices.start();
    const Clock::time_point bound = Clock::now() + std::chrono::seconds(5);
    std::vector<DeviceSample> batch;
    std::size_t next = 0;
    while (recorder.samples() < expected && Clock::now() < bound) {
        for (int k = 0; k < 8 && next < grams.size(); ++k)
            sender.send(grams[next++]);
        batch.clear();
        devices.wait(batch, Clock::now() + std::chrono::milliseconds(20));
        recorder.push(devices, batch);
    }
    devices.stop();
    return recorder.finish(devices);
}

} // namespace

TEST_CASE("udp: a capture sent to 127.0.0.1 is received exactly") {
    DeviceSet devices;
    devices.add(open_device("udp:127.0.0.1:0"));
    REQUIRE(bound_port(devices[0]) != 0);
    CHECK_THAT(devices[0].describe(), Contains("udp 127.0.0.1:" + std::to_string(bound_port(devices[0]))));
    const smd::Take take = random_take(11, 4, 250, 1000.0);
    const smd::Take input = smd::parse_stream(smd::format_stream(take), "in").take;
    const smd::Take got = send_and_record(devices, datagrams(smd::format_stream(take), 5), 1000);
    require_same_samples(got, input);
    CHECK(devices[0].counters().malformed_lines == 0);
    CHECK(devices[0].nominal_rate_hz() == 1000.0);
    CHECK(got.tracks[0].character == "knight");
}

TEST_CASE("udp: malformed lines in datagrams are counted, not fatal") {
    DeviceSet devices;
    devices.add(open_device("udp:0")); // loopback by default
    std::vector<std::string> grams = {
        R"({"track":"a","t":0.0,"p":[0,1,0],"q":[1,0,0,0]})",
        "garbage\n"
        R"({"track":"a","t":0.01,"p":[0,1,0],"q":[1,0,0,0]})",
        R"({"track":"a","t":0.02,"p":[0,1,0]})",
        R"({"track":"a","t":0.03,"p":[0,1,0],"q":[0,0,0,1]})"
        "\n{\"track\":",
        R"({"track":"a","t":0.04,"p":[0,1,0],"q":[1,0,0,0]})",
    };
    const smd::Take got = send_and_record(devices, grams, 4);
    REQUIRE(got.tracks.size() == 1);
    CHECK(got.tracks[0].samples.size() == 4);
    CHECK(devices[0].counters().malformed_lines == 3);
    REQUIRE(devices[0].counters().warnings.size() == 3);
    CHECK_THAT(devices[0].counters().warnings[0], Contains("udp 127.0.0.1:") && Contains("not JSON"));
}

TEST_CASE("udp: binding an address that is not ours fails to open, naming it") {
    CHECK_THAT(smd::test::error_of([] { open_device("udp:192.0.2.1:0"); }),
               Contains("udp 192.0.2.1:0") && Contains("cannot bind"));
}

TEST_CASE("stdin: a stream on standard input is read to its end") {
    const smd::Take take = random_take(12, 2, 300, 500.0);
    const std::string text = smd::format_stream(take) + "bad line\n";
    DeviceSet devices;
    Recorder recorder(RecorderOptions{});
    const RecordOutcome outcome = smd::devices::test::record_stdin(text, devices, recorder);
    CHECK(outcome.end == RecordEnd::sources_ended);
    require_same_samples(recorder.finish(devices), smd::parse_stream(smd::format_stream(take), "in").take);
    CHECK(devices[0].counters().malformed_lines == 1);
}
