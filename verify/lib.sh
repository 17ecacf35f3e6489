# verify/lib.sh: the report of a verification script, the shell twin of
# verify/verify.h (same blocks on stdout, same TSV row, same verdicts).
# Source it, then
#   verify_begin NAME
#   verify_report ID ITEM KIND COMPARE CLAIM METHOD EXPECTED SOURCE \
#                 TOLERANCE DERIVATION MEASURED SE UNIT
#       KIND: correctness | replication;  COMPARE: within | above | below
#       SE: '-' when exact
#   verify_info TEXT...
#   verify_end          # prints "N passed, M failed"; returns 0 or 1
# and, for a group that runs shellbd commands,
#   verify_scratch      # after verify_begin; $tmp: scratch directory, removed at exit
#   verify_enter_work DIR
#   verify_die TEXT     # a step the group cannot do without failed
#   verify_sweep ARGS   # shellbd sweep ARGS, or SHELLBD_VERIFY_SWEEP ARGS
# SHELLBD_VERIFY_TIER (fast | full) and SHELLBD_VERIFY_DIR as in verify.h.

verify_tier=${SHELLBD_VERIFY_TIER:-fast}
[ "$verify_tier" = full ] || verify_tier=fast

verify_begin() {
  verify_name=$1
  verify_passed=0
  verify_failed=0
  verify_rows=$(mktemp "${TMPDIR:-/tmp}/verify_rows.XXXXXX") || exit 1
  echo "== $verify_name ($verify_tier tier)"
}

verify_info() { echo "INFO $*"; }

# $tmp: the group's private scratch directory (absolute, so that it
# survives verify_enter_work), removed when the script exits, also when it
# is stopped by HUP, INT or TERM; the rows of a group that dies go with it.
verify_scratch() {
  tmp=$(mktemp -d "${TMPDIR:-/tmp}/$verify_name.XXXXXX") || exit 1
  case $tmp in /*) ;; *) tmp=$(pwd)/$tmp ;; esac
  trap 'rm -rf "$tmp" "$verify_rows"' EXIT
  trap 'exit 1' HUP INT TERM
}

# Run the rest of the group inside DIR (made if missing) with relative file
# names, so that the provenance the commands record ("# command = ...")
# names no path of this machine: the kept data go into the report.
verify_enter_work() {
  mkdir -p "$1" || exit 1
  case $SHELLBD in /*) ;; *) SHELLBD=$(pwd)/$SHELLBD ;; esac
  case ${SHELLBD_VERIFY_DIR:-} in ''|/*) ;; *) SHELLBD_VERIFY_DIR=$(pwd)/$SHELLBD_VERIFY_DIR ;; esac
  cd "$1" || exit 1
}

# A step without which the group cannot go on failed: say which, show its
# stderr (the scripts send it to $tmp/err) and fail the group, counting the
# rows already reported.
verify_die() {
  echo "FAIL: $*"
  [ -f "$tmp/err" ] && cat "$tmp/err"
  echo "$verify_passed passed, $((verify_failed + 1)) failed"
  exit 1
}

# A group's sweeps: `shellbd sweep ARGS`, or, when SHELLBD_VERIFY_SWEEP
# holds a command line (make verify VERIFY_MPIRUN='mpirun -np 64' sets it
# to that launcher with shellbd-mpi sweep), that command with ARGS, to run
# the tasks across a cluster's ranks.  Who runs a task does not change its
# seeds, so the merged tables are the same bits either way, and a study
# stopped under one resumes under the other (tests/sweep_invariance.sh).
verify_sweep() {
  if [ -n "${SHELLBD_VERIFY_SWEEP:-}" ]; then
    # shellcheck disable=SC2086 # a command line: split on purpose
    $SHELLBD_VERIFY_SWEEP "$@"
  else
    "$SHELLBD" sweep "$@"
  fi
}

# The verdict: awk does the arithmetic (numbers such as 1e-9 and '-').
verify_report() {
  v_id=$1 v_item=$2 v_kind=$3 v_cmp=$4 v_claim=$5 v_method=$6
  v_exp=$7 v_source=$8 v_tol=$9
  shift 9
  v_deriv=$1 v_meas=$2 v_se=$3 v_unit=$4
  v_ok=$(awk -v m="$v_meas" -v e="$v_exp" -v t="$v_tol" -v c="$v_cmp" '
    BEGIN {
      if (m !~ /^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/) { print 0; exit }
      d = m - e
      if (c == "above") ok = d > t + 0
      else if (c == "below") ok = -d > t + 0
      else ok = (d < 0 ? -d : d) <= t + 0
      print ok ? 1 : 0 }')
  if [ "$v_kind" = replication ]; then
    if [ "$v_ok" = 1 ]; then v_verdict=REPRODUCED; else v_verdict="NOT REPRODUCED"; fi
    verify_passed=$((verify_passed + 1))
  else
    if [ "$v_ok" = 1 ]; then
      v_verdict=PASS; verify_passed=$((verify_passed + 1))
    else
      v_verdict=FAIL; verify_failed=$((verify_failed + 1))
    fi
  fi
  case $v_cmp in
    above) v_rel='measured - expected > tolerance' ;;
    below) v_rel='expected - measured > tolerance' ;;
    *) v_rel='|measured - expected| <= tolerance' ;;
  esac
  if [ "$v_se" = - ]; then v_pm=""; else v_pm=" +- $v_se"; fi
  echo "$v_verdict [$v_id] $v_claim"
  echo "    method:    $v_method"
  echo "    expected:  $v_exp $v_unit ($v_source)"
  echo "    measured:  $v_meas$v_pm $v_unit"
  echo "    tolerance: $v_tol ($v_deriv; $v_rel)"
  printf '%s\n' "$v_id	$verify_name	$v_item	$v_kind	$verify_tier	$v_verdict	$v_claim	$v_exp	$v_meas	$v_se	$v_tol	$v_unit	$v_source	$v_deriv	$v_method" \
    | tr -d '\r' >> "$verify_rows"
}

verify_end() {
  v_status=0
  [ "$verify_failed" -eq 0 ] || v_status=1
  if [ -n "${SHELLBD_VERIFY_DIR:-}" ]; then
    if cp "$verify_rows" "$SHELLBD_VERIFY_DIR/$verify_name.tsv.tmp" &&
       mv "$SHELLBD_VERIFY_DIR/$verify_name.tsv.tmp" \
          "$SHELLBD_VERIFY_DIR/$verify_name.tsv"; then
      :
    else
      echo "$verify_name: cannot write $SHELLBD_VERIFY_DIR/$verify_name.tsv" >&2
      v_status=1
    fi
  fi
  rm -f "$verify_rows"
  echo "$verify_passed passed, $verify_failed failed"
  return $v_status
}
