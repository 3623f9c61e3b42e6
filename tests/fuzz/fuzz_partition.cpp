// libFuzzer target for the smd-partition/1 reader (partition.hpp): returns or throws smd::Error.
#include <smd/animation/partition.hpp>
#include <smd/error.hpp>

#include <cstddef>
#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        (void)smd::animation::parse_partition_override(text, "fuzz");
    } catch (const smd::Error&) {
    }
    return 0;
}
