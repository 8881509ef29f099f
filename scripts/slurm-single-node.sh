#!/bin/bash
# A single-node Slurm on this machine (Debian's slurm-wlm, as root), to run
# scripts/slurm-sweep.sbatch under a real scheduler:
#
#   apt-get install -y slurm-wlm && bash scripts/slurm-single-node.sh
#   HOLODESIGN=$PWD/target/release/holodesign sbatch --export=ALL scripts/slurm-sweep.sbatch sweeps/pitch_vs_width.toml /tmp/slurm-results
#   squeue   # until the array's three tasks are gone
#   target/release/holodesign merge sweeps/pitch_vs_width.toml --results /tmp/slurm-results
set -euo pipefail
host=$(hostname -s)
mkdir -p /etc/slurm /var/spool/slurmctld /var/spool/slurmd /var/log/slurm /run/munge
cat > /etc/slurm/slurm.conf <<CONF
ClusterName=local
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
ReturnToService=2
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
test -f /etc/munge/munge.key || mungekey --create
chown -R munge:munge /etc/munge /run/munge
su -s /bin/sh munge -c /usr/sbin/munged
slurmctld
slurmd
sleep 3
sinfo
