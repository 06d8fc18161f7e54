#!/usr/bin/env bash
# isolated.sh COMMAND [ARGS...]: runs COMMAND with its ROS graph off the network.
#
# ROS 1 has no authentication, and roscpp's XML-RPC server binds every interface whatever
# ROS_HOSTNAME or ROS_IP say: any peer that reaches a node's port can shut it down or point its
# subscribers at a publisher of its own. So every simulation of ours (missions, campaigns, rostests,
# benchmarks) runs in a network namespace of its own that holds nothing but loopback: its master and
# nodes are reachable from inside it only. `scripts/sim_shell.sh` opens a shell in it (rostopic,
# rosbag, rviz work there as usual).
#
# IMAV_OPEN_NETWORK=1 runs COMMAND on this machine's network instead: then every node's XML-RPC
# port answers on every interface (README, Security). When no namespace can be made (neither root
# nor unprivileged user namespaces), one line says so and COMMAND runs on the machine's network.
#
# Each namespace is registered in $IMAV_NETNS_REGISTRY (default /tmp/imav-netns-$UID) as a file
# named after the PID of the process that holds it, with the command and ROS_MASTER_URI, and
# removed when COMMAND ends. COMMAND's exit status is returned.
#
# When COMMAND ends (or this wrapper is told to end: SIGINT, SIGTERM, SIGHUP), every process still
# in the namespace is ended, SIGTERM then SIGKILL after 5 s: roslaunch starts each node with setsid,
# so a node that outlived its launch (roslaunch killed by SIGKILL, say) is in no process group of
# ours, but it is in this namespace. So is a shell opened in it with sim_shell.sh.
set -euo pipefail
[ $# -gt 0 ] || { echo "usage: isolated.sh COMMAND [ARGS...]" >&2; exit 2; }

if [ "${IMAV_OPEN_NETWORK:-0}" = 1 ]; then
  echo "network: IMAV_OPEN_NETWORK=1: the ROS graph runs on this machine's network; its nodes answer on every interface" >&2
  exec "$@"
fi

# Inside the new namespace (called as `isolated.sh --inside COMMAND...`): loopback up, register,
# run COMMAND as a child so that the registration is removed when it ends.
if [ "$1" = "--inside" ]; then
  shift
  ip link set lo up
  registry=$IMAV_NETNS_REGISTRY
  mkdir -p "$registry"
  entry="$registry/$$"
  printf 'ROS_MASTER_URI=%s\nCOMMAND=%s\nSTARTED=%s\n' "${ROS_MASTER_URI:-}" "$*" "$(date -Is)" >"$entry"
  # Every process in this namespace but this shell, into `left`: builtins only (`-ef`: the same
  # namespace inode), so that no process of the listing's own is listed.
  others() {
    local d
    left=()
    for d in /proc/[0-9]*; do
      [ "${d#/proc/}" != $$ ] && [ "$d/ns/net" -ef /proc/$$/ns/net ] && left+=("${d#/proc/}")
    done
    return 0
  }
  sweep() {
    # Never outside a namespace of our own (it would be the machine's).
    [ "$(stat -L -c %i /proc/$$/ns/net)" != "${IMAV_NETNS_OUTER:-}" ] || return 0
    local i
    others
    [ ${#left[@]} -gt 0 ] || return 0
    kill -TERM "${left[@]}" 2>/dev/null || true
    for i in $(seq 50); do
      sleep 0.1
      others
      [ ${#left[@]} -gt 0 ] || return 0
    done
    echo "network: killing what is left in the namespace after 5 s: ${left[*]}" >&2
    kill -KILL "${left[@]}" 2>/dev/null || true
  }
  # bash runs the EXIT trap on SIGINT, SIGTERM and SIGHUP too (not on SIGKILL: see the campaign's
  # agent, imav_mission/src/imav_campaign/agent.py, for a holder that outlives nothing).
  trap 'sweep; rm -f "$entry"' EXIT
  echo "network: the ROS graph runs in a loopback-only namespace; scripts/sim_shell.sh $$ opens a shell in it" >&2
  # In the foreground, so that a signal to the process group (Ctrl-C, a campaign's timeout)
  # reaches COMMAND as it would without this wrapper.
  status=0
  "$@" || status=$?
  exit "$status"
fi

self=$(readlink -f "${BASH_SOURCE[0]}")
# The namespace we start in, so that the one inside can tell it is new.
IMAV_NETNS_OUTER=$(stat -L -c %i /proc/self/ns/net)
export IMAV_NETNS_OUTER
# Named here, outside: inside a user namespace the caller's uid reads as 0.
export IMAV_NETNS_REGISTRY=${IMAV_NETNS_REGISTRY:-/tmp/imav-netns-$(id -ru)}
command -v ip >/dev/null || { echo "network: 'ip' (iproute2) is missing: run scripts/setup.sh" >&2; exit 1; }
if [ "$(id -u)" -eq 0 ] && unshare --net true 2>/dev/null; then
  exec unshare --net -- "$self" --inside "$@"
elif unshare --user --map-root-user --net true 2>/dev/null; then
  exec unshare --user --map-root-user --net -- "$self" --inside "$@"
fi
echo "network: cannot create a network namespace here (no privilege for unshare --net): the ROS graph runs on this machine's network, its nodes reachable on every interface" >&2
exec "$@"
