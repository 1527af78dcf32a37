# Shared by the CLI test scripts (sourced, after dgpc=PATH): a scratch folder removed on exit,
# check NAME COMMAND... (counts the command's success or prints FAIL: NAME) and expect_error.
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0
passes=0
check() {  # check NAME COMMAND...: the command must succeed
  local name=$1
  shift
  if "$@"; then
    passes=$((passes + 1))
  else
    echo "FAIL: $name" >&2
    failures=$((failures + 1))
  fi
}
expect_error() {  # expect_error NAME CODE NEEDLE ARGS...: "$dgpc" ARGS exits CODE with one line holding NEEDLE
  local name=$1 code=$2 needle=$3
  shift 3
  timeout 20 "$dgpc" "$@" > /dev/null 2> "$tmp/err"  # a hang fails, it doesn't block the suite
  local rc=$?
  check "$name: exit $code" test "$rc" -eq "$code"
  check "$name: one line" test "$(wc -l < "$tmp/err")" -eq 1
  check "$name: names the problem" grep -qF -- "$needle" "$tmp/err"
}
