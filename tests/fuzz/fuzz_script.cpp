// libFuzzer target for the smd-script/1 reader (synth.hpp): parse_script either returns or throws
// smd::Error, within the reader's bounds (repeats, durations), on any input.
#include <smd/error.hpp>
#include <smd/recognition/synth.hpp>

#include <cstddef>
#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        (void)smd::recognition::parse_script(text, "fuzz");
    } catch (const smd::Error&) {
    }
    return 0;
}
