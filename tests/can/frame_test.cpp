// CanFrame validation, construction and notation; filter semantics.

#include "react/can/frame.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "react/can/filter.hpp"

namespace react::can {
namespace {

TEST(CanFrame, MakesStandardAndExtendedDataFrames) {
  auto standard = make_frame(0x123, {0xDE, 0xAD, 0xBE, 0xEF});
  ASSERT_TRUE(standard.ok()) << standard.error().message;
  EXPECT_EQ(standard->id, 0x123U);
  EXPECT_FALSE(standard->extended());
  EXPECT_FALSE(standard->remote);
  EXPECT_EQ(standard->dlc, 4);
  EXPECT_EQ(std::vector<std::uint8_t>(standard->payload().begin(), standard->payload().end()),
            (std::vector<std::uint8_t>{0xDE, 0xAD, 0xBE, 0xEF}));

  auto extended = make_frame(kMaxExtendedId, {}, IdFormat::kExtended);
  ASSERT_TRUE(extended.ok()) << extended.error().message;
  EXPECT_TRUE(extended->extended());
  EXPECT_EQ(extended->dlc, 0);
  EXPECT_TRUE(make_frame(kMaxStandardId, {1, 2, 3, 4, 5, 6, 7, 8}).ok());
}

TEST(CanFrame, RejectsIdentifiersOutOfRange) {
  auto too_big = make_frame(0x800, {1});
  ASSERT_FALSE(too_big.ok());
  EXPECT_EQ(too_big.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(too_big.error().message.find("0x800"), std::string::npos) << too_big.error().message;
  EXPECT_NE(too_big.error().message.find("standard"), std::string::npos);

  auto too_big_extended = make_frame(0x20000000, {1}, IdFormat::kExtended);
  ASSERT_FALSE(too_big_extended.ok());
  EXPECT_NE(too_big_extended.error().message.find("0x20000000"), std::string::npos);
  // A SocketCAN flag bit in the identifier is not an identifier.
  EXPECT_FALSE(make_frame(0x80000123, {}, IdFormat::kExtended).ok());
}

TEST(CanFrame, RejectsMoreThanEightBytes) {
  const std::vector<std::uint8_t> nine(9, 0xAA);
  auto result = make_frame(0x100, nine);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(result.error().message.find("9 data bytes"), std::string::npos)
      << result.error().message;

  CanFrame frame;
  frame.id = 0x100;
  frame.dlc = 9;
  auto valid = validate(frame);
  ASSERT_FALSE(valid.ok());
  EXPECT_NE(valid.error().message.find("DLC 9"), std::string::npos) << valid.error().message;
  frame.dlc = 15;  // the largest raw DLC a controller can put on the wire
  EXPECT_FALSE(validate(frame).ok());
  frame.dlc = 8;
  EXPECT_TRUE(validate(frame).ok());
}

TEST(CanFrame, RemoteFramesCarryALengthButNoData) {
  auto remote = make_remote_frame(0x701, 1);
  ASSERT_TRUE(remote.ok());
  EXPECT_TRUE(remote->remote);
  EXPECT_EQ(remote->dlc, 1);
  EXPECT_TRUE(remote->payload().empty());
  EXPECT_FALSE(make_remote_frame(0x701, 9).ok());
  EXPECT_FALSE(make_remote_frame(0x800, 0).ok());
}

TEST(CanFrame, EqualityIgnoresBytesPastTheDlc) {
  CanFrame a = make_frame(0x10, {1, 2}).value();
  CanFrame b = a;
  b.data[5] = 0x55;  // not part of the frame
  EXPECT_EQ(a, b);
  b.data[1] = 3;
  EXPECT_NE(a, b);
  CanFrame remote_a = make_remote_frame(0x10, 2).value();
  CanFrame remote_b = remote_a;
  remote_b.data[0] = 9;  // a remote frame has no data at all
  EXPECT_EQ(remote_a, remote_b);
  EXPECT_NE(remote_a, a);
  CanFrame extended = a;
  extended.format = IdFormat::kExtended;
  EXPECT_NE(extended, a);
}

TEST(CanFrame, PrintsInCansendNotation) {
  EXPECT_EQ(to_string(make_frame(0x123, {0xDE, 0xAD, 0xBE, 0xEF}).value()), "123#DEADBEEF");
  EXPECT_EQ(to_string(make_frame(0x7, {}).value()), "007#");
  EXPECT_EQ(to_string(make_frame(0x1ABCDEF0, {0x00}, IdFormat::kExtended).value()), "1ABCDEF0#00");
  EXPECT_EQ(to_string(make_frame(0x5, {0x01}, IdFormat::kExtended).value()), "00000005#01");
  EXPECT_EQ(to_string(make_remote_frame(0x123, 0).value()), "123#R");
  EXPECT_EQ(to_string(make_remote_frame(0x123, 4).value()), "123#R4");
  EXPECT_EQ(to_string(make_remote_frame(0x12345678, 8, IdFormat::kExtended).value()),
            "12345678#R8");
}

// --- filters ---------------------------------------------------------------------------------

CanFrame standard(std::uint32_t id) { return make_frame(id, {}).value(); }
CanFrame extended(std::uint32_t id) { return make_frame(id, {}, IdFormat::kExtended).value(); }

TEST(CanFilter, DefaultAcceptsEverything) {
  const CanFilter all = CanFilter::all();
  EXPECT_TRUE(matches(all, standard(0)));
  EXPECT_TRUE(matches(all, standard(0x7FF)));
  EXPECT_TRUE(matches(all, extended(0x1FFFFFFF)));
  EXPECT_TRUE(matches(all, make_remote_frame(0x55, 2).value()));
}

TEST(CanFilter, ExactMatchesOneIdentifierOfOneFormat) {
  const CanFilter sdo_response = CanFilter::exact(0x581);
  EXPECT_TRUE(matches(sdo_response, standard(0x581)));
  EXPECT_TRUE(matches(sdo_response, make_remote_frame(0x581, 0).value()));
  EXPECT_FALSE(matches(sdo_response, standard(0x582)));
  EXPECT_FALSE(matches(sdo_response, extended(0x581)));

  const CanFilter ext = CanFilter::exact(0x18FF0001, IdFormat::kExtended);
  EXPECT_TRUE(matches(ext, extended(0x18FF0001)));
  EXPECT_FALSE(matches(ext, extended(0x18FF0002)));
  EXPECT_FALSE(matches(ext, standard(0x001)));
}

TEST(CanFilter, MaskSelectsARange) {
  // Every TPDO1 (0x180 + node): function code bits must be 0x180.
  CanFilter tpdo1;
  tpdo1.id = 0x180;
  tpdo1.mask = 0x780;
  tpdo1.format = FilterFormat::kStandard;
  for (std::uint32_t node = 1; node <= 127; ++node) {
    EXPECT_TRUE(matches(tpdo1, standard(0x180 + node)));
  }
  EXPECT_FALSE(matches(tpdo1, standard(0x200)));
  EXPECT_FALSE(matches(tpdo1, standard(0x17F)));
  EXPECT_FALSE(matches(tpdo1, extended(0x181)));

  // Without a fixed format the mask alone decides, for both lengths.
  CanFilter any = tpdo1;
  any.format = FilterFormat::kAny;
  EXPECT_TRUE(matches(any, extended(0x181)));
  EXPECT_TRUE(matches(any, extended(0x1FFFF181)));  // high bits are outside the mask
}

TEST(CanFilter, ListMatchesWhenAnyFilterDoes) {
  const std::vector<CanFilter> filters = {CanFilter::exact(0x81), CanFilter::exact(0x701)};
  EXPECT_TRUE(matches_any(filters, standard(0x81)));
  EXPECT_TRUE(matches_any(filters, standard(0x701)));
  EXPECT_FALSE(matches_any(filters, standard(0x82)));
  EXPECT_FALSE(matches_any({}, standard(0x81)));  // an empty list receives nothing
}

TEST(CanFilter, ValidationNamesTheBadFilter) {
  CanFilter too_wide;
  too_wide.id = 0x20000000;
  EXPECT_FALSE(validate(too_wide).ok());
  CanFilter mask_too_wide;
  mask_too_wide.mask = 0xFFFFFFFF;
  EXPECT_FALSE(validate(mask_too_wide).ok());
  CanFilter standard_too_big;
  standard_too_big.id = 0x800;
  standard_too_big.format = FilterFormat::kStandard;
  EXPECT_FALSE(validate(standard_too_big).ok());

  const std::vector<CanFilter> list = {CanFilter::exact(1), CanFilter::exact(2), too_wide};
  auto result = validate_filters(list);
  ASSERT_FALSE(result.ok());
  EXPECT_EQ(result.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(result.error().message.find("filters[2]"), std::string::npos) << result.error().message;

  EXPECT_TRUE(validate_filters({}).ok());
  const std::vector<CanFilter> too_many(kMaxFilters + 1, CanFilter::all());
  EXPECT_FALSE(validate_filters(too_many).ok());
  const std::vector<CanFilter> most(kMaxFilters, CanFilter::all());
  EXPECT_TRUE(validate_filters(most).ok());
}

}  // namespace
}  // namespace react::can
