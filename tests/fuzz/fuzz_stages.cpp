// libFuzzer target for the smd-stages/1 reader (stages.hpp): returns or throws smd::Error.
#include <smd/animation/stages.hpp>
#include <smd/error.hpp>

#include <cstddef>
#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        (void)smd::animation::parse_stages(text, "fuzz");
    } catch (const smd::Error&) {
    }
    return 0;
}
