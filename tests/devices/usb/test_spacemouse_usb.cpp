// The SpaceMouse driver through the real libusb code path, under umockdev: a testbed holds emulated
// USB devices (sysfs attributes and descriptors, as the kernel shows them) and an ioctl handler plays
// the kernel's usbfs for their device nodes — URBs submitted, reaped, discarded, the interface's
// kernel driver bound or not, and unplugging. Interrupt reports are scripted from the test. The
// samples must lie on the driver's fixed 100 Hz grid from the origin, without gaps, also at rest, and
// the poses must be what the reports imply from the read that took them (the test bounds that read's
// time by the clock before and after it). Must run under umockdev-wrapper (LD_PRELOAD); every wait
// is bounded.
#include <smd/devices/device.hpp>
#include <smd/devices/device_set.hpp>
#include <smd/devices/recorder.hpp>
#include <smd/devices/spacemouse.hpp>
#include <smd/io.hpp>

#include "../spacemouse_fixtures.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>

#include <umockdev.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <linux/usbdevice_fs.h>
#include <signal.h>
#include <spawn.h>
#include <sys/ioctl.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

using Catch::Matchers::Contains;
using namespace smd::devices;
using smd::devices::test::hid_report;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr auto kPoll = std::chrono::milliseconds(2); // the driver's poll period

// One emulated usbfs device node: the state the kernel would keep, and what the client asked for.
class UsbfsMock {
public:
    explicit UsbfsMock(bool driver_bound) : m_driver_bound(driver_bound) {}
    ~UsbfsMock() {
        for (auto* list : {&m_urbs, &m_discarded})
            for (const Urb& urb : *list) {
                g_object_unref(urb.urb);
                g_object_unref(urb.buffer);
            }
    }
    UsbfsMock(const UsbfsMock&) = delete;
    UsbfsMock& operator=(const UsbfsMock&) = delete;

    // An interrupt report for the next submitted URB to complete with.
    void send(std::vector<std::uint8_t> report) {
        const std::lock_guard lock(m_mutex);
        m_reports.push_back(std::move(report));
    }
    // The device goes away: URBs in flight complete with -ESHUTDOWN, everything else fails ENODEV.
    void unplug() {
        const std::lock_guard lock(m_mutex);
        m_unplugged = true;
    }
    // The device goes away right after the next report: that URB completes, its resubmission fails.
    void unplug_after_next_report() {
        const std::lock_guard lock(m_mutex);
        m_unplug_after_report = true;
    }
    std::vector<std::string> log() const {
        const std::lock_guard lock(m_mutex);
        return m_log;
    }
    bool driver_bound() const {
        const std::lock_guard lock(m_mutex);
        return m_driver_bound;
    }
    std::size_t urbs_in_flight() const {
        const std::lock_guard lock(m_mutex);
        return m_urbs.size();
    }
    std::size_t reports_left() const {
        const std::lock_guard lock(m_mutex);
        return m_reports.size();
    }

    // The handle-ioctl signal (umockdev's worker thread).
    static gboolean on_ioctl(UMockdevIoctlBase*, UMockdevIoctlClient* client, gpointer self) {
        static_cast<UsbfsMock*>(self)->handle(client);
        return TRUE;
    }

private:
    struct Urb {
        UMockdevIoctlData* urb;    // the client's struct usbdevfs_urb, resolved
        UMockdevIoctlData* buffer; // its buffer, resolved
    };

    static UMockdevIoctlData* resolve(UMockdevIoctlData* data, std::size_t offset, std::size_t size) {
        GError* error = nullptr;
        UMockdevIoctlData* out = umockdev_ioctl_data_resolve(data, offset, size, &error);
        if (error != nullptr) {
            std::fprintf(stderr, "umockdev: cannot resolve ioctl data: %s\n", error->message);
            g_error_free(error);
            return nullptr;
        }
        return out;
    }

    template <typename T>
    static void write(UMockdevIoctlData* data, std::size_t offset, const T& value) {
        std::vector<guint8> bytes(sizeof value);
        std::memcpy(bytes.data(), &value, sizeof value);
        umockdev_ioctl_data_update(data, offset, bytes.data(), static_cast<gint>(bytes.size()));
    }

