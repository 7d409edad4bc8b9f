#!/usr/bin/env bash
# Prints the path of a Python interpreter that imports matplotlib and numpy (Debian's
# /usr/bin/python3 first: another python3 earlier on PATH may lack them).
for py in /usr/bin/python3 "$(command -v python3 2>/dev/null)"; do
  [ -n "$py" ] && [ -x "$py" ] && "$py" -c 'import matplotlib, numpy' 2>/dev/null && { echo "$py"; exit 0; }
done
echo "no python3 with matplotlib and numpy found (run ci/deps.sh)" >&2
exit 1
