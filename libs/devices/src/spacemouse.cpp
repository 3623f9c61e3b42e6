// The SpaceMouse driver (`spacemouse[:N]`): a 3Dconnexion 6-DoF cap read over USB with libusb, its
// deflection integrated into a pose (spacemouse.hpp: ids, report layouts, gains, axes). Behaviour and
// reasons: docs/devices.md#the-spacemouse
//
// USB: the N-th connected SpaceMouse in libusb's enumeration order is opened, the kernel's HID
// driver detached from its interface (only when one is bound, and attached again on stop: the
// desktop gets its device back), the interface claimed, and its interrupt IN endpoint read with one
// asynchronous transfer, resubmitted on every completion. libusb's automatic detaching is left off:
// the driver does it itself, so it knows what to give back.
//
// Without threads: the device has no descriptor of its own to poll (libusb's usbfs descriptors
// signal completions with POLLOUT, and there may be several), so it offers next_due() every
// kPollPeriod and each on_read lets libusb handle what completed, with a zero timeout: it never
// blocks. A report's arrival time is therefore known to within kPollPeriod.
//
// Samples: on a fixed grid, t_k = k / kRateHz seconds since the recording's origin (k = 0, 1, ...),
// whether the cap moves or not: the action recognizer counts its sensitivity in samples of the
// track's rate and reads pauses from still samples, and a velocity controller's pose exists at all
// times (released, the device sends one zero report and then nothing, and the pose holds). Each
// on_read first collects the reports that completed, then emits every grid time up to now not yet
// emitted (the integrator advanced to it; several when the recorder was late), then applies the
// reports at now, the time we learnt of them (the device has no clock): a report moves the pose from
// the read that saw it, within kPollPeriod of its arrival, and never before an emitted sample. A
// sample's arrival is the read's time; its t is the grid time, exactly.
//
// Unplugged mid-take (a transfer completing with LIBUSB_TRANSFER_NO_DEVICE, or a resubmission
// failing with LIBUSB_ERROR_NO_DEVICE), or libusb failing: on_read appends the grid samples up to
// now and throws, so the recording ends with everything captured kept.
#include "drivers.hpp"

#include <smd/devices/spacemouse.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include <glm/gtc/quaternion.hpp>
#include <libusb.h>