    void handle(UMockdevIoctlClient* client) {
        const std::lock_guard lock(m_mutex);
        const gulong request = umockdev_ioctl_client_get_request(client);
        UMockdevIoctlData* arg = umockdev_ioctl_client_get_arg(client);
        const auto done = [&](long result, int error) { umockdev_ioctl_client_complete(client, result, error); };
        if (m_unplugged && request != USBDEVFS_REAPURB && request != USBDEVFS_REAPURBNDELAY &&
            request != USBDEVFS_DISCARDURB) {
            m_log.push_back("after unplug");
            return done(-1, ENODEV);
        }
        switch (request) {
        case USBDEVFS_GET_CAPABILITIES: {
            UMockdevIoctlData* caps = resolve(arg, 0, sizeof(std::uint32_t));
            if (caps == nullptr) return done(-1, EFAULT);
            write<std::uint32_t>(caps, 0,
                                 USBDEVFS_CAP_ZERO_PACKET | USBDEVFS_CAP_BULK_CONTINUATION |
                                     USBDEVFS_CAP_NO_PACKET_SIZE_LIM | USBDEVFS_CAP_REAP_AFTER_DISCONNECT);
            return done(0, 0);
        }
        case USBDEVFS_GETDRIVER: {
            m_log.emplace_back("getdriver");
            UMockdevIoctlData* get = resolve(arg, 0, sizeof(usbdevfs_getdriver));
            if (get == nullptr) return done(-1, EFAULT);
            if (!m_driver_bound) return done(-1, ENODATA);
            const char name[] = "usbhid";
            umockdev_ioctl_data_update(get, offsetof(usbdevfs_getdriver, driver),
                                       reinterpret_cast<guint8*>(const_cast<char*>(name)), sizeof name);
            return done(0, 0);
        }
        case USBDEVFS_IOCTL: {
            UMockdevIoctlData* command = resolve(arg, 0, sizeof(usbdevfs_ioctl));
            if (command == nullptr) return done(-1, EFAULT);
            usbdevfs_ioctl call{};
            std::memcpy(&call, command->data, sizeof call);
            if (call.ioctl_code == static_cast<int>(USBDEVFS_DISCONNECT)) {
                m_log.emplace_back("disconnect");
                if (!m_driver_bound) return done(-1, ENODATA);
                m_driver_bound = false;
                return done(0, 0);
            }
            if (call.ioctl_code == static_cast<int>(USBDEVFS_CONNECT)) {
                m_log.emplace_back("connect");
                m_driver_bound = true;
                return done(1, 0); // the kernel: 1 = a driver was bound
            }
            return done(-1, ENOTTY);
        }
        case USBDEVFS_CLAIMINTERFACE:
            m_log.emplace_back(m_driver_bound ? "claim (driver still bound)" : "claim");
            return done(m_driver_bound ? -1 : 0, m_driver_bound ? EBUSY : 0);
        case USBDEVFS_RELEASEINTERFACE: m_log.emplace_back("release"); return done(0, 0);
        case USBDEVFS_SUBMITURB: {
            UMockdevIoctlData* urb = resolve(arg, 0, sizeof(usbdevfs_urb));
            if (urb == nullptr) return done(-1, EFAULT);
            usbdevfs_urb fields{};
            std::memcpy(&fields, urb->data, sizeof fields);
            if (fields.type != USBDEVFS_URB_TYPE_INTERRUPT || (fields.endpoint & 0x80) == 0) return done(-1, EINVAL);
            UMockdevIoctlData* buffer =
                resolve(urb, offsetof(usbdevfs_urb, buffer), static_cast<std::size_t>(fields.buffer_length));
            if (buffer == nullptr) return done(-1, EFAULT);
            g_object_ref(urb);
            g_object_ref(buffer);
            m_urbs.push_back({urb, buffer});
            ++m_submitted;
            return done(0, 0);
        }
        case USBDEVFS_DISCARDURB: {
            gulong address = 0;
            std::memcpy(&address, arg->data, sizeof address);
            for (auto it = m_urbs.begin(); it != m_urbs.end(); ++it)
                if (it->urb->client_addr == address) {
                    m_log.emplace_back("discard");
                    write<int>(it->urb, offsetof(usbdevfs_urb, status), -ENOENT);
                    write<int>(it->urb, offsetof(usbdevfs_urb, actual_length), 0);
                    m_discarded.push_back(*it);
                    m_urbs.erase(it);
                    return done(0, 0);
                }
            return done(-1, EINVAL);
        }
        case USBDEVFS_REAPURB:
        case USBDEVFS_REAPURBNDELAY: {
            Urb urb{};
            if (!m_discarded.empty()) {
                urb = m_discarded.front();
                m_discarded.pop_front();
            } else if (!m_urbs.empty() && m_unplugged) {
                urb = m_urbs.front();
                m_urbs.pop_front();
                write<int>(urb.urb, offsetof(usbdevfs_urb, status), -ESHUTDOWN);
                write<int>(urb.urb, offsetof(usbdevfs_urb, actual_length), 0);
            } else if (!m_urbs.empty() && !m_reports.empty()) {
                urb = m_urbs.front();
                m_urbs.pop_front();
                std::vector<std::uint8_t> report = std::move(m_reports.front());
                m_reports.pop_front();
                const auto room = static_cast<std::size_t>(urb.buffer->data_len);
                report.resize(std::min(report.size(), room));
                umockdev_ioctl_data_update(urb.buffer, 0, report.data(), static_cast<gint>(report.size()));
                write<int>(urb.urb, offsetof(usbdevfs_urb, status), 0);
                write<int>(urb.urb, offsetof(usbdevfs_urb, actual_length), static_cast<int>(report.size()));
                if (m_unplug_after_report) m_unplugged = true;
            } else {
                return done(-1, m_unplugged ? ENODEV : EAGAIN);
            }
            UMockdevIoctlData* pointer = resolve(arg, 0, sizeof(void*));
            GError* error = nullptr;
            if (pointer == nullptr || !umockdev_ioctl_data_set_ptr(pointer, 0, urb.urb)) {
                if (error != nullptr) g_error_free(error);
                return done(-1, EFAULT);
            }
            g_object_unref(urb.urb);
            g_object_unref(urb.buffer);
            return done(0, 0);
        }
        default: return done(-1, ENOTTY);
        }
    }

