#!/usr/bin/env python3
"""gridrun: the one runner of grids of snapoff runs (issue 13 item 7).

Used by scripts/sweep.sh, scripts/matrix.sh, bench/extremes.sh,
bench/spatial_study.sh (through the command line below) and
bench/convergence_study.py (imported). It runs the points of a grid with at
most JOBS processes at once, skips the points that are finished, resumes
after a kill without redoing or corrupting a finished point, and collects
the summaries. docs/robustness.md, "Grids of runs", says what is guaranteed.

A point is a name, a command and a rule for "finished". In OUTDIR it owns
  NAME.json       the snapoff summary: the command's "{summary}" is replaced
                  by this path; snapoff writes it atomically (PATH.tmpPID,
                  then rename), so it is either absent or complete
  NAME.meta.json  the runner's record, written atomically after the process
                  ended: command, exit status, CPU (user + system, from
                  wait4) and wall seconds, timeout, last stderr line
  NAME.log        stderr;  NAME.out  stdout (if asked for, else discarded)
  NAME.lock       flock held by the runner and the snapoff process while the
                  point runs: a second runner on the same OUTDIR skips it
Finished (the point is skipped) when
  accept "ok"   (default): NAME.json is valid JSON whose "status" is
                "separated" or "ok" (a summary without "status" is a mode's
                success: static and theory write their summary only then),
                and every file of `require` exists and is not empty;
  accept "exit": that, or NAME.meta.json is valid JSON and the process ended
                by itself (exit status, or this runner's timeout; not killed
                by a signal from elsewhere): for points whose expected
                outcome is a refusal (bench/extremes.sh) or that are run
                once whatever happens (the studies).
A point that is not finished is run again from scratch: its stale summary,
record and leftover temporary files are removed first. If the runner is
killed, a running point has no record and no summary (or an earlier,
complete one that is not "ok"), so the next call runs it again; a finished
point is never touched. SIGTERM/SIGINT to the runner stop its running
points (SIGTERM to each) and exit 128 + signal.

Command line:
  gridrun.py run -o OUTDIR [-j JOBS] [--timeout S] [--force] [--label TEXT] POINTS
  gridrun.py todo -o OUTDIR POINTS      prints the names not finished
POINTS is a file ("-" for stdin) with one point per line, TAB-separated:
  NAME <TAB> ACCEPT <TAB> REQUIRE <TAB> COMMAND
ACCEPT "ok" or "exit" (optionally "+out": keep stdout in NAME.out), REQUIRE a
comma-separated list of files (relative to OUTDIR) or "-", COMMAND shell
words (as bash's printf %q writes them), with {summary} for the summary
path. Points run in the order given (put the slowest first). Exit status 0;
2 for bad input; 128 + signal if stopped.
"""
import fcntl
import glob
import json
import os
import shlex
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time

OK_STATUS = ("separated", "ok")


class Point:
    def __init__(self, name, cmd, accept="ok", require=(), keep_stdout=False, env=None):
        if not name or "/" in name or name.startswith("."):
            raise ValueError(f"gridrun: bad point name {name!r}")
        self.name, self.cmd, self.accept = name, list(cmd), accept
        self.require, self.keep_stdout, self.env = list(require), keep_stdout, env
        if accept not in ("ok", "exit"):
            raise ValueError(f"gridrun: point {name}: accept must be ok or exit, not {accept!r}")


def path(outdir, name, suffix):
    return os.path.join(outdir, name + suffix)


def load_json(p):
    """The JSON object in p, or None if p is missing, empty or not valid JSON."""
    try:
        with open(p) as f:
            v = json.load(f)
        return v if isinstance(v, dict) else None
    except (OSError, ValueError):
        return None


def load_summary(outdir, name):
    return load_json(path(outdir, name, ".json"))


def load_meta(outdir, name):
    return load_json(path(outdir, name, ".meta.json"))


def summary_ok(s):
    return s is not None and s.get("status", "ok") in OK_STATUS


def atomic_write_json(p, obj):
    """Writes obj to p.tmpPID, flushes it to disk and renames it onto p."""
    tmp = f"{p}.tmp{os.getpid()}"
    with open(tmp, "w") as f:
        json.dump(obj, f, indent=1)
        f.write("\n")
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, p)


def finished(outdir, p):
    if summary_ok(load_summary(outdir, p.name)) and all(
            os.path.isfile(os.path.join(outdir, r)) and os.path.getsize(os.path.join(outdir, r)) > 0 for r in p.require):
        return True
    if p.accept == "exit":
        m = load_meta(outdir, p.name)
        return m is not None and not m.get("signalled", True)
    return False


def execute(cmd, errf, outf=None, timeout=None, env=None, pass_fds=()):
    """Runs cmd (in the runner's process group, so that killing the grid's
    group kills its runs too); returns a record: rc, cpu_s = user +
    system (wait4), user_s, sys_s, wall_s, timeout, signalled, stderr_last."""
    t0 = time.time()
    # a TMPDIR of its own: MPI singletons started at once can race on Open
    # MPI's session folder in a shared /tmp (a failed start, about 1 in 500)
    mt = tempfile.mkdtemp(prefix="gridrun-")
    e = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", TMPDIR=mt)
    if env:
        e.update(env)
    with open(errf, "w") as ef, (open(outf, "w") if outf else open(os.devnull, "w")) as of:
        p = subprocess.Popen(cmd, stdout=of, stderr=ef, env=e, pass_fds=pass_fds)
        _running.add(p)
        killed = []
        timer = None
        if timeout:
            timer = threading.Timer(timeout, lambda: (killed.append(1), _kill(p, signal.SIGKILL)))
            timer.start()
        try:
            _, status, ru = os.wait4(p.pid, 0)
        finally:
            if timer:
                timer.cancel()
            _running.discard(p)
        rc = os.waitstatus_to_exitcode(status)
    shutil.rmtree(mt, ignore_errors=True)
    err = open(errf, errors="replace").read().strip().splitlines()
    return {"cmd": cmd, "rc": rc if rc >= 0 else 128 - rc, "cpu_s": ru.ru_utime + ru.ru_stime, "user_s": ru.ru_utime,
            "sys_s": ru.ru_stime, "wall_s": time.time() - t0, "timeout": bool(killed),
            "signalled": rc < 0 and not killed, "stderr_last": (err[-1] if err else "")[:400]}


