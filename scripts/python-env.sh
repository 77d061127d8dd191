#!/usr/bin/env bash
# Makes (once) a Python virtual environment under the build tree with the PyPI packages the
# Python tests and the report use, and prints the path of its interpreter. The packages are the
# report package's pinned dependencies (reports/pyproject.toml); the package itself is used in
# place from the checkout, so a change to it needs no reinstall.
set -euo pipefail
build=${1:-build}
venv="$build/pyenv"
pyproject="$(cd "$(dirname "$0")/.." && pwd)/reports/pyproject.toml"
stamp="$venv/.installed-$(md5sum "$pyproject" | cut -c1-12)"
if [ ! -f "$stamp" ]; then
  python3 -m venv "$venv" >&2
  "$venv/bin/python" -c 'import sys, tomllib; print("\n".join(tomllib.load(open(sys.argv[1], "rb"))["project"]["dependencies"]))' \
    "$pyproject" > "$venv/requirements.txt"
  "$venv/bin/pip" install -q --disable-pip-version-check -r "$venv/requirements.txt" >&2
  touch "$stamp"
fi
echo "$venv/bin/python"
