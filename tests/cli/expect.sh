#!/usr/bin/env bash
# expect.sh CODE REGEX -- COMMAND...
# Runs COMMAND; passes when it exits with CODE and its output (stdout and
# stderr together) matches the extended regular expression REGEX. For a
# non-zero CODE the message must also fit on one line of stderr.
set -u
want=$1; regex=$2; shift 2
[ "$1" = "--" ] && shift
out=$("$@" 2>/tmp/expect.$$.err); code=$?
err=$(cat /tmp/expect.$$.err); rm -f /tmp/expect.$$.err
all="$out"$'\n'"$err"
echo "$all"
if [ "$code" != "$want" ]; then echo "FAIL: exit status $code, expected $want"; exit 1; fi
if [ -n "$regex" ] && ! grep -Eq -- "$regex" <<<"$all"; then
  echo "FAIL: output does not match: $regex"; exit 1
fi
if [ "$want" != 0 ] && [ -n "$regex" ]; then
  lines=$(grep -c '^error: ' <<<"$err")
  if [ "$lines" != 1 ]; then echo "FAIL: expected exactly one 'error:' line on stderr, got $lines"; exit 1; fi
fi
echo "PASS"
