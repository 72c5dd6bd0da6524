#include "react/app/process.hpp"

#include <gtest/gtest.h>

namespace react::app {
namespace {

TEST(SecurityIdentity, IsTheParticipantNameWithoutReactAndSlash) {
  EXPECT_EQ(security_identity("react_agent/3"), "agent3");
  EXPECT_EQ(security_identity("react_manager"), "manager");
  EXPECT_EQ(security_identity("react_sim_bridge"), "sim_bridge");
  EXPECT_EQ(security_identity("react_inspect"), "inspect");
  EXPECT_EQ(security_identity("guest"), "guest");
}

// With dds.security, a participant takes the CA and the governance from the directory and its
// own certificate, key and permissions from the directory of its identity.
TEST(ParticipantOptions, SecurityFilesOfTheProcesssIdentity) {
  config::SystemConfig system;
  EXPECT_FALSE(participant_options(system, "react_agent/3").security);
  system.dds.security = "/etc/react/security";
  const dds::ParticipantOptions options = participant_options(system, "react_agent/3");
  ASSERT_TRUE(options.security);
  EXPECT_EQ(options.security->identity_ca, "/etc/react/security/ca.pem");
  EXPECT_EQ(options.security->permissions_ca, "/etc/react/security/ca.pem");
  EXPECT_EQ(options.security->governance, "/etc/react/security/governance.p7s");
  EXPECT_EQ(options.security->identity_certificate, "/etc/react/security/agent3/cert.pem");
  EXPECT_EQ(options.security->private_key, "/etc/react/security/agent3/key.pem");
  EXPECT_EQ(options.security->permissions, "/etc/react/security/agent3/permissions.p7s");
}

}  // namespace
}  // namespace react::app