namespace smd::devices::spacemouse {

const std::array<Model, 20>& models() noexcept {
    static const std::array<Model, 20> table{{
        {0x046d, 0xc603, "3Dconnexion SpaceMouse Plus XT"},
        {0x046d, 0xc605, "3Dconnexion CadMan"},
        {0x046d, 0xc606, "3Dconnexion SpaceMouse Classic"},
        {0x046d, 0xc621, "3Dconnexion SpaceBall 5000"},
        {0x046d, 0xc623, "3Dconnexion SpaceTraveler"},
        {0x046d, 0xc625, "3Dconnexion SpacePilot"},
        {0x046d, 0xc626, "3Dconnexion SpaceNavigator"},
        {0x046d, 0xc627, "3Dconnexion SpaceExplorer"},
        {0x046d, 0xc628, "3Dconnexion SpaceNavigator for Notebooks"},
        {0x046d, 0xc629, "3Dconnexion SpacePilot Pro"},
        {0x046d, 0xc62b, "3Dconnexion SpaceMouse Pro"},
        {0x256f, 0xc62e, "3Dconnexion SpaceMouse Wireless (cabled)"},
        {0x256f, 0xc62f, "3Dconnexion SpaceMouse Wireless (receiver)"},
        {0x256f, 0xc631, "3Dconnexion SpaceMouse Pro Wireless (cabled)"},
        {0x256f, 0xc632, "3Dconnexion SpaceMouse Pro Wireless (receiver)"},
        {0x256f, 0xc633, "3Dconnexion SpaceMouse Enterprise"},
        {0x256f, 0xc635, "3Dconnexion SpaceMouse Compact"},
        {0x256f, 0xc636, "3Dconnexion SpaceMouse Module"},
        {0x256f, 0xc638, "3Dconnexion SpaceMouse (256f:c638)"},
        {0x256f, 0xc652, "3Dconnexion Universal Receiver"},
    }};
    return table;
}

const Model* find_model(std::uint16_t vendor, std::uint16_t product) noexcept {
    for (const Model& model : models())
        if (model.vendor == vendor && model.product == product) return &model;
    return nullptr;
}

namespace {

int int16_at(const std::uint8_t* data) noexcept {
    return static_cast<std::int16_t>(static_cast<std::uint16_t>(data[0] | (data[1] << 8)));
}

} // namespace

std::optional<Report> decode_report(const std::uint8_t* data, std::size_t size) noexcept {
    if (data == nullptr || size < 7) return std::nullopt;
    Report report;
    const auto three = [&](std::size_t at) {
        return std::array<int, 3>{int16_at(data + at), int16_at(data + at + 2), int16_at(data + at + 4)};
    };
    switch (data[0]) {
    case 1:
        report.has_translation = true;
        report.translation = three(1);
        if (size >= 13) {
            report.has_rotation = true;
            report.rotation = three(7);
        }
        return report;
    case 2:
        report.has_rotation = true;
        report.rotation = three(1);
        return report;
    default: return std::nullopt;
    }
}

double axis_fraction(int counts, const Gains& gains) noexcept {
    const double magnitude = std::abs(counts);
    if (magnitude <= gains.dead_zone) return 0.0;
    const double span = gains.full_scale - gains.dead_zone;
    const double fraction = std::min(1.0, (magnitude - gains.dead_zone) / span);
    return counts < 0 ? -fraction : fraction;
}

glm::dvec3 to_world(const glm::dvec3& device) noexcept { return {device.x, -device.z, device.y}; }

namespace {

glm::dvec3 fractions(const std::array<int, 3>& counts, const Gains& gains) noexcept {
    return {axis_fraction(counts[0], gains), axis_fraction(counts[1], gains), axis_fraction(counts[2], gains)};
}

} // namespace

glm::dvec3 Integrator::linear_velocity() const noexcept {
    return to_world(fractions(m_translation, m_gains)) * m_gains.max_speed;
}

glm::dvec3 Integrator::angular_velocity() const noexcept {
    return to_world(fractions(m_rotation, m_gains)) * m_gains.max_angular_speed;
}

void Integrator::advance(double t) noexcept {
    if (!m_started) {
        m_started = true;
        m_sample.t = t;
        m_hold_until = t + m_gains.max_hold; // a report applied before the first call counts from it
        return;
    }
    if (!(t > m_sample.t)) return;
    // The deflection moves the pose up to the hold's end: a step past it moves only its part before.
    const double dt = std::min(t, m_hold_until) - m_sample.t;
    m_sample.t = t;
    if (!(dt > 0.0)) return;
    m_sample.p += linear_velocity() * dt;
    // A constant world-frame angular velocity ω over dt: the rotation exp(ω dt) applied on the left.
    const glm::dvec3 omega = angular_velocity();
    const double rate = glm::length(omega);
    if (rate > 0.0) {
        const glm::dquat step = glm::angleAxis(rate * dt, omega / rate);
        m_sample.q = glm::normalize(step * m_sample.q);
    }
}

void Integrator::apply(const Report& report) noexcept {
    if (report.has_translation) m_translation = report.translation;
    if (report.has_rotation) m_rotation = report.rotation;
    if (m_started) m_hold_until = m_sample.t + m_gains.max_hold;
}

namespace {

// A libusb context for the scope of one function or one device.
class Context {
public:
    explicit Context(const std::string& who) {
        if (const int rc = libusb_init(&m_context); rc != 0)
            throw Error(Location{who, {}, {}, {}}, std::string("cannot initialise libusb: ") + libusb_strerror(rc));
    }
    ~Context() {
        if (m_context != nullptr) libusb_exit(m_context);
    }
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;
    libusb_context* get() const noexcept { return m_context; }

private:
    libusb_context* m_context = nullptr;
};

// The device list, freed (and its devices unreferenced) on scope exit.
class DeviceList {
public:
    explicit DeviceList(libusb_context* context, const std::string& who) {
        const ssize_t n = libusb_get_device_list(context, &m_list);
        if (n < 0)
            throw Error(Location{who, {}, {}, {}},
                        std::string("cannot list the USB devices: ") + libusb_strerror(static_cast<int>(n)));
        m_size = static_cast<std::size_t>(n);
    }
    ~DeviceList() {
        if (m_list != nullptr) libusb_free_device_list(m_list, 1);
    }
    DeviceList(const DeviceList&) = delete;
    DeviceList& operator=(const DeviceList&) = delete;