_running = set()


def _kill(p, sig):
    try:
        os.kill(p.pid, sig)
    except (ProcessLookupError, PermissionError):
        pass


def _stop(signum, frame):
    for p in list(_running):
        _kill(p, signal.SIGTERM)
    os._exit(128 + signum)


def install_signal_handlers():
    signal.signal(signal.SIGTERM, _stop)
    signal.signal(signal.SIGINT, _stop)


def run_point(outdir, p, force=False, timeout=None, log=None, extra_meta=None):
    """Runs one point unless finished; returns ("done" | "busy" | "ran", meta)."""
    log = log or (lambda m: print(m, file=sys.stderr, flush=True))
    lockf = open(path(outdir, p.name, ".lock"), "w")
    try:
        try:
            fcntl.flock(lockf, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            log(f"gridrun: {p.name} is being run by another grid, skipped")
            return "busy", None
        if not force and finished(outdir, p):
            return "done", load_meta(outdir, p.name)
        js, mf = path(outdir, p.name, ".json"), path(outdir, p.name, ".meta.json")
        for f in [js, mf] + glob.glob(glob.escape(js) + ".tmp*") + glob.glob(glob.escape(mf) + ".tmp*"):
            if os.path.exists(f):
                os.remove(f)
        cmd = [c.replace("{summary}", js) for c in p.cmd]
        meta = execute(cmd, path(outdir, p.name, ".log"), path(outdir, p.name, ".out") if p.keep_stdout else None, timeout,
                       p.env, pass_fds=(lockf.fileno(),))
        if extra_meta:
            meta.update(extra_meta(p, meta) or {})
        atomic_write_json(mf, meta)
        s = load_summary(outdir, p.name)
        st = s.get("status", "ok") if s else "-"
        log(f"gridrun: {p.name}: rc {meta['rc']}{' (timeout)' if meta['timeout'] else ''} status {st} "
            f"cpu {meta['cpu_s']:.1f} s wall {meta['wall_s']:.1f} s")
        return "ran", meta
    finally:
        lockf.close()


def run(outdir, points, jobs=2, force=False, timeout=None, label="", log=None):
    """Runs the points not finished, at most jobs at a time, in the order
    given; returns {name: "done" | "busy" | "ran"}."""
    log = log or (lambda m: print(m, file=sys.stderr, flush=True))
    os.makedirs(outdir, exist_ok=True)
    todo = [p for p in points if force or not finished(outdir, p)]
    log(f"gridrun: {len(points)} points, {len(todo)} to run (-j {jobs}){' ' + label if label else ''} in {outdir}")
    result = {p.name: "done" for p in points}
    lock = threading.Lock()
    queue = list(todo)

    def worker():
        while True:
            with lock:
                if not queue:
                    return
                p = queue.pop(0)
            what, _ = run_point(outdir, p, force, timeout, log)
            result[p.name] = what

    threads = [threading.Thread(target=worker, daemon=True) for _ in range(max(1, min(jobs, len(todo))))]
    for t in threads:
        t.start()
    for t in threads:
        while t.is_alive():
            t.join(0.2)  # short joins: SIGTERM/SIGINT reach the main thread
    return result


def collect(outdir, points):
    """[(point, summary or {}, meta or {})] in the order of points."""
    return [(p, load_summary(outdir, p.name) or {}, load_meta(outdir, p.name) or {}) for p in points]


def read_points(f):
    pts = []
    for n, line in enumerate(f, 1):
        line = line.rstrip("\n")
        if not line.strip() or line.startswith("#"):
            continue
        parts = line.split("\t", 3)
        if len(parts) != 4:
            raise ValueError(f"gridrun: points line {n}: NAME<TAB>ACCEPT<TAB>REQUIRE<TAB>COMMAND expected")
        name, accept, req, cmd = parts
        keep = accept.endswith("+out")
        pts.append(Point(name, shlex.split(cmd), accept[:-4] if keep else accept,
                         [] if req in ("", "-") else req.split(","), keep))
    return pts


def main(argv):
    import argparse
    ap = argparse.ArgumentParser(prog="gridrun.py", description="run a grid of snapoff runs (see the module doc)")
    ap.add_argument("action", choices=("run", "todo"))
    ap.add_argument("points")
    ap.add_argument("-o", "--outdir", required=True)
    ap.add_argument("-j", "--jobs", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=None)
    ap.add_argument("--force", action="store_true")
    ap.add_argument("--label", default="")
    a = ap.parse_args(argv)
    try:
        pts = read_points(sys.stdin if a.points == "-" else open(a.points))
    except (OSError, ValueError) as e:
        print(e, file=sys.stderr)
        return 2
    if a.action == "todo":
        for p in pts:
            if not finished(a.outdir, p):
                print(p.name)
        return 0
    install_signal_handlers()
    run(a.outdir, pts, a.jobs, a.force, a.timeout, a.label)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
