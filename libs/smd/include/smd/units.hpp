#pragma once
// Length units a file may declare (docs/decisions.md#conventions): readers convert to metres on load.

#include <string>
#include <string_view>

namespace smd {

// Metres per unit for "m", "cm", "mm"; throws Error (naming the unit) for anything else.
double metres_per_unit(std::string_view unit);

} // namespace smd
