#include "dds/security.hpp"

#include <gtest/gtest.h>

#include "dds/profiles.hpp"

namespace mrnav::dds {
namespace {

TEST(SecurityPartitions, RobotPartitionsRoundTrip) {
  EXPECT_EQ(robotPartition(RobotId{7}), "robot_7");
  RobotId r{};
  ASSERT_TRUE(parseRobotPartition("robot_12", r));
  EXPECT_EQ(r, RobotId{12});
  for (const char* bad : {"", "robot_", "robot_*", "robot_1x", "Robot_1", "robot_12345678901", "world"}) {
    EXPECT_FALSE(parseRobotPartition(bad, r)) << bad;
  }
  const auto subs = subscriberPartitions();
  ASSERT_EQ(subs.size(), 2u);
  EXPECT_EQ(subs[0], "");
  EXPECT_EQ(subs[1], "robot_*");
}

TEST(SecurityIdentity, MissingDirectoryOrFileIsAProfileErrorNamingIt) {
  EXPECT_THROW(static_cast<void>(loadSecurityIdentity("/nonexistent/mrnav_team/world")), ProfileError);
  try {
    static_cast<void>(loadSecurityIdentity(MRNAV_TEST_DATA_DIR));
    FAIL() << "a directory without credentials was accepted";
  } catch (const ProfileError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("identity_ca.pem"), std::string::npos) << what;
    EXPECT_NE(what.find(security_property::kIdentityCa), std::string::npos) << what;
    EXPECT_NE(what.find("missing"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace mrnav::dds
