#!/usr/bin/env bash
# Loads every URDF of example-robot-data (github.com/Gepetto/example-robot-data) with
# mcmotion's reader, fixed and free-flyer base, and prints a Markdown table
# `URDF | fixed base | free-flyer base` with "ok (N dof)" or the error message.
#
# Usage: tests/public_robots.sh            # installs into a temporary venv, removed after
#        MCMOTION_PUBLIC_ROBOTS=<dir> tests/public_robots.sh   # use URDFs already on disk
#
# Needs python3 with venv and network access to PyPI. The PyPI package `example-robot-data`
# is a cmeel wheel: its robots land in
# <venv>/lib/python3.X/site-packages/cmeel.prefix/share/example-robot-data/robots/*/
# (most under urdf/, some under robots/; the test searches the tree for *.urdf).
# Nothing is copied into the repository. The Rust side is the #[ignore]d test
# core/tests/public_robots.rs; it fails only on a panic or a non-finite loaded model.
set -euo pipefail
cd "$(dirname "$0")/.."

if [[ -z "${MCMOTION_PUBLIC_ROBOTS:-}" ]]; then
    tmp=$(mktemp -d)
    trap 'rm -rf "$tmp"' EXIT
    python3 -m venv "$tmp/venv"
    timeout 600 "$tmp/venv/bin/pip" install --quiet example-robot-data
    MCMOTION_PUBLIC_ROBOTS=$(find "$tmp/venv" -type d -path '*share/example-robot-data/robots' | head -n 1)
    if [[ -z "$MCMOTION_PUBLIC_ROBOTS" ]]; then
        echo "example-robot-data installed no share/example-robot-data/robots directory" >&2
        exit 1
    fi
fi
export MCMOTION_PUBLIC_ROBOTS
echo "URDFs from $MCMOTION_PUBLIC_ROBOTS" >&2
cargo test -q -p mcmotion-core --test public_robots -- --ignored --nocapture public_robots_load
