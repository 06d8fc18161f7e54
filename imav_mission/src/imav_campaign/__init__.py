"""The campaign tool's library: flights as Dask tasks (imav_mission/scripts/campaign).

- plan: the flights of a campaign or a sweep (conditions drawn per run, launch arguments per cell)
- stack: a worker's flight stacks (warm: one roslaunch kept up and reset between flights) and
  their cleanup
- agent: the stack's holder inside its loopback-only network namespace (run by path)
- worker: what runs on a Dask worker: the flight task, the workspace and rendering fingerprint
- cluster: the client's side: the cluster, the workers' admission, the flights streamed back
- stats: Wilson intervals, per-cell tables (Markdown, CSV, JSON) and the sweep's plot
"""
# Nothing here but this text: catkin's devel space runs this file under its own name, so paths are
# found in the modules (paths.py).
