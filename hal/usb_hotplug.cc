#include "hal/usb_hotplug.h"

#include <libusb.h>

#include <algorithm>

namespace vt::hal {
namespace {

const UsbId* Known(uint16_t vendor, uint16_t product) {
  for (const UsbId& id : kDepthSensorIds) {
    if (id.vendor == vendor && id.product == product) return &id;
  }
  return nullptr;
}

}  // namespace

struct UsbHotplugWatch::Impl {
  libusb_context* context = nullptr;
  std::vector<libusb_hotplug_callback_handle> handles;
  std::vector<UsbEvent> pending;
  std::vector<UsbId> present;

  ~Impl() {
    for (auto handle : handles) libusb_hotplug_deregister_callback(context, handle);
    if (context != nullptr) libusb_exit(context);
  }

  static int LIBUSB_CALL OnHotplug(libusb_context*, libusb_device* device,
                                   libusb_hotplug_event event, void* user) {
    auto* self = static_cast<Impl*>(user);
    libusb_device_descriptor descriptor{};
    if (libusb_get_device_descriptor(device, &descriptor) != 0) return 0;
    const UsbId* id = Known(descriptor.idVendor, descriptor.idProduct);
    if (id == nullptr) return 0;
    const bool arrived = event == LIBUSB_HOTPLUG_EVENT_DEVICE_ARRIVED;
    self->pending.push_back({arrived, *id});
    if (arrived) {
      self->present.push_back(*id);
    } else {
      auto it = std::find_if(self->present.begin(), self->present.end(), [id](const UsbId& p) {
        return p.vendor == id->vendor && p.product == id->product;
      });
      if (it != self->present.end()) self->present.erase(it);
    }
    return 0;  // Stay registered.
  }
};

UsbHotplugWatch::UsbHotplugWatch(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
UsbHotplugWatch::~UsbHotplugWatch() = default;

Result<std::unique_ptr<UsbHotplugWatch>> UsbHotplugWatch::Create() {
  auto impl = std::make_unique<Impl>();
  const int status = libusb_init(&impl->context);
  if (status != 0) {
    impl->context = nullptr;
    return Error{"libusb", 0, std::string("cannot start: ") + libusb_strerror(status)};
  }
  if (libusb_has_capability(LIBUSB_CAP_HAS_HOTPLUG) == 0) {
    return Error{"libusb", 0, "no hotplug support on this system"};
  }
  for (const UsbId& id : kDepthSensorIds) {
    libusb_hotplug_callback_handle handle = 0;
    // ENUMERATE reports the sensors already plugged in as arrivals, so `present` starts right.
    const int rc = libusb_hotplug_register_callback(
        impl->context,
        static_cast<libusb_hotplug_event>(LIBUSB_HOTPLUG_EVENT_DEVICE_ARRIVED |
                                          LIBUSB_HOTPLUG_EVENT_DEVICE_LEFT),
        LIBUSB_HOTPLUG_ENUMERATE, id.vendor, id.product, LIBUSB_HOTPLUG_MATCH_ANY, &Impl::OnHotplug,
        impl.get(), &handle);
    if (rc != LIBUSB_SUCCESS) {
      return Error{"libusb", 0,
                   std::string("cannot watch ") + id.name + ": " + libusb_strerror(rc)};
    }
    impl->handles.push_back(handle);
  }
  return std::unique_ptr<UsbHotplugWatch>(new UsbHotplugWatch(std::move(impl)));
}

std::vector<UsbEvent> UsbHotplugWatch::Poll() {
  timeval zero{0, 0};
  libusb_handle_events_timeout_completed(impl_->context, &zero, nullptr);
  std::vector<UsbEvent> out;
  out.swap(impl_->pending);
  return out;
}

const std::vector<UsbId>& UsbHotplugWatch::present() const { return impl_->present; }

std::string UsbHotplugWatch::Describe() const {
  if (impl_->present.empty()) return "no depth sensor on USB";
  const UsbId& id = impl_->present.front();
  return std::string(id.name) + (id.openni2_driver ? " on USB" : " found: unsupported");
}

}  // namespace vt::hal
