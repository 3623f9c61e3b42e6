#pragma once
// The drivers behind open_device (device.cpp): one factory per device kind.

#include <smd/devices/device.hpp>

#include <cstdint>
#include <memory>

namespace smd::devices::detail {

std::unique_ptr<Device> open_replay(const DeviceSpec& spec, const OpenOptions& options);
std::unique_ptr<Device> open_stdin(const DeviceSpec& spec);
std::unique_ptr<Device> open_udp(const DeviceSpec& spec);
std::uint16_t udp_port(const Device& device) noexcept; // 0 when not a udp device

} // namespace smd::devices::detail
