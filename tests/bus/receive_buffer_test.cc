#include <gtest/gtest.h>

#include "bus/bus.h"

namespace hbmpc::bus {
namespace {

TEST(WithLargeReceiveBuffer, AsksUdpmBusesFor8MiBUnlessTheUrlSaysOtherwise) {
  EXPECT_EQ(WithLargeReceiveBuffer("udpm://239.255.76.67:7667"),
            "udpm://239.255.76.67:7667?recv_buf_size=8388608");
  EXPECT_EQ(WithLargeReceiveBuffer("udpm://239.255.76.67:7667?ttl=0"),
            "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=8388608");
  EXPECT_EQ(WithLargeReceiveBuffer("udpm://239.255.76.67:7667?recv_buf_size=65536"),
            "udpm://239.255.76.67:7667?recv_buf_size=65536");
  EXPECT_EQ(WithLargeReceiveBuffer("memq://"), "memq://");
  EXPECT_EQ(WithLargeReceiveBuffer(""), "");  // LCM's default bus (LCM_DEFAULT_URL) as it is
}

}  // namespace
}  // namespace hbmpc::bus
