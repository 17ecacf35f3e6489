# tests/lib.sh: the helpers of the command-line tests (cli_errors.sh,
# cli_analysis.sh).  Source it with test_name set; then
#   $work                  a private scratch directory, removed at exit
#                          (also when the test is stopped by HUP, INT, TERM)
#   pass; fail TEXT        count a case (fail prints "FAIL: TEXT")
#   new_case_dir           $dir: a new empty directory for one case
#   lines_of FILE          its number of lines
#   expect_failure STATUS NAME NEEDLE COMMAND...
#   expect_usage NAME NEEDLE COMMAND...     the same with STATUS 2
#   test_end               prints "N passed, M failed"; fails if M > 0

passed=0
failed=0

work=$(mktemp -d "${TMPDIR:-/tmp}/$test_name.XXXXXX") || {
  echo "$test_name: cannot create a temporary directory" >&2
  exit 1
}
trap 'rm -rf "$work"' EXIT
trap 'exit 1' HUP INT TERM

pass() { passed=$((passed + 1)); }
fail() { failed=$((failed + 1)); echo "FAIL: $*"; }

# Every case writes into its own empty directory, so "no output" is
# checked as "the directory is still empty".
case_number=0
new_case_dir() {
  case_number=$((case_number + 1))
  dir="$work/case$case_number"
  mkdir "$dir"
}

lines_of() { awk 'END { print NR }' "$1"; }

# Run COMMAND (it may write into $dir) and check the exit STATUS, one
# stderr line containing NEEDLE (a grep pattern) and $dir left empty.
expect_failure() {
  expected=$1
  name=$2
  needle=$3
  shift 3
  "$@" >"$work/stdout" 2>"$work/stderr"
  status=$?
  problem=""
  if [ "$status" -ne "$expected" ]; then
    problem="exit status $status, expected $expected"
  elif [ "$(lines_of "$work/stderr")" -ne 1 ]; then
    problem="$(lines_of "$work/stderr") lines on stderr, expected 1"
  elif ! grep -q -e "$needle" "$work/stderr"; then
    problem="stderr does not name '$needle'"
  elif [ -n "$(ls -A "$dir")" ]; then
    problem="left files behind: $(ls -A "$dir" | tr '\n' ' ')"
  fi
  if [ -z "$problem" ]; then
    pass
  else
    fail "$name: $problem; stderr: $(cat "$work/stderr")"
  fi
}

# Bad input: status 2.
expect_usage() { expect_failure 2 "$@"; }

test_end() {
  echo "$passed passed, $failed failed"
  [ "$failed" -eq 0 ]
}
