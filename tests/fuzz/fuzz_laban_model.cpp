// libFuzzer target for the smd-laban/1 model reader (model.hpp): returns or throws smd::Error.
#include <smd/error.hpp>
#include <smd/laban/model.hpp>

#include <cstddef>
#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        (void)smd::laban::parse_laban_model(text, "fuzz");
    } catch (const smd::Error&) {
    }
    return 0;
}