    mutable std::mutex m_mutex;
    bool m_driver_bound;
    bool m_unplugged = false;
    bool m_unplug_after_report = false;
    std::deque<Urb> m_urbs;
    std::deque<Urb> m_discarded;
    std::deque<std::vector<std::uint8_t>> m_reports;
    std::vector<std::string> m_log;
    std::size_t m_submitted = 0;
};

// A testbed with emulated USB devices. Destroyed after the devices that use it.
class Testbed {
public:
    // umockdev_in_mock_environment() is only true once a testbed exists (it finds /sys redirected),
    // and it remembers its first answer.
    Testbed() : m_testbed(umockdev_testbed_new()) {
        if (!umockdev_in_mock_environment())
            FAIL("not under umockdev: run this test through umockdev-wrapper (CTest does)");
    }
    ~Testbed() {
        for (auto* handler : m_handlers)
            g_object_unref(handler);
        g_object_unref(m_testbed);
    }
    Testbed(const Testbed&) = delete;
    Testbed& operator=(const Testbed&) = delete;

    // Adds a USB device with one HID interface and an interrupt IN endpoint 0x81 of `packet` bytes;
    // its node /dev/bus/usb/001/<address> is played by `mock`.
    std::string add(std::uint16_t vendor, std::uint16_t product, int address, std::uint16_t packet, UsbfsMock* mock) {
        // The umockdev record format (what umockdev-record writes), as it also creates the device
        // node: a USB device as the kernel shows it, on bus 1 at `address`.
        char record[1024];
        std::snprintf(record, sizeof record,
                      "P: /devices/pci0000:00/0000:00:14.0/usb1/1-%d\n"
                      "N: bus/usb/001/%03d\n"
                      "E: DEVNAME=/dev/bus/usb/001/%03d\n"
                      "E: DEVTYPE=usb_device\n"
                      "E: SUBSYSTEM=usb\n"
                      "E: BUSNUM=001\n"
                      "E: DEVNUM=%03d\n"
                      "A: idVendor=%04x\\n\n"
                      "A: idProduct=%04x\\n\n"
                      "A: busnum=1\\n\n"
                      "A: devnum=%d\\n\n"
                      "A: speed=12\\n\n"
                      "A: bConfigurationValue=1\\n\n"
                      "A: bNumConfigurations=1\\n\n"
                      "A: dev=189:%d\\n\n",
                      address, address, address, address, vendor, product, address, address - 1);
        GError* error = nullptr;
        const gboolean added = umockdev_testbed_add_from_string(m_testbed, record, &error);
        if (error != nullptr) {
            FAIL_CHECK("cannot add the device: " << error->message);
            g_error_free(error);
        }
        REQUIRE(added);
        std::string path = "/sys/devices/pci0000:00/0000:00:14.0/usb1/1-" + std::to_string(address);
        char node[32];
        std::snprintf(node, sizeof node, "bus/usb/001/%03d", address);
        std::vector<guint8> descriptors{
            // device: USB 2.0, class per interface, EP0 8 bytes, one configuration
            18, 1, 0x00, 0x02, 0, 0, 0, 8, static_cast<guint8>(vendor & 0xff), static_cast<guint8>(vendor >> 8),
            static_cast<guint8>(product & 0xff), static_cast<guint8>(product >> 8), 0x00, 0x01, 1, 2, 0, 1,
            // configuration 1: 34 bytes in all, one interface, bus powered
            9, 2, 34, 0, 1, 1, 0, 0x80, 50,
            // interface 0: HID, one endpoint
            9, 4, 0, 0, 1, 3, 0, 0, 0,
            // HID 1.11, one report descriptor of 217 bytes
            9, 0x21, 0x11, 0x01, 0, 1, 0x22, 217, 0,
            // endpoint 0x81: interrupt IN, every 10 ms
            7, 5, 0x81, 3, static_cast<guint8>(packet & 0xff), static_cast<guint8>(packet >> 8), 10};
        umockdev_testbed_set_attribute_binary(m_testbed, path.c_str(), "descriptors", descriptors.data(),
                                              static_cast<gint>(descriptors.size()));
        if (mock != nullptr) {
            UMockdevIoctlBase* handler = umockdev_ioctl_base_new();
            g_signal_connect(handler, "handle-ioctl", reinterpret_cast<GCallback>(&UsbfsMock::on_ioctl), mock);
            const std::string devnode = std::string("/dev/") + node;
            const gboolean ok = umockdev_testbed_attach_ioctl(m_testbed, devnode.c_str(), handler, &error);
            if (error != nullptr) {
                FAIL_CHECK("cannot attach the ioctl handler: " << error->message);
                g_error_free(error);
            }
            REQUIRE(ok);
            m_handlers.push_back(handler);
        }
        return path;
    }

private:
    UMockdevTestbed* m_testbed;
    std::vector<UMockdevIoctlBase*> m_handlers;
};

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

