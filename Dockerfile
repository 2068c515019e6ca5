# The `strider` image: the one program on Debian 12 with only its runtime
# libraries, running as the unprivileged user `strider` (uid 10001) in /runs.
# Nothing of a run is baked in: configuration, run folders and keys come in
# through the command line, the environment and volumes (docker-compose.yml).
#
# Targets (docker-compose.yml picks one with STRIDER_TARGET):
#   runtime   (the default, the last stage) compiles strider from source in
#             the `build` stage and copies in only the binary.
#   prebuilt  copies a binary built on a Debian 12 host instead
#             (STRIDER_BINARY, a path in the build context; default
#             build/app/strider after scripts/build.sh): seconds instead of
#             minutes, what the CI test (tests/container/) uses.
# Both check with ldd that every library the binary needs is in the image.
#
# BASE_IMAGE: any Debian 12 image. debian:bookworm-slim from a registry, or,
# with no registry, the one scripts/container-base.sh makes with debootstrap
# (it already holds the runtime libraries and has no apt sources: to build
# from source on it, mount the host's sources into the build, see README).
ARG BASE_IMAGE=debian:bookworm-slim

# The runtime libraries (docker/runtime-packages), installed only if missing.
FROM ${BASE_IMAGE} AS runtime-base
COPY docker/runtime-packages /usr/local/share/strider/runtime-packages
RUN set -eu; \
    missing=""; \
    for p in $(sed -e 's/#.*//' /usr/local/share/strider/runtime-packages); do \
      dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" \
        || missing="$missing $p"; \
    done; \
    if [ -n "$missing" ]; then \
      apt-get update -qq; \
      DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $missing; \
      rm -rf /var/lib/apt/lists/* /var/cache/apt/*.bin /var/log/apt /var/log/dpkg.log; \
    fi; \
    groupadd --system --gid 10001 strider; \
    useradd --system --uid 10001 --gid 10001 --home-dir /runs --no-create-home strider; \
    install -d -o strider -g strider /runs
WORKDIR /runs
ENTRYPOINT ["strider"]
CMD ["--help"]

# Fails the build, naming the libraries, when the binary needs one the image
# lacks; then runs it once.
FROM runtime-base AS check
RUN printf '%s\n' '#!/bin/sh' 'set -e' \
      'if ldd /usr/local/bin/strider | grep "not found"; then' \
      '  echo "strider needs the libraries above: add their runtime packages to docker/runtime-packages" >&2' \
      '  exit 1' \
      'fi' \
      'strider --help >/dev/null' >/usr/local/bin/strider-check-libraries && \
    chmod +x /usr/local/bin/strider-check-libraries

# A binary built on a Debian 12 host (before the `build` stage, so that even
# a builder that builds every earlier stage never compiles for this target).
FROM check AS prebuilt
ARG STRIDER_BINARY=build/app/strider
COPY ${STRIDER_BINARY} /usr/local/bin/strider
RUN strider-check-libraries
USER strider

# Compiles strider from source with the Debian -dev packages it needs
# (scripts/install-deps.sh strider: no test, fuzz or container tools).
FROM ${BASE_IMAGE} AS build
COPY scripts/install-deps.sh /src/scripts/install-deps.sh
RUN bash /src/scripts/install-deps.sh strider && rm -rf /var/lib/apt/lists/*
COPY . /src
# 0 = one compile job per core of the build machine.
ARG BUILD_JOBS=0
RUN jobs=${BUILD_JOBS}; [ "$jobs" -gt 0 ] || jobs=$(nproc); \
    cmake -S /src -B /build -G Ninja -DCMAKE_BUILD_TYPE=Release -DSTRIDER_TESTS=OFF >/dev/null && \
    cmake --build /build --target strider -- -j"$jobs"

FROM check AS runtime
COPY --from=build /build/app/strider /usr/local/bin/strider
RUN strider-check-libraries
USER strider
