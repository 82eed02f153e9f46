#!/bin/sh
# ParaView opens the VTK XML files sphaml writes: WRITER writes them into DIR, SCRIPT checks them
# under pvpython. Skipped (exit 77) where pvpython is not installed: ParaView is not part of the
# set-up (too large for CI); Debian's python3-paraview brings it.
#
#     sh paraview_reads_vtk_xml.sh WRITER SCRIPT DIR
if ! command -v pvpython >/dev/null 2>&1; then
  echo "SKIP: pvpython not installed (Debian: python3-paraview)"
  exit 77
fi
set -e
rm -rf "$3"
mkdir -p "$3"
"$1" "$3"
exec pvpython "$2" "$3"
