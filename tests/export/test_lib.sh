# Sourced by the export tests' scripts (with the aerofrac binary as $1): the binary, the system
# Python (Debian's vtkmodules, from python3-paraview or python3-vtk9, live there), a scratch folder removed at exit and entered, and
# `no MESSAGE`, which counts a failure.
set -u
bin=$(realpath "$1")
py=/usr/bin/python3; [[ -x $py ]] || py=python3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
no() { echo "FAIL $*"; fail=$((fail + 1)); }
cd "$tmp"
