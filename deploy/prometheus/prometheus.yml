# Prometheus scraping a strider run on this machine (docs/prometheus.md):
#
#   strider train --out runs/walker --metrics-listen 127.0.0.1:9464
#   prometheus --config.file=deploy/prometheus/prometheus.yml \
#              --storage.tsdb.path=runs/prometheus --web.listen-address=127.0.0.1:9090
#
# `strider train` serves the coordinator's (or A3C parameter server's)
# endpoint only; workers started by hand with `strider worker
# --metrics-listen 127.0.0.1:9465` (9466, ...) are scraped by the second job,
# and a port with nothing on it is just shown as down (up == 0).
global:
  scrape_interval: 5s
  evaluation_interval: 5s

scrape_configs:
  - job_name: strider-coordinator
    static_configs:
      - targets: ["127.0.0.1:9464"]
  - job_name: strider-workers
    static_configs:
      - targets: ["127.0.0.1:9465", "127.0.0.1:9466", "127.0.0.1:9467", "127.0.0.1:9468"]