constexpr double kGrid = 1.0 / spacemouse::kRateHz; // s between two samples
constexpr double kSpeed = 0.5;                      // m/s at full deflection (the default gains)
constexpr double kTurnRate = kPi;                   // rad/s at full deflection

// One read of a device alone, at its next due time: false once it no longer runs.
bool read_once(Device& device, std::vector<DeviceSample>& out) {
    if (device.state() != DeviceState::running) return false;
    std::this_thread::sleep_until(std::max(Clock::now(), std::min(device.next_due(), Clock::now() + kPoll)));
    device.read(out);
    return device.state() == DeviceState::running;
}

// Reads a device alone at its pace for `duration` (at least once).
void read_for(Device& device, std::vector<DeviceSample>& out, Clock::duration duration) {
    const Clock::time_point until = Clock::now() + duration;
    do
        read_once(device, out);
    while (Clock::now() < until && device.state() == DeviceState::running);
}

// The read that took the scripted reports: it ran within [from, to] (seconds since the origin), so
// they move the pose from a time in there; out[index] is the first sample emitted after it.
struct Taken {
    double from = 0.0;
    double to = 0.0;
    std::size_t index = 0;
};

// Reads, one bounded `step` at a time, until the mock has handed out every scripted report (for at
// most 3 s). The mock hands a report out only when libusb reaps, which it does in a read.
template <typename Step>
Taken until_taken(Step step, const std::vector<DeviceSample>& out, const UsbfsMock& mock, Clock::time_point origin) {
    const auto until = Clock::now() + std::chrono::seconds(3);
    while (Clock::now() < until) {
        const Clock::time_point before = Clock::now();
        const bool running = step();
        const Clock::time_point after = Clock::now();
        if (mock.reports_left() == 0) return {seconds(before - origin), seconds(after - origin), out.size()};
        if (!running) break;
    }
    FAIL("the scripted reports were not read within 3 s");
    return {};
}

// The samples lie on the fixed grid from the origin: out[i].t is i / kRateHz exactly (no gap), none
// emitted before its time.
void check_grid(const std::vector<DeviceSample>& out, Clock::time_point origin) {
    for (std::size_t i = 0; i < out.size(); ++i) {
        CHECK(out[i].sample.t == static_cast<double>(i) / spacemouse::kRateHz);
        CHECK(seconds(out[i].arrival - origin) >= out[i].sample.t);
        CHECK(out[i].track == 0);
        if (i > 0) CHECK(out[i].sample.t - out[i - 1].sample.t == Approx(kGrid).margin(1e-12));
    }
}

void check_pose(const smd::Sample& s, glm::dvec3 p, glm::dquat q) {
    CHECK(s.p.x == Approx(p.x).margin(1e-12));
    CHECK(s.p.y == Approx(p.y).margin(1e-12));
    CHECK(s.p.z == Approx(p.z).margin(1e-12));
    CHECK(std::abs(glm::dot(s.q, q)) == Approx(1.0).margin(1e-12));
}

// lo <= value <= hi, to rounding.
void check_within(double value, double lo, double hi) {
    CHECK(value >= lo - 1e-12);
    CHECK(value <= hi + 1e-12);
}

// The angle of a rotation (precise also when small).
double angle_of(const glm::dquat& q) { return 2.0 * std::atan2(glm::length(glm::dvec3(q.x, q.y, q.z)), std::abs(q.w)); }

// From out[from] to out[to - 1] the pose moves at constant world velocities, v m/s and ω rad/s:
// each step is exactly what its time difference implies.
void check_steady(const std::vector<DeviceSample>& out, std::size_t from, std::size_t to, glm::dvec3 v,
                  glm::dvec3 omega) {
    REQUIRE(from <= to);
    REQUIRE(to <= out.size());
    const double rate = glm::length(omega);
    for (std::size_t i = from + 1; i < to; ++i) {
        const smd::Sample& a = out[i - 1].sample;
        const smd::Sample& b = out[i].sample;
        const double dt = b.t - a.t;
        const glm::dquat step = rate > 0.0 ? glm::angleAxis(rate * dt, omega / rate) : glm::dquat(1, 0, 0, 0);
        check_pose(b, a.p + v * dt, step * a.q);
    }
}

} // namespace

