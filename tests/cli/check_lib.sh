# Shared by the CLI test scripts (sourced): a scratch folder removed on exit and
# check NAME COMMAND..., which counts the command's success or prints FAIL: NAME.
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
