"""The client's side: the Dask cluster, the workers' admission, and the flights streamed back.

Admission: before any flight is scheduled, every worker's fingerprint (worker.fingerprint) is
compared with the client's own; a worker that differs is refused, named with what differs, and
gets no flight. Flights need the resource `imav_flight`, which only admitted workers are granted
(as many slots as they have threads), so a refused worker can never run one; a worker that joins
later (a replacement, a restarted one) is checked the same way within a few seconds.

Lost workers: a flight in progress on a worker that dies is rescheduled by Dask's scheduler on
another admitted worker (up to distributed.scheduler.allowed-failures times); its result comes back
once, through its future. The dead worker's stack ends itself (agent.py).
"""
import os
import sys
import threading
import time

from imav_campaign import worker as W

LOOPBACK = "127.0.0.1"


def start_local_cluster(n_workers, dashboard_address):
    """A local cluster on loopback only: the scheduler, each worker (one thread) and its nanny, and
    the dashboard (when Bokeh is installed) listen on 127.0.0.1 unless an address is given."""
    import tempfile
    from distributed import LocalCluster
    space = tempfile.mkdtemp(prefix="imav-campaign-dask-")
    local = LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True, host=LOOPBACK,
                         dashboard_address=dashboard_address, worker_dashboard_address=None,
                         local_directory=space, silence_logs=30)
    local.imav_space = space  # removed by close_local_cluster
    return local


def close_local_cluster(local):
    import shutil
    local.close()
    shutil.rmtree(getattr(local, "imav_space", ""), ignore_errors=True)


def security(args):
    """A distributed.Security for a tls:// scheduler, from --tls-ca-file/--tls-cert/--tls-key."""
    if not (args.tls_ca_file or args.tls_cert or args.tls_key):
        return None
    from distributed.security import Security
    return Security(tls_ca_file=args.tls_ca_file, tls_client_cert=args.tls_cert, tls_client_key=args.tls_key,
                    require_encryption=True)


def _nudge_scheduler(address, dask_scheduler=None):
    """Flights that had no admitted worker left ("no-worker") are looked at again now that
    `address` has slots, as the scheduler does when a worker joins."""
    ws = dask_scheduler.workers.get(address)
    if ws is None:
        return 0
    recs = dask_scheduler.bulk_schedule_unrunnable_after_adding_worker(ws)
    dask_scheduler.transitions(recs, "imav-admit-%f" % time.time())
    return len(recs)


class Admission:
    """Checks workers against the client's fingerprint and grants flight slots to those that agree."""

    def __init__(self, client, reference, log=print):
        self.client = client
        self.reference = reference
        self.log = log
        self.admitted, self.refused = {}, {}
        self.seen = set()
        self.lost = set()
        self.lock = threading.Lock()
        self.stop = threading.Event()
        self.thread = None

    def check_new(self):
        infos = self.client.scheduler_info()["workers"]
        with self.lock:
            gone = (set(self.admitted) - set(infos)) - self.lost
            self.lost |= gone
            new = [a for a in infos if a not in self.seen]
            self.seen.update(new)
        for addr in gone:
            self.log("worker %s lost" % addr)
        if not new:
            return
        prints = self.client.run(W.fingerprint_on_worker, workers=new, on_error="return")
        for addr in new:
            info = infos[addr]
            fp = prints.get(addr)
            host = fp["host"] if isinstance(fp, dict) else info.get("host") or "?"
            name = "%s (host %s%s)" % (addr, host, ", name %s" % info["name"] if info.get("name") not in (None, addr) else "")
            if fp is None or isinstance(fp, BaseException):
                why = ("cannot compute its fingerprint: %s: %s (is the devel space sourced where it runs?)"
                       % (type(fp).__name__, fp)) if fp is not None else "gone before its check"
                self.refused[addr] = why
                self.log("refusing worker %s: %s" % (name, why))
                continue
            diff = W.differences(self.reference, fp)
            if diff:
                why = "; ".join("%s: %s here, %s there" % (k, _short(a), _short(b)) for k, a, b in diff)
                self.refused[addr] = why
                self.log("refusing worker %s: it differs from this workspace: %s" % (name, why))
                continue
            slots = int(info.get("nthreads") or 1)
            try:
                self.client.run(W.grant, slots, workers=[addr])
                self.client.run_on_scheduler(_nudge_scheduler, addr)
            except Exception as e:  # it died meanwhile
                self.refused[addr] = "could not be granted slots: %s" % e
                self.log("refusing worker %s: %s" % (name, self.refused[addr]))
                continue
            self.admitted[addr] = {"host": fp["host"], "slots": slots}
            self.log("worker %s admitted: %d flight%s at a time" % (name, slots, "s" if slots > 1 else ""))

    def watch(self, period_s=2.0):
        def loop():
            while not self.stop.wait(period_s):
                try:
                    self.check_new()
                except Exception as e:  # the client is closing, or the scheduler is gone
                    if not self.stop.is_set():
                        self.log("admission check failed: %s" % e)
        self.thread = threading.Thread(target=loop, daemon=True)
        self.thread.start()

    def close(self):
        self.stop.set()
        if self.thread:
            self.thread.join(timeout=10)


