#!/usr/bin/env bash
# A real single-node SLURM cluster on this machine: munged, slurmctld and slurmd on localhost.
#   tests/slurm/cluster.sh install   apt-get install slurm-wlm munge (needs root)
#   tests/slurm/cluster.sh start     write slurm.conf under $SLURM_DIR, start the daemons
#   tests/slurm/cluster.sh stop      stop them
# The configuration goes where every SLURM command and job step looks for it,
# /etc/slurm/slurm.conf; a file there that this script did not write is left alone (error).
# State, spool and logs live under $SLURM_DIR. No accounting database: job states come from squeue, so MinJobAge keeps
# finished jobs visible for 10 minutes (the plugin accepts squeue when MinJobAge >= 120 s).
set -euo pipefail
SLURM_DIR=${SLURM_DIR:-/tmp/plugflow-slurm}
CONF=/etc/slurm/slurm.conf
MARK="# written by plugflow tests/slurm/cluster.sh"
HOST=$(hostname -s)

die() { echo "cluster.sh: $*" >&2; exit 1; }

install() {
    if command -v slurmctld >/dev/null && command -v munged >/dev/null; then
        echo "slurm-wlm and munge already installed: $(slurmctld -V)"
        return
    fi
    [[ $(id -u) -eq 0 ]] || die "installing slurm-wlm needs root (apt-get)"
    DEBIAN_FRONTEND=noninteractive apt-get install -y -q slurm-wlm munge >/dev/null \
        || die "apt-get install slurm-wlm munge failed"
    echo "installed $(slurmctld -V)"
}

write_conf() {
    local cpus mem
    cpus=$(nproc)
    mem=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 - 1024 ))
    if [[ -f "$CONF" ]] && ! grep -qF "$MARK" "$CONF"; then
        die "$CONF exists and was not written by this script; not touching a real cluster's setup"
    fi
    mkdir -p "$SLURM_DIR"/{state,spool,log} /etc/slurm
    cat > "$CONF" <<EOF
$MARK
ClusterName=plugflow
SlurmctldHost=$HOST
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$SLURM_DIR/state
SlurmdSpoolDir=$SLURM_DIR/spool
SlurmctldPidFile=$SLURM_DIR/slurmctld.pid
SlurmdPidFile=$SLURM_DIR/slurmd.pid
SlurmctldLogFile=$SLURM_DIR/log/slurmctld.log
SlurmdLogFile=$SLURM_DIR/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
MinJobAge=600
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=30
NodeName=$HOST CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=local Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
}

start() {
    command -v slurmctld >/dev/null || die "slurm-wlm is not installed: run '$0 install'"
    write_conf
    if ! pgrep -x munged >/dev/null; then
        [[ -s /etc/munge/munge.key ]] || (umask 077 && dd if=/dev/urandom of=/etc/munge/munge.key \
            bs=1024 count=1 status=none)
        mkdir -p /run/munge /var/log/munge /var/lib/munge
        chown -R munge:munge /etc/munge /run/munge /var/log/munge /var/lib/munge 2>/dev/null || true
        if id munge >/dev/null 2>&1; then
            su -s /bin/sh munge -c "munged" || die "munged did not start"
        else
            munged --force || die "munged did not start"
        fi
    fi
    munge -n | unmunge >/dev/null || die "munge does not authenticate (see /var/log/munge)"
    pgrep -x slurmctld >/dev/null || slurmctld -f "$CONF" \
        || die "slurmctld did not start; see $SLURM_DIR/log/slurmctld.log"
    pgrep -x slurmd >/dev/null || slurmd -f "$CONF" \
        || die "slurmd did not start; see $SLURM_DIR/log/slurmd.log"
    for _ in $(seq 60); do
        if sinfo -h -o "%T" 2>/dev/null | grep -q -E "^idle|^mixed|^allocated"; then
            echo "SLURM up ($CONF, logs in $SLURM_DIR/log)"
            sinfo
            return
        fi
        sleep 1
    done
    sinfo || true
    die "the node did not become idle within 60 s; see $SLURM_DIR/log/"
}

stop() {
    pkill -x slurmd 2>/dev/null || true
    pkill -x slurmctld 2>/dev/null || true
    for _ in $(seq 20); do
        pgrep -x slurmd >/dev/null || pgrep -x slurmctld >/dev/null || break
        sleep 0.5
    done
    echo "SLURM stopped"
}

case "${1:-}" in
    install) install ;;
    start) start ;;
    stop) stop ;;
    *) echo "usage: $0 install|start|stop" >&2; exit 2 ;;
esac
