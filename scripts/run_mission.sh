#!/usr/bin/env bash
# Sets up what is missing, flies the full simulated IMAV 2016 mission headless, prints its result.
# Extra arguments go to roslaunch, e.g. scripts/run_mission.sh seed:=3 start_y:=1.5 entry:=door
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
"$IMAV_ROOT/scripts/setup.sh"
imav_source_devel
mkdir -p "$IMAV_ROOT/results"
result="$IMAV_ROOT/results/mission.json"
rm -f "$result"
# Our own master on a free loopback port, so a running roscore is never disturbed.
port=$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://localhost:$port
status=0
roslaunch -p "$port" "$IMAV_ROOT/launch/mission.launch" headless:=true result:="$result" "$@" \
  >"$IMAV_ROOT/results/mission.log" 2>&1 || status=$?
if [ ! -s "$result" ]; then
  echo "mission: no result written (roslaunch exit $status); see results/mission.log" >&2
  tail -n 30 "$IMAV_ROOT/results/mission.log" >&2
  exit 1
fi
cat "$result"; echo
/usr/bin/python3 -c 'import json,sys; sys.exit(0 if json.load(open(sys.argv[1]))["success"] else 3)' "$result"