TEST_CASE("spacemouse: a SpaceNavigator, translation and rotation in reports 1 and 2", "[usb]") {
    Testbed bed;
    UsbfsMock mock(true);
    bed.add(0x046d, 0xc31c, 1, 8, nullptr); // a keyboard first: not a SpaceMouse
    bed.add(0x046d, 0xc626, 2, 7, &mock);
    std::vector<DeviceSample> out;
    {
        const auto device = open_device("spacemouse");
        CHECK_THAT(device->describe(), Contains("SpaceNavigator") && Contains("046d:c626"));
        REQUIRE(device->tracks().size() == 1);
        CHECK(device->tracks()[0].id == "spacemouse");
        CHECK(device->nominal_rate_hz() == spacemouse::kRateHz);
        // The kernel's driver was bound: detached politely before claiming.
        CHECK(mock.log() == std::vector<std::string>{"getdriver", "getdriver", "disconnect", "claim"});
        CHECK_FALSE(mock.driver_bound());

        const Clock::time_point origin = Clock::now();
        device->start(origin);
        REQUIRE(device->state() == DeviceState::running);
        CHECK(device->next_due() <= Clock::now());
        const auto step = [&] { return read_once(*device, out); };

        // Untouched: samples from t = 0, all the start pose.
        read_for(*device, out, std::chrono::milliseconds(30));
        REQUIRE(out.size() >= 3);
        const std::size_t untouched = out.size();

        mock.send(hid_report(1, {350, 0, 0})); // full right
        const Taken right = until_taken(step, out, mock, origin);
        read_for(*device, out, std::chrono::milliseconds(40));
        mock.send(hid_report(2, {0, 0, -350})); // twisted as well: about world +Y, pi rad/s
        const Taken twist = until_taken(step, out, mock, origin);
        read_for(*device, out, std::chrono::milliseconds(40));
        mock.send(hid_report(1, {0, 0, 0})); // released: a zero report of each kind
        const Taken stop = until_taken(step, out, mock, origin);
        read_for(*device, out, std::chrono::milliseconds(20));
        mock.send(hid_report(2, {0, 0, 0}));
        const Taken still = until_taken(step, out, mock, origin);
        read_for(*device, out, std::chrono::milliseconds(30));
        CHECK(device->state() == DeviceState::running);

        check_grid(out, origin);
        // Each stretch lasted at least its reading time: three grid times or more.
        REQUIRE(right.index >= untouched);
        REQUIRE(twist.index >= right.index + 3);
        REQUIRE(stop.index >= twist.index + 3);
        REQUIRE(still.index >= stop.index + 1);
        REQUIRE(out.size() >= still.index + 2); // at rest, samples keep coming

        // Until the read that took the push: the start pose.
        for (std::size_t i = 0; i < right.index; ++i)
            check_pose(out[i].sample, {0, 0, 0}, {1, 0, 0, 0});
        // Then right at 0.5 m/s, from that read's time.
        const smd::Sample& moved = out[right.index].sample;
        check_within(moved.p.x, kSpeed * (moved.t - right.to), kSpeed * (moved.t - right.from));
        check_steady(out, right.index, twist.index, {kSpeed, 0, 0}, {0, 0, 0});
        // Twisting too, from the read that took report 2; the translation goes on unbroken.
        CHECK(out[twist.index].sample.p.x == Approx(out[twist.index - 1].sample.p.x + kSpeed * kGrid).margin(1e-12));
        const smd::Sample& twisted = out[twist.index].sample;
        check_within(angle_of(twisted.q), kTurnRate * (twisted.t - twist.to), kTurnRate * (twisted.t - twist.from));
        check_steady(out, twist.index, stop.index, {kSpeed, 0, 0}, {0, kTurnRate, 0});
        // The translation stops at the read that took the zero report 1, the twist at report 2's.
        const double pushed = out[stop.index].sample.p.x;
        check_within(pushed, kSpeed * (stop.from - right.to), kSpeed * (stop.to - right.from));
        check_steady(out, stop.index, still.index, {0, 0, 0}, {0, kTurnRate, 0});
        const double turned = angle_of(out[still.index].sample.q);
        check_within(turned, kTurnRate * (still.from - twist.to), kTurnRate * (still.to - twist.from));
        // At rest the pose holds, sample after sample.
        check_steady(out, still.index, out.size(), {0, 0, 0}, {0, 0, 0});
        check_pose(out.back().sample, {pushed, 0, 0}, glm::angleAxis(turned, glm::dvec3(0, 1, 0)));

        device->stop();
        CHECK(mock.urbs_in_flight() == 0); // the transfer was cancelled and reaped
        const auto log = mock.log();
        REQUIRE(log.size() >= 3);
        CHECK(std::vector<std::string>(log.end() - 3, log.end()) ==
              std::vector<std::string>{"discard", "release", "connect"});
        CHECK(mock.driver_bound()); // given back to the kernel
    }
}