    // The SpaceMice among them, in enumeration order.
    std::vector<std::pair<libusb_device*, const Model*>> spacemice() const {
        std::vector<std::pair<libusb_device*, const Model*>> found;
        for (std::size_t i = 0; i < m_size; ++i) {
            libusb_device_descriptor descriptor{};
            if (libusb_get_device_descriptor(m_list[i], &descriptor) != 0) continue;
            if (const Model* model = find_model(descriptor.idVendor, descriptor.idProduct))
                found.emplace_back(m_list[i], model);
        }
        return found;
    }

private:
    libusb_device** m_list = nullptr;
    std::size_t m_size = 0;
};

} // namespace

namespace {

Connected connected_of(libusb_device* device, const Model& model) {
    return {libusb_get_bus_number(device), libusb_get_device_address(device), model.vendor, model.product, model.name};
}

} // namespace

std::string label(const Connected& mouse) {
    char ids[16];
    std::snprintf(ids, sizeof ids, "%04x:%04x", unsigned{mouse.vendor}, unsigned{mouse.product});
    return mouse.name + " (" + ids + ", bus " + std::to_string(mouse.bus) + " device " + std::to_string(mouse.address) +
           ")";
}

std::vector<Connected> connected() {
    const Context context("spacemouse");
    const DeviceList list(context.get(), "spacemouse");
    std::vector<Connected> out;
    for (const auto& [device, model] : list.spacemice())
        out.push_back(connected_of(device, *model));
    return out;
}

} // namespace smd::devices::spacemouse

namespace smd::devices::detail {

namespace {

using namespace spacemouse;

// How often on_read runs: within the grid's period, so that each grid time is emitted within a poll.
constexpr auto kPollPeriod = std::chrono::milliseconds(2);
static_assert(std::chrono::duration<double>(kPollPeriod).count() <= 1.0 / kRateHz);
// Consecutive failed transfers (not an unplug: a stall, a CRC error) before the device fails.
constexpr int kMaxTransferErrors = 10;
// How long stop() waits for the cancelled transfer to come back.
constexpr auto kCancelWait = std::chrono::milliseconds(500);

std::string hex4(unsigned value) {
    char text[8];
    std::snprintf(text, sizeof text, "%04x", value & 0xffffu);
    return text;
}

class SpaceMouseDevice final : public Device {
public:
    explicit SpaceMouseDevice(const DeviceSpec& spec) : Device(spec.text), m_context(spec.text) {
        const DeviceList list(m_context.get(), spec.text);
        const auto found = list.spacemice();
        if (found.empty()) fail("no 3Dconnexion SpaceMouse found (is it plugged in?)");
        if (spec.index >= found.size())
            fail("no 3Dconnexion SpaceMouse number " + std::to_string(spec.index) +
                 " (0 = the first): " + std::to_string(found.size()) + " connected");
        libusb_device* device = found[spec.index].first;
        const Model& model = *found[spec.index].second;
        m_name = label(connected_of(device, model));

        if (const int rc = libusb_open(device, &m_handle); rc != 0) {
            m_handle = nullptr;
            std::string why = std::string("cannot open the ") + m_name + ": " + libusb_strerror(rc);
            if (rc == LIBUSB_ERROR_ACCESS)
                why += " (give the user access to it with a udev rule, e.g. SUBSYSTEM==\"usb\", ATTRS{idVendor}==\"" +
                       hex4(model.vendor) + "\", MODE=\"0660\", TAG+=\"uaccess\")";
            fail(why);
        }
        try {
            setup();
        } catch (...) {
            close();
            throw;
        }
        m_tracks.push_back({spec.index == 0 ? "spacemouse" : "spacemouse-" + std::to_string(spec.index), "", ""});
        m_nominal_rate_hz = kRateHz; // the grid's: the recorder judges dropouts by it
    }
    ~SpaceMouseDevice() override { close(); }
    SpaceMouseDevice(const SpaceMouseDevice&) = delete;
    SpaceMouseDevice& operator=(const SpaceMouseDevice&) = delete;

