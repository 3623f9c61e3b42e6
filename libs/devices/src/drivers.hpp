#pragma once
// The drivers behind open_device (device.cpp): one factory per device kind.

#include <smd/devices/device.hpp>
#include <smd/take.hpp>

#include <cstdint>
#include <memory>
#include <string>

namespace smd::devices::detail {

std::unique_ptr<Device> open_replay(const DeviceSpec& spec, const OpenOptions& options);
// A take held in memory (an import) played like a replay (replay.cpp): at options.speed, with
// `source` saying what Device::describe() names, the rate the source declares (0: unknown) and what
// reading it counted (malformed lines and their warnings).
struct TakeSource {
    std::string description;
    double nominal_rate_hz = 0.0;
    DeviceCounters counters;
};
std::unique_ptr<Device> play_take(const std::string& spec_text, const Take& take, TakeSource source,
                                  const OpenOptions& options);
std::unique_ptr<Device> open_stdin(const DeviceSpec& spec);
std::unique_ptr<Device> open_udp(const DeviceSpec& spec);
std::unique_ptr<Device> open_osc(const DeviceSpec& spec);                                     // osc.cpp
std::unique_ptr<Device> open_spacemouse(const DeviceSpec& spec);                              // spacemouse.cpp
std::unique_ptr<Device> open_survive_rec(const DeviceSpec& spec, const OpenOptions& options); // survive.cpp

} // namespace smd::devices::detail
