#!/bin/sh
# tests/sanitize.sh: `make check` (the unit tests, the fast verification
# tier, the shell tests and the fuzz regressions) built with
# AddressSanitizer and UndefinedBehaviorSanitizer, out of tree.
#
#   sh tests/sanitize.sh [--programs] [BUILD_DIR]
#
# from the source tree, or anywhere with SRCDIR set; BUILD_DIR defaults to
# a new directory in $TMPDIR.  --programs runs `make check-programs`
# instead of `make check`: the Check unit tests (the fuzz regressions among
# them) and the verification programs, without the shell tests, which run
# the instrumented CLI for 15-25 minutes (what .ci/run does;
# docs/robustness.md).  Configures with
#   CFLAGS="-fsanitize=address,undefined,float-cast-overflow
#           -fno-sanitize-recover=all -fno-omit-frame-pointer -g -O1"
# and --disable-shared (no libtool wrapper between the sanitizer runtime and
# the program), so that any report fails the test that triggered it.  CC
# defaults to gcc (clang works too: CC=clang sh tests/sanitize.sh).
# LeakSanitizer is on (detect_leaks=1): a leak fails the test as well.
set -eu

target=check
if [ "${1:-}" = "--programs" ]; then
  target=check-programs
  shift
fi
SRCDIR=${SRCDIR:-$(cd "$(dirname "$0")/.." && pwd)}
BUILD=${1:-$(mktemp -d "${TMPDIR:-/tmp}/shellbd-sanitize.XXXXXX")}
echo "sanitize: building in $BUILD"
CC=${CC:-gcc}
JOBS=${JOBS:-2}
# float-cast-overflow is part of clang's "undefined" but not of gcc's
flags="-fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer -g -O1"

ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1}
UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export ASAN_OPTIONS UBSAN_OPTIONS

mkdir -p "$BUILD"
if [ -f "$SRCDIR/config.status" ]; then
  # configured in place (./quickstart): a second, out-of-tree build needs a
  # pristine tree, so take the distribution's files (`make distdir`)
  (cd "$SRCDIR" && make distdir distdir="$BUILD/src" >"$BUILD/distdir.out" 2>&1) \
    || { tail -n 20 "$BUILD/distdir.out"; exit 1; }
  SRC=$BUILD/src
else
  [ -x "$SRCDIR/configure" ] || (cd "$SRCDIR" && autoreconf -fi)
  SRC=$SRCDIR
fi
mkdir -p "$BUILD/build"
cd "$BUILD/build"
"$SRC/configure" --disable-shared CC="$CC" CFLAGS="$flags" \
  LDFLAGS="-fsanitize=address,undefined,float-cast-overflow" >configure.out \
  || { tail -n 20 config.log; exit 1; }
make -j"$JOBS" >make.out 2>&1 || { tail -n 40 make.out; exit 1; }
if ! make -j"$JOBS" "$target" >check.out 2>&1; then
  grep -E '^(FAIL|ERROR)' check.out || true
  for log in tests/*.log verify/*.log; do
    [ -f "$log" ] || continue
    if grep -q -E 'ERROR: AddressSanitizer|runtime error|ERROR: LeakSanitizer|^FAIL' "$log"; then
      echo "---- $log"
      grep -E -A 20 'ERROR: AddressSanitizer|runtime error|ERROR: LeakSanitizer|^FAIL' "$log" | head -n 60
    fi
  done
  tail -n 30 check.out
  exit 1
fi
if [ "$target" = check ]; then
  sed -n '/^Check summaries/,$p' check.out
else
  # the harness's summary: the counts of PASS, FAIL, ... over the programs
  sed -n '/^# TOTAL:/,/^# ERROR:/p' check.out
  for log in tests/check_*.log; do
    printf '  %s: %s\n' "${log%.log}" \
      "$(grep -E '[0-9]+%: Checks: [0-9]+' "$log" | tail -n 1)"
  done
fi
echo "sanitize: make $target passed under -fsanitize=address,undefined,float-cast-overflow ($CC)"
