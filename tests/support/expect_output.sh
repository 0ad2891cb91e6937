#!/bin/sh
# expect_output.sh <exit code> <extended regex> <command> [args...]
# Runs the command, prints what it wrote (stdout then stderr), and passes only if it exited with
# the given code AND its stdout matches the regex (as one text: `.` spans lines). CTest's
# PASS_REGULAR_EXPRESSION alone ignores the exit code, so a command that printed the right words
# and then failed would pass.
want="$1"
regex="$2"
shift 2
errf=$(mktemp)
out=$("$@" 2>"$errf")
code=$?
err=$(cat "$errf")
rm -f /tmp/expect_output.$$
printf '%s\n' "$out"
printf '%s\n' "$err" >&2
if [ "$code" -ne "$want" ]; then
  echo "expect_output: exit code $code, expected $want" >&2
  exit 1
fi
if ! printf '%s' "$out" | grep -Eqz -- "$regex"; then
  echo "expect_output: stdout does not match: $regex" >&2
  exit 1
fi
exit 0
