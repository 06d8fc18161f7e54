"""What runs on a Dask worker: the flight task, and the fingerprint that admits the worker.

The flight task takes a stack from this worker process's pool (stack.py), flies the flight and
returns its record: the mission's result JSON, where and how it flew, and its times. A stack that
fails is taken down and counted against the flight (an error record), not the worker.

The fingerprint is what must be the same on every worker for a seed to give the same flight
anywhere: the workspace (path, commit, changes, build), the libraries the stack loads (their Debian
packages and versions: Mesa and LLVM among them), the CPU's vector extensions, what llvmpipe makes
of them (GALLIUM_DUMP_CPU), the rendering environment, and the pixels of two reference views drawn
with the flights' pinned environment. The client compares each worker's with its own and admits only
those that agree (cluster.py).
"""
import atexit
import hashlib
import os
import socket
import subprocess
import sys
import tempfile
import threading
import time

from imav_campaign import paths
from imav_campaign.stack import RENDER_ENV, StackError, StackPool

RESOURCE = "imav_flight"  # a flight slot: granted to admitted workers only
# CPU flags that decide which vector code runs (llvmpipe's JIT, OpenCV's and Eigen's dispatch).
CPU_FLAGS = ("sse2", "sse3", "ssse3", "sse4_1", "sse4_2", "popcnt", "avx", "avx2", "fma", "f16c", "bmi1", "bmi2",
             "avx512f", "avx512dq", "avx512cd", "avx512bw", "avx512vl", "avx512ifma", "avx512vbmi", "avx512_vnni",
             "avx512_bf16", "avx512_fp16", "amx_tile")
# The reference views: x y z yaw pitch roll (render_view), the take-off view and one at the window.
REFERENCE_VIEWS = (("4", "0.25", "1", "0", "0", "0"), ("8.2", "-1.2", "1.4", "0", "0", "0"))
# Fields compared between workers (the others are for the reader).
COMPARED = ("repo", "build_dir", "commit", "changes", "build", "libraries", "cpu_flags", "llvmpipe_caps",
            "render_env", "render")

_POOL = None
_POOL_LOCK = threading.Lock()
_CURRENT = {}  # flight key -> what it is doing (current_flights)
_FINGERPRINT = {}  # cache: build state -> fingerprint


def _run(cmd, **kw):
    return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=120, **kw)


def _sha(data):
    return hashlib.sha256(data).hexdigest()


def _build_files(build):
    """Our built binaries: every shared library and executable under devel/lib."""
    out = []
    lib = os.path.join(build, "devel", "lib")
    for root, dirs, files in os.walk(lib):
        dirs[:] = [d for d in dirs if d not in ("python3", "pkgconfig", "cmake")]
        for f in files:
            p = os.path.join(root, f)
            if os.path.isfile(p) and not os.path.islink(p) and (".so" in f or os.access(p, os.X_OK)):
                out.append(p)
    return sorted(out)


def _libraries(files):
    """name:arch=version of every Debian package owning a shared library that our binaries load
    (and the names of those that no package owns)."""
    libs = set()
    for f in files:
        if ".so" not in os.path.basename(f) and not f.endswith("nodelet_stack"):
            continue
        for line in _run(["ldd", f]).stdout.splitlines():
            parts = line.split("=>")
            if len(parts) == 2 and parts[1].strip().startswith("/"):
                path = parts[1].split("(")[0].strip()
                if not os.path.realpath(path).startswith(os.path.dirname(os.path.dirname(os.path.realpath(f)))):
                    libs.add(path)
    # dpkg knows a library by one of its names: as ldd prints it, or with /usr merged.
    names = {}
    for lib in libs:
        for alias in {lib, os.path.realpath(lib), lib.replace("/lib/", "/usr/lib/", 1) if lib.startswith("/lib/") else lib}:
            names[alias] = lib
    owned, pkgs = set(), set()
    if names:
        for line in _run(["dpkg-query", "-S"] + sorted(names)).stdout.splitlines():
            pkg, sep, path = line.partition(": ")
            if sep and path.strip() in names:
                owned.add(names[path.strip()])
                pkgs.update(p.strip() for p in pkg.split(","))
    out = set()
    if pkgs:
        q = _run(["dpkg-query", "-W", "-f", "${Package}:${Architecture}=${Version}\n"] + sorted(pkgs))
        out.update(q.stdout.split())
    out.update("%s (no package)" % os.path.basename(lib) for lib in libs - owned)
    return sorted(out)


def _cpu_flags():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("flags"):
                    have = set(line.split(":", 1)[1].split())
                    return [fl for fl in CPU_FLAGS if fl in have]
    except OSError:
        pass
    return []


def _render(build):
    """llvmpipe's view of the CPU and the digest of the reference views' pixels, drawn with the
    flights' environment."""
    exe = os.path.join(build, "devel", "lib", "imav_sim", "render_view")
    env = dict(os.environ, **RENDER_ENV)
    caps, digests = [], []
    with tempfile.TemporaryDirectory(prefix="imav-fingerprint-") as tmp:
        for i, view in enumerate(REFERENCE_VIEWS):
            out = os.path.join(tmp, "view%d.ppm" % i)
            done = _run([exe] + list(view) + [out], env=dict(env, GALLIUM_DUMP_CPU="1" if i == 0 else "0"))
            if done.returncode != 0 or not os.path.exists(out):
                return ["render_view failed: %s" % (done.stderr.strip()[-300:])], None
            if i == 0:
                caps = sorted(line.strip() for line in (done.stdout + done.stderr).splitlines()
                              if line.startswith("util_cpu_caps.has_"))
            with open(out, "rb") as f:
                digests.append(_sha(f.read()))
    return caps, _sha(" ".join(digests).encode())