TEST_CASE("spacemouse: a SpaceMouse Wireless, six axes in a 13-byte report 1, through a DeviceSet", "[usb]") {
    Testbed bed;
    UsbfsMock mock(false); // no kernel driver bound: none detached, none attached again
    bed.add(0x256f, 0xc62e, 3, 16, &mock);
    DeviceSet set;
    set.add(open_device("spacemouse:0"));
    Device& device = set[0];
    CHECK_THAT(device.describe(), Contains("SpaceMouse Wireless"));
    const Clock::time_point origin = Clock::now();
    set.start(origin);
    std::vector<DeviceSample> out;
    const auto step = [&] {
        set.wait(out, Clock::now() + std::chrono::milliseconds(50));
        return device.state() == DeviceState::running;
    };
    const auto run_for = [&](Clock::duration duration) {
        const Clock::time_point until = Clock::now() + duration;
        do
            set.wait(out, until);
        while (Clock::now() < until && device.state() == DeviceState::running);
    };
    run_for(std::chrono::milliseconds(20));
    // Toward the user (world +Z) and tilted about device x (world +X), both full deflection.
    mock.send(hid_report(1, {0, 350, 0, 350, 0, 0}));
    const Taken push = until_taken(step, out, mock, origin);
    run_for(std::chrono::milliseconds(40));
    mock.send(hid_report(1, {0, 350, 0, 350, 0, 0})); // still held: the device keeps reporting
    until_taken(step, out, mock, origin);
    run_for(std::chrono::milliseconds(20));
    mock.send(hid_report(3, {1})); // buttons: ignored
    mock.send(hid_report(1, {0, 0, 0, 0, 0, 0}));
    const Taken release = until_taken(step, out, mock, origin);
    run_for(std::chrono::milliseconds(30));
    CHECK(device.state() == DeviceState::running);

    check_grid(out, origin);
    REQUIRE(release.index >= push.index + 5);
    REQUIRE(out.size() >= release.index + 3);
    for (const DeviceSample& s : out)
        CHECK(s.device == 0);
    for (std::size_t i = 0; i < push.index; ++i)
        check_pose(out[i].sample, {0, 0, 0}, {1, 0, 0, 0});
    // Both at once, from the read that took the report, through the second report unbroken.
    const smd::Sample& moved = out[push.index].sample;
    check_within(moved.p.z, kSpeed * (moved.t - push.to), kSpeed * (moved.t - push.from));
    check_within(angle_of(moved.q), kTurnRate * (moved.t - push.to), kTurnRate * (moved.t - push.from));
    check_steady(out, push.index, release.index, {0, 0, kSpeed}, {kTurnRate, 0, 0});
    // Released (the buttons' report changes nothing): still from the read that took the zero report.
    const smd::Sample& last = out[release.index].sample;
    check_within(last.p.z, kSpeed * (release.from - push.to), kSpeed * (release.to - push.from));
    check_within(angle_of(last.q), kTurnRate * (release.from - push.to), kTurnRate * (release.to - push.from));
    check_pose(last, {0, 0, last.p.z}, glm::angleAxis(angle_of(last.q), glm::dvec3(1, 0, 0)));
    check_steady(out, release.index, out.size(), {0, 0, 0}, {0, 0, 0});
    set.stop();
    const auto log = mock.log();
    CHECK(std::find(log.begin(), log.end(), "disconnect") == log.end());
    CHECK(std::find(log.begin(), log.end(), "connect") == log.end());
    CHECK(std::find(log.begin(), log.end(), "claim") != log.end());
    CHECK(std::find(log.begin(), log.end(), "release") != log.end());
}

TEST_CASE("spacemouse: no such SpaceMouse", "[usb]") {
    Testbed bed;
    UsbfsMock mock(true);
    bed.add(0x046d, 0xc31c, 1, 8, nullptr);
    SECTION("none connected") {
        CHECK_THROWS_WITH(open_device("spacemouse"),
                          Contains("spacemouse") && Contains("no 3Dconnexion SpaceMouse found"));
    }
    SECTION("spacemouse:1 with one connected") {
        bed.add(0x256f, 0xc635, 2, 16, &mock);
        CHECK_THROWS_WITH(open_device("spacemouse:1"),
                          Contains("spacemouse:1") && Contains("number 1") && Contains("1 connected"));
        CHECK(mock.log().empty()); // never opened
        const auto list = spacemouse::connected();
        REQUIRE(list.size() == 1);
        CHECK(list[0].product == 0xc635);
        CHECK(list[0].address == 2);
    }
}

TEST_CASE("spacemouse: two connected, spacemouse:1 is the second", "[usb]") {
    Testbed bed;
    UsbfsMock first(false), second(false);
    bed.add(0x046d, 0xc626, 2, 7, &first);
    bed.add(0x256f, 0xc62e, 3, 16, &second);
    const auto list = spacemouse::connected();
    REQUIRE(list.size() == 2);
    const auto index = list[0].product == 0xc62e ? 0 : 1;
    const auto device = open_device("spacemouse:" + std::to_string(index));
    CHECK_THAT(device->describe(), Contains("256f:c62e"));
    CHECK(device->tracks()[0].id == (index == 0 ? "spacemouse" : "spacemouse-1"));
    CHECK(first.log().empty());
    CHECK_FALSE(second.log().empty());
}

TEST_CASE("spacemouse: unplugged mid-take, the device fails and keeps what it read", "[usb]") {
    Testbed bed;
    UsbfsMock mock(true);
    bed.add(0x046d, 0xc626, 2, 7, &mock);
    const auto device = open_device("spacemouse");
    const Clock::time_point origin = Clock::now();
    device->start(origin);
    std::vector<DeviceSample> out;
    const auto step = [&] { return read_once(*device, out); };
    mock.send(hid_report(1, {0, 0, -350})); // lifted: world +Y
    const Taken lift = until_taken(step, out, mock, origin);
    read_for(*device, out, std::chrono::milliseconds(20));
    mock.send(hid_report(1, {0, 0, -350})); // still lifted
    until_taken(step, out, mock, origin);
    read_for(*device, out, std::chrono::milliseconds(10));
    const std::size_t before = out.size();

    SECTION("a transfer in flight completes with -ESHUTDOWN") { mock.unplug(); }
    SECTION("a report arrives, then resubmitting fails with ENODEV") {
        mock.unplug_after_next_report();
        mock.send(hid_report(1, {0, 0, -350}));
    }
    double failing = 0.0; // when the last read began, s since the origin
    const auto until = Clock::now() + std::chrono::seconds(3);
    while (device->state() == DeviceState::running && Clock::now() < until) {
        std::this_thread::sleep_for(kPoll);
        failing = seconds(Clock::now() - origin);
        device->read(out);
    }
    REQUIRE(device->state() == DeviceState::failed);
    CHECK_THAT(device->error(),
               Contains("spacemouse") && Contains("the SpaceMouse was unplugged") && Contains("SpaceNavigator"));
    // Everything up to the failing read was kept: the grid is complete up to its time.
    check_grid(out, origin);
    REQUIRE(out.size() >= before);
    CHECK(out.back().sample.t > failing - kGrid);
    CHECK(out.back().sample.t <= seconds(out.back().arrival - origin));
    // Lifted from the read that took the first report to the end, unbroken.
    const smd::Sample& moved = out[lift.index].sample;
    check_within(moved.p.y, kSpeed * (moved.t - lift.to), kSpeed * (moved.t - lift.from));
    check_steady(out, lift.index, out.size(), {0, kSpeed, 0}, {0, 0, 0});
    device->stop(); // nothing to give back to: no hang, no crash
    CHECK(device->state() == DeviceState::failed);
}

