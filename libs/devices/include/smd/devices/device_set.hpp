#pragma once
// Several devices at once on one clock (two controllers → two synchronized tracks): one start
// origin for all, one wait over their descriptors and due times, samples tagged with their device.

#include <smd/devices/device.hpp>

#include <cstddef>
#include <memory>
#include <vector>

namespace smd::devices {

class DeviceSet {
public:
    // Returns the device's index (DeviceSample::device).
    std::size_t add(std::unique_ptr<Device> device);
    std::size_t size() const noexcept { return m_devices.size(); }
    Device& operator[](std::size_t i) { return *m_devices[i]; }
    const Device& operator[](std::size_t i) const { return *m_devices[i]; }

    // Starts every device with the same origin (now, unless given).
    void start(Clock::time_point origin = Clock::now());
    Clock::time_point origin() const noexcept { return m_origin; }

    // Waits until input arrives, a replayed sample falls due, `deadline` passes or `wake_fd` (e.g.
    // the self-pipe of a signal handler; -1: none) becomes readable, then appends every device's
    // samples to `out`. Returns true when `wake_fd` woke it. Never throws for a device's failure
    // (see Device::state); throws Error only if waiting itself fails.
    bool wait(std::vector<DeviceSample>& out, Clock::time_point deadline, int wake_fd = -1);

    // Every device has ended or failed / some device has failed.
    bool all_done() const noexcept;
    bool any_failed() const noexcept;
    void stop();

private:
    std::vector<std::unique_ptr<Device>> m_devices;
    Clock::time_point m_origin{};
};

} // namespace smd::devices
