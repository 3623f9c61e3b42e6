#pragma once
// Messages of libs/laban's model code: errors at a place of the model, numbers in full. Private.

#include <smd/error.hpp>

#include <sstream>
#include <string>

namespace smd::laban::detail {

// Throws smd::Error at `where` (no file: the reader or tool that knows it adds it).
[[noreturn]] inline void fail(const std::string& where, const std::string& message) {
    Location location;
    location.where = where;
    throw Error(location, message);
}

// v with 17 significant digits, for messages ("nan" and "inf" shown as such).
inline std::string num(double v) {
    std::ostringstream out;
    out.precision(17);
    out << v;
    return out.str();
}

} // namespace smd::laban::detail
