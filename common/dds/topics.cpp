#include "dds/topics.hpp"

namespace mrnav::dds::topics {

std::string perRobot(RobotId robot, const std::string& topic) {
  const std::size_t slash = topic.find_last_of('/');
  const std::string leaf = slash == std::string::npos ? topic : topic.substr(slash + 1);
  return "mrnav/robot_" + std::to_string(robot.value) + "/" + leaf;
}

}  // namespace mrnav::dds::topics
