// PLACEHOLDER (being written): the OSC driver.
#include "drivers.hpp"
namespace smd::devices::detail {
std::unique_ptr<Device> open_osc(const DeviceSpec& spec) { throw Error("device '" + spec.text + "': not built yet"); }
std::uint16_t osc_port(const Device&) noexcept { return 0; }
} // namespace smd::devices::detail
