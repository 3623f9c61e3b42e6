// Uses the installed smd: builds a take, writes it as text, reads it back; parses a device spec.
#include <smd/devices/device.hpp>
#include <smd/io.hpp>
#include <smd/rotation.hpp>

#include <cstdio>

int main() {
    smd::Take take;
    smd::Track track;
    track.id = "prop";
    for (int i = 0; i < 3; ++i)
        track.samples.push_back({0.1 * i, {0.1 * i, 0.0, 0.0}, smd::quat_from_euler_zyx(0.0, 0.0, 0.1 * i)});
    take.tracks.push_back(track);
    const smd::Take back = smd::parse_take(smd::format_take(take), "<consumer>");
    if (back.tracks.size() != 1 || back.tracks[0].samples.size() != 3) return 1;
    if (smd::devices::parse_spec("udp:9000").port != 9000) return 1;
    std::puts("consumer ok");
    return 0;
}
