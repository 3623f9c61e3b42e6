// libFuzzer target for the OSC tracker decoder (osc_decoder.hpp), fed datagrams as the osc: device
// receives them: the input is a sequence of datagrams, each a 2-byte big-endian length and that many
// bytes (the last takes what is left). Bad datagrams are counted and skipped, never fatal; every
// sample made is finite and belongs to a track the decoder announced.
#include <smd/devices/osc_decoder.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto origin = smd::devices::Clock::now();
    smd::devices::OscDecoder decoder("fuzz", origin);
    std::vector<smd::devices::DeviceSample> out;
    std::size_t at = 0;
    auto arrival = origin;
    while (at < size) {
        std::size_t length = size - at;
        if (length >= 2) {
            length = std::min<std::size_t>((std::size_t{data[at]} << 8) | data[at + 1], size - at - 2);
            at += 2;
        }
        arrival += std::chrono::milliseconds(1);
        decoder.datagram(data + at, length, arrival, out);
        at += length;
    }
    for (const auto& s : out) {
        if (s.track >= decoder.tracks().size()) std::abort();
        if (!std::isfinite(s.sample.t) || !std::isfinite(s.sample.p.x) || !std::isfinite(s.sample.q.w)) std::abort();
    }
    return 0;
}
