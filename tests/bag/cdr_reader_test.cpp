// The XCDR1 primitives: encapsulation header, alignment, strings, sequence counts and bounds.
#include "ctxmap/bag/cdr_reader.hpp"

#include <gtest/gtest.h>

#include "ctxmap/bag/cdr_messages.hpp"
#include "ctxmap/bag/cdr_writer.hpp"
#include "ctxmap/core/error.hpp"

namespace ctxmap::bag::cdr {
namespace {

using Bytes = std::vector<std::uint8_t>;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::Error& e) {
    return e.what();
  }
  return "";
}

TEST(CdrReader, AlignsFromAfterTheHeader) {
  // u8 at body 0, u16 at 2, u32 at 4, u64 at 8, f64 at 16.
  const Bytes b = {0, 1, 0, 0, 0xaa, 0, 0x02, 0x01, 4, 3, 2, 1, 8,    7,
                   6, 5, 4, 3, 2,    1, 0,    0,    0, 0, 0, 0, 0xf0, 0x3f};
  Reader r(b);
  EXPECT_EQ(r.byte_order(), ByteOrder::kLittle);
  EXPECT_EQ(r.u8(), 0xaa);
  EXPECT_EQ(r.read<std::uint16_t>(), 0x0102);
  EXPECT_EQ(r.u32(), 0x01020304u);
  EXPECT_EQ(r.read<std::uint64_t>(), 0x0102030405060708ull);
  EXPECT_EQ(r.f64(), 1.0);
  EXPECT_EQ(r.remaining(), 0u);
}

TEST(CdrReader, BigEndianPrimitives) {
  const Bytes b = {0, 0, 0, 0, 0x01, 0x02, 0x03, 0x04, 0, 0, 0, 0, 0x3f, 0xf0, 0, 0, 0, 0, 0, 0};
  Reader r(b);
  EXPECT_EQ(r.byte_order(), ByteOrder::kBig);
  EXPECT_EQ(r.u32(), 0x01020304u);
  EXPECT_EQ(r.f64(), 1.0);
}

TEST(CdrReader, WriterMatchesReaderBothOrders) {
  for (ByteOrder order : {ByteOrder::kLittle, ByteOrder::kBig}) {
    Writer w(order);
    w.u8(5);
    w.write<std::int16_t>(-3);
    w.string("frame");
    w.write<std::int64_t>(-1234567890123);
    const std::vector<float> fs = {1.5f, -2.0f};
    w.write_sequence(fs);
    const double ds[3] = {1, 2, 3};
    w.write_array(ds, 3);
    const Bytes b = w.take();
    Reader r(b);
    EXPECT_EQ(r.u8(), 5);
    EXPECT_EQ(r.read<std::int16_t>(), -3);
    EXPECT_EQ(r.string(), "frame");
    EXPECT_EQ(r.read<std::int64_t>(), -1234567890123);
    std::vector<float> back;
    r.read_sequence(back);
    EXPECT_EQ(back, fs);
    double dback[3];
    r.read_array(dback, 3);
    EXPECT_EQ(dback[2], 3.0);
    EXPECT_EQ(r.remaining(), 0u);
  }
}

TEST(CdrReader, RejectsOtherEncapsulations) {
  EXPECT_NE(error_of([] {
              Reader r(Bytes{0x00, 0x03, 0, 0});
            }).find("PL_CDR_LE"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              Reader r(Bytes{0x00, 0x07, 0, 0});
            }).find("0x0007 (CDR2_LE)"),
            std::string::npos);
  EXPECT_NE(error_of([] { Reader r(Bytes{0x12, 0x34, 0, 0}); }).find("0x1234"), std::string::npos);
  EXPECT_NE(error_of([] { Reader r(Bytes{}); }).find("shorter than the 4-byte"), std::string::npos);
  EXPECT_NE(error_of([] { Reader r(Bytes{0, 1, 0}); }).find("shorter"), std::string::npos);
}

TEST(CdrReader, BoundsAndCounts) {
  const Bytes b = {0, 1, 0, 0, 0xff, 0xff, 0xff, 0x7f, 1, 2};
  {
    Reader r(b, "test/Msg");
    const std::string e = error_of([&] { r.field("ranges").sequence_count(4); });
    EXPECT_NE(e.find("test/Msg: offset 8: field ranges: sequence of 2147483647"), std::string::npos)
        << e;
  }
  {
    Reader r(b);
    EXPECT_NE(error_of([&] { r.string(); }).find("string length 2147483647"), std::string::npos);
  }
  {
    Reader r(b);
    r.u32();
    EXPECT_THROW(r.u32(), core::Error);
    EXPECT_EQ(r.u8(), 1);  // a failed read consumed nothing
    EXPECT_THROW(r.skip(2), core::Error);
  }
}

TEST(CdrReader, ErrorsNameTypeAndField) {
  Bytes scan = encode(LaserScan{});
  scan.resize(scan.size() - 2);  // into the intensities count
  const std::string e = error_of([&] {
    LaserScan s;
    decode(scan, s);
  });
  EXPECT_NE(e.find("sensor_msgs/msg/LaserScan"), std::string::npos) << e;
  EXPECT_NE(e.find("intensities"), std::string::npos) << e;
}

}  // namespace
}  // namespace ctxmap::bag::cdr
