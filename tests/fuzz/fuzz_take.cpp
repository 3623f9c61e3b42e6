// libFuzzer target for the smd-take/1 reader (io.hpp, DESIGN §7): on any input, parse_take either returns or
// throws smd::Error; anything else escaping, or a sanitizer report, is a bug. What it accepts must
// survive the writer: formatting, reading back and formatting again gives the same text.
#include <smd/io.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    std::string first;
    try {
        first = smd::format_take(smd::parse_take(text, "fuzz"));
    } catch (const smd::Error&) {
        return 0;
    }
    // Accepted input: the writer's output must be accepted too, and be a fixed point.
    const std::string second = smd::format_take(smd::parse_take(first, "fuzz-again"));
    if (second != first) std::abort();
    return 0;
}
