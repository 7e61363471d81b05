# The stack as one container per robot plus the world and the recorder (docs/deploy.md,
# "Containers"). Every container runs a deploy/ script through deploy/compose-entry.sh, on a
# bridge network with fixed addresses that are the DDS initial peers (no multicast needed).
#
#   docker compose -f deploy/docker-compose.yml up --abort-on-container-exit
#   MRNAV_LINK_PROFILE=mrnav_link_lossy_fast docker compose -f deploy/docker-compose.yml up ...
#
# The scenario's robot count must match the robot_<i> services: kinematic_2.yaml has two; copy a
# robot service (next address) for more, and add its address to MRNAV_PEERS.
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
    MRNAV_PEERS: 172.28.5.10,172.28.5.11,172.28.5.20,172.28.5.21
    MRNAV_RUN_DIR: /out
  volumes:
    - ${MRNAV_OUT:-../out/compose}:/out

services:
  recorder:
    <<: *mrnav
    command: ["deploy/compose-entry.sh", "recorder"]
    networks:
      mrnav: {ipv4_address: 172.28.5.10}
  world:
    <<: *mrnav
    command: ["deploy/compose-entry.sh", "world"]
    depends_on: [recorder]
    networks:
      mrnav: {ipv4_address: 172.28.5.11}
  robot_0:
    <<: *mrnav
    command: ["deploy/compose-entry.sh", "robot", "0"]
    depends_on: [world]
    networks:
      mrnav: {ipv4_address: 172.28.5.20}
  robot_1:
    <<: *mrnav
    command: ["deploy/compose-entry.sh", "robot", "1"]
    depends_on: [world]
    networks:
      mrnav: {ipv4_address: 172.28.5.21}

networks:
  mrnav:
    driver: bridge
    ipam:
      config:
        - subnet: 172.28.5.0/24
