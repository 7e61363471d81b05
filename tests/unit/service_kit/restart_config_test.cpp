#include "service_kit/stack_config.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

namespace mrnav::service_kit {
namespace {

std::string violations(const std::string& yaml) {
  try {
    (void)core::loadConfig<StackConfig>(YAML::Load(yaml), "stack");
  } catch (const core::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(RestartConfig, DefaultsNeverRestart) {
  const StackConfig config = core::loadConfig<StackConfig>(YAML::Load("{}"), "stack");
  for (const RestartPolicy* p :
       {&config.restart.planner, &config.restart.controller, &config.restart.world, &config.restart.recorder}) {
    EXPECT_EQ(p->policy, "never");
    EXPECT_EQ(p->max_restarts, 3);
    EXPECT_DOUBLE_EQ(p->backoff_s, 0.5);
  }
}

TEST(RestartConfig, ParsesPerProcessKind) {
  const StackConfig config = core::loadConfig<StackConfig>(
      YAML::Load("restart: {planner: {policy: on_failure, max_restarts: 2, backoff_s: 0.25},"
                 " controller: {policy: always}}"),
      "stack");
  EXPECT_EQ(config.restart.planner.policy, "on_failure");
  EXPECT_EQ(config.restart.planner.max_restarts, 2);
  EXPECT_DOUBLE_EQ(config.restart.planner.backoff_s, 0.25);
  EXPECT_EQ(config.restart.controller.policy, "always");
  EXPECT_EQ(config.restart.controller.max_restarts, 3);
}

TEST(RestartConfig, RejectsBadValuesAndUnknownKeysWithTheirPath) {
  EXPECT_NE(violations("restart: {planner: {policy: sometimes}}").find("stack.restart.planner.policy"),
            std::string::npos);
  EXPECT_NE(violations("restart: {controller: {max_restarts: -1}}").find("stack.restart.controller.max_restarts"),
            std::string::npos);
  EXPECT_NE(violations("restart: {planner: {backoff_s: -0.1}}").find("stack.restart.planner.backoff_s"),
            std::string::npos);
  EXPECT_NE(violations("restart: {world: {policy: sometimes}}").find("stack.restart.world.policy"),
            std::string::npos);
  EXPECT_NE(violations("restart: {recorder: {backoff_s: -1}}").find("stack.restart.recorder.backoff_s"),
            std::string::npos);
  EXPECT_NE(violations("restart: {commander: {policy: always}}").find("stack.restart.commander"), std::string::npos);
  EXPECT_NE(violations("world: {checkpoint_period_s: 0.001}").find("stack.world.checkpoint_period_s"),
            std::string::npos);
  EXPECT_EQ(violations("restart: {world: {policy: on_failure}, recorder: {policy: always, max_restarts: 1}}"), "");
  EXPECT_EQ(violations("restart: {planner: {policy: always, max_restarts: 0, backoff_s: 0}}"), "");
}

// Either world resumes from its checkpoint (docs/faults.md): a rigid-body scenario file may
// restart its world.
TEST(RestartConfig, TheRigidBodyWorldIsRestartable) {
  std::ifstream in(std::string(MRNAV_TEST_DATA_DIR) + "/../../deploy/scenarios/stack/physics_8.yaml");
  ASSERT_TRUE(in);
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::size_t stack = yaml.find("\nstack:\n");
  ASSERT_NE(stack, std::string::npos);
  yaml.insert(stack + 8, "  restart:\n    world: {policy: on_failure, max_restarts: 1}\n");
  const std::string path =
      (std::filesystem::temp_directory_path() / ("mrnav_restart_" + std::to_string(::getpid()) + ".yaml")).string();
  std::ofstream(path) << yaml;
  const StackScenario s = loadStackScenario(path);
  std::filesystem::remove(path);
  EXPECT_EQ(s.stack.world.dynamics, sim::DynamicsKind::kRigidBody);
  EXPECT_EQ(s.stack.restart.world.policy, "on_failure");
}

}  // namespace
}  // namespace mrnav::service_kit
