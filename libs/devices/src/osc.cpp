// The OSC driver (osc:[HOST:]PORT): trackers sent as Open Sound Control messages over UDP in the
// address layout of VRChat's OSC trackers. What a datagram may hold, and how it becomes samples
// (frame, pairing, time, bounds), is the decoder's (osc_decoder.hpp); this is the socket around it.
// The socket is ours, bound like udp:'s (127.0.0.1 unless told otherwise: liblo's servers cannot bind
// one address). Bad datagrams are counted and skipped with a located warning, never fatal.
#include "drivers.hpp"
#include "udp_socket.hpp"

#include <smd/devices/osc_decoder.hpp>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <memory>
#include <utility>
#include <vector>

#include <sys/socket.h>
#include <unistd.h>

namespace smd::devices::detail {

namespace {

constexpr int kDatagramsPerRead = 256; // bounded, so that other devices are served too

class OscDevice final : public Device {
public:
    explicit OscDevice(const DeviceSpec& spec)
        : Device(spec.text), m_name("osc " + spec.host + ":" + std::to_string(spec.port)), m_decoder(m_name) {
        const UdpSocket socket = bind_udp(spec.host, spec.port, m_name);
        m_fd = socket.fd;
        m_port = socket.port;
        m_name = "osc " + spec.host + ":" + std::to_string(m_port);
        m_decoder = OscDecoder(m_name);
    }
    ~OscDevice() override {
        if (m_fd >= 0) ::close(m_fd);
    }

    std::string describe() const override { return m_name; }
    int wait_fd() const noexcept override { return m_fd; }
    std::uint16_t port() const noexcept override { return m_port; }

protected:
    void on_start(Clock::time_point origin) override { m_decoder.set_origin(origin); }

    bool on_read(std::vector<DeviceSample>& out, Clock::time_point) override {
        for (int i = 0; i < kDatagramsPerRead; ++i) {
            ssize_t got = 0;
            do {
                got = ::recv(m_fd, m_buffer.data(), m_buffer.size(), MSG_DONTWAIT);
            } while (got < 0 && errno == EINTR);
            if (got < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
            if (got < 0) throw Error(Location{m_name, {}, {}, {}}, std::string("cannot receive: ") + std::strerror(errno));
            m_decoder.datagram(m_buffer.data(), static_cast<std::size_t>(got), Clock::now(), out);
        }
        if (m_decoder.tracks().size() != m_tracks.size()) m_tracks = m_decoder.tracks();
        m_counters.malformed_lines = m_decoder.malformed();
        if (m_decoder.warnings().size() != m_counters.warnings.size()) m_counters.warnings = m_decoder.warnings();
        return true;
    }

    void on_stop() override {
        if (m_fd >= 0) ::close(std::exchange(m_fd, -1));
    }

private:
    std::string m_name;
    OscDecoder m_decoder;
    int m_fd = -1;
    std::uint16_t m_port = 0;
    std::vector<unsigned char> m_buffer = std::vector<unsigned char>(OscDecoder::kMaxDatagramBytes);
};

} // namespace

std::unique_ptr<Device> open_osc(const DeviceSpec& spec) { return std::make_unique<OscDevice>(spec); }

} // namespace smd::devices::detail
