// libFuzzer target for the smd-profile/1 reader (calibration.hpp): returns or throws smd::Error.
#include <smd/error.hpp>
#include <smd/recognition/calibration.hpp>

#include <cstddef>
#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        (void)smd::recognition::parse_profile(text, "fuzz");
    } catch (const smd::Error&) {
    }
    return 0;
}
