// Binding the drivers' datagram sockets (udp_socket.hpp).
#include "udp_socket.hpp"

#include <smd/error.hpp>

#include <cerrno>
#include <cstring>

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

namespace smd::devices::detail {

UdpSocket bind_udp(const std::string& host, std::uint16_t port, const std::string& name) {
    addrinfo hints{};
    hints.ai_family = AF_UNSPEC;
    hints.ai_socktype = SOCK_DGRAM;
    hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
    addrinfo* found = nullptr;
    const std::string service = std::to_string(port);
    if (const int rc = ::getaddrinfo(host.c_str(), service.c_str(), &hints, &found); rc != 0)
        throw Error(Location{name, {}, {}, {}}, std::string("cannot resolve the host: ") + ::gai_strerror(rc));
    UdpSocket out;
    int error = 0;
    for (const addrinfo* a = found; a != nullptr && out.fd < 0; a = a->ai_next) {
        const int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol);
        if (fd < 0) {
            error = errno;
            continue;
        }
        if (::bind(fd, a->ai_addr, a->ai_addrlen) != 0) {
            error = errno;
            ::close(fd);
            continue;
        }
        out.fd = fd;
    }
    ::freeaddrinfo(found);
    if (out.fd < 0) throw Error(Location{name, {}, {}, {}}, std::string("cannot bind: ") + std::strerror(error));
    const int size = 1 << 20;
    ::setsockopt(out.fd, SOL_SOCKET, SO_RCVBUF, &size, sizeof size);
    sockaddr_storage bound{};
    socklen_t length = sizeof bound;
    if (::getsockname(out.fd, reinterpret_cast<sockaddr*>(&bound), &length) == 0) {
        if (bound.ss_family == AF_INET) out.port = ntohs(reinterpret_cast<const sockaddr_in*>(&bound)->sin_port);
        if (bound.ss_family == AF_INET6) out.port = ntohs(reinterpret_cast<const sockaddr_in6*>(&bound)->sin6_port);
    }
    return out;
}

} // namespace smd::devices::detail
