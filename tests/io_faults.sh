#!/bin/sh
# tests/io_faults.sh: shellbd under I/O faults.  Each fault must give one
# line on stderr naming the file and the problem, exit status 2 (the
# user's path: a directory, an unwritable place, a missing input) or 1 (the
# machine's: a full disk), leave no partial output and no temporary, and
# leave an existing result at the destination untouched.
#
#   directory     -o names a directory;
#   unwritable    -o in a directory without write permission (skipped as
#                 root, who has it anyway) and, for root, in /proc;
#   /dev/full     -o on a full device (a node of our own with the numbers
#                 of /dev/full as root, else a link to /dev/full), a link
#                 to /dev/full, and --final on it beside a good -o: ENOSPC
#                 at the flush, the device left alone (a rename over it
#                 would replace the node); solve's -o on it beside an
#                 existing --final, which must stay as it was;
#   symlink       -o through a symbolic link to a regular file: the file is
#                 replaced, the link kept;
#   vanished      an input that does not exist, a directory as input, an
#                 unreadable input (not as root);
#   tmpfs         a 64 kB tmpfs filled up by build and run (root with
#                 mount(8) only; otherwise SKIP lines and not counted);
#   stopped       run and solve stopped by SIGTERM while writing: they die
#                 of the signal and remove their temporaries; a SIGHUP that
#                 was ignored when the command started (nohup) stays
#                 ignored.  (SIGINT takes the same path, but a background
#                 command of a script starts with it ignored, so it cannot
#                 be sent from here.)
#
# Run by `make check` with SHELLBD and srcdir set; standalone:
# sh tests/io_faults.sh from the build tree.  Last line "N passed, M
# failed[, K skipped]".

SHELLBD=${SHELLBD:-./shellbd}

passed=0
failed=0
skipped=0
mounted=""

