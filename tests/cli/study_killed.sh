#!/bin/sh
# A killed sphaml-study leaves no truncated file under a final name: it is started into a
# fresh directory that holds a previous run's study.h5, killed with SIGKILL while it runs, and
# then every final name must hold either the previous file unchanged or nothing.
# Usage: study_killed.sh SPHAML_STUDY OUT_DIR
set -u
study=$1
out=$2
rm -rf "$out"
mkdir -p "$out" || exit 1
previous="previous complete results"
printf '%s\n' "$previous" > "$out/study.h5"
# The log exists before the background job opens it: its redirection runs in the child, and a
# loop that read a missing file would see no count and stop waiting at once.
: > "$out/progress.log"

"$study" --out "$out" --max-np 64 --single-max-np 32 --scaling-np 16 --levels-np 16 2> "$out/progress.log" &
pid=$!
# Wait for the third progress line: the temporary file is open and runs are being written.
i=0
while [ "$(wc -l < "$out/progress.log")" -lt 3 ] && [ $i -lt 600 ] && kill -0 $pid 2> /dev/null; do
    sleep 0.05
    i=$((i + 1))
done
kill -KILL $pid 2> /dev/null
wait $pid
rc=$?
if [ $rc -ne 137 ]; then
    echo "FAIL: sphaml-study was not killed partway (exit $rc); progress: $(cat "$out/progress.log")"
    exit 1
fi
if [ ! -e "$out/study.h5.tmp" ]; then
    echo "FAIL: killed before it wrote anything (no study.h5.tmp): the test did not test"
    exit 1
fi
if [ "$(cat "$out/study.h5")" != "$previous" ]; then
    echo "FAIL: study.h5 was replaced or truncated by a run that did not complete"
    exit 1
fi
for f in study.xdmf summary.md; do
    if [ -e "$out/$f" ]; then
        echo "FAIL: $f exists after a killed run"
        exit 1
    fi
done
echo "ok: killed after $(wc -l < "$out/progress.log") progress lines; study.h5 untouched, no study.xdmf or summary.md"
