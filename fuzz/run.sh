#!/bin/sh
# fuzz/run.sh: builds the libFuzzer targets of fuzz/ and runs each for
# FUZZ_SECONDS (default 60) on its seed corpus: `make fuzz-smoke`.
#
# The library is compiled again with clang and -fsanitize=fuzzer-no-link,
# address,undefined (UBSan findings abort, so they count as crashes), each
# target fuzz/fuzz_<name>.c is linked with -fsanitize=fuzzer.  Work goes to
# fuzz-out/ in the build tree: the grown corpus (fuzz-out/corpus/<name>;
# the seeds in fuzz/corpus/<name> are read, never written), crash and hang
# inputs (fuzz-out/crashes/<name>-*), and one log per target.  A crash or a
# hang fails the run and names the input: replay it with
#   fuzz-out/bin/fuzz_<name> fuzz-out/crashes/<name>-crash-...
# then store it under tests/fuzz-regressions/<name>/ (docs/robustness.md).
#
# Set by the Makefile (make fuzz-smoke): FUZZ_CC, FUZZ_CPPFLAGS, FUZZ_LIBS,
# FUZZ_LIB_SOURCES, FUZZ_TARGETS, srcdir.  Optional:
# FUZZ_SECONDS, FUZZ_JOBS (targets run at the same time, default 1; the
# whole run takes about the compilation plus
# FUZZ_SECONDS * ceil(targets / FUZZ_JOBS)), FUZZ_FLAGS (more libFuzzer
# flags).
set -u

srcdir=${srcdir:-.}
FUZZ_CC=${FUZZ_CC:-clang}
FUZZ_SECONDS=${FUZZ_SECONDS:-60}
FUZZ_JOBS=${FUZZ_JOBS:-1}
FUZZ_FLAGS=${FUZZ_FLAGS:-}
out=fuzz-out
sanitize="-fsanitize=address,undefined -fno-sanitize-recover=undefined"
cflags="-std=c11 -g -O1 -fno-omit-frame-pointer $sanitize"

case $FUZZ_JOBS in
  '' | *[!0-9]* | 0)
    echo "fuzz-smoke: FUZZ_JOBS: expected a positive integer, got '$FUZZ_JOBS'" >&2
    exit 1 ;;
esac
if ! command -v "$FUZZ_CC" >/dev/null 2>&1; then
  echo "fuzz-smoke: $FUZZ_CC not found (Debian: apt-get install clang-14 libclang-rt-14-dev; make fuzz-smoke FUZZ_CC=clang-14)" >&2
  exit 1
fi

mkdir -p "$out/obj" "$out/bin" "$out/crashes" "$out/corpus" || exit 1

# The library, instrumented for coverage (the targets link no CLI file).
objects=""
for s in $FUZZ_LIB_SOURCES fuzz/fuzz_common.c; do
  case $s in *.c) ;; *) continue ;; esac
  o="$out/obj/$(echo "$s" | tr '/' '_' | sed 's/\.c$/.o/')"
  if [ ! -f "$o" ] || [ "$srcdir/$s" -nt "$o" ]; then
    echo "  FUZZCC   $s"
    # shellcheck disable=SC2086
    $FUZZ_CC $FUZZ_CPPFLAGS $cflags -fsanitize=fuzzer-no-link \
      -c "$srcdir/$s" -o "$o" || exit 1
  fi
  objects="$objects $o"
done

for t in $FUZZ_TARGETS; do
  echo "  FUZZLD   fuzz/fuzz_$t.c"
  # shellcheck disable=SC2086
  $FUZZ_CC $FUZZ_CPPFLAGS $cflags -DSHELLBD_FUZZ_LIBFUZZER -fsanitize=fuzzer \
    "$srcdir/fuzz/fuzz_$t.c" $objects $FUZZ_LIBS -o "$out/bin/fuzz_$t" \
    || exit 1
  mkdir -p "$out/corpus/$t" || exit 1
done

# fuzz_one T: runs target T, its exit status to fuzz-out/fuzz_T.rc.
fuzz_one() {
  # -timeout: an input taking 10 s is a hang; -rss_limit_mb: a run above
  # 2 GB is a leak or an unchecked allocation; stderr of the targets'
  # one-line error messages is closed (-close_fd_mask=2), libFuzzer's own
  # reports still appear.
  # shellcheck disable=SC2086
  "$out/bin/fuzz_$1" -max_total_time="$FUZZ_SECONDS" -timeout=10 \
    -rss_limit_mb=2048 -max_len=65536 -close_fd_mask=2 -print_final_stats=1 \
    -artifact_prefix="$out/crashes/$1-" $FUZZ_FLAGS \
    "$out/corpus/$1" "$srcdir/fuzz/corpus/$1" >"$out/fuzz_$1.log" 2>&1
  echo $? >"$out/fuzz_$1.rc"
}

# FUZZ_JOBS targets at a time (each runs for the same time, so in rounds)
running=0
for t in $FUZZ_TARGETS; do
  rm -f "$out/fuzz_$t.rc"
  echo "  FUZZ     $t for ${FUZZ_SECONDS}s (log $out/fuzz_$t.log)"
  fuzz_one "$t" &
  running=$((running + 1))
  if [ "$running" -ge "$FUZZ_JOBS" ]; then
    wait
    running=0
  fi
done
wait

status=0
summary=""
for t in $FUZZ_TARGETS; do
  log="$out/fuzz_$t.log"
  rc=$(cat "$out/fuzz_$t.rc" 2>/dev/null || echo "none")
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  units=$(ls "$out/corpus/$t" | wc -l)
  seeds=$(ls "$srcdir/fuzz/corpus/$t" | wc -l)
  line="$t: ${execs:-?} execs, corpus $seeds seeds + $units new, exit $rc"
  if [ "$rc" != 0 ]; then
    status=1
    line="$line: FAILED: $(ls "$out/crashes" | grep "^$t-" | tr '\n' ' ')"
    grep -m 3 -E 'ERROR|runtime error|fuzz [a-z]+:' "$log" | sed 's/^/    /'
  fi
  summary="$summary
  $line"
done
echo "fuzz-smoke:$summary"
exit $status