work=$(mktemp -d "${TMPDIR:-/tmp}/io_faults.XXXXXX") || {
  echo "io_faults: cannot create a temporary directory" >&2
  exit 1
}
cleanup() {
  [ -n "$mounted" ] && umount "$mounted" 2>/dev/null
  chmod -R u+rwx "$work" 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 1' HUP INT TERM

pass() { passed=$((passed + 1)); }
fail() { failed=$((failed + 1)); echo "FAIL: $*"; }
skip() { skipped=$((skipped + 1)); echo "SKIP: $*"; }

lines_of() { awk 'END { print NR }' "$1"; }

# expect STATUS NAME NEEDLE COMMAND...: exit STATUS, one stderr line that
# contains NEEDLE (a fixed string).
expect() {
  expected=$1 name=$2 needle=$3
  shift 3
  "$@" >"$work/stdout" 2>"$work/stderr"
  status=$?
  if [ "$status" -ne "$expected" ]; then
    fail "$name: exit status $status, expected $expected; stderr: $(cat "$work/stderr")"
  elif [ "$(lines_of "$work/stderr")" -ne 1 ]; then
    fail "$name: $(lines_of "$work/stderr") lines on stderr, expected 1: $(cat "$work/stderr")"
  elif ! grep -q -F -e "$needle" "$work/stderr"; then
    fail "$name: stderr does not name '$needle': $(cat "$work/stderr")"
  else
    pass
  fi
}

# no_temporaries NAME DIR: nothing named *.tmp.* left in DIR.
no_temporaries() {
  if ls -A "$2" 2>/dev/null | grep -q '\.tmp\.'; then
    fail "$1: temporaries left in $2: $(ls -A "$2" | grep '\.tmp\.' | tr '\n' ' ')"
  else
    pass
  fi
}

# unchanged NAME FILE COPY: FILE still has the content of COPY.
unchanged() {
  if cmp -s "$2" "$3"; then pass; else fail "$1: $2 was changed or removed"; fi
}

# A small network, and a "previous result" to protect.
net="$work/shell.net"
if ! "$SHELLBD" build --beads 40 --radius 1.414 --tau-build 1 -o "$net" \
     >/dev/null 2>"$work/build.err"; then
  echo "io_faults: cannot build the test network: $(cat "$work/build.err")" >&2
  exit 1
fi
printf 'an earlier result\n' >"$work/previous"
run_args="--force 1 --kT 0.001 --time 0.05 --sample-every 0.01"

# ---------------------------------------------------------------- directory
mkdir "$work/adir"
expect 2 "build -o a directory" "is a directory" \
  "$SHELLBD" build --beads 40 --radius 1.414 --tau-build 1 -o "$work/adir"
expect 2 "run -o a directory" "is a directory" \
  "$SHELLBD" run "$net" $run_args -o "$work/adir"
if [ -z "$(ls -A "$work/adir")" ]; then pass; else fail "directory case: files left in it"; fi

# ---------------------------------------------------------------- unwritable
if [ "$(id -u)" -ne 0 ]; then
  mkdir "$work/ro"
  cp "$work/previous" "$work/ro/s.net"
  chmod 555 "$work/ro"
  expect 2 "build -o in a read-only directory" "cannot create" \
    "$SHELLBD" build --beads 40 --radius 1.414 --tau-build 1 -o "$work/ro/s.net"
  unchanged "read-only directory" "$work/ro/s.net" "$work/previous"
  no_temporaries "read-only directory" "$work/ro"
  chmod 755 "$work/ro"
else
  skip "read-only directory: root may write anyway"
  expect 2 "build -o in /proc (root)" "cannot create" \
    "$SHELLBD" build --beads 40 --radius 1.414 --tau-build 1 \
    -o /proc/shellbd-io-faults.net
fi

# ---------------------------------------------------------------- /dev/full
# The device is reached through a node of our own (root: mknod c 1 7, the
# numbers of /dev/full) or a symbolic link to it, never as /dev/full
# itself: a shellbd built before the output fix renamed its temporary over
# the destination, and as root that replaced the system's /dev/full.
mkdir "$work/full"
full=""
if [ "$(id -u)" -eq 0 ] && mknod "$work/full/dev-full" c 1 7 2>/dev/null; then
  full="$work/full/dev-full"
elif [ -c /dev/full ]; then
  ln -s /dev/full "$work/full/dev-full"
  full="$work/full/dev-full"
fi
if [ -n "$full" ]; then
  expect 1 "build -o a full device" "No space left on device" \
    "$SHELLBD" build --beads 40 --radius 1.414 --tau-build 1 -o "$full"
  expect 1 "run -o a full device" "No space left on device" \
    "$SHELLBD" run "$net" $run_args -o "$full"
  if [ -c "$full" ] && [ "$(ls -A "$work/full")" = "dev-full" ]; then
    pass
  else
    fail "the full device was replaced, or temporaries were left beside it"
  fi
  if [ -c /dev/full ]; then
    ln -s /dev/full "$work/full/link.csv"
    expect 1 "run -o a symbolic link to /dev/full" "No space left on device" \
      "$SHELLBD" run "$net" $run_args -o "$work/full/link.csv"
    if [ -L "$work/full/link.csv" ] && [ -c /dev/full ]; then
      pass
    else
      fail "the link to /dev/full was replaced"
    fi
  fi
  cp "$work/previous" "$work/full/series.csv"
  expect 1 "run --final on a full device beside a good -o" "No space left on device" \
    "$SHELLBD" run "$net" $run_args -o "$work/full/series.csv" --final "$full"
  unchanged "--final on a full device" "$work/full/series.csv" "$work/previous"
  # solve writes --final before it commits its curve: the curve must fail
  # first, or the earlier --final file is replaced and then removed.
  cp "$work/previous" "$work/full/final.net"
  expect 1 "solve -o a full device beside a good --final" "No space left on device" \
    "$SHELLBD" solve "$net" --force 0 -o "$full" --final "$work/full/final.net"
  unchanged "solve: --final beside a full -o" "$work/full/final.net" "$work/previous"
  # merge's errors are merge's, not sweep's
  "$SHELLBD" sweep --beads 20 --radius 1 --force 0,1 --shells 1 --tau-build 0.2 \
    --tau-zero 0.05 --tau-sim 0.05 --window 0.1 --sample-every 0.01 --quiet \
    -o "$work/full/tiny.csv" >/dev/null 2>&1 || fail "the tiny sweep for merge"
  expect 1 "merge -o a full device" "shellbd merge: " \
    "$SHELLBD" merge "$work/full/tiny.csv.work" -o "$full" \
    --shells-output "$work/full/tiny-shells.csv"
  rm -rf "$work/full/tiny.csv.work" "$work/full/tiny.csv" "$work/full/tiny-shells.csv"
  no_temporaries "full device cases" "$work/full"
else
  skip "a full device: /dev/full is not a character device here"
fi

# ---------------------------------------------------------------- symlink
mkdir "$work/link"
cp "$work/previous" "$work/link/real.net"
ln -s real.net "$work/link/s.net"
if "$SHELLBD" build --beads 40 --radius 1.414 --tau-build 1 -o "$work/link/s.net" \
     >/dev/null 2>"$work/stderr" && [ -L "$work/link/s.net" ] \
   && head -n 1 "$work/link/real.net" | grep -q '^# shellbd network$'; then
  pass
else
  fail "-o through a symbolic link: the link or its file is wrong; $(cat "$work/stderr")"
fi
no_temporaries "symbolic link" "$work/link"

# ---------------------------------------------------------------- vanished
mkdir "$work/gone"
expect 2 "run a missing network" "cannot open" \
  "$SHELLBD" run "$work/gone/shell.net" $run_args -o "$work/gone/s.csv"
expect 2 "info a missing network" "cannot open" \
  "$SHELLBD" info "$work/gone/shell.net"
expect 2 "info a directory" "cannot read: Is a directory" "$SHELLBD" info "$work/gone"
expect 2 "linescan a missing file" "gone/scan.csv" \
  "$SHELLBD" linescan "$work/gone/scan.csv"
if [ -z "$(ls -A "$work/gone")" ]; then pass; else fail "vanished inputs: files left behind"; fi
if [ "$(id -u)" -ne 0 ]; then
  cp "$net" "$work/unreadable.net"
  chmod 000 "$work/unreadable.net"
  expect 2 "info an unreadable network" "Permission denied" \
    "$SHELLBD" info "$work/unreadable.net"
else
  skip "unreadable input: root reads anyway"
fi

# ---------------------------------------------------------------- tmpfs
tiny="$work/tiny"
mkdir "$tiny"
if [ "$(id -u)" -eq 0 ] && mount -t tmpfs -o size=64k tmpfs "$tiny" 2>/dev/null; then
  mounted="$tiny"
  cp "$net" "$tiny/old.net"
  cp "$net" "$work/old.net"
  # 400 beads: some 100 kB of network file, more than the 64 kB there
  expect 1 "build onto a full tmpfs" "write failed" \
    "$SHELLBD" build --beads 400 --radius 4.472 --tau-build 1 -o "$tiny/old.net"
  unchanged "build onto a full tmpfs" "$tiny/old.net" "$work/old.net"
  no_temporaries "build onto a full tmpfs" "$tiny"
  # 5000 rows of some 300 bytes: 1.5 MB of series
  expect 1 "run onto a full tmpfs" "write failed" \
    "$SHELLBD" run "$net" --force 1 --kT 0.001 --time 2.5 --sample-every 0.0005 \
    -o "$tiny/series.csv"
  if [ ! -e "$tiny/series.csv" ]; then pass; else fail "run onto a full tmpfs: partial series left"; fi
  no_temporaries "run onto a full tmpfs" "$tiny"
else
  skip "tmpfs of 64 kB: needs root and mount(8)"
fi

# ---------------------------------------------------------------- stopped
stop="$work/stop"
mkdir "$stop"
# started NAME: wait (up to 10 s) until the command in the background, $pid,
# has its temporary in $stop; false if it ended or never made one.
started() {
  tries=0
  until ls -A "$stop" | grep -q '\.tmp\.'; do
    tries=$((tries + 1))
    if [ $tries -gt 200 ] || ! kill -0 $pid 2>/dev/null; then
      fail "$1: no temporary appeared while it ran"
      return 1
    fi
    sleep 0.05
  done
}
# stopped NAME SIGNAL STATUS COMMAND...: COMMAND (writing into $stop/out,
# where an earlier result lies) is sent SIGNAL once its temporary exists; it
# must die of it (exit status STATUS = 128 + the signal's number), leave no
# temporary and leave the earlier result as it was.
stopped() {
  name=$1 signal=$2 expected=$3
  shift 3
  cp "$work/previous" "$stop/out"
  "$@" >/dev/null 2>"$work/stderr" &
  pid=$!
  started "$name" || { kill -s KILL $pid 2>/dev/null; wait $pid 2>/dev/null; return; }
  kill -s "$signal" $pid
  wait $pid 2>/dev/null
  status=$?
  if [ "$status" -ne "$expected" ]; then
    fail "$name: exit status $status, expected $expected; stderr: $(cat "$work/stderr")"
  else
    pass
  fi
  no_temporaries "$name" "$stop"
  unchanged "$name" "$stop/out" "$work/previous"
}
long_run="--force 1 --kT 0.001 --time 1e6 --sample-every 0.01"
stopped "run stopped by SIGTERM" TERM 143 "$SHELLBD" run "$net" $long_run -o "$stop/out"
stopped "solve stopped by SIGTERM" TERM 143 \
  "$SHELLBD" solve "$net" --force 0:0.0001:50 -o "$stop/out"
# Under nohup the command must not die of SIGHUP: its ignored disposition
# is kept (the clean-up handler goes only over the default action).
cp "$work/previous" "$stop/out"
(trap '' HUP; exec "$SHELLBD" run "$net" $long_run -o "$stop/out") >/dev/null 2>&1 &
pid=$!
if started "run with SIGHUP ignored"; then
  kill -s HUP $pid
  sleep 0.5
  if kill -0 $pid 2>/dev/null; then pass; else fail "run with SIGHUP ignored: died of SIGHUP"; fi
  kill -s TERM $pid
  wait $pid 2>/dev/null
  no_temporaries "run with SIGHUP ignored, then SIGTERM" "$stop"
else
  kill -s KILL $pid 2>/dev/null
  wait $pid 2>/dev/null
fi

# ---------------------------------------------------------------- unsafe inputs refused
# Huge, sparse and binary inputs are refused at their first line without
# being read whole: every reader goes line by line with a bounded line
# length (parse.h: SHELLBD_LINE_MAX = 1 MiB).  The files are sparse (truncate
# -s: 2 GB of holes, no disk used) and each command runs under ulimit -v of
# 1 GB: reading one whole would fail its allocation, not give the message.
mkdir "$work/big"
truncate -s 2G "$work/big/nul.net" 2>/dev/null
if [ -f "$work/big/nul.net" ] && (ulimit -v 1048576 && "$SHELLBD" --version) >/dev/null 2>&1; then
  bounded() { (ulimit -v 1048576; exec "$@"); }
  for c in info fit linescan; do
    expect 2 "$c a 2 GB NUL-filled file" "nul.net:1: a NUL byte: not a text file" \
      bounded "$SHELLBD" $c "$work/big/nul.net"
  done
  expect 2 "compare a 2 GB NUL-filled file" "nul.net:1: a NUL byte" \
    bounded "$SHELLBD" compare "$work/big/nul.net" "$work/big/nul.net"
  expect 2 "import a 2 GB NUL-filled file" "nul.net:1: a NUL byte" \
    bounded "$SHELLBD" import "$work/big/nul.net" --bonds "$work/big/nul.net" -o "$work/big/x.net"
  # a valid header, then a 2 GB hole where the positions should be
  sed '/^\[positions\]$/q' "$net" >"$work/big/hole.net"
  header_lines=$(lines_of "$work/big/hole.net")
  truncate -s 2G "$work/big/hole.net"
  expect 2 "info a header and a 2 GB hole" "hole.net:$((header_lines + 1)): a NUL byte" \
    bounded "$SHELLBD" info "$work/big/hole.net"
  # one line of 2 MiB (real bytes): longer than any line shellbd reads
  awk 'BEGIN { s = "0123456789abcdef"; while (length(s) < 2097152) s = s s; print s }' \
    >"$work/big/long.csv"
  expect 2 "fit a 2 MiB line" "long.csv:1: a line longer than 1048576 bytes" \
    bounded "$SHELLBD" fit "$work/big/long.csv"
  rm -f "$work/big/nul.net" "$work/big/hole.net" "$work/big/long.csv"
  if [ -z "$(ls -A "$work/big")" ]; then pass; else fail "big inputs: files left: $(ls -A "$work/big")"; fi
else
  skip "sparse files or ulimit -v not available"
fi
# A directory is "Is a directory" for every reader (info had it already).
mkdir "$work/dir"
expect 2 "fit a directory" "cannot read: Is a directory" "$SHELLBD" fit "$work/dir"
expect 2 "compare a directory" "cannot read: Is a directory" \
  "$SHELLBD" compare "$work/dir" "$work/dir"
expect 2 "linescan a directory" "cannot read: Is a directory" "$SHELLBD" linescan "$work/dir"
expect 2 "import a directory" "cannot read: Is a directory" \
  "$SHELLBD" import "$work/dir" --bonds "$work/dir" -o "$work/x.net"

# The jobs of `sweep --jobs 2` die with the sweep, also when it is killed by
# SIGKILL (PR_SET_PDEATHSIG: they get SIGTERM and checkpoint), and the
# study resumed from their checkpoints is bit-identical to one run whole.
# Linux only (the jobs are found through /proc).
jobs_of() { # the children of process $1
  for stat in /proc/[0-9]*/stat; do
    awk -v p="$1" '$4 == p { print $1 }' "$stat" 2>/dev/null
  done
}
alive() { # process $1 exists and is not a zombie
  [ -r "/proc/$1/stat" ] && [ "$(awk '{ print $3 }' "/proc/$1/stat" 2>/dev/null)" != Z ]
}
if [ -r /proc/self/stat ]; then
  mkdir "$work/orphan" "$work/whole"
  study="--beads 40 --radius 1.414 --force 0,2 --kT 1e-3 --shells 1 --tau-build 1 \
    --tau-zero 1 --tau-sim 400 --window 100 --quiet --jobs 2"
  "$SHELLBD" sweep $study -o "$work/orphan/curve.csv" >/dev/null 2>&1 &
  pid=$!
  kids=""
  for tick in 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20; do
    kids=$(jobs_of $pid)
    [ "$(echo $kids | wc -w)" -eq 2 ] && break
    sleep 0.25
  done
  sleep 0.5
  kill -s KILL $pid
  wait $pid 2>/dev/null
  orphans=$kids
  for tick in 1 2 3 4 5 6 7 8 9 10; do
    orphans=""
    for k in $kids; do alive "$k" && orphans="$orphans $k"; done
    [ -z "$orphans" ] && break
    sleep 0.3
  done
  if [ -n "$kids" ] && [ -z "$orphans" ]; then
    pass
  else
    fail "sweep --jobs 2 killed by SIGKILL: jobs '$kids', still running 3 s later: '$orphans'"
    for k in $orphans; do kill -s KILL "$k" 2>/dev/null; done
  fi
  if ls "$work/orphan/curve.csv.work" | grep -q '^checkpoint-'; then
    pass
  else
    fail "sweep --jobs 2 killed by SIGKILL: no checkpoint left by the jobs: $(ls "$work/orphan/curve.csv.work" | tr '\n' ' ')"
  fi
  if "$SHELLBD" sweep $study --resume -o "$work/orphan/curve.csv" >/dev/null 2>&1 \
     && "$SHELLBD" sweep $study -o "$work/whole/curve.csv" >/dev/null 2>&1 \
     && grep -v '^# command' "$work/orphan/curve.csv" >"$work/orphan/a" \
     && grep -v '^# command' "$work/whole/curve.csv" >"$work/orphan/b" \
     && cmp -s "$work/orphan/a" "$work/orphan/b" \
     && grep -v '^# command' "$work/orphan/curve-shells.csv" >"$work/orphan/a" \
     && grep -v '^# command' "$work/whole/curve-shells.csv" >"$work/orphan/b" \
     && cmp -s "$work/orphan/a" "$work/orphan/b"; then
    pass
  else
    fail "sweep --jobs 2 killed, then --resume: not the bits of the whole run"
  fi
else
  skip "orphaned jobs: no /proc"
fi

if [ "$skipped" -gt 0 ]; then
  echo "$passed passed, $failed failed, $skipped skipped"
else
  echo "$passed passed, $failed failed"
fi
[ "$failed" -eq 0 ]
