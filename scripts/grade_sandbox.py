"""The grader's sandbox (scripts/grade.py): builds and runs of students' code in new namespaces.

toolchain() finds the instructor's Rust toolchain and cargo home. sandbox(job, work, timeout), on
the host, writes the job (its steps: argv, limits, user) to work/job.json and runs this file again
under `unshare` as the first process of new mount, network, PID, IPC and UTS namespaces:
`python3 -I scripts/grade_sandbox.py --inside JOBFILE`; it returns the steps' results, which that
half prints as JSON. Inside (inside(), as root): build_root() makes a new root on a size-capped
tmpfs (only /usr, a few files of /etc, null devices, a /proc of its own, the toolchain and the
registry read-only, the tree read-only at /sandbox/tree, the target folder at /sandbox/target as
the template itself, an overlay on it, or read-only); run_step() runs each step chrooted there as
its user (nobody for builds) with no new privileges, RLIMIT_AS, RLIMIT_FSIZE, RLIMIT_NPROC, no
core files, a wall-time limit (its process group killed, then everything else in the namespace:
kill_all_but_me) and stdout/stderr read through pipes with a cap.
"""

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

NOBODY = 65534                  # the builds' user (the template target is its)
BOX_TREE = "/sandbox/tree"
BOX_TARGET = "/sandbox/target"
STDERR_CAP = 256 << 10


# ---- the toolchain the instructor's tree builds with ----------------------------------------

def toolchain():
    """(sysroot, cargo home) of the toolchain the instructor's tree builds with."""
    sysroot = subprocess.run(["rustc", "--print", "sysroot"], cwd=ROOT, capture_output=True,
                             text=True, check=True).stdout.strip()
    home = os.environ.get("CARGO_HOME") or str(Path.home() / ".cargo")
    return str(Path(sysroot).resolve()), home


# ---- the sandbox (host side) -----------------------------------------------------------------

def sandbox(job, work, timeout):
    """Runs the job's steps in new namespaces (this file's --inside half); their results."""
    work.mkdir(parents=True, exist_ok=True)
    jobfile = work / "job.json"
    job = dict(job, root=str(work / "root"))
    (work / "root").mkdir(exist_ok=True)
    jobfile.write_text(json.dumps(job))
    cmd = ["unshare", "--mount", "--net", "--pid", "--ipc", "--uts", "--fork", "--kill-child",
           "--mount-proc", sys.executable, "-I", str(Path(__file__).resolve()), "--inside", str(jobfile)]
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True,
                         stdin=subprocess.DEVNULL)
    try:
        out, err = p.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        p.communicate()
        return None, "the sandbox itself did not finish"
    try:
        return json.loads(out), None
    except json.JSONDecodeError:
        return None, f"the sandbox failed: {err.decode(errors='replace')[-800:]}"


# ---- the sandbox (inside the namespaces, as root; the steps run as nobody) --------------------

def sh(*args):
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)


def bind(src, dst, ro=True, dev=False):
    dst.mkdir(parents=True, exist_ok=True) if Path(src).is_dir() else dst.touch()
    sh("mount", "--bind", str(src), str(dst))
    opts = "remount,bind," + ("ro," if ro else "") + "nosuid" + ("" if dev else ",nodev")
    sh("mount", "-o", opts, str(dst))


def build_root(job):
    r = Path(job["root"])
    sh("mount", "--make-rprivate", "/")
    sh("mount", "-t", "tmpfs", "-o", f"size={job['tmpfs_mb']}m,mode=755,nosuid,nodev", "box", str(r))
    bind("/usr", r / "usr")
    for link in ("bin", "lib", "lib64", "sbin"):
        target = os.readlink("/" + link) if os.path.islink("/" + link) else None
        if target:
            os.symlink(target, r / link)
    etc = r / "etc"
    etc.mkdir()
    for name in ("passwd", "group", "ld.so.cache", "ld.so.conf", "nsswitch.conf", "hosts", "localtime"):
        src = Path("/etc") / name
        if src.is_file():
            shutil.copy(src, etc / name, follow_symlinks=True)
    if Path("/etc/ld.so.conf.d").is_dir():
        shutil.copytree("/etc/ld.so.conf.d", etc / "ld.so.conf.d", symlinks=False)
    if Path("/etc/alternatives").is_dir():      # /usr/bin/cc is a link through it
        shutil.copytree("/etc/alternatives", etc / "alternatives", symlinks=True)
    dev = r / "dev"
    dev.mkdir()
    for name in ("null", "zero", "full", "random", "urandom"):
        bind(f"/dev/{name}", dev / name, ro=False, dev=True)
    for name, target in (("fd", "/proc/self/fd"), ("stdin", "/proc/self/fd/0"),
                         ("stdout", "/proc/self/fd/1"), ("stderr", "/proc/self/fd/2")):
        os.symlink(target, dev / name)
    (r / "proc").mkdir()
    sh("mount", "-t", "proc", "-o", "nosuid,nodev,noexec", "proc", str(r / "proc"))
    (r / "tmp").mkdir()
    os.chmod(r / "tmp", 0o1777)
    # The toolchain and the registry, read-only, where the instructor's builds see them (the same
    # paths: the template's fingerprints stay valid).
    bind(job["sysroot"], r / job["sysroot"].lstrip("/"))
    home = r / job["cargo_home"].lstrip("/")
    home.mkdir(parents=True)
    os.chown(home, NOBODY, NOBODY)
    bind(job["registry"], home / "registry")
    bind(job["tree"], r / BOX_TREE.lstrip("/"))
    target = r / BOX_TARGET.lstrip("/")
    target.mkdir(parents=True)
    mode = job["target_mode"]
    if mode == "rw":            # the template's own build
        bind(job["template"], target, ro=False)
    elif mode == "overlay":     # a submission's build: writes go to its upper folder
        sh("mount", "-t", "overlay", "-o",
           f"lowerdir={job['template']},upperdir={job['upper']},workdir={job['overwork']}",
           "overlay", str(target))
    else:                       # runs: the built target folder, read-only
        if job.get("upper"):
            sh("mount", "-t", "overlay", "-o", f"ro,lowerdir={job['upper']}:{job['template']}",
               "overlay", str(target))
            sh("mount", "-o", "remount,ro,nosuid,nodev", str(target))
        else:
            bind(job["template"], target)
    return r


