#!/bin/sh
# tests/sweep_invariance.sh: a sweep's merged result is bit-identical however
# its tasks were run: one process, two jobs, three slices merged,
# a run killed mid-way and resumed, and (when built) two MPI ranks, also
# resuming a stopped serial run through verify_sweep.  Only the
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
# How many attempts it took depends on the machine's load, so it is an INFO
# line, not part of the claim (the report's rows stay the same run to run).
verify_info "SIGINT mid-task: $attempt attempt(s), the last exit $stopped with $checkpoints checkpoint(s)"
if [ $stopped -eq 3 ] && [ "$checkpoints" -ge 1 ] && [ ! -f "$tmp/resume/curve.csv" ]; then
  ok "SIGINT mid-task: exit 3, a checkpoint, no curve"
else
  bad "SIGINT mid-task: exit $stopped, $checkpoints checkpoint(s) after $attempt attempt(s)"
fi
if $SHELLBD sweep $args -o "$tmp/resume/curve.csv" > /dev/null 2>&1; then
  bad "a second run without --resume was accepted"
else
  ok "a second run without --resume is refused"
fi
# The stopped state, for the partial archive's checks below.
mkdir "$tmp/stopped"
cp -R "$tmp/resume/curve.csv.work" "$tmp/stopped/" || bad "cannot copy the stopped work directory"
if $SHELLBD sweep $args --resume -o "$tmp/resume/curve.csv" > /dev/null \
   && same "$tmp/one/curve.csv" "$tmp/resume/curve.csv" \
   && same "$tmp/one/curve-shells.csv" "$tmp/resume/curve-shells.csv"; then
  ok "resumed run equals the uninterrupted one bit for bit"
else
  bad "resumed run differs"
fi

# ---- the nucleus (sweep --nucleus) -----------------------------------------
# A small filled shell (N = 80, R = 2; 12 polymer beads, about the paper's
# 10 % volume fraction; 1 cross-link, 3 tethers): the same bits for one
# process, two jobs and two slices merged, and a stopped run resumed; filled
# and empty shells refused wherever a study could mix them.
nargs="--nucleus --beads 80 --radius 2 --polymer-beads 12 --crosslinks 1 \
 --tethers 3 --tether-margin 0.5 --tau-polymer 5 --force 0,5,10 --shells 2 \
 --tau-build 10 --tau-zero 10 --tau-sim 20 --window 20 --quiet"
eargs="--beads 80 --radius 2 --z 4 --force 0,5,10 --shells 2 --tau-build 10 \
 --tau-zero 10 --tau-sim 20 --window 20 --quiet"
mkdir "$tmp/n1" "$tmp/n2" "$tmp/nslices" "$tmp/nres" "$tmp/e1"
if $SHELLBD sweep $nargs -o "$tmp/n1/curve.csv" > /dev/null \
   && grep -q '^# interior = nucleus-' "$tmp/n1/curve.csv" \
   && grep -q '^# nucleus.polymer_beads = 12$' "$tmp/n1/curve-shells.csv" \
   && grep -v '^#' "$tmp/n1/curve.csv" | head -n 1 | grep -q ',interior$' \
   && [ "$(grep -v '^#' "$tmp/n1/curve-shells.csv" | awk -F, 'NR > 1 && $NF != "nucleus"' | wc -l)" -eq 0 ]
then
  ok "nucleus: one process; tables marked filled (# interior, interior column)"
else
  bad "nucleus: one process failed or its tables are not marked"
fi
if $SHELLBD sweep $nargs --jobs 2 -o "$tmp/n2/curve.csv" > /dev/null \
   && same "$tmp/n1/curve.csv" "$tmp/n2/curve.csv" \
   && same "$tmp/n1/curve-shells.csv" "$tmp/n2/curve-shells.csv"; then
  ok "nucleus: --jobs 2 equals one process bit for bit"
else
  bad "nucleus: --jobs 2 differs from one process"
fi
status=0
for i in 0 1; do
  $SHELLBD sweep $nargs --task $i/2 --workdir "$tmp/nslices/w$i" \
    -o "$tmp/nslices/curve.csv" > /dev/null || status=1
done
if [ $status -eq 0 ] && $SHELLBD merge "$tmp/nslices/w0" "$tmp/nslices/w1" \
     -o "$tmp/nslices/curve.csv" > /dev/null \
   && same "$tmp/n1/curve.csv" "$tmp/nslices/curve.csv"; then
  ok "nucleus: two slices merged equal one process"
else
  bad "nucleus: two slices merged differ"
fi
# The empty shells of the same construction and seed: an unmarked table.
if $SHELLBD sweep $eargs -o "$tmp/e1/curve.csv" > /dev/null \
   && ! grep -q 'interior' "$tmp/e1/curve.csv" "$tmp/e1/curve-shells.csv"; then
  ok "empty: no interior marks (the tables of an empty study are unchanged)"
else
  bad "empty study failed or carries nucleus marks"
fi
# The nucleus's shell beads start from the empty shell's placement: the
# seeds are paired (same build seed key).
if [ "$(grep '^seed = ' "$tmp/n1/curve.csv.work/shell-p0-s1.net")" = \
     "$(grep '^seed = ' "$tmp/e1/curve.csv.work/shell-p0-s1.net")" ]; then
  ok "nucleus and empty shell 1 share their build seed"
