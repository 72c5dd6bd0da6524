// The SDO client: one transfer at a time, response matching, timeouts with retries, aborts from
// the server, and malformed or mismatched responses.

#include "react/canopen/sdo_client.hpp"

#include <gtest/gtest.h>

#include "react/canopen/objects.hpp"

namespace react::canopen {
namespace {

constexpr TimeNs kMs = 1'000'000;

can::CanFrame frame(std::uint32_t id, std::initializer_list<std::uint8_t> data) {
  return can::make_frame(id, data).value();
}

SdoClient client() {
  SdoClientOptions options;
  options.timeout = 100 * kMs;
  options.retries = 2;
  return SdoClient(1, options);
}

TEST(SdoClient, ReadsAValue) {
  SdoClient sdo = client();
  auto request = sdo.start(SdoRequest::upload(1, od::kModesOfOperationDisplay), 1, 0);
  ASSERT_TRUE(request.ok());
  EXPECT_EQ(*request, frame(0x601, {0x40, 0x61, 0x60, 0x00, 0, 0, 0, 0}));
  EXPECT_TRUE(sdo.busy());
  const SdoStep step = sdo.on_frame(frame(0x581, {0x4F, 0x61, 0x60, 0x00, 0x03, 0, 0, 0}), kMs);
  ASSERT_TRUE(step.done.has_value());
  EXPECT_FALSE(step.send.has_value());
  EXPECT_TRUE(step.done->ok);
  EXPECT_EQ(step.done->data.as_signed(), 3);
  EXPECT_EQ(step.done->attempts, 1);
  EXPECT_FALSE(sdo.busy());
}

TEST(SdoClient, WritesAValue) {
  SdoClient sdo = client();
  ASSERT_TRUE(sdo.start(SdoRequest::download(1, od::kModesOfOperation, SdoData::i8(3)), 0, 0).ok());
  const SdoStep step = sdo.on_frame(frame(0x581, {0x60, 0x60, 0x60, 0x00, 0, 0, 0, 0}), kMs);
  ASSERT_TRUE(step.done.has_value());
  EXPECT_TRUE(step.done->ok);
}

TEST(SdoClient, OneTransferAtATime) {
  SdoClient sdo = client();
  ASSERT_TRUE(sdo.start(SdoRequest::upload(1, od::kStatusword), 2, 0).ok());
  auto second = sdo.start(SdoRequest::upload(1, od::kControlword), 2, 0);
  ASSERT_FALSE(second.ok());
  EXPECT_EQ(second.error().message,
            "SDO read 0x6040:00 from node 1: the SDO channel is busy with SDO read 0x6041:00 "
            "from node 1");
  EXPECT_FALSE(sdo.start(SdoRequest::upload(2, od::kControlword), 2, 0).ok());
}

TEST(SdoClient, RetriesThenTimesOutWithAnAbort) {
  SdoClient sdo = client();
  const can::CanFrame request = sdo.start(SdoRequest::upload(1, od::kStatusword), 2, 0).value();
  EXPECT_FALSE(sdo.update(99 * kMs).send.has_value());  // not yet
  SdoStep step = sdo.update(100 * kMs);
  ASSERT_TRUE(step.send.has_value());
  EXPECT_EQ(*step.send, request);  // sent again
  EXPECT_FALSE(step.done.has_value());
  step = sdo.update(200 * kMs);
  ASSERT_TRUE(step.send.has_value());
  EXPECT_EQ(*step.send, request);
  EXPECT_FALSE(sdo.update(299 * kMs).done.has_value());
  step = sdo.update(300 * kMs);
  ASSERT_TRUE(step.done.has_value());
  EXPECT_FALSE(step.done->ok);
  EXPECT_EQ(step.done->abort_code, kAbortTimeout);
  EXPECT_EQ(step.done->attempts, 3);
  EXPECT_EQ(step.done->error,
            "SDO read 0x6041:00 from node 1: no response within 100 ms (3 attempts)");
  // And the server hears that the transfer is over.
  ASSERT_TRUE(step.send.has_value());
  EXPECT_EQ(*step.send, frame(0x601, {0x80, 0x41, 0x60, 0x00, 0x00, 0x00, 0x04, 0x05}));
  EXPECT_FALSE(sdo.busy());
  // A late answer to it is ignored.
  EXPECT_FALSE(
      sdo.on_frame(frame(0x581, {0x4B, 0x41, 0x60, 0x00, 0x37, 0x02, 0, 0}), 0).done.has_value());
  EXPECT_EQ(sdo.ignored_frames(), 1U);
}

TEST(SdoClient, ReportsTheServersAbort) {
  SdoClient sdo = client();
  ASSERT_TRUE(sdo.start(SdoRequest::upload(1, ObjectAddress{0x2000, 0}), 4, 0).ok());
  const SdoStep step =
      sdo.on_frame(frame(0x581, {0x80, 0x00, 0x20, 0x00, 0x00, 0x00, 0x02, 0x06}), kMs);
  ASSERT_TRUE(step.done.has_value());
  EXPECT_FALSE(step.done->ok);
  EXPECT_TRUE(step.done->aborted_by_server);
  EXPECT_EQ(step.done->abort_code, kAbortNoObject);
  EXPECT_FALSE(step.send.has_value());  // no abort back to an abort
  EXPECT_EQ(step.done->error,
            "SDO read 0x2000:00 from node 1: aborted by the server: 0x06020000 (object does not "
            "exist in the object dictionary)");
}

TEST(SdoClient, MalformedResponsesFailTheTransfer) {
  struct Case {
    can::CanFrame response;
    std::uint32_t abort;
    std::string error;
  };
  const Case cases[] = {
      {frame(0x581, {0x4F, 0x61, 0x60}), kAbortCommandSpecifier,
       "SDO read 0x6061:00 from node 1: malformed response: frame 581#4F6160: SDO response must "
       "have DLC 8, got 3"},
      {frame(0x581, {0x41, 0x61, 0x60, 0x00, 1, 0, 0, 0}), kAbortCommandSpecifier,
       "SDO read 0x6061:00 from node 1: malformed response: frame 581#4161600001000000: "
       "segmented SDO upload response: only expedited transfers (1..4 bytes) are supported"},
      {frame(0x581, {0x4F, 0x60, 0x60, 0x00, 3, 0, 0, 0}), kAbortGeneral,
       "SDO read 0x6061:00 from node 1: response is about 0x6060:00, not 0x6061:00"},
      {frame(0x581, {0x4B, 0x61, 0x60, 0x00, 3, 0, 0, 0}), kAbortLengthMismatch,
       "SDO read 0x6061:00 from node 1: response has 2 bytes, the object 1"},
      {frame(0x581, {0x60, 0x61, 0x60, 0x00, 0, 0, 0, 0}), kAbortCommandSpecifier,
       "SDO read 0x6061:00 from node 1: answered with a download response"},
  };
  for (const Case& c : cases) {
    SdoClient sdo = client();
    ASSERT_TRUE(sdo.start(SdoRequest::upload(1, od::kModesOfOperationDisplay), 1, 0).ok());
    const SdoStep step = sdo.on_frame(c.response, kMs);
    ASSERT_TRUE(step.done.has_value()) << c.error;
    EXPECT_FALSE(step.done->ok);
    EXPECT_EQ(step.done->abort_code, c.abort);
    EXPECT_EQ(step.done->error, c.error);
    ASSERT_TRUE(step.send.has_value());  // the client aborts toward the server
    EXPECT_EQ(step.send->id, 0x601U);
    EXPECT_EQ(step.send->data[0], 0x80);
    EXPECT_FALSE(sdo.busy());
  }
}

TEST(SdoClient, SizeNotIndicatedTakesTheObjectsSize) {
  SdoClient sdo = client();
  ASSERT_TRUE(sdo.start(SdoRequest::upload(1, od::kStatusword), 2, 0).ok());
  const SdoStep step = sdo.on_frame(frame(0x581, {0x42, 0x41, 0x60, 0x00, 0x37, 0x02, 0, 0}), 0);
  ASSERT_TRUE(step.done.has_value());
  EXPECT_TRUE(step.done->ok);
  EXPECT_EQ(step.done->data.size, 2);
  EXPECT_EQ(step.done->data.as_unsigned(), 0x0237U);
}

}  // namespace
}  // namespace react::canopen
