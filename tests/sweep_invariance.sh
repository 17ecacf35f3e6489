#!/bin/sh
# tests/sweep_invariance.sh: a sweep's merged result is bit-identical however
# its tasks were run (issue 4): one process, two jobs, three slices merged,
# a run killed mid-way and resumed, and (when built) two MPI ranks.  Only the
# "# command" provenance line may differ.  Last line: "N passed, M failed".
# Run from the source directory or with srcdir set (verify/lib.sh).
set -u
SHELLBD=${SHELLBD:-./shellbd}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/shellbd-sweep.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
# Each invariance is check 15 of the verification suite (verify/lib.sh):
# a correctness check whose measured value is 0 when the results are
# identical and 1 when they differ.
. "${srcdir:-.}/verify/lib.sh"
verify_begin sweep_invariance
checks=0
invariance() {
  checks=$((checks + 1))
  verify_report "invariance-$checks" 15 correctness within "$2" \
    "sweep of N = 80, 3 tensions, 3 shells, every stage present" 0 \
    "bit identity of the merged curve and per-shell table" 0 "exact" "$1" - ""
}
ok() { invariance 0 "$1"; }
bad() { invariance 1 "$1"; }
same() { # same data in two curves, provenance aside
  grep -v '^# command' "$1" > "$tmp/a.cmp"
  grep -v '^# command' "$2" > "$tmp/b.cmp"
  cmp -s "$tmp/a.cmp" "$tmp/b.cmp"
}

# Small and short, but every stage present: under 1 s per task, 9 tasks.
args="--beads 80 --radius 2 --force 0,5,10 --shells 3 --tau-build 10 \
 --tau-zero 10 --tau-sim 60 --window 20 --quiet"

mkdir "$tmp/one" "$tmp/two" "$tmp/slices" "$tmp/resume"
if $SHELLBD sweep $args -o "$tmp/one/curve.csv" > /dev/null; then
  ok "one process"
else
  bad "one process: exit $?"
fi

if $SHELLBD sweep $args --jobs 2 -o "$tmp/two/curve.csv" > /dev/null \
   && same "$tmp/one/curve.csv" "$tmp/two/curve.csv" \
   && same "$tmp/one/curve-shells.csv" "$tmp/two/curve-shells.csv"; then
  ok "--jobs 2 equals one process bit for bit"
else
  bad "--jobs 2 differs from one process"
fi

status=0
for i in 0 1 2; do
  $SHELLBD sweep $args --task $i/3 --workdir "$tmp/slices/w$i" \
    -o "$tmp/slices/curve.csv" > /dev/null || status=1
done
if [ $status -eq 0 ] && [ ! -f "$tmp/slices/curve.csv" ] \
   && $SHELLBD merge "$tmp/slices/w0" "$tmp/slices/w1" "$tmp/slices/w2" \
        -o "$tmp/slices/curve.csv" > /dev/null \
   && same "$tmp/one/curve.csv" "$tmp/slices/curve.csv"; then
  ok "three slices merged equal one process"
else
  bad "three slices merged differ (or a slice wrote the curve early)"
fi

# Slurm array variables select the slice when --task is not given.
if SLURM_ARRAY_TASK_ID=4 SLURM_ARRAY_TASK_MIN=3 SLURM_ARRAY_TASK_COUNT=3 \
     $SHELLBD sweep $args --workdir "$tmp/slices/slurm" -o "$tmp/slices/x.csv" \
     > "$tmp/slurm.out" && grep -q 'slice 1/3' "$tmp/slurm.out"; then
  ok "SLURM_ARRAY_TASK_ID/MIN/COUNT choose slice 1 of 3"
else
  bad "Slurm array variables not honoured"
fi

# Killed mid-way by SIGINT, then resumed: the same bits as the uninterrupted
# run.  A signal that lands in the last chunk of a task stops the sweep
# cleanly between tasks without a checkpoint; then the resumed run is killed
# again, until one stop has left a checkpoint (a task stopped mid-way).
resume_flag=
stopped=0
checkpoints=0
for attempt in 1 2 3 4; do
  $SHELLBD sweep $args $resume_flag -o "$tmp/resume/curve.csv" > /dev/null 2>&1 &
  pid=$!
  sleep 2
  kill -INT $pid 2> /dev/null
  wait $pid
  stopped=$?
  resume_flag=--resume
  checkpoints=$(ls "$tmp/resume/curve.csv.work" | grep -c '^checkpoint-')
  [ $stopped -eq 3 ] && [ "$checkpoints" -ge 1 ] && break
  [ $stopped -ne 3 ] && break
done
if [ $stopped -eq 3 ] && [ "$checkpoints" -ge 1 ] && [ ! -f "$tmp/resume/curve.csv" ]; then
  ok "SIGINT mid-task (attempt $attempt): exit 3, a checkpoint, no curve"
else
  bad "SIGINT mid-task: exit $stopped, $checkpoints checkpoint(s) after $attempt attempt(s)"
fi
if $SHELLBD sweep $args -o "$tmp/resume/curve.csv" > /dev/null 2>&1; then
  bad "a second run without --resume was accepted"
else
  ok "a second run without --resume is refused"
fi
if $SHELLBD sweep $args --resume -o "$tmp/resume/curve.csv" > /dev/null \
   && same "$tmp/one/curve.csv" "$tmp/resume/curve.csv" \
   && same "$tmp/one/curve-shells.csv" "$tmp/resume/curve-shells.csv"; then
  ok "resumed run equals the uninterrupted one bit for bit"
else
  bad "resumed run differs"
fi

# MPI: two ranks on this machine, when the MPI driver was built.
SHELLBD_MPI=${SHELLBD_MPI:-}
if [ -n "$SHELLBD_MPI" ] && [ -x "$SHELLBD_MPI" ]; then
  mkdir "$tmp/mpi"
  if mpirun --allow-run-as-root --oversubscribe -np 2 "$SHELLBD_MPI" sweep $args \
       -o "$tmp/mpi/curve.csv" > /dev/null 2>&1 \
     && same "$tmp/one/curve.csv" "$tmp/mpi/curve.csv"; then
    ok "mpirun -np 2 equals one process"
  else
    bad "mpirun -np 2 differs or failed"
  fi
fi

verify_end
exit $?
