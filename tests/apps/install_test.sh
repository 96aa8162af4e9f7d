#!/usr/bin/env bash
# An installed dwell works without its source tree: `cmake --install` into a
# scratch prefix, then, with the source tree (and the build tree inside it)
# hidden under an empty tmpfs in a private mount namespace, `dwell run` with its
# report and `import dwell` from the prefix.
#
#   tests/apps/install_test.sh BUILD_DIR SOURCE_DIR PYTHON_SUBDIR
# Exit 77 (skipped) where a mount namespace cannot be made (not root, or a
# container without CAP_SYS_ADMIN).
set -euo pipefail
build="$1"
src="$(cd "$2" && pwd)"
pysub="$3"
prefix="$(mktemp -d /tmp/dwell-install.XXXXXX)"
trap 'rm -rf "$prefix"' EXIT
case "$prefix" in "$src"/*) echo "install_test: the prefix $prefix lies inside the source tree" >&2; exit 1 ;; esac

cmake --install "$build" --prefix "$prefix" >/dev/null
pydir="$prefix/$pysub"
test -x "$prefix/bin/dwell" || { echo "install_test: no $prefix/bin/dwell" >&2; exit 1; }
test -f "$pydir/dwell/report/__main__.py" || { echo "install_test: no package in $pydir" >&2; exit 1; }
compgen -G "$pydir/_dwell*.so" >/dev/null || { echo "install_test: no _dwell module in $pydir" >&2; exit 1; }

if ! unshare --mount true 2>/dev/null; then
  echo "install_test: SKIP (cannot make a mount namespace here)"
  exit 77
fi
# Inside: the source tree is an empty directory; nothing of it can be read.
unshare --mount bash -euo pipefail -c '
  mount -t tmpfs -o size=1m none "$1"
  test -z "$(ls -A "$1")"
  cd /tmp
  "$2/bin/dwell" run ch3-sim --duration 2 -o "$2/runs/ch3" > "$2/run.log" 2>&1 || { cat "$2/run.log" >&2; exit 1; }
  test -f "$2/runs/ch3/report.html" || { echo "install_test: no report.html; dwell run said:" >&2; cat "$2/run.log" >&2; exit 1; }
  PYTHONPATH="$3" /usr/bin/python3 - "$2" <<PY
import sys
import dwell
prefix = sys.argv[1]
assert dwell.__file__.startswith(prefix), dwell.__file__
result = dwell.run("ch3-sim", duration_s=1.0)
assert result.metrics["ticks"] == 1001, result.metrics["ticks"]
print("installed dwell:", dwell.__file__)
PY
' install_test "$src" "$prefix" "$pydir"
echo "install_test: the installed dwell ran, reported and imported without $src"