    std::string describe() const override { return "spacemouse " + m_name; }
    Clock::time_point next_due() const noexcept override { return m_next_poll; }

protected:
    void on_start(Clock::time_point origin) override {
        m_origin = origin;
        m_transfer = libusb_alloc_transfer(0);
        if (m_transfer == nullptr) fail("cannot allocate a USB transfer");
        libusb_fill_interrupt_transfer(m_transfer, m_handle, m_endpoint, m_buffer.data(),
                                       static_cast<int>(m_packet_size), &SpaceMouseDevice::on_transfer, this, 0);
        submit();
        if (m_unplugged) fail("the SpaceMouse was unplugged: " + m_name);
        if (!m_failure.empty()) fail(m_failure);
        m_integrator.advance(0.0); // the pose starts at the origin's time: t_0 is the start pose
        m_next_k = 0;
        m_next_poll = Clock::now();
    }

    bool on_read(std::vector<DeviceSample>& out, Clock::time_point now) override {
        m_next_poll = now + kPollPeriod;
        timeval zero{0, 0};
        if (const int rc = libusb_handle_events_timeout_completed(m_context.get(), &zero, nullptr);
            rc != 0 && rc != LIBUSB_ERROR_INTERRUPTED) {
            if (rc == LIBUSB_ERROR_NO_DEVICE)
                m_unplugged = true;
            else if (m_failure.empty()) // thrown below, after the samples up to now
                m_failure = std::string("cannot handle USB events: ") + libusb_strerror(rc);
        }
        // The grid up to now, with the deflection as it was before this read's reports.
        const double t_now = std::chrono::duration<double>(now - m_origin).count();
        for (;;) {
            const double t = static_cast<double>(m_next_k) / kRateHz;
            if (t > t_now) break;
            m_integrator.advance(t);
            out.push_back({0, 0, m_integrator.sample(), now});
            ++m_next_k;
        }
        // This read's reports take effect from now (after the last emitted grid time).
        if (!m_pending.empty()) {
            m_integrator.advance(t_now);
            for (const Report& report : m_pending)
                m_integrator.apply(report);
            m_pending.clear();
        }
        if (m_unplugged) fail("the SpaceMouse was unplugged: " + m_name);
        if (!m_failure.empty()) fail(m_failure);
        return true;
    }

    void on_stop() override { close(); }

private:
    [[noreturn]] void fail(const std::string& what) const { throw Error(Location{spec(), {}, {}, {}}, what); }

    // Finds the HID interface's interrupt IN endpoint, detaches the kernel's driver, claims.
    void setup() {
        libusb_set_auto_detach_kernel_driver(m_handle, 0);
        libusb_config_descriptor* config = nullptr;
        if (const int rc = libusb_get_active_config_descriptor(libusb_get_device(m_handle), &config); rc != 0)
            fail("cannot read the configuration of the " + m_name + ": " + libusb_strerror(rc));
        bool found = false;
        for (int i = 0; i < config->bNumInterfaces && !found; ++i) {
            const libusb_interface& interface = config->interface[i];
            for (int a = 0; a < interface.num_altsetting && !found; ++a) {
                const libusb_interface_descriptor& alt = interface.altsetting[a];
                if (alt.bInterfaceClass != LIBUSB_CLASS_HID) continue;
                for (int e = 0; e < alt.bNumEndpoints; ++e) {
                    const libusb_endpoint_descriptor& endpoint = alt.endpoint[e];
                    const bool in = (endpoint.bEndpointAddress & LIBUSB_ENDPOINT_DIR_MASK) == LIBUSB_ENDPOINT_IN;
                    const bool interrupt =
                        (endpoint.bmAttributes & LIBUSB_TRANSFER_TYPE_MASK) == LIBUSB_TRANSFER_TYPE_INTERRUPT;
                    if (!in || !interrupt) continue;
                    m_interface = alt.bInterfaceNumber;
                    m_endpoint = endpoint.bEndpointAddress;
                    // One packet a transfer: a report never spans two (a short packet ends the transfer).
                    m_packet_size = std::clamp<std::size_t>(endpoint.wMaxPacketSize & 0x7ff, 1, m_buffer.size());
                    found = true;
                    break;
                }
            }
        }
        libusb_free_config_descriptor(config);
        if (!found) fail("the " + m_name + " has no HID interface with an interrupt IN endpoint");

        // Detach the kernel's driver only when one is bound (usbhid, giving the desktop its
        // events), and remember it, to attach it again on close.
        const int active = libusb_kernel_driver_active(m_handle, m_interface);
        if (active == 1) {
            if (const int rc = libusb_detach_kernel_driver(m_handle, m_interface);
                rc != 0 && rc != LIBUSB_ERROR_NOT_FOUND)
                fail("cannot detach the kernel driver from the " + m_name + ": " + libusb_strerror(rc));
            else if (rc == 0)
                m_detached = true;
        } else if (active == LIBUSB_ERROR_NO_DEVICE) {
            fail("the SpaceMouse was unplugged: " + m_name);
        } // other answers (not supported, unknown): claiming says whether the interface is free
        if (const int rc = libusb_claim_interface(m_handle, m_interface); rc != 0) {
            std::string why = "cannot claim the " + m_name + ": " + libusb_strerror(rc);
            if (rc == LIBUSB_ERROR_BUSY) why += " (another program has claimed it)";
            fail(why);
        }
        m_claimed = true;
    }