TEST_CASE("spacemouse: recorded until unplugged, the take keeps what was captured", "[usb]") {
    Testbed bed;
    UsbfsMock mock(true);
    bed.add(0x256f, 0xc635, 4, 16, &mock);
    DeviceSet set;
    set.add(open_device("spacemouse"));
    Recorder recorder(RecorderOptions{});
    // The hand on the cap: ten reports 10 ms apart, then the cable is pulled.
    std::thread hand([&mock] {
        for (int i = 0; i < 10; ++i) {
            mock.send(hid_report(1, {350, 0, 0, 0, 0, 0}));
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        const auto until = Clock::now() + std::chrono::seconds(2);
        while (mock.reports_left() > 0 && Clock::now() < until)
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        mock.unplug();
    });
    RecordOptions options;
    options.duration = std::chrono::seconds(5); // bound: the unplug ends it long before
    const RecordOutcome outcome = record(set, recorder, options);
    hand.join();
    CHECK(outcome.end == RecordEnd::device_failed);
    REQUIRE(outcome.device_errors.size() == 1);
    CHECK_THAT(outcome.device_errors[0], Contains("unplugged"));
    const smd::Take take = recorder.finish(set);
    REQUIRE(take.tracks.size() == 1);
    CHECK(take.tracks[0].id == "spacemouse");
    CHECK(take.rate_hz == spacemouse::kRateHz); // measured on the grid, to 1 mHz
    REQUIRE(recorder.stats().size() == 1);
    CHECK(recorder.stats()[0].dropouts == 0);
    CHECK(recorder.stats()[0].out_of_order == 0);
    const auto& samples = take.tracks[0].samples;
    REQUIRE(samples.size() >= 10); // the reports alone took 0.1 s
    CHECK(samples.front().p == glm::dvec3(0.0));
    for (std::size_t i = 0; i < samples.size(); ++i) {
        CHECK(samples[i].t == static_cast<double>(i) / spacemouse::kRateHz);
        CHECK(samples[i].p.y == 0.0);
        CHECK(samples[i].p.z == 0.0);
        if (i > 0) { // to the right, never faster than a full deflection
            const double dx = samples[i].p.x - samples[i - 1].p.x;
            check_within(dx, 0.0, kSpeed * (samples[i].t - samples[i - 1].t));
        }
    }
    CHECK(samples.back().p.x > 0.0);     // moved right
    CHECK(mock.driver_bound() == false); // gone with the device: nothing to give back to
}

#ifdef SMD_RECORD_EXE
// smd-record as a child process: it inherits umockdev's preload and the testbed ($UMOCKDEV_DIR),
// so its usbfs ioctls come to this process's mock. Its standard error goes to `errors`, its standard
// output to `output` (when given). Returns its exit status (-1: killed after 20 s).
int run_smd_record(const std::vector<std::string>& args, const std::string& errors, const std::string& output = {}) {
    std::vector<std::string> all{SMD_RECORD_EXE};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    argv.reserve(all.size() + 1);
    for (std::string& a : all)
        argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    ::posix_spawn_file_actions_init(&actions);
    ::posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, errors.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (!output.empty())
        ::posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, output.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    pid_t pid = 0;
    const int spawned = ::posix_spawn(&pid, SMD_RECORD_EXE, &actions, nullptr, argv.data(), environ);
    ::posix_spawn_file_actions_destroy(&actions);
    REQUIRE(spawned == 0);
    const auto until = Clock::now() + std::chrono::seconds(20);
    int status = 0;
    while (::waitpid(pid, &status, WNOHANG) == 0) {
        if (Clock::now() > until) {
            ::kill(pid, SIGKILL);
            ::waitpid(pid, &status, 0);
            return -1;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST_CASE("spacemouse: smd-record --list-devices names the connected ones by their spec", "[usb][tool]") {
    Testbed bed;
    UsbfsMock first(false), second(false);
    bed.add(0x046d, 0xc626, 2, 7, &first);
    bed.add(0x256f, 0xc62e, 3, 16, &second);
    const std::string dir = smd::test::scratch_dir("spacemouse-list");
    REQUIRE(run_smd_record({"--list-devices"}, dir + "/stderr.txt", dir + "/stdout.txt") == 0);
    const std::string out = smd::test::slurp(dir + "/stdout.txt");
    CHECK_THAT(out, Contains("connected: 2 SpaceMouse device(s)"));
    const auto list = spacemouse::connected();
    REQUIRE(list.size() == 2);
    for (std::size_t i = 0; i < list.size(); ++i) {
        char ids[16];
        std::snprintf(ids, sizeof ids, "%04x:%04x", list[i].vendor, list[i].product);
        CHECK_THAT(out, Contains("spacemouse:" + std::to_string(i) + "\t" + list[i].name + " (" + ids));
    }
    CHECK(first.log().empty()); // listing opens nothing
    CHECK(second.log().empty());
}

TEST_CASE("spacemouse: smd-record --device spacemouse keeps a take, and gives the device back", "[usb][tool]") {
    Testbed bed;
    UsbfsMock mock(true);
    bed.add(0x046d, 0xc626, 2, 7, &mock);
    const std::string dir = smd::test::scratch_dir("spacemouse-record");
    const std::string take_path = dir + "/take.smd.json";
    bool pull = false;
    int expected_exit = 0;
    SECTION("to the end of --duration") {}
    SECTION("unplugged before the end") {
        pull = true;
        expected_exit = 1;
    }
    // The hand on the cap, once smd-record reads (its transfer submitted): pushed right, reported every
    // 10 ms for 0.3 s, then released, or unplugged.
    double held_s = 0.0; // from the first report sent to the release sent, as the hand measures it
    std::thread hand([&mock, pull, &held_s] {
        const auto until = Clock::now() + std::chrono::seconds(5);
        while (mock.urbs_in_flight() == 0 && Clock::now() < until)
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        const Clock::time_point first = Clock::now();
        for (int i = 0; i < 30; ++i) {
            mock.send(hid_report(1, {350, 0, 0}));
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        held_s = seconds(Clock::now() - first);
        if (pull)
            mock.unplug();
        else
            mock.send(hid_report(1, {0, 0, 0}));
    });
    const std::string errors = dir + "/stderr.txt";
    const int exit_status =
        run_smd_record({"--device", "spacemouse", "--duration", "1", "-q", "-o", take_path}, errors);
    hand.join();
    CHECK(exit_status == expected_exit);
    if (pull)
        CHECK_THAT(smd::test::slurp(errors), Contains("the SpaceMouse was unplugged"));
    else
        CHECK(smd::test::slurp(errors).empty());
    const smd::Take take = smd::read_take(take_path);
    REQUIRE(take.tracks.size() == 1);
    CHECK(take.tracks[0].id == "spacemouse");
    CHECK_THAT(take.device, Contains("SpaceNavigator"));
    CHECK(take.rate_hz == spacemouse::kRateHz); // measured on the grid, to 1 mHz
    const auto& samples = take.tracks[0].samples;
    REQUIRE(samples.size() >= 25); // 0.3 s of reports at least
    // On the grid from t = 0, no gaps; to the end of --duration when not unplugged.
    for (std::size_t i = 0; i < samples.size(); ++i) {
        CHECK(samples[i].t == static_cast<double>(i) / spacemouse::kRateHz);
        CHECK(samples[i].p.y == 0.0);
        CHECK(samples[i].p.z == 0.0);
    }
    if (!pull) CHECK(samples.back().t >= 0.95);
    // At rest until the read that took the first report, then right at exactly 0.5 m/s, then (released)
    // still to the end.
    std::size_t moving = 0;
    while (moving < samples.size() && samples[moving].p.x == 0.0)
        ++moving;
    REQUIRE(moving > 0);
    REQUIRE(moving < samples.size());
    CHECK(samples[moving].p.x <= kSpeed * kGrid + 1e-12);
    std::size_t released = samples.size();
    for (std::size_t i = moving + 1; i < samples.size() && released == samples.size(); ++i)
        if (std::abs(samples[i].p.x - samples[i - 1].p.x - kSpeed * kGrid) > 1e-12) released = i;
    if (pull) {
        CHECK(released == samples.size()); // moving until the device went
    } else {
        REQUIRE(released < samples.size());
        check_within(samples[released].p.x - samples[released - 1].p.x, 0.0, kSpeed * kGrid);
        for (std::size_t i = released + 1; i < samples.size(); ++i)
            CHECK(samples[i].p.x == samples[i - 1].p.x);
        // Pushed for as long as the hand held it, to within a grid period and a poll (the reports
        // take effect at the reads that saw them, 2 ms apart; the first shows at the next grid time).
        const double slack = kGrid + seconds(kPoll);
        check_within(samples.back().p.x, kSpeed * (held_s - slack), kSpeed * (held_s + slack));
    }
    const auto log = mock.log();
    CHECK(std::find(log.begin(), log.end(), "disconnect") != log.end());
    if (!pull) CHECK(log.back() == "connect"); // the kernel's driver attached again at the end
    CHECK(mock.driver_bound() == !pull);
}
#endif
