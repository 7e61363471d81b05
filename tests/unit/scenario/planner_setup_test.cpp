#include "scenario/planner_setup.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "scenario/desired.hpp"
#include "shipped_scenarios.hpp"

namespace mrnav::scenario {
namespace {

std::string violations(const std::function<void()>& f) {
  try {
    f();
  } catch (const core::ConfigError& e) {
    return e.what();
  }
  return "";
}

planning::RobotTask taskFor(const scenario::Scenario& s) {
  const auto ends = s.endpoints();
  planning::RobotTask task;
  task.shape = s.shapeAtOrigin();
  task.workspace = geometry::AlignedBox(s.workspace.min, s.workspace.max);
  task.desired =
      scenario::polylineTrajectory(Points{ends.at(0).start, ends.at(0).goal}, s.desiredSpeed());
  task.continuity = s.robots.continuity;
  task.max_derivative = s.robots.max_derivative;
  return task;
}

TEST(PlannerRegistry, BuildsEveryRegisteredPlannerByName) {
  const scenario::Scenario s = scenario::loadScenario(YAML::Load("name: x"));
  ASSERT_GE(planning::plannerRegistry().size(), 2U);
  for (const std::string& name : planning::plannerNames()) {
    const auto planner = loadPlanner(s, name)->create(taskFor(s));
    ASSERT_TRUE(planner);
    EXPECT_EQ(planner->name(), name);
    EXPECT_FALSE(planning::plannerEntry(name).label.empty());
  }
}

TEST(PlannerRegistry, NamesAreUnique) {
  std::vector<std::string> names = planning::plannerNames();
  std::sort(names.begin(), names.end());
  EXPECT_EQ(std::adjacent_find(names.begin(), names.end()), names.end());
}

TEST(PlannerRegistry, RejectsUnknownPlannerNames) {
  const std::string what = violations([&] { (void)planning::plannerEntry("rrt"); });
  EXPECT_NE(what.find("planner.name: unknown planner 'rrt' (expected one of: " +
                      planning::plannerNameList() + ")"),
            std::string::npos)
      << what;
  const std::string in_file =
      violations([&] { (void)scenario::loadScenario(YAML::Load("planner: {name: rrt}")); });
  EXPECT_NE(in_file.find("planner.name: unknown planner 'rrt'"), std::string::npos) << in_file;
}

TEST(PlannerSetup, SectionErrorsNameTheDottedKey) {
  const scenario::Scenario s = scenario::loadScenario(
      YAML::Load("planner: {name: rlss, rlss: {serch_step: 1}, ebvc: {horizon_steps: 0}}"));
  const std::string what = violations([&] { validatePlannerSections(s); });
  EXPECT_NE(what.find("planner.rlss.serch_step: unknown key"), std::string::npos) << what;
  EXPECT_NE(what.find("planner.ebvc.horizon_steps"), std::string::npos) << what;
}

TEST(PlannerSetup, ReplanningPeriodIsOwnedByTheScenario) {
  const scenario::Scenario s = scenario::loadScenario(
      YAML::Load("replanning_period: 0.2\nplanner: {rlss: {safety_duration: 0.25}}"));
  EXPECT_DOUBLE_EQ(describePlannerConfig(s, "rlss")["replanning_period"].as<double>(), 0.2);
  const scenario::Scenario bad = scenario::loadScenario(
      YAML::Load("replanning_period: 0.2\nplanner: {rlss: {replanning_period: 0.1}}"));
  const std::string what = violations([&] { validatePlannerSections(bad); });
  EXPECT_NE(what.find("planner.rlss.replanning_period: must equal replanning_period"),
            std::string::npos)
      << what;
}

TEST(PlannerSetup, DescribesTheEffectiveConfig) {
  const scenario::Scenario s =
      scenario::loadScenario(YAML::Load("planner: {rlss: {search_step: 0.5}}"));
  const YAML::Node rlss = describePlannerConfig(s, "rlss");
  EXPECT_DOUBLE_EQ(rlss["search_step"].as<double>(), 0.5);
  EXPECT_TRUE(rlss["bezier_degree"].IsDefined());
  EXPECT_TRUE(describePlannerConfig(s, "ebvc")["horizon_steps"].IsDefined());
}

TEST(PlannerSetup, EveryShippedScenarioBuildsItsPlanners) {
  const std::vector<std::filesystem::path> files = testing::shippedScenarios();
  ASSERT_GE(files.size(), 15U);
  for (const auto& file : files) {
    SCOPED_TRACE(file.string());
    scenario::Scenario s = scenario::loadScenarioFile(file.string(), {"stack"});
    EXPECT_NO_THROW(validatePlannerSections(s));
    for (const std::string& name : planning::plannerNames()) {
      s.planner.name = name;
      if (name == "sbc" && !std::isfinite(s.robots.max_derivative.back())) {
        // The studies without derivative limits (Tables 6.2, 6.3) cannot fly SBC, whose barrier
        // certificates bound the acceleration: it refuses them by name.
        EXPECT_THROW((void)plannerFactory(s)(taskFor(s)), std::invalid_argument) << name;
        continue;
      }
      EXPECT_NO_THROW((void)plannerFactory(s)(taskFor(s))) << name;
    }
  }
}

}  // namespace
}  // namespace mrnav::scenario
