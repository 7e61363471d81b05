# MRNAV stack image (docs/deploy.md, "Containers"): Debian 12 with the project's packages
# (deploy/install-deps.sh), the stack executables built in Release. Every container of
# deploy/docker-compose.yml runs one deploy/ script from this image.
#
#   docker build -f deploy/Dockerfile -t mrnav:latest .
#   podman build --build-arg BASE_IMAGE=localhost/mrnav-base:bookworm ...   (deploy/compose-smoke.sh)
ARG BASE_IMAGE=debian:bookworm
FROM ${BASE_IMAGE}

ARG JOBS=2
ENV DEBIAN_FRONTEND=noninteractive
WORKDIR /mrnav

# Dependencies first, so that source edits do not re-run the package installation.
COPY deploy/install-deps.sh deploy/install-deps.sh
RUN ./deploy/install-deps.sh && apt-get install -y --no-install-recommends python3-yaml iputils-ping \
    && apt-get clean && rm -rf /var/lib/apt/lists/*

# Sources next; deploy/ last, so that editing a script does not rebuild the executables.
COPY CMakeLists.txt ./
COPY idl idl
COPY common common
COPY sim sim
COPY services services
COPY tools tools
RUN cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DMRNAV_BUILD_TESTS=OFF -DMRNAV_BUILD_BENCHMARKS=OFF \
    && cmake --build build -j"${JOBS}" --target mrnav-world mrnav-medium-horizon-planner mrnav-safe-controller mrnav-behavior-predictor mrnav-record mrnav-report \
    && find build -name '*.o' -delete
COPY deploy deploy

ENV MRNAV_BIN=/mrnav/build/bin
CMD ["deploy/launch.sh", "--help"]
