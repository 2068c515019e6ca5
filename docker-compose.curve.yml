# CURVE for the containers (an override of docker-compose.yml): the traffic is
# encrypted and only workers whose public key is allowed get in; then the
# coordinator's port may be published for workers on other machines.
#
#   mkdir -p keys/workers
#   strider keygen --out keys/coordinator && strider keygen --out keys/worker
#   cp keys/worker.pub keys/workers/
#   chown -R 10001:10001 keys      # or STRIDER_USER="$(id -u):$(id -g)"
#   docker compose -f docker-compose.yml -f docker-compose.curve.yml up --scale worker=4
#
# STRIDER_KEYS (default ./keys) is mounted read-only at /keys and holds
#   coordinator.key  the coordinator's key pair (secret: mode 0600, owned by the
#                    containers' user, STRIDER_USER)
#   coordinator.pub  its public key, which the workers check
#   worker.key       the workers' key pair (one for all the containers here)
#   workers/         the allowed workers' public keys, *.pub (the coordinator's
#                    --curve-allow; add the keys of workers elsewhere too)
# The other variables are docker-compose.yml's; STRIDER_SECURITY is not used.

services:
  coordinator:
    command: >-
      coordinator --bind tcp://0.0.0.0:5555 --out /runs/${STRIDER_RUN:-es}
      --curve-secret /keys/coordinator.key --curve-allow /keys/workers ${STRIDER_ARGS:-}
    volumes:
      - ${STRIDER_KEYS:-./keys}:/keys:ro
    # Workers on other machines: uncomment, and give them keys/coordinator.pub.
    # ports:
    #   - "5555:5555"

  worker:
    command: >-
      worker --connect tcp://coordinator:5555 --threads ${STRIDER_THREADS:-1}
      --curve-secret /keys/worker.key --curve-server-key /keys/coordinator.pub
      ${STRIDER_WORKER_ARGS:-}
    volumes:
      - ${STRIDER_KEYS:-./keys}:/keys:ro
