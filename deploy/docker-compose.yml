# The stack as one container per robot plus the world and the recorder (docs/deploy.md,
# "Containers"). Every container runs a deploy/ script through deploy/compose-entry.sh on one
# bridge network; the service names, resolved by each container at start, are the DDS initial
# peers (no multicast needed). A robot_<i> container runs deploy/robot.sh, which starts that
# robot's processes as the scenario asks (service_kit robotModules, docs/deploy.md): its
# medium_horizon_planner, its safe_controller in a rigid_body world, and its
# behavior_predictor when stack.world.dynamic_obstacles.count > 0 (dream_8.yaml). Processes are
# not services of their own: they share their robot's container, network name and identity.
#
#   docker compose -f deploy/docker-compose.yml up --abort-on-container-exit
#   MRNAV_LINK_PROFILE=mrnav_link_lossy_fast docker compose -f deploy/docker-compose.yml up ...
#
# The scenario's robot count must match the robot_<i> services: kinematic_2.yaml has two; copy a
# robot service for more, and add its name to MRNAV_PEERS.
# ulimits must not exceed the host's limits under rootful podman (docs/deploy.md).

x-mrnav: &mrnav
  image: ${MRNAV_IMAGE:-localhost/mrnav:latest}
  shm_size: 256m
  ulimits:
    nofile: {soft: 4096, hard: 4096}
    nproc: {soft: 4096, hard: 4096}
  environment:
    MRNAV_SCENARIO: ${MRNAV_SCENARIO:-deploy/scenarios/stack/kinematic_2.yaml}
    MRNAV_LINK_PROFILE: ${MRNAV_LINK_PROFILE:-mrnav_link_clean_udp}
    MRNAV_DOMAIN: ${MRNAV_DOMAIN:-7}
    MRNAV_PEERS: recorder,world,robot_0,robot_1
    MRNAV_RUN_DIR: /out
  volumes:
    - ${MRNAV_OUT:-../out/compose}:/out

services:
  recorder:
    <<: *mrnav
    command: ["deploy/compose-entry.sh", "recorder"]
    networks: [mrnav]
  world:
    <<: *mrnav
    command: ["deploy/compose-entry.sh", "world"]
    depends_on: [recorder]
    networks: [mrnav]
  robot_0:
    <<: *mrnav
    command: ["deploy/compose-entry.sh", "robot", "0"]
    depends_on: [world]
    networks: [mrnav]
  robot_1:
    <<: *mrnav
    command: ["deploy/compose-entry.sh", "robot", "1"]
    depends_on: [world]
    networks: [mrnav]

networks:
  mrnav:
    driver: bridge