else
  bad "nucleus and empty shell 1 have different build seeds"
fi
# Mixing refused: an empty study in the nucleus's work directory; merging a
# filled and an empty slice; a filled result in an empty work directory; a
# filled shell file cached in an empty one.
if $SHELLBD sweep $eargs --resume --workdir "$tmp/n1/curve.csv.work" \
     -o "$tmp/n1/x.csv" > /dev/null 2> "$tmp/mix.err"; then
  bad "an empty study resumed in a nucleus work directory"
else
  [ $? -eq 2 ] && grep -q 'different study' "$tmp/mix.err" \
    && ok "an empty study in a nucleus work directory: refused, exit 2" \
    || bad "an empty study in a nucleus work directory: wrong refusal"
fi
if $SHELLBD merge "$tmp/nslices/w0" "$tmp/e1/curve.csv.work" -o "$tmp/x.csv" \
     > /dev/null 2>&1; then
  bad "a filled and an empty work directory merged"
else
  ok "a filled and an empty work directory: merge refused"
fi
cp -r "$tmp/e1/curve.csv.work" "$tmp/emix"
cp "$tmp/n1/curve.csv.work/result-t1-k0.csv" "$tmp/emix/result-t1-k0.csv"
if $SHELLBD merge "$tmp/emix" -o "$tmp/x.csv" > /dev/null 2> "$tmp/mix.err"; then
  bad "a filled result merged into an empty study"
else
  grep -q 'interior nucleus-' "$tmp/mix.err" \
    && ok "a filled result in an empty work directory: merge refused" \
    || bad "a filled result in an empty work directory: wrong message"
fi
rm -f "$tmp/emix"/result-t0-k0.csv
cp "$tmp/n1/curve.csv.work/shell-p0-s0.net" "$tmp/emix/shell-p0-s0.net"
if $SHELLBD sweep $eargs --resume --workdir "$tmp/emix" -o "$tmp/x.csv" \
     > /dev/null 2> "$tmp/mix.err"; then
  bad "a filled shell file used by an empty study"
else
  grep -q 'interior nucleus-' "$tmp/mix.err" \
    && ok "a filled shell file in an empty work directory: refused" \
    || bad "a filled shell file in an empty work directory: wrong message"
fi
# Stopped mid-task and resumed (as above); a checkpoint whose interior line
# says otherwise is refused.  The whole study takes a few seconds, its
# shells' construction a good part of it, so a signal may land where no
# checkpoint is written (exit 3: resumed and signalled again) or after the
# last task (exit 0: the study is started afresh); any other exit status is
# a failure.  The delays vary over twelve attempts, so that some land
# inside a task's Brownian dynamics whatever the speed of the machine.
resume_flag=
stopped=0
checkpoints=0
attempt=0
for delay in 1 1.5 2 0.7 1.2 1.7 2.2 0.9 1.4 1.9 2.4 1.1; do
  attempt=$((attempt + 1))
  $SHELLBD sweep $nargs $resume_flag -o "$tmp/nres/curve.csv" > /dev/null 2>&1 &
  pid=$!
  sleep $delay
  kill -INT $pid 2> /dev/null
  wait $pid
  stopped=$?
  checkpoints=$(ls "$tmp/nres/curve.csv.work" 2> /dev/null | grep -c '^checkpoint-')
  [ $stopped -eq 3 ] && [ "$checkpoints" -ge 1 ] && break
  if [ $stopped -eq 0 ]; then
    rm -rf "$tmp/nres/curve.csv.work" "$tmp/nres/curve.csv" "$tmp/nres/curve-shells.csv"
    resume_flag=
    continue
  fi
  [ $stopped -ne 3 ] && break
  resume_flag=--resume
done
if [ $stopped -eq 3 ] && [ "$checkpoints" -ge 1 ]; then
  ok "nucleus: SIGINT mid-task leaves a checkpoint"
  ck=$(ls "$tmp/nres/curve.csv.work"/checkpoint-* | head -n 1)
  cp "$ck" "$tmp/ck.saved"
  sed 's/^interior = nucleus-.*/interior = empty/' "$tmp/ck.saved" > "$ck"
  if $SHELLBD sweep $nargs --resume -o "$tmp/nres/curve.csv" > /dev/null \
       2> "$tmp/mix.err"; then
    bad "a checkpoint of an empty shell resumed a nucleus task"
  else
    grep -q 'interior: the checkpoint is of a shell with interior empty' "$tmp/mix.err" \
      && ok "a checkpoint of another interior: refused" \
      || bad "a checkpoint of another interior: wrong message"
  fi
  # a checkpoint of a build with one observable more (observe.h's recipe):
  # refused as bad input, its line and column named
  sed 's/^observables = .*/& radius_of_gyration/' "$tmp/ck.saved" > "$ck"
  line=$(grep -n '^observables = ' "$tmp/ck.saved" | cut -d: -f1)
  $SHELLBD sweep $nargs --resume -o "$tmp/nres/curve.csv" > /dev/null \
    2> "$tmp/obs.err"
  st=$?
  if [ $st -eq 2 ] && grep -q "$(basename "$ck"):$line: checkpoint: observables: column 15 is 'radius_of_gyration', this build's is '(none)'" "$tmp/obs.err"; then
    ok "a checkpoint of other observables: refused (exit 2, line and column named)"
  else
    bad "a checkpoint of other observables: exit $st, $(cat "$tmp/obs.err")"
  fi
  cp "$tmp/ck.saved" "$ck"
  if $SHELLBD sweep $nargs --resume -o "$tmp/nres/curve.csv" > /dev/null \
     && same "$tmp/n1/curve.csv" "$tmp/nres/curve.csv" \
     && same "$tmp/n1/curve-shells.csv" "$tmp/nres/curve-shells.csv"; then
    ok "nucleus: resumed run equals the uninterrupted one bit for bit"
  else
    bad "nucleus: resumed run differs"
  fi
