#include "react/canopen/pdo.hpp"

#include "bytes.hpp"

namespace react::canopen {
namespace {

can::CanFrame pdo_frame(std::uint32_t id, std::uint16_t word, std::int32_t value) {
  can::CanFrame frame = detail::frame_of(id, kPdo1Dlc);
  detail::put_u16(frame, 0, word);
  detail::put_u32(frame, 2, static_cast<std::uint32_t>(value));
  return frame;
}

}  // namespace

std::string_view to_string(DriveKind kind) {
  switch (kind) {
    case DriveKind::kTraction:
      return "traction";
    case DriveKind::kSteering:
      return "steering";
  }
  return "unknown";
}

std::int8_t mode_of_operation(DriveKind kind) {
  return kind == DriveKind::kTraction ? od::kModeProfileVelocity : od::kModeProfilePosition;
}

PdoMapping pdo_mapping(DriveKind kind) {
  const bool traction = kind == DriveKind::kTraction;
  PdoMapping mapping;
  mapping.rpdo1[0] = od::mapping_entry(od::kControlword, 16);
  mapping.rpdo1[1] = od::mapping_entry(traction ? od::kTargetVelocity : od::kTargetPosition, 32);
  mapping.tpdo1[0] = od::mapping_entry(od::kStatusword, 16);
  mapping.tpdo1[1] = od::mapping_entry(traction ? od::kVelocityActual : od::kPositionActual, 32);
  return mapping;
}

Result<can::CanFrame> encode(const Rpdo1& pdo) {
  if (auto ok = detail::check_encode_node(pdo.node, "RPDO1"); !ok) return ok.error();
  return pdo_frame(kRpdo1Base + pdo.node, pdo.controlword, pdo.target);
}

Result<can::CanFrame> encode(const Tpdo1& pdo) {
  if (auto ok = detail::check_encode_node(pdo.node, "TPDO1"); !ok) return ok.error();
  return pdo_frame(kTpdo1Base + pdo.node, pdo.statusword, pdo.actual);
}

Result<Rpdo1> decode_rpdo1(const can::CanFrame& frame) {
  auto node = detail::check_node_frame(frame, kRpdo1Base, kPdo1Dlc, "RPDO1");
  if (!node) return node.error();
  Rpdo1 pdo;
  pdo.node = *node;
  pdo.controlword = detail::get_u16(frame, 0);
  pdo.target = static_cast<std::int32_t>(detail::get_u32(frame, 2));
  return pdo;
}

Result<Tpdo1> decode_tpdo1(const can::CanFrame& frame) {
  auto node = detail::check_node_frame(frame, kTpdo1Base, kPdo1Dlc, "TPDO1");
  if (!node) return node.error();
  Tpdo1 pdo;
  pdo.node = *node;
  pdo.statusword = detail::get_u16(frame, 0);
  pdo.actual = static_cast<std::int32_t>(detail::get_u32(frame, 2));
  return pdo;
}

}  // namespace react::canopen
