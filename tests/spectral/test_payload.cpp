// Bit layout under the key, voting, and the payload helpers.
#include "spectral/spectral.hpp"

#include <gtest/gtest.h>

using namespace umbi::spectral;

TEST(Layout, EveryBitUsedEvenlyAndKeyDependent) {
  for (auto [count, bits] : {std::pair{200, 64}, std::pair{64, 64}, std::pair{65, 64}, std::pair{199, 7}}) {
    const BitLayout l = bit_layout(42, 20, count, bits);
    ASSERT_EQ(static_cast<int>(l.bit_of.size()), count);
    EXPECT_EQ(l.first, 20);
    std::vector<int> uses(bits, 0);
    for (int b : l.bit_of) {
      ASSERT_GE(b, 0);
      ASSERT_LT(b, bits);
      ++uses[b];
    }
    for (int b = 0; b < bits; ++b) {
      EXPECT_GE(uses[b], count / bits);
      EXPECT_LE(uses[b], (count + bits - 1) / bits);
    }
    EXPECT_EQ(bit_layout(42, 20, count, bits).bit_of, l.bit_of);  // deterministic
    EXPECT_NE(bit_layout(43, 20, count, bits).bit_of, l.bit_of);  // key-dependent
  }
  EXPECT_THROW(bit_layout(1, 0, 10, 4), std::invalid_argument);  // eigenvector 0 is constant
  EXPECT_THROW(bit_layout(1, 1, 0, 4), std::invalid_argument);
  EXPECT_THROW(bit_layout(1, 1, 10, 0), std::invalid_argument);
  EXPECT_THROW(bit_layout(1, 20, 50, 64), std::invalid_argument);  // a patch must carry every bit
}

TEST(Vote, SumsSoftValuesPerBit) {
  BitLayout l;
  l.first = 1;
  l.bit_of = {0, 1, 0, 1, 2};
  TripletReading r;
  r.soft = {0.5, -0.25, 0.25, -0.75, -0.1};
  r.bits = {1, 0, 1, 0, 0};
  const PatchVote v = vote(r, l, 3);
  ASSERT_EQ(v.sum.size(), 3u);
  EXPECT_DOUBLE_EQ(v.sum[0], 0.75);
  EXPECT_DOUBLE_EQ(v.sum[1], -1.0);
  EXPECT_DOUBLE_EQ(v.sum[2], -0.1);
  EXPECT_EQ(v.bits, (std::vector<std::uint8_t>{1, 0, 0}));
  EXPECT_DOUBLE_EQ(v.agreement, 1.0);  // every repetition agrees
  r.soft = {0.5, -0.25, -0.5, 0.25, 0.0};
  const PatchVote w = vote(r, l, 3);
  EXPECT_DOUBLE_EQ(w.agreement, 0.0);  // full disagreement
  EXPECT_EQ(w.bits, (std::vector<std::uint8_t>{0, 0, 0}));
  r.soft.assign(5, 0.0);
  EXPECT_DOUBLE_EQ(vote(r, l, 3).agreement, 0.0);
  r.soft.resize(4);
  EXPECT_THROW(vote(r, l, 3), std::invalid_argument);
}

TEST(Payload, HexRoundTrip) {
  EXPECT_EQ(bits_from_hex("0xA5", 8), (std::vector<std::uint8_t>{1, 0, 1, 0, 0, 1, 0, 1}));
  EXPECT_EQ(bits_from_hex("5", 6), (std::vector<std::uint8_t>{0, 0, 0, 1, 0, 1}));  // left-padded
  EXPECT_EQ(bits_from_hex("0X0f", 4), (std::vector<std::uint8_t>{1, 1, 1, 1}));     // leading zero digit fine
  EXPECT_EQ(hex_from_bits({1, 0, 1, 0, 0, 1, 0, 1}), "a5");
  EXPECT_EQ(hex_from_bits({1, 0, 1}), "5");
  EXPECT_EQ(hex_from_bits({}), "");
  for (int bits : {1, 5, 8, 63, 64, 65}) {
    std::vector<std::uint8_t> b(bits);
    for (int k = 0; k < bits; ++k) b[k] = static_cast<std::uint8_t>((k * 7 + bits) % 3 == 0);
    EXPECT_EQ(bits_from_hex(hex_from_bits(b), bits), b) << bits;
    EXPECT_EQ(bits_from_hex("0x" + hex_from_bits(b), bits), b) << bits;
  }
  const std::string h = "0123456789abcdef0123456789abcdef";
  EXPECT_EQ(hex_from_bits(bits_from_hex(h, 128)), h);
  EXPECT_THROW(bits_from_hex("1F", 4), std::invalid_argument);   // 5 significant bits
  EXPECT_THROW(bits_from_hex("0x", 4), std::invalid_argument);
  EXPECT_THROW(bits_from_hex("12g4", 16), std::invalid_argument);
}

TEST(Payload, BitErrorRate) {
  EXPECT_DOUBLE_EQ(bit_error_rate({1, 0, 1, 1}, {1, 1, 1, 0}), 0.5);
  EXPECT_DOUBLE_EQ(bit_error_rate({}, {}), 0.0);
  EXPECT_THROW(bit_error_rate({1}, {1, 0}), std::invalid_argument);
}