def kill_all_but_me():
    """SIGKILL every other process of this PID namespace (our /proc is the namespace's)."""
    for _ in range(50):
        others = [int(p) for p in os.listdir("/proc") if p.isdigit() and int(p) != os.getpid()]
        if not others:
            return
        for pid in others:
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        try:
            while os.waitpid(-1, os.WNOHANG)[0]:
                pass
        except ChildProcessError:
            pass
        time.sleep(0.02)


def run_step(root, step, env):
    import ctypes
    import resource
    import selectors
    libc = ctypes.CDLL(None, use_errno=True)
    gb = 1 << 30

    def child():
        os.setsid()
        resource.setrlimit(resource.RLIMIT_AS, (int(step["memory_gb"] * gb),) * 2)
        resource.setrlimit(resource.RLIMIT_FSIZE, (step["fsize"],) * 2)
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
        resource.setrlimit(resource.RLIMIT_NPROC, (step.get("nproc", 4096),) * 2)
        resource.setrlimit(resource.RLIMIT_NOFILE, (4096, 4096))
        os.chroot(root)
        os.chdir(step.get("cwd", BOX_TREE))
        uid = step.get("uid", NOBODY)
        os.setgroups([])
        os.setgid(uid)
        os.setuid(uid)
        if libc.prctl(38, 1, 0, 0, 0) != 0:      # PR_SET_NO_NEW_PRIVS
            os._exit(126)

    t0 = time.monotonic()
    p = subprocess.Popen(step["argv"], stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, env=env, preexec_fn=child, close_fds=True)
    caps = {p.stdout: step["stdout_cap"], p.stderr: STDERR_CAP}
    data = {p.stdout: bytearray(), p.stderr: bytearray()}
    sel = selectors.DefaultSelector()
    sel.register(p.stdout, selectors.EVENT_READ)
    sel.register(p.stderr, selectors.EVENT_READ)
    deadline = t0 + step["seconds"]
    timed_out, capped = False, None
    open_pipes = 2
    while open_pipes:
        left = deadline - time.monotonic()
        if left <= 0:
            timed_out = True
            break
        for key, _ in sel.select(timeout=min(left, 1.0)):
            chunk = os.read(key.fd, 65536)
            if not chunk:
                sel.unregister(key.fileobj)
                open_pipes -= 1
                continue
            buf = data[key.fileobj]
            buf += chunk
            if len(buf) > caps[key.fileobj]:
                capped = "stdout" if key.fileobj is p.stdout else "stderr"
                del buf[caps[key.fileobj]:]
                break
        if capped:
            break
    if timed_out or capped:
        try:
            os.killpg(p.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    while True:
        left = deadline + 5 - time.monotonic()
        try:
            p.wait(timeout=max(left, 0.1))
            break
        except subprocess.TimeoutExpired:
            # The pipes closed but the process lives on: it outstayed its time.
            timed_out = True
            os.killpg(p.pid, signal.SIGKILL)
    kill_all_but_me()
    code = p.returncode
    return {"code": code if code >= 0 else None, "signal": -code if code < 0 else None,
            "timed_out": timed_out, "capped": capped, "seconds": round(time.monotonic() - t0, 2),
            "stdout": data[p.stdout].decode("utf-8", "replace"),
            "stderr": data[p.stderr].decode("utf-8", "replace")}


def inside(jobfile):
    job = json.loads(Path(jobfile).read_text())
    root = build_root(job)
    env = {"PATH": f"{job['sysroot']}/bin:/usr/bin:/bin", "HOME": "/tmp", "TMPDIR": "/tmp",
           "CARGO_HOME": job["cargo_home"], "CARGO_TARGET_DIR": BOX_TARGET,
           "RUSTC": f"{job['sysroot']}/bin/rustc", "CARGO_TERM_COLOR": "never",
           "CARGO_PROFILE_DEV_OPT_LEVEL": "0", "RUST_BACKTRACE": "0", "LANG": "C.UTF-8",
           "CARGO_NET_OFFLINE": "true"}
    results = []
    for step in job["steps"]:
        if step.get("mkdir"):
            d = root / step["mkdir"].lstrip("/")
            d.mkdir(parents=True, exist_ok=True)
            os.chown(d, step.get("uid", NOBODY), step.get("uid", NOBODY))
        res = run_step(str(root), step, dict(env, **step.get("env", {})))
        res["id"] = step["id"]
        results.append(res)
        if job.get("stop_on_failure") and (res["code"] != 0 or res["timed_out"] or res["capped"]):
            break
    json.dump(results, sys.stdout)
    return 0


if __name__ == "__main__":
    # The half run inside the namespaces (sandbox() above starts it); scripts/grade.py --inside
    # JOBFILE does the same.
    if len(sys.argv) != 3 or sys.argv[1] != "--inside":
        print("usage: grade_sandbox.py --inside JOBFILE (sandbox() runs it in new namespaces; "
              "grade a class with scripts/grade.py)", file=sys.stderr)
        sys.exit(2)
    sys.exit(inside(sys.argv[2]))
