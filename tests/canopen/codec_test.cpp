// CiA 301 codecs: every frame the driver and the virtual drive use, byte for byte, both ways,
// and the frames they must refuse (wrong DLC, unknown identifiers, malformed SDO).

#include <gtest/gtest.h>

#include "react/canopen/emcy.hpp"
#include "react/canopen/nmt.hpp"
#include "react/canopen/objects.hpp"
#include "react/canopen/pdo.hpp"
#include "react/canopen/protocol.hpp"
#include "react/canopen/sdo.hpp"

namespace react::canopen {
namespace {

can::CanFrame frame(std::uint32_t id, std::initializer_list<std::uint8_t> data) {
  return can::make_frame(id, data).value();
}

// The error text of a failed decode, or a marker if it succeeded.
template <class R>
std::string error_of(const R& result) {
  return result.ok() ? std::string("(decoded)") : result.error().message;
}

TEST(Protocol, ClassifiesThePredefinedConnectionSet) {
  const auto is = [](std::uint32_t id, Service service, NodeId node) {
    auto cob = classify(frame(id, {}));
    return cob.ok() && cob->service == service && cob->node == node;
  };
  EXPECT_TRUE(is(0x000, Service::kNmt, 0));
  EXPECT_TRUE(is(0x080, Service::kSync, 0));
  EXPECT_TRUE(is(0x081, Service::kEmcy, 1));
  EXPECT_TRUE(is(0x0FF, Service::kEmcy, 127));
  EXPECT_TRUE(is(0x182, Service::kTpdo1, 2));
  EXPECT_TRUE(is(0x201, Service::kRpdo1, 1));
  EXPECT_TRUE(is(0x5FF, Service::kSdoResponse, 127));
  EXPECT_TRUE(is(0x601, Service::kSdoRequest, 1));
  EXPECT_TRUE(is(0x77F, Service::kHeartbeat, 127));
  for (const Service service : {Service::kEmcy, Service::kTpdo1, Service::kRpdo1,
                                Service::kSdoResponse, Service::kSdoRequest, Service::kHeartbeat}) {
    EXPECT_TRUE(is(cob_id(service, 42), service, 42)) << to_string(service);
  }
  EXPECT_EQ(cob_id(Service::kNmt, 5), 0x000U);
  EXPECT_EQ(cob_id(Service::kSync, 5), 0x080U);
}

TEST(Protocol, RefusesUnknownIdentifiers) {
  // TPDO2 (0x280 + node), RPDO2..4, LSS (0x7E4/0x7E5), node id 0 of a per-node service.
  for (const std::uint32_t id :
       {0x281U, 0x301U, 0x381U, 0x401U, 0x481U, 0x501U, 0x7E5U, 0x700U, 0x600U, 0x180U, 0x200U}) {
    auto cob = classify(frame(id, {}));
    ASSERT_FALSE(cob.ok()) << std::hex << id;
    EXPECT_NE(cob.error().message.find("unknown identifier"), std::string::npos)
        << cob.error().message;
  }
  EXPECT_EQ(error_of(classify(frame(0x281, {1, 2}))),
            "frame 281#0102: unknown identifier: not NMT, SYNC, EMCY, TPDO1, RPDO1, SDO or "
            "heartbeat of the predefined connection set");
  EXPECT_EQ(error_of(classify(frame(0x700, {0}))),
            "frame 700#00: unknown identifier: node id 0 is not a node");
  EXPECT_EQ(error_of(classify(can::make_frame(0x701, {0x05}, can::IdFormat::kExtended).value())),
            "frame 00000701#05: extended identifier: CANopen (CiA 301) uses 11-bit identifiers");
  EXPECT_EQ(error_of(classify(can::make_remote_frame(0x701, 1).value())),
            "frame 701#R1: remote frame: not used by this CANopen subset");
}

TEST(Nmt, EncodesEveryCommand) {
  const std::pair<NmtCommand, std::uint8_t> commands[] = {
      {NmtCommand::kStart, 0x01},
      {NmtCommand::kStop, 0x02},
      {NmtCommand::kEnterPreOperational, 0x80},
      {NmtCommand::kResetNode, 0x81},
      {NmtCommand::kResetCommunication, 0x82},
  };
  for (const auto& [command, code] : commands) {
    NmtMessage message;
    message.command = command;
    message.node = 5;
    const can::CanFrame encoded = encode(message).value();
    EXPECT_EQ(encoded, frame(0x000, {code, 5})) << to_string(command);
    EXPECT_EQ(decode_nmt(encoded).value(), message);
  }
  NmtMessage all;
  all.command = NmtCommand::kResetNode;
  all.node = 0;
  EXPECT_EQ(encode(all).value(), frame(0x000, {0x81, 0x00}));
  EXPECT_TRUE(addresses(all, 7));
  NmtMessage one;
  one.node = 3;
  EXPECT_TRUE(addresses(one, 3));
  EXPECT_FALSE(addresses(one, 4));
}

TEST(Nmt, RefusesMalformedFrames) {
  EXPECT_EQ(error_of(decode_nmt(frame(0x000, {0x01}))), "frame 000#01: NMT must have DLC 2, got 1");
  EXPECT_EQ(error_of(decode_nmt(frame(0x000, {0x01, 0x02, 0x03}))),
            "frame 000#010203: NMT must have DLC 2, got 3");
  EXPECT_EQ(error_of(decode_nmt(frame(0x000, {0x03, 0x01}))),
            "frame 000#0301: unknown NMT command specifier 0x03");
  EXPECT_EQ(error_of(decode_nmt(frame(0x000, {0x01, 0x80}))),
            "frame 000#0180: NMT node id 128 outside 0..127");
  EXPECT_EQ(error_of(decode_nmt(frame(0x001, {0x01, 0x01}))),
            "frame 001#0101: not an NMT frame (identifier 0x000, standard data frame)");
  NmtMessage bad;
  bad.node = 200;
  EXPECT_FALSE(encode(bad).ok());
}

TEST(Heartbeat, EncodesEveryState) {
  const std::pair<NmtState, std::uint8_t> states[] = {
      {NmtState::kBootUp, 0x00},
      {NmtState::kStopped, 0x04},
      {NmtState::kOperational, 0x05},
      {NmtState::kPreOperational, 0x7F},
  };
  for (const auto& [state, code] : states) {
    Heartbeat heartbeat;
    heartbeat.node = 0x7F;
    heartbeat.state = state;
    const can::CanFrame encoded = encode(heartbeat).value();
    EXPECT_EQ(encoded, frame(0x77F, {code})) << to_string(state);
    EXPECT_EQ(decode_heartbeat(encoded).value(), heartbeat);
  }
}

TEST(Heartbeat, RefusesMalformedFrames) {
  EXPECT_EQ(error_of(decode_heartbeat(frame(0x701, {}))),
            "frame 701#: heartbeat must have DLC 1, got 0");
  EXPECT_EQ(error_of(decode_heartbeat(frame(0x701, {0x05, 0x00}))),
            "frame 701#0500: heartbeat must have DLC 1, got 2");
  EXPECT_EQ(error_of(decode_heartbeat(frame(0x701, {0x85}))),
            "frame 701#85: unknown NMT state 0x85 in heartbeat (0x00, 0x04, 0x05 or 0x7F)");
  EXPECT_EQ(error_of(decode_heartbeat(frame(0x701, {0x01}))),
            "frame 701#01: unknown NMT state 0x01 in heartbeat (0x00, 0x04, 0x05 or 0x7F)");
  EXPECT_EQ(error_of(decode_heartbeat(frame(0x601, {0x05}))),
            "frame 601#05: heartbeat needs an identifier in 0x701..0x77F (standard data frame)");
  EXPECT_EQ(error_of(decode_heartbeat(frame(0x700, {0x05}))),
            "frame 700#05: heartbeat needs an identifier in 0x701..0x77F (standard data frame)");
  Heartbeat bad;
  bad.node = 0;
  EXPECT_EQ(error_of(encode(bad)), "heartbeat: node id 0 outside 1..127");
}

TEST(Sync, WithAndWithoutCounter) {
  EXPECT_EQ(encode(Sync{}).value(), frame(0x080, {}));
  Sync counted;
  counted.counter = 240;
  EXPECT_EQ(encode(counted).value(), frame(0x080, {240}));
  EXPECT_EQ(decode_sync(frame(0x080, {7})).value().counter, 7);
  EXPECT_FALSE(decode_sync(frame(0x080, {})).value().counter.has_value());
  EXPECT_EQ(error_of(decode_sync(frame(0x080, {0}))),
            "frame 080#00: SYNC counter 0 outside 1..240");
  EXPECT_EQ(error_of(decode_sync(frame(0x080, {1, 2}))),
            "frame 080#0102: SYNC must have DLC 0 or 1, got 2");
  counted.counter = 241;
  EXPECT_FALSE(encode(counted).ok());
}

TEST(Emcy, EncodesCodeRegisterAndVendorBytes) {
  Emergency emergency;
  emergency.node = 1;
  emergency.error_code = kEmcyOverCurrent;
  emergency.error_register = 0x03;
  emergency.vendor = {0xA1, 0xA2, 0xA3, 0xA4, 0xA5};
  const can::CanFrame encoded = encode(emergency).value();
  EXPECT_EQ(encoded, frame(0x081, {0x10, 0x23, 0x03, 0xA1, 0xA2, 0xA3, 0xA4, 0xA5}));
  EXPECT_EQ(decode_emergency(encoded).value(), emergency);
  EXPECT_EQ(describe(emergency), "EMCY 0x2310 (continuous over-current), error register 0x03");
  // Error reset.
  Emergency reset;
  reset.node = 2;
  EXPECT_EQ(encode(reset).value(), frame(0x082, {0, 0, 0, 0, 0, 0, 0, 0}));
}

TEST(Emcy, RefusesMalformedFramesAndSync) {
  EXPECT_EQ(error_of(decode_emergency(frame(0x081, {0x10, 0x23, 0x03}))),
            "frame 081#102303: EMCY must have DLC 8, got 3");
  // 0x080 is SYNC, not an EMCY of node 0.
  EXPECT_EQ(error_of(decode_emergency(frame(0x080, {0, 0, 0, 0, 0, 0, 0, 0}))),
            "frame 080#0000000000000000: EMCY needs an identifier in 0x081..0x0FF (standard data "
            "frame)");
}

TEST(Emcy, DescribesCodesAndTheirRegisterBits) {
  EXPECT_EQ(describe_emcy_code(kEmcyHeartbeat), "life guard error or heartbeat error");
  EXPECT_EQ(describe_emcy_code(0x0000), "error reset or no error");
  EXPECT_EQ(describe_emcy_code(0x2399), "current, device output side (class 0x2300)");
  EXPECT_EQ(describe_emcy_code(0xFF42), "device specific (class 0xFF00)");
  EXPECT_EQ(error_register_for(kEmcyOverCurrent), kErrorRegisterGeneric | kErrorRegisterCurrent);
  EXPECT_EQ(error_register_for(kEmcyDcLinkOverVoltage),
            kErrorRegisterGeneric | kErrorRegisterVoltage);
  EXPECT_EQ(error_register_for(kEmcyDriveTemperature),
            kErrorRegisterGeneric | kErrorRegisterTemperature);
  EXPECT_EQ(error_register_for(kEmcyHeartbeat),
            kErrorRegisterGeneric | kErrorRegisterCommunication);
  EXPECT_EQ(error_register_for(kEmcyFollowingError), kErrorRegisterGeneric | kErrorRegisterProfile);
  EXPECT_EQ(error_register_for(kEmcyNoError), 0);
}

TEST(Pdo, Rpdo1CarriesControlwordAndTarget) {
  Rpdo1 velocity;
  velocity.node = 1;
  velocity.controlword = 0x000F;
  velocity.target = 166667;  // 0x00028B0B
  const can::CanFrame encoded = encode(velocity).value();
  EXPECT_EQ(encoded, frame(0x201, {0x0F, 0x00, 0x0B, 0x8B, 0x02, 0x00}));
  EXPECT_EQ(decode_rpdo1(encoded).value(), velocity);
  Rpdo1 position;
  position.node = 2;
  position.controlword = 0x003F;
  position.target = -3000;  // 0xFFFFF448
  EXPECT_EQ(encode(position).value(), frame(0x202, {0x3F, 0x00, 0x48, 0xF4, 0xFF, 0xFF}));
  EXPECT_EQ(decode_rpdo1(encode(position).value()).value().target, -3000);
}

TEST(Pdo, Tpdo1CarriesStatuswordAndActual) {
  Tpdo1 pdo;
  pdo.node = 2;
  pdo.statusword = 0x1637;
  pdo.actual = -1;
  const can::CanFrame encoded = encode(pdo).value();
  EXPECT_EQ(encoded, frame(0x182, {0x37, 0x16, 0xFF, 0xFF, 0xFF, 0xFF}));
  EXPECT_EQ(decode_tpdo1(encoded).value(), pdo);
}

TEST(Pdo, RefusesWrongLengthAndIdentifier) {
  EXPECT_EQ(error_of(decode_tpdo1(frame(0x181, {0x37, 0x02, 0, 0}))),
            "frame 181#37020000: TPDO1 must have DLC 6, got 4");
  EXPECT_EQ(error_of(decode_tpdo1(frame(0x181, {0x37, 0x02, 0, 0, 0, 0, 0}))),
            "frame 181#37020000000000: TPDO1 must have DLC 6, got 7");
  EXPECT_EQ(error_of(decode_rpdo1(frame(0x201, {}))), "frame 201#: RPDO1 must have DLC 6, got 0");
  EXPECT_EQ(
      error_of(decode_rpdo1(frame(0x181, {0, 0, 0, 0, 0, 0}))),
      "frame 181#000000000000: RPDO1 needs an identifier in 0x201..0x27F (standard data frame)");
  EXPECT_EQ(
      error_of(decode_tpdo1(frame(0x281, {0, 0, 0, 0, 0, 0}))),
      "frame 281#000000000000: TPDO1 needs an identifier in 0x181..0x1FF (standard data frame)");
}

TEST(Pdo, MappingOfEachDriveKind) {
  const PdoMapping traction = pdo_mapping(DriveKind::kTraction);
  EXPECT_EQ(traction.rpdo1[0], 0x60400010U);
  EXPECT_EQ(traction.rpdo1[1], 0x60FF0020U);
  EXPECT_EQ(traction.tpdo1[0], 0x60410010U);
  EXPECT_EQ(traction.tpdo1[1], 0x606C0020U);
  const PdoMapping steering = pdo_mapping(DriveKind::kSteering);
  EXPECT_EQ(steering.rpdo1[1], 0x607A0020U);
  EXPECT_EQ(steering.tpdo1[1], 0x60640020U);
  EXPECT_EQ(mode_of_operation(DriveKind::kTraction), 3);
  EXPECT_EQ(mode_of_operation(DriveKind::kSteering), 1);
}

// --- SDO ---------------------------------------------------------------------------------------

TEST(SdoData, LittleEndianValuesAndSignExtension) {
  EXPECT_EQ(SdoData::u16(0x1234).bytes[0], 0x34);
  EXPECT_EQ(SdoData::u16(0x1234).bytes[1], 0x12);
  EXPECT_EQ(SdoData::u32(0xDEADBEEF).as_unsigned(), 0xDEADBEEFU);
  EXPECT_EQ(SdoData::i8(-3).as_signed(), -3);
  EXPECT_EQ(SdoData::i8(-3).as_unsigned(), 0xFDU);
  EXPECT_EQ(SdoData::i16(-2).as_signed(), -2);
  EXPECT_EQ(SdoData::i32(-70000).as_signed(), -70000);
  EXPECT_EQ(SdoData::u8(0x7F).as_signed(), 127);
}

TEST(Sdo, ExpeditedDownloadOfEverySize) {
  const ObjectAddress mode{0x6060, 0x00};
  // ccs 1, n = 4 - size, e = 1, s = 1: 0x2F (1 byte), 0x2B (2), 0x27 (3), 0x23 (4).
  EXPECT_EQ(encode(SdoRequest::download(1, mode, SdoData::i8(3))).value(),
            frame(0x601, {0x2F, 0x60, 0x60, 0x00, 0x03, 0, 0, 0}));
  EXPECT_EQ(encode(SdoRequest::download(1, od::kProducerHeartbeatTime, SdoData::u16(20))).value(),
            frame(0x601, {0x2B, 0x17, 0x10, 0x00, 0x14, 0x00, 0, 0}));
  SdoData three = SdoData::u32(0x00ABCDEF);
  three.size = 3;
  EXPECT_EQ(encode(SdoRequest::download(1, ObjectAddress{0x2000, 1}, three)).value(),
            frame(0x601, {0x27, 0x00, 0x20, 0x01, 0xEF, 0xCD, 0xAB, 0}));
  const SdoRequest consumer =
      SdoRequest::download(2, od::kConsumerHeartbeat1, SdoData::u32(0x007F003C));
  const can::CanFrame encoded = encode(consumer).value();
  EXPECT_EQ(encoded, frame(0x602, {0x23, 0x16, 0x10, 0x01, 0x3C, 0x00, 0x7F, 0x00}));
  EXPECT_EQ(decode_sdo_request(encoded).value(), consumer);
}

TEST(Sdo, UploadRequestAndExpeditedResponses) {
  EXPECT_EQ(encode(SdoRequest::upload(1, od::kModesOfOperationDisplay)).value(),
            frame(0x601, {0x40, 0x61, 0x60, 0x00, 0, 0, 0, 0}));
  // scs 2: 0x4F (1 byte), 0x4B (2), 0x47 (3), 0x43 (4).
  EXPECT_EQ(encode(SdoResponse::uploaded(1, od::kModesOfOperationDisplay, SdoData::i8(3))).value(),
            frame(0x581, {0x4F, 0x61, 0x60, 0x00, 0x03, 0, 0, 0}));
  EXPECT_EQ(encode(SdoResponse::uploaded(1, od::kStatusword, SdoData::u16(0x0237))).value(),
            frame(0x581, {0x4B, 0x41, 0x60, 0x00, 0x37, 0x02, 0, 0}));
  const SdoResponse device =
      SdoResponse::uploaded(1, od::kDeviceType, SdoData::u32(od::kDeviceTypeServo402));
  EXPECT_EQ(encode(device).value(), frame(0x581, {0x43, 0x00, 0x10, 0x00, 0x92, 0x01, 0x02, 0x00}));
  EXPECT_EQ(decode_sdo_response(encode(device).value()).value(), device);
  // Expedited without a size (s = 0): four bytes, size not indicated.
  auto unsized = decode_sdo_response(frame(0x581, {0x42, 0x00, 0x10, 0x00, 1, 2, 3, 4}));
  ASSERT_TRUE(unsized.ok()) << unsized.error().message;
  EXPECT_FALSE(unsized->size_indicated);
  EXPECT_EQ(unsized->data.size, 4);
  EXPECT_EQ(unsized->data.as_unsigned(), 0x04030201U);
}

TEST(Sdo, DownloadResponseAndAborts) {
  EXPECT_EQ(encode(SdoResponse::downloaded(1, od::kModesOfOperation)).value(),
            frame(0x581, {0x60, 0x60, 0x60, 0x00, 0, 0, 0, 0}));
  // Abort codes travel little-endian in bytes 4..7.
  const std::pair<std::uint32_t, const char*> aborts[] = {
      {kAbortNoObject, "object does not exist in the object dictionary"},
      {kAbortTimeout, "SDO protocol timed out"},
      {kAbortNoSubindex, "sub-index does not exist"},
      {kAbortLengthMismatch,
       "data type does not match, length of service parameter does not match"},
  };
  for (const auto& [code, text] : aborts) {
    const SdoResponse abort = SdoResponse::abort(1, ObjectAddress{0x2000, 0x05}, code);
    const can::CanFrame encoded = encode(abort).value();
    EXPECT_EQ(encoded.data[0], 0x80);
    EXPECT_EQ(encoded.data[4], code & 0xFF);
    EXPECT_EQ(encoded.data[7], code >> 24);
    EXPECT_EQ(decode_sdo_response(encoded).value(), abort);
    EXPECT_EQ(describe_abort(code), text);
  }
  EXPECT_EQ(encode(SdoResponse::abort(1, ObjectAddress{0x6060, 0}, kAbortNoObject)).value(),
            frame(0x581, {0x80, 0x60, 0x60, 0x00, 0x00, 0x00, 0x02, 0x06}));
  EXPECT_EQ(abort_text(0x06090011), "0x06090011 (sub-index does not exist)");
  EXPECT_EQ(abort_text(0x12345678), "0x12345678 (unknown abort code)");
  const SdoRequest client_abort = SdoRequest::abort(3, od::kStatusword, kAbortTimeout);
  EXPECT_EQ(encode(client_abort).value(), frame(0x603, {0x80, 0x41, 0x60, 0x00, 0, 0, 0x04, 0x05}));
  EXPECT_EQ(decode_sdo_request(encode(client_abort).value()).value(), client_abort);
}

TEST(Sdo, RefusesMalformedResponses) {
  // Wrong DLC.
  EXPECT_EQ(error_of(decode_sdo_response(frame(0x581, {0x60, 0x60, 0x60, 0x00}))),
            "frame 581#60606000: SDO response must have DLC 8, got 4");
  // Not a response identifier (a request, an unknown id).
  EXPECT_EQ(error_of(decode_sdo_response(frame(0x601, {0x60, 0x60, 0x60, 0, 0, 0, 0, 0}))),
            "frame 601#6060600000000000: SDO response needs an identifier in 0x581..0x5FF "
            "(standard data frame)");
  // Segmented upload response (e = 0).
  EXPECT_EQ(error_of(decode_sdo_response(frame(0x581, {0x41, 0x08, 0x10, 0x00, 20, 0, 0, 0}))),
            "frame 581#4108100014000000: segmented SDO upload response: only expedited transfers "
            "(1..4 bytes) are supported");
  // Reserved bit 4 of an upload response.
  EXPECT_EQ(error_of(decode_sdo_response(frame(0x581, {0x5F, 0x61, 0x60, 0x00, 3, 0, 0, 0}))),
            "frame 581#5F61600003000000: SDO upload response with reserved bit 4 set");
  // A download response with stray bits.
  EXPECT_EQ(error_of(decode_sdo_response(frame(0x581, {0x61, 0x60, 0x60, 0x00, 0, 0, 0, 0}))),
            "frame 581#6160600000000000: SDO download response must have byte 0 0x60, got 0x61");
  EXPECT_EQ(error_of(decode_sdo_response(frame(0x581, {0x81, 0x60, 0x60, 0x00, 0, 0, 2, 6}))),
            "frame 581#8160600000000206: SDO abort must have byte 0 0x80, got 0x81");
  // Segment and block responses, reserved command specifier 7.
  EXPECT_EQ(error_of(decode_sdo_response(frame(0x581, {0x00, 1, 2, 3, 4, 5, 6, 7}))),
            "frame 581#0001020304050607: unsupported SDO server command specifier 0x00 (upload "
            "segment response)");
  EXPECT_EQ(error_of(decode_sdo_response(frame(0x581, {0x20, 0, 0, 0, 0, 0, 0, 0}))),
            "frame 581#2000000000000000: unsupported SDO server command specifier 0x20 (download "
            "segment response)");
  EXPECT_EQ(error_of(decode_sdo_response(frame(0x581, {0xA4, 0x00, 0x20, 0, 0, 0, 0, 0}))),
            "frame 581#A400200000000000: unsupported SDO server command specifier 0xA4 (block "
            "download response)");
  EXPECT_EQ(error_of(decode_sdo_response(frame(0x581, {0xE0, 0, 0, 0, 0, 0, 0, 0}))),
            "frame 581#E000000000000000: unsupported SDO server command specifier 0xE0 "
            "(reserved command specifier 7)");
}

TEST(Sdo, RefusesMalformedRequests) {
  EXPECT_EQ(error_of(decode_sdo_request(frame(0x601, {0x40, 0x00, 0x10}))),
            "frame 601#400010: SDO request must have DLC 8, got 3");
  EXPECT_EQ(error_of(decode_sdo_request(frame(0x601, {0x21, 0x00, 0x20, 0, 10, 0, 0, 0}))),
            "frame 601#210020000A000000: segmented SDO download: only expedited transfers (1..4 "
            "bytes) are supported");
  EXPECT_EQ(error_of(decode_sdo_request(frame(0x601, {0x41, 0x00, 0x10, 0, 0, 0, 0, 0}))),
            "frame 601#4100100000000000: SDO initiate upload with reserved bits set in 0x41");
  EXPECT_EQ(error_of(decode_sdo_request(frame(0x601, {0x60, 0x00, 0x10, 0, 0, 0, 0, 0}))),
            "frame 601#6000100000000000: unsupported SDO client command specifier 0x60 (upload "
            "segment): only expedited transfers are supported");
  // A download with s = 0 (size not indicated) is expedited all the same.
  auto unsized = decode_sdo_request(frame(0x601, {0x22, 0x17, 0x10, 0x00, 20, 0, 0, 0}));
  ASSERT_TRUE(unsized.ok());
  EXPECT_FALSE(unsized->size_indicated);
  EXPECT_EQ(unsized->data.size, 4);
}

TEST(Sdo, RefusesUnencodableMessages) {
  SdoData empty;
  EXPECT_EQ(error_of(encode(SdoRequest::download(1, od::kControlword, empty))),
            "SDO download: expedited data must be 1..4 bytes, got 0");
  EXPECT_EQ(error_of(encode(SdoRequest::upload(0, od::kControlword))),
            "SDO request: node id 0 outside 1..127");
  EXPECT_EQ(error_of(encode(SdoResponse::downloaded(128, od::kControlword))),
            "SDO response: node id 128 outside 1..127");
  EXPECT_EQ(to_string(ObjectAddress{0x1016, 1}), "0x1016:01");
}

}  // namespace
}  // namespace react::canopen
