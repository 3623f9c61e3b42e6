#pragma once
// The pure parts of the SpaceMouse driver (spacemouse.cpp), apart so that they can be tested without
// a device: which USB ids are 3Dconnexion SpaceMice, how their HID input reports decode, and how the
// deflection of the cap is integrated into a pose. Behaviour and reasons: docs/devices.md#the-spacemouse
//
// Reports (int16 little-endian axes, report ID first):
//   ID 1, 7 bytes       translation x, y, z (older models: SpaceNavigator, SpacePilot, ...)
//   ID 2, 7 bytes       rotation rx, ry, rz (the same models, in a report of its own)
//   ID 1, 13 bytes      all six axes x, y, z, rx, ry, rz (the Wireless family, SpaceMouse Pro, ...)
//   any other ID        ignored (3 = buttons: not used, not counted)
// The layout is decided per report by the length of report 1 (13 bytes or more: all six axes), so no
// table of models is needed and a device that changes its mind is still read correctly. A report
// too short for its layout is ignored.
//
// Device frame (as the HID reports count): +x right, +y toward the user, +z down (pushing the cap),
// rotations right-handed about those axes. Our world: right-handed, +Y up, the user looking along −Z,
// so world (X, Y, Z) = (x, −z, y) for translation and rotation alike (a proper rotation, det +1).
//
// Integration: the cap is a velocity controller. Beyond a dead zone, the deflection scales linearly
// to a speed that reaches the maximum at full deflection (clamped beyond it); the velocities are in
// the world frame (pushing right moves the prop to the right whatever its orientation; twisting
// turns it about the world's vertical). The deflection is held between reports (zero-order hold),
// but it moves the pose only until Gains::max_hold after the last report (the last apply()): a
// device that stops reporting stops the motion, however often the pose is sampled meanwhile.
// The pose starts at the origin with the identity orientation.
//
// Sampling: the driver emits the pose on a fixed grid of kRateHz, t_k = k / kRateHz seconds since
// the recording's origin, whether the cap moves or not (docs/devices.md#the-spacemouse, "Timing").

#include <smd/sample.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace smd::devices::spacemouse {

// The driver's fixed sample rate (Hz): the action recognizer counts its sensitivity in samples of
// the track's rate and reads pauses from still samples, so the pose is sampled continuously, also
// at rest. Its period (10 ms) is five of the driver's 2 ms polls, so each sample is emitted within
// a poll of its time.
inline constexpr double kRateHz = 100.0;

struct Model {
    std::uint16_t vendor;
    std::uint16_t product;
    const char* name;
};

// The 3Dconnexion family: Logitech's VID 046d (older models) and 3Dconnexion's own 256f.
const std::array<Model, 20>& models() noexcept;
// The model with these ids, nullptr when it is not a SpaceMouse.
const Model* find_model(std::uint16_t vendor, std::uint16_t product) noexcept;

// What one report carries (device frame, raw counts).
struct Report {
    bool has_translation = false;
    bool has_rotation = false;
    std::array<int, 3> translation{}; // x, y, z
    std::array<int, 3> rotation{};    // rx, ry, rz
};
// Decodes one input report (report ID first); nullopt when it carries no axes (other IDs, too short).
std::optional<Report> decode_report(const std::uint8_t* data, std::size_t size) noexcept;

struct Gains {
    double full_scale = 350.0;                   // counts of a full deflection
    int dead_zone = 16;                          // counts: |axis| <= dead_zone reads as 0
    double max_speed = 0.5;                      // m/s at full deflection
    double max_angular_speed = 3.14159265358979; // rad/s at full deflection (half a turn a second)
    double max_hold = 0.25;                      // s: how long after the last report a deflection moves the pose
};

// The speed of one axis, as a fraction of the maximum: 0 inside the dead zone, then linear to ±1 at
// full scale, clamped.
double axis_fraction(int counts, const Gains& gains) noexcept;

class Integrator {
public:
    explicit Integrator(Gains gains = {}) : m_gains(gains) {}

    // Moves the pose on to time t (seconds), holding the current deflection since the last call
    // but only until max_hold after the last apply() (the first call only sets the time). A t that
    // does not increase changes nothing.
    void advance(double t) noexcept;
    // Takes the deflection a report carries (its parts; the others stay), from the integrator's
    // time (the last advance(); before the first, from the first): it moves the pose until that
    // time + max_hold, or until the next report.
    void apply(const Report& report) noexcept;

    // The pose at the last advance() (t is that time).
    Sample sample() const noexcept { return m_sample; }
    // World-frame velocities of the current deflection: m/s and rad/s.
    glm::dvec3 linear_velocity() const noexcept;
    glm::dvec3 angular_velocity() const noexcept;
    bool at_rest() const noexcept {
        return m_translation == std::array<int, 3>{} && m_rotation == std::array<int, 3>{};
    }
    const Gains& gains() const noexcept { return m_gains; }

private:
    Gains m_gains;
    Sample m_sample;
    bool m_started = false;
    double m_hold_until = 0.0; // the last report's time + max_hold: the deflection moves nothing after
    std::array<int, 3> m_translation{};
    std::array<int, 3> m_rotation{};
};

// Device frame → world frame (see above).
glm::dvec3 to_world(const glm::dvec3& device) noexcept;

// A connected SpaceMouse, as listed by connected().
struct Connected {
    std::uint8_t bus = 0;
    std::uint8_t address = 0;
    std::uint16_t vendor = 0;
    std::uint16_t product = 0;
    std::string name;
};
// The SpaceMice connected now, in libusb's enumeration order (the order spacemouse:N counts in).
// Throws Error when libusb cannot be initialised.
std::vector<Connected> connected();
// How a connected SpaceMouse is named (the device's description, smd-record --list-devices):
// "3Dconnexion SpaceNavigator (046d:c626, bus 2 device 7)".
std::string label(const Connected& mouse);

} // namespace smd::devices::spacemouse