    void submit() {
        const int rc = libusb_submit_transfer(m_transfer);
        if (rc == 0)
            m_in_flight = true;
        else if (rc == LIBUSB_ERROR_NO_DEVICE)
            m_unplugged = true;
        else
            m_failure = std::string("cannot read the SpaceMouse: ") + libusb_strerror(rc);
    }

    static void LIBUSB_CALL on_transfer(libusb_transfer* transfer) {
        auto* self = static_cast<SpaceMouseDevice*>(transfer->user_data);
        self->m_in_flight = false;
        switch (transfer->status) {
        case LIBUSB_TRANSFER_COMPLETED:
            self->m_errors = 0;
            if (const auto report =
                    decode_report(transfer->buffer, static_cast<std::size_t>(std::max(0, transfer->actual_length))))
                self->m_pending.push_back(*report);
            break;
        case LIBUSB_TRANSFER_NO_DEVICE: self->m_unplugged = true; return;
        case LIBUSB_TRANSFER_CANCELLED: return;
        case LIBUSB_TRANSFER_TIMED_OUT: break;
        default: // ERROR, STALL, OVERFLOW: transient on a healthy bus
            if (++self->m_errors >= kMaxTransferErrors) {
                self->m_failure = "the SpaceMouse's transfers keep failing (" +
                                  std::string(libusb_error_name(transfer->status)) + ")";
                return;
            }
            break;
        }
        if (!self->m_stopping) self->submit();
    }

    // Cancels the transfer (waiting, bounded, for it to come back), gives the interface back to the
    // kernel's driver, closes. Idempotent.
    void close() noexcept {
        m_stopping = true;
        if (m_transfer != nullptr) {
            if (m_in_flight && libusb_cancel_transfer(m_transfer) != 0) m_in_flight = false;
            const auto until = Clock::now() + kCancelWait;
            while (m_in_flight && Clock::now() < until) {
                timeval tick{0, 10000};
                if (libusb_handle_events_timeout_completed(m_context.get(), &tick, nullptr) != 0 &&
                    Clock::now() >= until)
                    break;
            }
            // A transfer that never came back is leaked rather than freed while libusb holds it.
            if (!m_in_flight) libusb_free_transfer(m_transfer);
            m_transfer = nullptr;
        }
        if (m_handle != nullptr) {
            if (m_claimed) libusb_release_interface(m_handle, m_interface);
            if (m_detached) libusb_attach_kernel_driver(m_handle, m_interface);
            m_claimed = false;
            m_detached = false;
            libusb_close(m_handle);
            m_handle = nullptr;
        }
        m_next_poll = Clock::time_point::max();
    }

    Context m_context;
    libusb_device_handle* m_handle = nullptr;
    std::string m_name;
    int m_interface = 0;
    unsigned char m_endpoint = 0;
    std::size_t m_packet_size = 0;
    bool m_claimed = false;
    bool m_detached = false;

    libusb_transfer* m_transfer = nullptr;
    std::array<unsigned char, 64> m_buffer{};
    bool m_in_flight = false;
    bool m_stopping = false;
    bool m_unplugged = false;
    int m_errors = 0;
    std::string m_failure;
    std::vector<Report> m_pending;

    Clock::time_point m_origin{};
    Clock::time_point m_next_poll = Clock::time_point::max();
    Integrator m_integrator;
    std::uint64_t m_next_k = 0; // the next grid time to emit: m_next_k / kRateHz
};

} // namespace

std::unique_ptr<Device> open_spacemouse(const DeviceSpec& spec) { return std::make_unique<SpaceMouseDevice>(spec); }

} // namespace smd::devices::detail
