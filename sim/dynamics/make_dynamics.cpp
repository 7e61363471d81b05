#include "dynamics/make_dynamics.hpp"

#include "dynamics/box_merge.hpp"
#include "dynamics/kinematic_dynamics.hpp"

#include <stdexcept>
#include <string>

namespace mrnav::sim {

std::unique_ptr<Dynamics> makeDynamics(const DynamicsSetup& setup, const scenario::Scenario& scenario,
                                       const scenario::RunSetup& run) {
  Points starts;
  for (const scenario::RobotSetup& r : run.robots) {
    starts.push_back(r.start);
  }
  ObstacleSwarm swarm(setup.dynamic_obstacles, run.seed, starts);
  if (setup.kind == DynamicsKind::kKinematic) {
    return std::make_unique<KinematicDynamics>(starts, std::move(swarm));
  }
  const std::vector<control::QuadrotorParams>& vehicles = setup.rigid_body.vehicles;
  if (!vehicles.empty() && vehicles.size() != run.robots.size()) {
    throw std::invalid_argument("rigid_body.vehicles has " + std::to_string(vehicles.size()) + " entries for " +
                                std::to_string(run.robots.size()) + " robots");
  }
  std::vector<RigidBodyRobot> robots;
  for (std::size_t i = 0; i < run.robots.size(); ++i) {
    robots.push_back(RigidBodyRobot{run.robots[i].start, run.robots[i].task.shape, setup.rigid_body.vehicleOf(i)});
  }
  StaticScene scene;
  if (run.obstacles) {
    scene.boxes = mergedObstacles(*run.obstacles);
  }
  scene.floor = setup.rigid_body.floor;
  scene.floor_z = scenario.workspace.min.z();
  return std::make_unique<RigidBodyDynamics>(setup.rigid_body, std::move(robots), scene, std::move(swarm));
}

}  // namespace mrnav::sim