else
  bad "nucleus: SIGINT mid-task: exit $stopped, $checkpoints checkpoint(s)"
fi

# The first study's stopped state (tmp/stopped), kept by verify/partial.sh
# as make verify-archive keeps an unfinished full-tier group, and restored
# into another, empty work tree as make verify does in a later build: only
# the plan, results and checkpoints travel, the shells are built again, and
# the resumed run gives the same bits.  An archive made by a program that
# computes otherwise (here: a fingerprint with one digest changed) is not
# used; tests/archive_fingerprint.sh tests the fingerprint itself.
partial="${srcdir:-.}/verify/partial.sh"
mkdir "$tmp/moved" "$tmp/stale"
kept=$(ls "$tmp/stopped/curve.csv.work" | grep -c -e '^result-' -e '^checkpoint-')
if sh "$partial" save "$tmp/stopped" curve.csv "$tmp/archive" "$SHELLBD" > /dev/null \
   && [ -z "$(ls "$tmp/archive/curve.csv/curve.csv.work" | grep -v -e '^plan\.txt$' -e '^result-' -e '^checkpoint-')" ] \
   && sh "$partial" restore "$tmp/moved" curve.csv "$tmp/archive" "$SHELLBD" > /dev/null \
   && [ "$(ls "$tmp/moved/curve.csv.work" | grep -c -e '^result-' -e '^checkpoint-')" -eq "$kept" ] \
   && $SHELLBD sweep $args --resume -o "$tmp/moved/curve.csv" > /dev/null \
   && same "$tmp/one/curve.csv" "$tmp/moved/curve.csv" \
   && same "$tmp/one/curve-shells.csv" "$tmp/moved/curve-shells.csv"; then
  ok "stopped run kept by verify/partial.sh, restored elsewhere and resumed: the same bits"
else
  bad "stopped run kept and restored by verify/partial.sh: failed or differs"
fi
if grep -q '^bd/paper/mt19937/kT=1/' "$tmp/archive/curve.csv/fingerprint.txt" 2> /dev/null; then
  sed 's,^\(bd/paper/mt19937/kT=1/[^ ]*\) .*,\1 0 0,' "$tmp/archive/curve.csv/fingerprint.txt" > "$tmp/fp" \
    && mv "$tmp/fp" "$tmp/archive/curve.csv/fingerprint.txt"
  msg=$(sh "$partial" restore "$tmp/stale" curve.csv "$tmp/archive" "$SHELLBD")
  if [ $? -eq 0 ] && [ -z "$(ls "$tmp/stale")" ] \
     && printf '%s\n' "$msg" | grep -q 'computes otherwise; not used'; then
    ok "a partial archive made by a program that computes otherwise is not restored"
  else
    bad "a partial archive made by a program that computes otherwise was restored (or no message)"
  fi
else
  bad "verify/partial.sh save wrote no fingerprint.txt with the BD run under paper, mt19937, kT = 1"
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
  # make verify VERIFY_MPIRUN=...: a group's sweeps go through verify_sweep
  # with SHELLBD_VERIFY_SWEEP set (SHELLBD pointed nowhere, so that the
  # serial path cannot stand in), and the serial run stopped mid-task above
  # resumes under two ranks to the same bits as the uninterrupted run.
  mkdir "$tmp/mpiresume"
  if cp -R "$tmp/stopped/curve.csv.work" "$tmp/mpiresume/" \
     && (SHELLBD="$tmp/no-such-program" \
         SHELLBD_VERIFY_SWEEP="mpirun --allow-run-as-root --oversubscribe -np 2 $SHELLBD_MPI sweep" \
         verify_sweep $args --resume -o "$tmp/mpiresume/curve.csv") > /dev/null 2>&1 \
     && same "$tmp/one/curve.csv" "$tmp/mpiresume/curve.csv" \
     && same "$tmp/one/curve-shells.csv" "$tmp/mpiresume/curve-shells.csv"; then
    ok "a serial run stopped mid-task, resumed by verify_sweep under mpirun -np 2: the same bits"
  else
    bad "a serial run stopped mid-task and resumed by verify_sweep under mpirun: failed or differs"
  fi
fi

verify_end
exit $?
