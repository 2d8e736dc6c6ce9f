# What the case scripts (hostile.sh, render.sh, video.sh) share: a script defines its cases with
# `def NAME` and a function NAME each, then ends with `run_cases "$@"`.
#   SCRIPT --list                 the case names (ctest registers one test each)
#   SCRIPT KAITEN ARG WORK CASE   run one case in WORK/CASE, a fresh folder
cases=()
# These cases write goldens into their own scratch folders on purpose: a CI machine's CI=true
# (which makes kaiten refuse to write goldens) is not theirs to obey.
unset CI KAITEN_UPDATE_GOLDENS
def() { cases+=("$1"); }
fail() { echo "FAIL: $*" >&2; exit 1; }
# skip WHY: the case cannot run here (a tool is missing); ctest reports it skipped, not passed.
skip() { echo "skipped: $*"; exit 77; }
# run EXPECTED_RC STDERR_REGEX -- command...: the exit code, and (when a pattern is given)
# one line on stderr that matches it.
run() {
  local want=$1 pattern=$2; shift 3
  local err rc
  err=$(timeout 120 "$@" 2>&1 >/dev/null); rc=$?
  [[ $rc -eq $want ]] || fail "exit $rc, expected $want: $*"$'\n'"$err"
  [[ $err =~ $pattern ]] || fail "stderr does not match '$pattern': $*"$'\n'"$err"
  [[ -z $pattern || $(printf '%s' "$err" | grep -c '') -eq 1 ]] || fail "the error takes more than one line: $*"$'\n'"$err"
}
run_cases() {
  if [[ ${1:-} == --list ]]; then printf '%s\n' "${cases[@]}"; exit 0; fi
  [[ " ${cases[*]} " == *" $CASE "* ]] || fail "no case named $CASE"
  rm -rf "${WORK:?}/$CASE" && mkdir -p "$WORK/$CASE" && cd "$WORK/$CASE" || fail "cannot make $WORK/$CASE"
  "$CASE"
  echo "ok: $CASE"
}
