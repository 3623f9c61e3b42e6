// PLACEHOLDER (being written): the libsurvive import.
#include "drivers.hpp"
namespace smd::devices::detail {
std::unique_ptr<Device> open_survive_rec(const DeviceSpec& spec, const OpenOptions&) { throw Error("device '" + spec.text + "': not built yet"); }
} // namespace smd::devices::detail
