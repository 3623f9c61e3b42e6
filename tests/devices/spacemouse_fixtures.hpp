#pragma once
// Shared by the SpaceMouse tests (test_spacemouse.cpp, usb/test_spacemouse_usb.cpp): HID input
// reports as the device sends them.
#include <cstdint>
#include <initializer_list>
#include <vector>

namespace smd::devices::test {

// Report `id` followed by the axes as int16 little-endian.
inline std::vector<std::uint8_t> hid_report(std::uint8_t id, std::initializer_list<int> axes) {
    std::vector<std::uint8_t> bytes{id};
    for (const int v : axes) {
        const auto u = static_cast<std::uint16_t>(static_cast<std::int16_t>(v));
        bytes.push_back(static_cast<std::uint8_t>(u & 0xff));
        bytes.push_back(static_cast<std::uint8_t>(u >> 8));
    }
    return bytes;
}

} // namespace smd::devices::test
