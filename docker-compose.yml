# strider's ES cluster in containers: one coordinator, any number of workers.
#
#   docker compose up --scale worker=4          # or docker-compose (1.29)
#   docker compose up -d --no-recreate --scale worker=8   # more workers mid-run
#
# Workers find the coordinator by its service name (tcp://coordinator:5555)
# and may start before it, die, or join at any time: the result is the same
# bits (docs/cluster.md). Everything comes in from outside, nothing is baked
# into the image; the environment variables (all optional):
#
#   STRIDER_RUNS    where run folders go: a named volume (default `runs`) or a
#                   host folder (an absolute or ./ path, writable by the
#                   container's user)
#   STRIDER_RUN     the run folder's name under it (default es)
#   STRIDER_ARGS    more coordinator flags: --config /runs/my.toml, --seed 3,
#                   --generations 300, --resume, ... (`strider coordinator --help`)
#   STRIDER_SECURITY  the coordinator's security flags. Default --insecure
#                   (plain TCP on a non-loopback bind): acceptable only because
#                   the compose network is private to these containers and no
#                   port is published. CURVE: docker-compose.curve.yml.
#   STRIDER_THREADS evaluation threads per worker container (default 1)
#   STRIDER_WORKER_ARGS  more worker flags
#   STRIDER_USER    uid:gid the containers run as (default 10001:10001, the
#                   image's `strider`; with a host folder as STRIDER_RUNS, its
#                   owner, e.g. "$(id -u):$(id -g)")
#   Metrics (profile `metrics`, off unless asked for: docs/prometheus.md):
#     STRIDER_ARGS / STRIDER_WORKER_ARGS="--metrics-listen 0.0.0.0:9464
#     --metrics-allow-remote" make the coordinator and workers serve /metrics
#     on the compose network, and `docker compose --profile metrics up` adds a
#     Prometheus that scrapes them (deploy/prometheus/compose.yml), its UI on
#     127.0.0.1:${STRIDER_PROMETHEUS_PORT:-9090} (STRIDER_PROMETHEUS_IMAGE: its
#     image, default docker.io/prom/prometheus:v2.45.0).
#   Image build: STRIDER_IMAGE (tag, default localhost/strider:latest),
#   STRIDER_BASE_IMAGE (default debian:bookworm-slim), STRIDER_TARGET
#   (runtime = from source, default; prebuilt = a host binary),
#   STRIDER_BINARY (for prebuilt: its path in the context, default
#   build/app/strider), STRIDER_CONTEXT (default the repository).

x-strider: &strider
  image: ${STRIDER_IMAGE:-localhost/strider:latest}
  build:
    context: ${STRIDER_CONTEXT:-.}
    target: ${STRIDER_TARGET:-runtime}
    args:
      BASE_IMAGE: ${STRIDER_BASE_IMAGE:-debian:bookworm-slim}
      STRIDER_BINARY: ${STRIDER_BINARY:-build/app/strider}
  user: "${STRIDER_USER:-10001:10001}"

services:
  coordinator:
    <<: *strider
    # A container must bind a non-loopback address for the workers to reach it.
    command: >-
      coordinator --bind tcp://0.0.0.0:5555 --out /runs/${STRIDER_RUN:-es}
      ${STRIDER_SECURITY:---insecure} ${STRIDER_ARGS:-}
    volumes:
      - ${STRIDER_RUNS:-runs}:/runs
    # SIGTERM (docker compose stop) checkpoints; then STRIDER_ARGS=--resume continues.
    stop_grace_period: 30s

  worker:
    <<: *strider
    command: >-
      worker --connect tcp://coordinator:5555 --threads ${STRIDER_THREADS:-1}
      ${STRIDER_WORKER_ARGS:-}
    depends_on:
      - coordinator

  # Only with --profile metrics: scrapes the coordinator and the workers; its
  # data stays in the container (gone with it).
  prometheus:
    image: ${STRIDER_PROMETHEUS_IMAGE:-docker.io/prom/prometheus:v2.45.0}
    profiles: ["metrics"]
    command: >-
      --config.file=/etc/prometheus/prometheus.yml --storage.tsdb.path=/prometheus
    volumes:
      - ./deploy/prometheus/compose.yml:/etc/prometheus/prometheus.yml:ro
    ports:
      - "127.0.0.1:${STRIDER_PROMETHEUS_PORT:-9090}:9090"
    depends_on:
      - coordinator

volumes:
  runs:
