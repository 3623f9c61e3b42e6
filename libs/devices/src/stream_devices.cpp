// The stream drivers: smd-stream/1 JSON Lines (stream_parser.hpp) on standard input (`stdin`) or in
// UDP datagrams (`udp:HOST:PORT`, one or more whole lines a datagram; a line never spans two).
// Both are read only when poll(2) says so, so one thread serves any number of devices. UDP binds the
// loopback address unless told otherwise: accepting poses from the network is a deliberate choice.
#include "drivers.hpp"
#include "udp_socket.hpp"

#include <smd/devices/stream_parser.hpp>

#include <cerrno>
#include <cstring>
#include <utility>
#include <vector>

#include <fcntl.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

namespace smd::devices::detail {

namespace {

constexpr std::size_t kBuffer = 1 << 16; // the largest UDP payload

// What stdin and udp share: the parser as track table and counters.
class StreamDevice : public Device {
public:
    std::string describe() const override { return m_name; }

protected:
    StreamDevice(std::string spec, std::string name)
        : Device(std::move(spec)), m_name(name), m_parser(std::move(name)) {}

    // Copies what the parser learnt, only when it changed (new track, new header, malformed line):
    // a header repeated as it was copies nothing.
    void sync() {
        if (m_revision != m_parser.revision()) {
            m_tracks = m_parser.tracks();
            m_nominal_rate_hz = m_parser.rate_hz();
            m_revision = m_parser.revision();
        }
        if (m_counters.malformed_lines != m_parser.malformed()) {
            m_counters.malformed_lines = m_parser.malformed();
            if (m_counters.warnings.size() != m_parser.warnings().size()) m_counters.warnings = m_parser.warnings();
        }
    }

    [[noreturn]] void fail(const std::string& what, int error) const {
        throw Error(Location{m_name, {}, {}, {}}, what + ": " + std::strerror(error));
    }

    std::string m_name;
    StreamParser m_parser;
    std::uint64_t m_revision = 0;
};

class StdinDevice final : public StreamDevice {
public:
    explicit StdinDevice(const DeviceSpec& spec) : StreamDevice(spec.text, "<stdin>") {}
    int wait_fd() const noexcept override { return STDIN_FILENO; }

protected:
    void on_start(Clock::time_point) override {}

    bool on_read(std::vector<DeviceSample>& out, Clock::time_point now) override {
        char buffer[kBuffer];
        ssize_t got = 0;
        do {
            got = ::read(STDIN_FILENO, buffer, sizeof buffer);
        } while (got < 0 && errno == EINTR);
        if (got < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return true;
        if (got < 0) fail("cannot read", errno);
        if (got == 0) {
            m_parser.finish(now, out);
            sync();
            return false;
        }
        m_parser.push(std::string_view(buffer, static_cast<std::size_t>(got)), now, out);
        sync();
        return true;
    }
};

class UdpDevice final : public StreamDevice {
public:
    explicit UdpDevice(const DeviceSpec& spec)
        : StreamDevice(spec.text, "udp " + spec.host + ":" + std::to_string(spec.port)) {
        const UdpSocket socket = bind_udp(spec.host, spec.port, m_name);
        m_fd = socket.fd;
        m_port = socket.port;
        m_name = "udp " + spec.host + ":" + std::to_string(m_port);
        m_parser = StreamParser(m_name);
        for (unsigned i = 0; i < kBatch; ++i) {
            m_vectors[i] = {m_buffers.data() + i * kBuffer, kBuffer};
            m_headers_mm[i] = {};
            m_headers_mm[i].msg_hdr.msg_iov = &m_vectors[i];
            m_headers_mm[i].msg_hdr.msg_iovlen = 1;
        }
    }
    ~UdpDevice() override {
        if (m_fd >= 0) ::close(m_fd);
    }
    int wait_fd() const noexcept override { return m_fd; }
    std::uint16_t port() const noexcept override { return m_port; }

protected:
    void on_start(Clock::time_point) override {}

    bool on_read(std::vector<DeviceSample>& out, Clock::time_point) override {
        // recvmmsg: every queued datagram (up to kBatch) in one call. Bounded, so that other devices
        // are served too; poll() says when more is there.
        for (int round = 0; round < 32; ++round) {
            int got = 0;
            do {
                got = ::recvmmsg(m_fd, m_headers_mm.data(), kBatch, MSG_DONTWAIT, nullptr);
            } while (got < 0 && errno == EINTR);
            if (got < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
            if (got < 0) fail("cannot receive", errno);
            const Clock::time_point arrival = Clock::now();
            for (int i = 0; i < got; ++i) {
                const std::size_t n = m_headers_mm[i].msg_len;
                m_parser.push(std::string_view(m_buffers.data() + i * kBuffer, n), arrival, out);
                m_parser.finish(arrival, out);
            }
            if (got < static_cast<int>(kBatch)) break;
        }
        sync();
        return true;
    }

    void on_stop() override {
        if (m_fd >= 0) ::close(std::exchange(m_fd, -1));
    }

private:
    static constexpr unsigned kBatch = 16;
    int m_fd = -1;
    std::uint16_t m_port = 0;
    std::vector<char> m_buffers = std::vector<char>(kBatch * kBuffer);
    std::vector<iovec> m_vectors = std::vector<iovec>(kBatch);
    std::vector<mmsghdr> m_headers_mm = std::vector<mmsghdr>(kBatch);
};

} // namespace

std::unique_ptr<Device> open_stdin(const DeviceSpec& spec) { return std::make_unique<StdinDevice>(spec); }
std::unique_ptr<Device> open_udp(const DeviceSpec& spec) { return std::make_unique<UdpDevice>(spec); }

} // namespace smd::devices::detail
