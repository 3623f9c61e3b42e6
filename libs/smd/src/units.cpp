// Length units a file may declare (docs/decisions.md#conventions: metres inside the project;
// "units": "m" | "cm" | "mm" in files). Readers scale positions to metres on load with these factors.
#include <smd/error.hpp>
#include <smd/units.hpp>

#include <string>

namespace smd {

double metres_per_unit(std::string_view unit) {
    if (unit == "m") return 1.0;
    if (unit == "cm") return 0.01;
    if (unit == "mm") return 0.001;
    throw Error("unknown length unit '" + std::string(unit) + "' (expected m, cm or mm)");
}

} // namespace smd
