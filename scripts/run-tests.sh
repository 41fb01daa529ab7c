#!/usr/bin/env bash
# Run every cmocka suite given as an argument, from the repository root, and total them.
# Each suite prints its own cmocka summary; the last line here is the plain total
# "N passed, N failed", and the exit status is non-zero if any test failed or any suite crashed.
set -u
passed=0; failed=0; crashed=0
for t in "$@"; do
  log=$(mktemp)
  "$t" 2>&1 | tee "$log"
  rc=${PIPESTATUS[0]}
  p=$(sed -n 's/^\[  PASSED  \] \([0-9]*\) test(s)\./\1/p' "$log" | tail -n 1)
  f=$(sed -n 's/^\[  FAILED  \] \([0-9]*\) test(s), listed below:/\1/p' "$log" | tail -n 1)
  passed=$((passed + ${p:-0})); failed=$((failed + ${f:-0}))
  if [ "$rc" -ne 0 ] && [ -z "$f" ]; then
    echo "suite $t exited with status $rc without a cmocka summary"; crashed=$((crashed + 1))
  fi
  rm -f "$log"
done
echo "lumina tests: $passed passed, $((failed + crashed)) failed"
[ "$failed" -eq 0 ] && [ "$crashed" -eq 0 ]
