#!/usr/bin/env bash
# Builds the headless image with podman (same Dockerfile as docker) and runs the test
# suite and the main job inside it. Results land in ./runs/container on the host.
#   docker/container.sh [build|test|main|all]    (default: all)
set -euo pipefail
cd "$(dirname "$0")/.."
image=person-following:latest
what=${1:-all}
podman_flags=(--runtime runc --cgroup-manager=cgroupfs)
limits=(--ulimit nofile=20000:20000 --ulimit nproc=4096:4096)

need_root() { [ "$(id -u)" -eq 0 ] || { echo "container.sh: run as root (podman, debootstrap)" >&2; exit 1; }; }

ensure_podman() {
  command -v podman >/dev/null && command -v runc >/dev/null && command -v debootstrap >/dev/null && return
  need_root
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends podman runc debootstrap
}

# No registry is reachable: make debian:bookworm locally from Debian's packages, once.
ensure_base_image() {
  podman "${podman_flags[@]}" image exists docker.io/library/debian:bookworm && return
  need_root
  rootfs=$(mktemp -d)
  debootstrap --variant=minbase bookworm "$rootfs"
  tar -C "$rootfs" -c . | podman "${podman_flags[@]}" import - docker.io/library/debian:bookworm
  rm -rf "$rootfs"
}

build() {
  ensure_podman
  ensure_base_image
  podman "${podman_flags[@]}" build --network host "${limits[@]}" -t "$image" -f docker/Dockerfile .
}

run() {
  mkdir -p runs/container
  podman "${podman_flags[@]}" run --rm --network host --ipc host "${limits[@]}" \
    -v "$PWD/runs/container:/results" "$image" "$@"
}

case "$what" in
  build) build ;;
  test) run bash -c "tests/run_all.sh" ;;
  main) run ;;
  all) build; run bash -c "tests/run_all.sh"; run ;;
  *) echo "container.sh: unknown step '$what' (build, test, main or all)" >&2; exit 2 ;;
esac
