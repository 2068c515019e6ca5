# Prometheus in the compose file's `metrics` profile (docker-compose.yml):
# the coordinator at coordinator:9464 and every worker replica, found by the
# service name `worker` (the compose network's DNS answers with all of them).
# Both serve /metrics only when told to (docs/prometheus.md):
#
#   STRIDER_ARGS="--metrics-listen 0.0.0.0:9464 --metrics-allow-remote" \
#   STRIDER_WORKER_ARGS="--metrics-listen 0.0.0.0:9464 --metrics-allow-remote" \
#   docker compose --profile metrics up --scale worker=4
global:
  scrape_interval: 5s
  evaluation_interval: 5s

scrape_configs:
  - job_name: strider-coordinator
    static_configs:
      - targets: ["coordinator:9464"]
  - job_name: strider-workers
    dns_sd_configs:
      - names: ["worker"]
        type: A
        port: 9464
        refresh_interval: 15s
