#include "react/canopen/emcy.hpp"

#include "bytes.hpp"

namespace react::canopen {
namespace {

// The classes of CiA 301 Table 21, by the code's high byte (and top nibble).
std::string_view class_name(std::uint16_t code) {
  switch (code >> 8) {
    case 0x00:
      return "error reset or no error";
    case 0x10:
      return "generic error";
    case 0x21:
      return "current, device input side";
    case 0x22:
      return "current inside the device";
    case 0x23:
      return "current, device output side";
    case 0x31:
      return "mains voltage";
    case 0x32:
      return "voltage inside the device";
    case 0x33:
      return "output voltage";
    case 0x41:
      return "ambient temperature";
    case 0x42:
      return "device temperature";
    case 0x43:
      return "drive temperature";
    case 0x44:
      return "motor temperature";
    case 0x50:
      return "device hardware";
    case 0x61:
      return "internal software";
    case 0x62:
      return "user software";
    case 0x63:
      return "data set";
    case 0x73:
      return "sensor";
    case 0x81:
      return "communication";
    case 0x82:
      return "protocol error";
    case 0x84:
      return "velocity/speed controller";
    case 0x86:
      return "positioning controller";
    case 0x90:
      return "external error";
    case 0xF0:
      return "additional functions";
    case 0xFF:
      return "device specific";
    default:
      break;
  }
  switch (code >> 12) {
    case 0x2:
      return "current";
    case 0x3:
      return "voltage";
    case 0x4:
      return "temperature";
    case 0x5:
      return "device hardware";
    case 0x6:
      return "device software";
    case 0x7:
      return "additional modules";
    case 0x8:
      return "monitoring";
    default:
      return "unknown error class";
  }
}

}  // namespace

std::string describe_emcy_code(std::uint16_t code) {
  switch (code) {
    case kEmcyNoError:
      return "error reset or no error";
    case kEmcyGeneric:
      return "generic error";
    case kEmcyOverCurrent:
      return "continuous over-current";
    case kEmcyShortCircuit:
      return "short circuit or earth leakage";
    case kEmcyDcLinkOverVoltage:
      return "DC link over-voltage";
    case kEmcyDcLinkUnderVoltage:
      return "DC link under-voltage";
    case kEmcyDriveTemperature:
      return "excess drive temperature";
    case kEmcyMotorTemperature:
      return "excess motor temperature";
    case kEmcyEncoder:
      return "incremental sensor 1 fault";
    case 0x8110:
      return "CAN overrun (objects lost)";
    case 0x8120:
      return "CAN in error passive mode";
    case kEmcyHeartbeat:
      return "life guard error or heartbeat error";
    case kEmcyBusOffRecovered:
      return "recovered from bus off";
    case 0x8150:
      return "CAN-ID collision";
    case 0x8210:
      return "PDO not processed due to length error";
    case 0x8220:
      return "PDO length exceeded";
    case kEmcyFollowingError:
      return "following error";
    default:
      return std::string(class_name(code)) + " (class " +
             hex(static_cast<std::uint32_t>(code & 0xFF00), 4) + ")";
  }
}

std::uint8_t error_register_for(std::uint16_t code) {
  if (code == kEmcyNoError) return 0;
  std::uint8_t bits = kErrorRegisterGeneric;
  switch (code >> 12) {
    case 0x2:
      bits |= kErrorRegisterCurrent;
      break;
    case 0x3:
      bits |= kErrorRegisterVoltage;
      break;
    case 0x4:
      bits |= kErrorRegisterTemperature;
      break;
    case 0x8:
      if ((code >> 8) == 0x81 || (code >> 8) == 0x82)
        bits |= kErrorRegisterCommunication;
      else
        bits |= kErrorRegisterProfile;
      break;
    case 0xF:
      bits |= kErrorRegisterManufacturer;
      break;
    default:
      break;
  }
  return bits;
}

Result<can::CanFrame> encode(const Emergency& emergency) {
  if (auto ok = detail::check_encode_node(emergency.node, "EMCY"); !ok) return ok.error();
  can::CanFrame frame = detail::frame_of(kEmcyBase + emergency.node, 8);
  detail::put_u16(frame, 0, emergency.error_code);
  frame.data[2] = emergency.error_register;
  for (std::size_t i = 0; i < emergency.vendor.size(); ++i) frame.data[3 + i] = emergency.vendor[i];
  return frame;
}

Result<Emergency> decode_emergency(const can::CanFrame& frame) {
  auto node = detail::check_node_frame(frame, kEmcyBase, 8, "EMCY");
  if (!node) return node.error();
  Emergency emergency;
  emergency.node = *node;
  emergency.error_code = detail::get_u16(frame, 0);
  emergency.error_register = frame.data[2];
  for (std::size_t i = 0; i < emergency.vendor.size(); ++i) emergency.vendor[i] = frame.data[3 + i];
  return emergency;
}

std::string describe(const Emergency& emergency) {
  return "EMCY " + hex(emergency.error_code, 4) + " (" + describe_emcy_code(emergency.error_code) +
         "), error register " + hex(emergency.error_register, 2);
}

}  // namespace react::canopen
