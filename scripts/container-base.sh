#!/usr/bin/env bash
# Makes the base image localhost/strider-base:bookworm with podman, without a
# registry: debootstrap --variant=minbase of Debian 12 plus the runtime
# libraries the `strider` image needs (docker/runtime-packages), imported with
# `podman import`. Reused when it exists and was made from the same package
# list (label strider.packages); rebuilt otherwise. Run as root.
#
#   CONTAINERS_CONF=/tmp/c.conf bash scripts/container-base.sh [IMAGE]
#
# The mirror is read now from this machine's apt configuration (the first
# bookworm `deb` entry) and is not written into the image: its apt sources,
# lists and logs are removed before the import.
set -euo pipefail
cd "$(dirname "$0")/.."

image=${1:-localhost/strider-base:bookworm}
packages=$(sed -e 's/#.*//' docker/runtime-packages | tr -s ' \n' ' ' | sed -e 's/^ //; s/ $//')
packages_sum=$(printf '%s' "$packages" | sha256sum | cut -c1-16)

if podman image exists "$image"; then
  have=$(podman image inspect --format '{{index .Labels "strider.packages"}}' "$image")
  if [ "$have" = "$packages_sum" ]; then
    echo "container-base: reusing $image"
    exit 0
  fi
  echo "container-base: $image was made from another package list: making it again"
fi

# The first `deb` URI for bookworm: deb822 files first, then one-line lists.
apt_mirror() {
  local f
  for f in /etc/apt/sources.list.d/*.sources; do
    [ -e "$f" ] || continue
    awk '
      function flush() { if (deb && suite && uri != "") { print uri; found = 1; exit } deb = suite = 0; uri = "" }
      /^[[:space:]]*$/ { flush(); next }
      /^Types:/ { for (i = 2; i <= NF; i++) if ($i == "deb") deb = 1 }
      /^Suites:/ { for (i = 2; i <= NF; i++) if ($i == "bookworm") suite = 1 }
      /^URIs:/ { uri = $2 }
      END { if (!found) flush() }' "$f"
  done
  { cat /etc/apt/sources.list /etc/apt/sources.list.d/*.list 2>/dev/null || true; } |
    awk '$1 == "deb" { sub(/\[[^]]*\] */, ""); if ($3 == "bookworm") print $2 }'
}
mirror=$(apt_mirror | awk 'NR == 1')
if [ -z "$mirror" ]; then
  echo "container-base: no bookworm 'deb' entry in /etc/apt/sources.list{,.d}: cannot tell which" \
    "Debian mirror to debootstrap from; add one to the apt configuration" >&2
  exit 1
fi

work=$(mktemp -d /var/tmp/strider-base.XXXXXX)
trap 'rm -rf "$work"' EXIT
echo "container-base: debootstrap bookworm (minbase + $(echo "$packages" | wc -w) packages) from $mirror"
start=$SECONDS
if ! debootstrap --variant=minbase --include="${packages// /,}" bookworm "$work/rootfs" "$mirror" \
  >"$work/debootstrap.log" 2>&1; then
  tail -n 20 "$work/debootstrap.log" >&2
  echo "container-base: debootstrap from $mirror failed (log above)" >&2
  exit 1
fi
rm -rf "$work"/rootfs/etc/apt/sources.list "$work"/rootfs/etc/apt/sources.list.d/* \
  "$work"/rootfs/var/lib/apt/lists/* "$work"/rootfs/var/cache/apt/*.bin \
  "$work"/rootfs/var/cache/apt/archives/*.deb "$work"/rootfs/var/log/*
echo "container-base: debootstrap took $((SECONDS - start)) s; importing as $image"
tar -C "$work/rootfs" -c . |
  podman import --change 'CMD ["/bin/bash"]' --change "LABEL strider.packages=$packages_sum" \
    --quiet - "$image" >/dev/null
echo "container-base: made $image in $((SECONDS - start)) s"
