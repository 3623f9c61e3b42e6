// libFuzzer target for the live stream parser (stream_parser.hpp), fed as a device feeds it: the
// bytes arrive in pieces whose sizes the input's first byte chooses. A live parser never throws on
// bad lines (it counts and skips them) and never stops.
#include <smd/devices/stream_parser.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    const std::size_t piece = 1 + data[0] % 64;
    const std::string_view bytes(reinterpret_cast<const char*>(data + 1), size - 1);
    smd::devices::StreamParser parser("fuzz");
    std::vector<smd::devices::DeviceSample> out;
    const auto now = smd::devices::Clock::now();
    for (std::size_t at = 0; at < bytes.size(); at += piece)
        parser.push(bytes.substr(at, std::min(piece, bytes.size() - at)), now, out);
    parser.finish(now, out);
    return 0;
}
