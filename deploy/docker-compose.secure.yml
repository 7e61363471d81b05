# DDS Security for deploy/docker-compose.yml (docs/security.md): every container gets only its
# own identity directory of a team made beforehand, read-only; the team CA key stays on the host.
#
#   deploy/security/make-team.sh --out out/security --robots 2
#   docker compose -f deploy/docker-compose.yml -f deploy/docker-compose.secure.yml up --abort-on-container-exit
#
# MRNAV_TEAM: the team directory relative to deploy/ (default ../out/security).

services:
  recorder:
    environment: {MRNAV_SECURITY_DIR: /security}
    volumes: ["${MRNAV_TEAM:-../out/security}/recorder:/security/recorder:ro"]
  world:
    environment: {MRNAV_SECURITY_DIR: /security}
    volumes: ["${MRNAV_TEAM:-../out/security}/world:/security/world:ro"]
  robot_0:
    environment: {MRNAV_SECURITY_DIR: /security}
    volumes: ["${MRNAV_TEAM:-../out/security}/robot_0.medium_horizon_planner:/security/robot_0.medium_horizon_planner:ro"]
  robot_1:
    environment: {MRNAV_SECURITY_DIR: /security}
    volumes: ["${MRNAV_TEAM:-../out/security}/robot_1.medium_horizon_planner:/security/robot_1.medium_horizon_planner:ro"]