def _short(value):
    text = str(value)
    return text if len(text) <= 80 else text[:60] + "...(%d chars)" % len(text)


class Progress:
    """A plain-text progress bar: flights done, failures so far, ETA. One updated line on a
    terminal, one line per flight otherwise."""

    def __init__(self, total, stream=sys.stderr):
        self.total, self.done, self.failed, self.lost = total, 0, 0, 0
        self.start = time.monotonic()
        self.stream = stream
        self.tty = stream.isatty()

    def line(self):
        width = 30
        filled = int(width * self.done / self.total) if self.total else width
        elapsed = time.monotonic() - self.start
        eta = elapsed / self.done * (self.total - self.done) if self.done else None
        return "[%s%s] %d/%d flights, %d failed%s, %s elapsed, ETA %s" % (
            "#" * filled, "." * (width - filled), self.done, self.total, self.failed,
            ", %d lost" % self.lost if self.lost else "", _clock(elapsed), _clock(eta) if eta is not None else "-")

    def update(self, record=None, failed=False, lost=False, text=""):
        self.done += 1
        self.failed += 1 if failed else 0
        self.lost += 1 if lost else 0
        if self.tty:
            self.stream.write("\r\033[K" + self.line())
            if text and failed:
                self.stream.write("\n  " + text + "\n")
        else:
            self.stream.write(self.line() + ("  " + text if text else "") + "\n")
        self.stream.flush()

    def finish(self):
        if self.tty:
            self.stream.write("\n")
            self.stream.flush()


def _clock(seconds):
    seconds = int(round(seconds))
    return "%d:%02d:%02d" % (seconds // 3600, seconds // 60 % 60, seconds % 60) if seconds >= 3600 else \
        "%d:%02d" % (seconds // 60, seconds % 60)


def retries(client, keys):
    """How many times each flight's worker was lost while it ran (the scheduler's count)."""
    def count(keys, dask_scheduler=None):
        return {k: dask_scheduler.tasks[k].suspicious for k in keys if k in dask_scheduler.tasks}
    try:
        return client.run_on_scheduler(count, keys)
    except Exception:
        return {}


def run_flights(client, flights, config, on_record, progress, log=print):
    """Submits every flight as one task; calls on_record(flight, record) as each comes back.
    Returns the flights that came back without a record (their worker lost too often, or the task
    failed) as {key: why}."""
    from distributed import as_completed
    futures = {}
    for f in flights:
        fut = client.submit(W.fly, f, config, key="imav-flight-%s-%s" % (config["campaign"], f["key"]),
                            resources={W.RESOURCE: 1}, pure=False)
        futures[fut] = f
    failed = {}
    seen = set()
    for fut in as_completed(list(futures)):
        f = futures[fut]
        if f["key"] in seen:  # never expected: a future completes once
            log("flight %s came back twice: the second is ignored" % f["key"])
            continue
        seen.add(f["key"])
        try:
            record = fut.result()
        except Exception as e:
            failed[f["key"]] = "%s: %s" % (type(e).__name__, e)
            progress.update(failed=True, lost=True, text="%s: no record (%s)" % (f["key"], failed[f["key"]]))
            continue
        on_record(f, record)
    counts = retries(client, [fut.key for fut in futures])
    for fut in futures:
        fut.release()
    return failed, {futures_key.split("-", 3)[-1]: n for futures_key, n in counts.items()}
