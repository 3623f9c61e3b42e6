// Several devices on one clock (device_set.hpp): one poll(2) over their descriptors, with the
// nearest replay due time or the caller's deadline as timeout.
#include <smd/devices/device_set.hpp>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include <poll.h>
#include <unistd.h>

namespace smd::devices {

std::size_t DeviceSet::add(std::unique_ptr<Device> device) {
    m_devices.push_back(std::move(device));
    return m_devices.size() - 1;
}

void DeviceSet::start(Clock::time_point origin) {
    m_origin = origin;
    for (auto& device : m_devices)
        device->start(origin);
}

bool DeviceSet::wait(std::vector<DeviceSample>& out, Clock::time_point deadline, int wake_fd) {
    std::vector<pollfd> fds;
    std::vector<std::size_t> owner;
    Clock::time_point until = deadline;
    std::size_t running = 0;
    for (std::size_t i = 0; i < m_devices.size(); ++i) {
        const Device& device = *m_devices[i];
        if (device.state() != DeviceState::running) continue;
        ++running;
        if (const int fd = device.wait_fd(); fd >= 0) {
            fds.push_back({fd, POLLIN, 0});
            owner.push_back(i);
        }
        until = std::min(until, device.next_due());
    }
    if (wake_fd >= 0) fds.push_back({wake_fd, POLLIN, 0});
    const Clock::time_point now = Clock::now();
    int timeout_ms = 0;
    if (until > now && running > 0) { // nothing running: nothing to wait for
        // Round up, so that a due time is not polled for repeatedly a hair before it.
        const auto wait = std::chrono::ceil<std::chrono::milliseconds>(until - now).count();
        timeout_ms = static_cast<int>(std::min<long long>(wait, 1000));
    }
    int ready = 0;
    do {
        ready = ::poll(fds.data(), fds.size(), timeout_ms);
    } while (ready < 0 && errno == EINTR && wake_fd < 0);
    if (ready < 0 && errno != EINTR) throw Error(std::string("cannot wait for the devices: ") + std::strerror(errno));

    const Clock::time_point after = Clock::now();
    std::size_t polled = 0;
    for (std::size_t i = 0; i < m_devices.size(); ++i) {
        Device& device = *m_devices[i];
        if (device.state() != DeviceState::running) continue;
        bool readable = false;
        if (polled < owner.size() && owner[polled] == i) {
            // POLLHUP / POLLERR: read() reports the end or the error.
            readable = ready > 0 && fds[polled].revents != 0;
            ++polled;
        }
        if (!readable && device.next_due() > after) continue;
        const std::size_t first = out.size();
        device.read(out);
        for (std::size_t k = first; k < out.size(); ++k)
            out[k].device = static_cast<std::uint32_t>(i);
    }
    return wake_fd >= 0 && ready > 0 && (fds.back().revents & POLLIN) != 0;
}

bool DeviceSet::all_done() const noexcept {
    return std::all_of(m_devices.begin(), m_devices.end(), [](const auto& d) {
        return d->state() == DeviceState::ended || d->state() == DeviceState::failed;
    });
}

bool DeviceSet::any_failed() const noexcept {
    return std::any_of(m_devices.begin(), m_devices.end(),
                       [](const auto& d) { return d->state() == DeviceState::failed; });
}

void DeviceSet::stop() {
    for (auto& device : m_devices)
        device->stop();
}

} // namespace smd::devices
