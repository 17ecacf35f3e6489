# verify/lib.sh: the report of a verification script, the shell twin of
# verify/verify.h (same blocks on stdout, same TSV row, same verdicts).
# Source it, then
#   verify_begin NAME
#   verify_report ID ITEM correctness COMPARE CLAIM METHOD EXPECTED SOURCE \
#                 TOLERANCE DERIVATION MEASURED SE UNIT
#       COMPARE: within | above | below;  SE: '-' when exact
#   verify_replicate ID ITEM CLAIM METHOD EXPECTED SOURCE LOW HIGH REASON \
#                 MEASURED SE CI_LOW CI_HIGH UNIT
#       a claim of the paper: the margin [LOW, HIGH] (fixed in the script,
#       REASON its one-line why; -inf / inf for a one-sided claim) against
#       our 95 % CI [CI_LOW, CI_HIGH] (CI_LOW = CI_HIGH = MEASURED for an
#       exact value, '-' for none): REPRODUCED, NOT REPRODUCED, INCONCLUSIVE
#   verify_note ID ITEM CLAIM METHOD EXPECTED SOURCE MEASURED SE UNIT WHY
#       a number the report shows without a verdict (kind info), e.g. an
#       unpaired comparison kept beside its correct, paired form; WHY says
#       why it decides nothing
#   verify_t_interval MEAN SE DOF [LEVEL]   # "low high", Student's t
#   verify_t_quantile DOF LEVEL             # the two-sided t quantile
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
  case ${srcdir:-.} in /*) ;; *) srcdir=$(pwd)/${srcdir:-.} ;; esac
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

# The verdict of a correctness check: awk does the arithmetic (numbers such
# as 1e-9 and '-').  A replication row goes through verify_replicate.
verify_report() {
  v_id=$1 v_item=$2 v_kind=$3 v_cmp=$4 v_claim=$5 v_method=$6
  v_exp=$7 v_source=$8 v_tol=$9
  shift 9
  v_deriv=$1 v_meas=$2 v_se=$3 v_unit=$4
  if [ "$v_kind" != correctness ]; then
    echo "verify_report [$v_id]: kind '$v_kind': a claim of the paper is reported by verify_replicate" >&2
    verify_failed=$((verify_failed + 1))
    return 1
  fi
  v_ok=$(awk -v m="$v_meas" -v e="$v_exp" -v t="$v_tol" -v c="$v_cmp" '
    BEGIN {
      if (m !~ /^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/) { print 0; exit }
      d = m - e
      if (c == "above") ok = d > t + 0
      else if (c == "below") ok = -d > t + 0
      else ok = (d < 0 ? -d : d) <= t + 0
      print ok ? 1 : 0 }')
  if [ "$v_ok" = 1 ]; then
    v_verdict=PASS; verify_passed=$((verify_passed + 1))
  else
    v_verdict=FAIL; verify_failed=$((verify_failed + 1))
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
  printf '%s\n' "$v_id	$verify_name	$v_item	$v_kind	$verify_tier	$v_verdict	$v_claim	$v_exp	$v_meas	$v_se	$v_tol	$v_unit	$v_source	$v_deriv	$v_method	-	-" \
    | tr -d '\r' >> "$verify_rows"
}

# A row without a verdict: counted neither as passed nor as failed.
verify_note() {
  echo "INFO [$1] $3"
  echo "    method:    $4"
  echo "    reference: $5 ${9} ($6)"
  echo "    measured:  $7 +- $8 ${9}"
  echo "    why no verdict: ${10}"
  printf '%s\n' "$1	$verify_name	$2	info	$verify_tier	INFO	$3	$5	$7	$8	-	$9	$6	${10}	$4	-	-" \
    | tr -d '\r' >> "$verify_rows"
}

# Student's t, exactly, for an integer number of degrees of freedom (the
# finite sums of Abramowitz & Stegun 26.7.3-4 for A(t|nu) = P(|T| <= t)),
# and its quantile by bisection.  Shared by verify_t_quantile,
# verify_t_interval and tests/verdict_rules.sh.
verify_t_awk='
function tA(t, nu,    th, c, s, term, sum, k) {
  th = atan2(t, sqrt(nu)); c = cos(th); s = sin(th)
  if (nu % 2 == 1) {
    sum = 0; term = c
    if (nu > 1) { sum = term; for (k = 3; k <= nu - 2; k += 2) { term *= c * c * (k - 1) / k; sum += term } }
    return 2 / 3.141592653589793 * (th + (nu > 1 ? s * sum : 0))
  }
  sum = 1; term = 1
  for (k = 2; k <= nu - 2; k += 2) { term *= c * c * (k - 1) / k; sum += term }
  return s * sum
}
function tquantile(nu, level,    lo, hi, mid, i) {   # P(|T| <= q) = level
  lo = 0; hi = 1
  while (tA(hi, nu) < level) hi *= 2
  for (i = 0; i < 200; i++) { mid = (lo + hi) / 2; if (tA(mid, nu) < level) lo = mid; else hi = mid }
  return (lo + hi) / 2
}'

# The two-sided quantile q with P(|T| <= q) = LEVEL for DOF degrees of freedom.
verify_t_quantile() {
  awk -v nu="$1" -v level="$2" "$verify_t_awk"'
    BEGIN { printf "%.6g\n", tquantile(nu + 0, level + 0) }'
}

# MEAN +- t SE, the LEVEL (default 0.95) interval of a mean over DOF + 1
# independent units: "low high", or "- -" when the SE is not a number.
verify_t_interval() {
  awk -v m="$1" -v se="$2" -v nu="$3" -v level="${4:-0.95}" "$verify_t_awk"'
    BEGIN {
      if (m !~ /^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/ || se !~ /^([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/ || nu < 1) { print "- -"; exit }
      q = tquantile(nu + 0, level + 0); printf "%.6g %.6g\n", m - q * se, m + q * se }'
}

# A claim of the paper, decided as an equivalence test (TOST-like): the
# margin [LOW, HIGH] is declared in the script before any data, with its
# reason, and must hold the paper's value; the verdict compares our 95 % CI
# with it:
#   REPRODUCED      the CI lies inside the margin,
#   NOT REPRODUCED  the CI lies wholly outside it,
#   INCONCLUSIVE    the CI straddles an end of the margin, or there is no CI.
# No tolerance depends on the SE except through the CI, so a wider CI (more
# noise) can turn REPRODUCED or NOT REPRODUCED into INCONCLUSIVE, never
# into each other (tests/verdict_rules.sh).
verify_replicate() {
  v_id=$1 v_item=$2 v_claim=$3 v_method=$4 v_exp=$5 v_source=$6 v_lo=$7
  v_hi=$8 v_reason=$9
  shift 9
  v_meas=${1:-none} v_se=${2:--} v_cl=${3:--} v_ch=${4:--} v_unit=${5:-}
  v_verdict=$(awk -v e="$v_exp" -v lo="$v_lo" -v hi="$v_hi" -v cl="$v_cl" -v ch="$v_ch" '
    function num(x) { return x ~ /^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/ || x ~ /^[-+]?inf$/ }
    function val(x) { return x ~ /^\+?inf$/ ? 1e308 * 10 : x == "-inf" ? -1e308 * 10 : x + 0 }
    BEGIN {
      if (!num(lo) || !num(hi) || val(lo) > val(hi)) { print "BAD margin"; exit }
      L = val(lo); H = val(hi)
      if (num(e) && (val(e) < L || val(e) > H)) { print "BAD paper value outside its margin"; exit }
      if (!num(cl) || !num(ch)) { print "INCONCLUSIVE"; exit }
      cl = val(cl); ch = val(ch)
      if (cl > ch) { print "BAD interval"; exit }
      if (cl >= L && ch <= H) print "REPRODUCED"
      else if (ch < L || cl > H) print "NOT REPRODUCED"
      else print "INCONCLUSIVE" }')
  case $v_verdict in
    BAD*)
      echo "verify_replicate [$v_id]: ${v_verdict#BAD } (margin [$v_lo, $v_hi], paper $v_exp, CI [$v_cl, $v_ch])" >&2
      verify_failed=$((verify_failed + 1))
      return 1 ;;
  esac
  verify_passed=$((verify_passed + 1))
  if [ "$v_se" = - ]; then v_pm=""; else v_pm=" +- $v_se"; fi
  echo "$v_verdict [$v_id] $v_claim"
  echo "    method:    $v_method"
  echo "    paper:     $v_exp $v_unit ($v_source)"
  echo "    margin:    [$v_lo, $v_hi] ($v_reason)"
  echo "    measured:  $v_meas$v_pm $v_unit, 95% CI [$v_cl, $v_ch]"
  printf '%s\n' "$v_id	$verify_name	$v_item	replication	$verify_tier	$v_verdict	$v_claim	$v_exp	$v_meas	$v_se	[$v_lo, $v_hi]	$v_unit	$v_source	$v_reason	$v_method	$v_cl	$v_ch" \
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

# verify_jumps SHELLS.CSV: the strain-jump tests of verify/jumps.awk, one
# line of key=value words per branch of a sweep's per-shell table.
verify_jumps() {
  awk "$verify_t_awk$(cat "${srcdir:-.}/verify/jumps.awk")" "$1"
}
# verify_field LINE NAME: the value of NAME=... in a line of verify_jumps.
verify_field() {
  printf '%s\n' "$1" | tr ' ' '\n' | awk -F= -v k="$2" '$1 == k { print $2; exit }'
}
