#!/usr/bin/env bash
# progress_streams.sh DIR MARKER -- COMMAND...: with --progress=always, COMMAND writes its progress
# (lines containing MARKER) to stderr and nothing of it to stdout, and its stdout is the same as
# with --progress=never, which writes nothing to stderr. The front end's host time ("host N s")
# is the one line of stdout allowed to differ.
set -u
dir=$1 marker=$2; shift 3
mkdir -p "$dir"
"$@" --progress=always > "$dir/always.out" 2> "$dir/always.err" || { echo "--progress=always: exit $?"; cat "$dir/always.err"; exit 1; }
"$@" --progress=never > "$dir/never.out" 2> "$dir/never.err" || { echo "--progress=never: exit $?"; cat "$dir/never.err"; exit 1; }
grep -qF -- "$marker" "$dir/always.err" || { echo "stderr lacks the progress ('$marker'):"; cat "$dir/always.err"; exit 1; }
if grep -qF -- "$marker" "$dir/always.out"; then echo "the progress went to stdout:"; cat "$dir/always.out"; exit 1; fi
if grep -q $'\033' "$dir/always.err"; then echo "terminal escapes on a stderr that is no terminal"; exit 1; fi
[ -s "$dir/never.err" ] && { echo "--progress=never wrote to stderr:"; cat "$dir/never.err"; exit 1; }
if ! diff <(grep -v '^host ' "$dir/always.out") <(grep -v '^host ' "$dir/never.out") > "$dir/diff.txt"; then
  echo "stdout differs with the progress line:"; cat "$dir/diff.txt"; exit 1
fi
echo "progress on stderr only: $(wc -l < "$dir/always.err") lines"
