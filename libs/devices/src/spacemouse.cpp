// PLACEHOLDER (being written): the SpaceMouse driver.
#include "drivers.hpp"
namespace smd::devices::detail {
std::unique_ptr<Device> open_spacemouse(const DeviceSpec& spec) { throw Error("device '" + spec.text + "': not built yet"); }
} // namespace smd::devices::detail
