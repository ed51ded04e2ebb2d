#!/usr/bin/env bash
# Stop the local single-node Slurm cluster started by tools/slurm/start.sh:
# slurmd, slurmctld and munged. Safe to run when nothing is running.
#
#   KEEP_MUNGE=1 tools/slurm/stop.sh   leaves munged running.

set -u -o pipefail

RUN_DIR=/run/slurm
MUNGE_PID=/run/munge/munged.pid

# Stop the process whose pid is in $2 (named $1); wait up to 15 s, then KILL.
stop_pidfile() {
    local name="$1" file="$2" pid
    [ -f "$file" ] || return 0
    pid="$(cat "$file" 2>/dev/null)"
    if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then
        kill -TERM "$pid" 2>/dev/null
        for _ in $(seq 1 75); do
            kill -0 "$pid" 2>/dev/null || break
            sleep 0.2
        done
        if kill -0 "$pid" 2>/dev/null; then
            echo "slurm: $name (pid $pid) did not stop, killing it" >&2
            kill -KILL "$pid" 2>/dev/null
            sleep 0.5
        fi
    fi
    rm -f "$file"
}

# slurmd and slurmctld take a few seconds each to shut down: do both at once.
stop_pidfile slurmd "$RUN_DIR/slurmd.pid" &
stop_pidfile slurmctld "$RUN_DIR/slurmctld.pid" &
wait
if [ "${KEEP_MUNGE:-0}" != 1 ]; then
    stop_pidfile munged "$MUNGE_PID"
fi

left=""
for d in slurmd slurmctld; do
    pgrep -x "$d" >/dev/null 2>&1 && left="$left $d"
done
if [ -n "$left" ]; then
    echo "slurm: still running (not started from $RUN_DIR pid files):$left" >&2
    exit 1
fi
echo "slurm: stopped"