def fingerprint():
    """This machine's workspace and rendering, as the flights would see them."""
    repo, build = paths.REPO, paths.build_dir()
    files = _build_files(build)
    state = tuple((f, os.stat(f).st_size, os.stat(f).st_mtime_ns) for f in files)
    head = _run(["git", "-C", repo, "rev-parse", "HEAD"])
    diff = _run(["git", "-C", repo, "diff", "HEAD", "--no-ext-diff", "--binary"])
    key = (state, head.stdout, _sha(diff.stdout.encode()), tuple(sorted(os.environ.items())))
    cached = _FINGERPRINT.get(key)
    if cached is None:
        build_digest = hashlib.sha256()
        for f in files:
            with open(f, "rb") as fh:
                build_digest.update(os.path.relpath(f, build).encode() + b"\0" + _sha(fh.read()).encode() + b"\n")
        caps, render = _render(build)
        cached = {
            "repo": repo,
            "build_dir": build,
            "commit": head.stdout.strip() if head.returncode == 0 else "not a git checkout",
            "changes": _sha(diff.stdout.encode())[:16] if diff.stdout else "none",
            "build": build_digest.hexdigest()[:16] if files else "no build in %s" % build,
            "libraries": _libraries(files),
            "cpu_flags": _cpu_flags(),
            "llvmpipe_caps": caps,
            "render_env": sorted("%s=%s" % kv for kv in dict(os.environ, **RENDER_ENV).items()
                                 if kv[0].startswith(("GALLIUM_", "LP_", "MESA_", "LIBGL_", "GALLIVM_"))),
            "render": render,
        }
        _FINGERPRINT.clear()
        _FINGERPRINT[key] = cached
    return dict(cached, host=socket.gethostname(), pid=os.getpid(), python=sys.version.split()[0],
                distributed=_distributed_version())


async def fingerprint_on_worker(dask_worker=None):
    """fingerprint() for client.run: in a thread, so that the worker's event loop (its heartbeats,
    a flight's task in progress) is not held up for the second that it takes."""
    import asyncio
    return await asyncio.get_running_loop().run_in_executor(None, fingerprint)


def _distributed_version():
    try:
        import distributed
        return distributed.__version__
    except ImportError:
        return None


def differences(reference, other):
    """The compared fields in which `other` differs from `reference`: [(field, reference's, other's)]."""
    return [(k, reference.get(k), other.get(k)) for k in COMPARED if reference.get(k) != other.get(k)]


async def grant(slots, dask_worker=None):
    """Admits this worker: `slots` flights at a time (its threads)."""
    await dask_worker.set_resources(**{RESOURCE: slots})
    return slots


def pool():
    global _POOL
    with _POOL_LOCK:
        if _POOL is None:
            workdir = tempfile.mkdtemp(prefix="imav-campaign-worker-%d-" % os.getpid())
            _POOL = StackPool(workdir, idle_s=float(os.environ.get("IMAV_CAMPAIGN_IDLE_S", "600")))
            atexit.register(_at_exit, workdir)
        return _POOL


def _at_exit(workdir):
    close_stacks()
    try:
        os.rmdir(workdir)  # empty unless a stack failed and kept its logs
    except OSError:
        pass


def current_flights():
    """What this worker's flights are doing now: key -> {phase, since, stack, holder_pid, netns, pid}."""
    now = time.monotonic()
    return {k: dict(v, for_s=round(now - v["since"], 3), pid=os.getpid()) for k, v in list(_CURRENT.items())}


def close_stacks():
    """Takes this worker's stacks down (client.run(close_stacks) ends a campaign's warm stacks)."""
    if _POOL is not None:
        _POOL.close()
    return True


def fly(flight, config):
    """The task: one flight. Returns its record (the result, or why there is none)."""
    start = time.monotonic()
    key = flight["key"]
    stack = pool().acquire(config["launch"], config["warm"])
    status = {"phase": "starting", "since": time.monotonic(), "stack": stack.id}
    _CURRENT[key] = status

    def on_phase(phase, **more):
        status.update(more, phase=phase, since=time.monotonic(), holder_pid=stack.holder_pid, netns=stack.netns)

    record = {"key": key, "run": flight["run"], "cell": flight["cell"], "args": flight["args"],
              "host": socket.gethostname(), "worker": _worker_address()}
    try:
        result, info = stack.fly(key, flight["args"], config["run_timeout"], on_phase)
        record.update(result=result, **info)
    except StackError as e:
        record.update(result=None, error="stack: %s" % e, stack=stack.id)
    finally:
        _CURRENT.pop(key, None)
        pool().release(stack)
    if record.get("result") is None and "error" not in record:
        record["error"] = "no result"
    record["task_wall_s"] = round(time.monotonic() - start, 3)
    mission_wall = (record.get("result") or {}).get("wall_time_s")
    record["overhead_s"] = round(record["task_wall_s"] - mission_wall, 3) if mission_wall else None
    return record


def _worker_address():
    try:
        from distributed import get_worker
        return get_worker().address
    except (ImportError, ValueError):
        return None
