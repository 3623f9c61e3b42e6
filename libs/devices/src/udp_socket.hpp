#pragma once
// The datagram socket the udp: and osc: drivers read (stream_devices.cpp, osc.cpp): bound to one
// address, non-blocking, with room for bursts while the recorder writes.

#include <cstdint>
#include <string>

namespace smd::devices::detail {

struct UdpSocket {
    int fd = -1;
    std::uint16_t port = 0; // the port bound (the ephemeral one when 0 was asked for)
};

// Binds HOST:PORT (a numeric or resolvable host, IPv4 or IPv6; port 0 = any free one) with a 1 MiB
// receive buffer (the kernel caps it at rmem_max). Throws Error located at `name` when the host does
// not resolve or no address can be bound. The caller owns fd.
UdpSocket bind_udp(const std::string& host, std::uint16_t port, const std::string& name);

} // namespace smd::devices::detail
