"""The grader of a class (issue 25): every graded task of every submission, against the instructor's key.

    python3 scripts/grade.py CONFIG SUBMISSIONS OUT [--jobs N] [--keep]
    (scripts/class.sh grade CONFIG SUBMISSIONS OUT calls it)

CONFIG is the class's TOML file: `[class] name = "…", salt = "…", graded = ["task", …]`, and
optionally `[limits]` (build_seconds, check_seconds, run_seconds, build_memory_gb,
run_memory_gb). SUBMISSIONS is a folder with one entry per student: a directory (the student's
repository), a `.tar.gz`/`.tgz` (the repository packed) or a `.patch`/`.diff` against the class
edition. The student id is the entry's name without its extension. OUT/verdicts.json receives
the verdicts (the class report renders it).

What is taken from a submission (scripts/grade_submissions.py reads it): the graded tasks' files as
exercises.toml names them (`file`), and nothing else. Tarballs are read member by member, never
unpacked; a patch is applied to the class edition's task files (the instructor's, each graded body
blanked as scripts/task.py blank() does) in a scratch folder, file by file, refusing hunks on any
other file. What was ignored is noted for the report.

Where it runs: the task files go into a fresh copy of what builds and runs the checks (Cargo.toml,
Cargo.lock, src, examples and their data, benches, tests/tasks.rs and tests/tasks/; no snapshots,
no book, no .git), built and run in a sandbox (scripts/grade_sandbox.py, whose `--inside` half is
run by `unshare` as the first process of new mount, network, PID, IPC and UTS namespaces): a new
root on a size-capped tmpfs holding only /usr, a few files of /etc, null devices, a /proc of its
own, the toolchain and the registry read-only, the copy read-only at /sandbox/tree and a target
folder at /sandbox/target, an overlay on the template target folder (the dependencies, built once
from the class edition's tree). The student's code (compiler included) runs chrooted there as
`nobody`, with no new privileges, no network (a loopback that is down), a wall-time limit per build
and per run (the whole process group killed, then everything left in the namespace), RLIMIT_AS,
RLIMIT_FSIZE, RLIMIT_NPROC, no core files, and stdout/stderr read through pipes with a cap. Runs
see the target folder read-only; only /tmp (in the capped tmpfs) is writable. The key (the
instructor's snapshots/) is never in the sandbox: what a program printed is compared with the
pinned answer here, outside it (task.compare_printed).

Verdicts per task: passed (every named check the instructor's `tasks` binary lists reports ok,
the binary exits 0 with a matching summary, and every answer the task shows in is the pinned
one), wrong, does not build, timed out, crashed (a panic in the student's own code, a signal, out
of memory, too much output), not started. One submission's failure never stops the others.

This file holds the command line, the config (load_config), the template tree (the class
edition's, built once) and the class (Grader: each student graded, the named checks and the
examples judged, OUT/verdicts.json written); the names moved to grade_submissions and
grade_sandbox stay importable from here, and `grade.py --inside JOBFILE` still runs the
sandbox's inside half.
"""

import argparse
import concurrent.futures
import hashlib
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "scripts"))

# What was moved out, importable from here as before: reading the submissions and the sandbox.
from grade_submissions import (KINDS, MAX_TAR_BYTES, MAX_TAR_MEMBERS, MAX_TASK_FILE,  # noqa: E402,F401
                               limit_notes, notable, read_patch, read_repository, read_tarball,
                               safe_member_name, student_id)
from grade_sandbox import (BOX_TARGET, BOX_TREE, NOBODY, STDERR_CAP, bind, build_root,  # noqa: E402,F401
                           inside, kill_all_but_me, run_step, sandbox, sh, toolchain)

RUN_UID = 64000                 # the runs' users: RUN_UID + slot, no other process's
RUN_NPROC = 128                 # processes and threads of one run
# What of the instructor's tree the sandbox holds (relative paths; directories copied whole).
TREE_PARTS = ["Cargo.toml", "Cargo.lock", "rustfmt.toml", "src", "examples", "benches",
              "tests/tasks.rs", "tests/tasks"]
STDOUT_CAP = 1 << 20
# The grader builds our crate unoptimised, as scripts/answer.sh does, but for the exercise whose
# ~200 closed loops take minutes so: it keeps the dev profile's opt-level 1, in a second build.
SLOW_UNOPTIMISED = {"ziegler_nichols"}
BUILD_STDOUT_CAP = 32 << 20
LOG_CAP = 64 << 10             # what OUT/runs/ keeps of each run's output
DEFAULT_LIMITS = {
    "build_seconds": 900, "check_seconds": 60, "run_seconds": 120,
    "build_memory_gb": 8, "run_memory_gb": 4,
}
VERDICTS = ("passed", "wrong", "does not build", "timed out", "crashed", "not started")


class ConfigError(Exception):
    pass


def say(text):
    print(text, file=sys.stderr, flush=True)


# ---- the config ------------------------------------------------------------------------------

def load_config(path, table):
    try:
        data = tomllib.loads(Path(path).read_text())
    except FileNotFoundError:
        raise ConfigError(f"{path}: no such file (expected the class's TOML config: "
                          "[class] name, salt, graded)")
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as e:
        raise ConfigError(f"{path}: not a readable TOML file: {e}")
    cls = data.get("class")
    if not isinstance(cls, dict):
        raise ConfigError(f"{path}: no [class] table (expected [class] with name, salt, graded)")
    for key, kind in (("name", str), ("graded", list)):
        if key not in cls:
            raise ConfigError(f"{path}: [class] has no `{key}` (expected name = \"…\", "
                              "salt = \"…\", graded = [\"task\", …])")
        if not isinstance(cls[key], kind):
            raise ConfigError(f"{path}: [class] {key} must be a {kind.__name__}")
    graded = cls["graded"]
    if not graded or not all(isinstance(g, str) for g in graded):
        raise ConfigError(f"{path}: [class] graded must be a non-empty list of task names")
    unknown = [g for g in graded if g not in table]
    if unknown:
        raise ConfigError(f"{path}: [class] graded names {', '.join(unknown)}, which "
                          f"exercises.toml does not have. The tasks: {' '.join(table)}")
    if len(set(graded)) != len(graded):
        raise ConfigError(f"{path}: [class] graded names a task twice")
    limits = dict(DEFAULT_LIMITS)
    for key, value in data.get("limits", {}).items():
        if key not in DEFAULT_LIMITS or not isinstance(value, (int, float)) or value <= 0:
            raise ConfigError(f"{path}: [limits] {key} = {value!r}: expected one of "
                              f"{', '.join(DEFAULT_LIMITS)} with a positive number")
        limits[key] = value
    return {"name": cls["name"], "salt": cls.get("salt", ""), "graded": graded, "limits": limits}


# ---- the trees: the template (class edition, built once) and each submission's copy --------

def copy_part(src, dst):
    if src.is_dir():
        shutil.copytree(src, dst, symlinks=False, ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
    elif src.is_file():
        dst.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(src, dst)


def edition_files(table, graded):
    """{file: bytes} of the class edition's graded task files: the instructor's, each graded body blanked."""
    import task
    files = {}
    for name in graded:
        row = table[name]
        source = files.get(row["file"], (ROOT / row["file"]).read_bytes()).decode()
        files[row["file"]] = task.blank(source, row).encode()
    return files


def sync_tree(dst, edition):
    """dst becomes the sandbox's copy of the instructor's tree with the edition's task files;
    files that did not change keep their times (so cargo rebuilds nothing it need not)."""
    fresh = dst.parent / (dst.name + ".new")
    shutil.rmtree(fresh, ignore_errors=True)
    fresh.mkdir(parents=True)
    for part in TREE_PARTS:
        copy_part(ROOT / part, fresh / part)
    for rel, data in edition.items():
        (fresh / rel).write_bytes(data)
    if dst.exists():
        # Keep the old time of every file whose bytes are the same (a blanked file included).
        for p in fresh.rglob("*"):
            old = dst / p.relative_to(fresh)
            if p.is_file() and old.is_file() and old.read_bytes() == p.read_bytes():
                st = old.stat()
                os.utime(p, ns=(st.st_atime_ns, st.st_mtime_ns))
        shutil.rmtree(dst)
    fresh.rename(dst)


def seed_template(target):
    """A new template target gets the dependencies the instructor's own build compiled (the check
    command's `cargo test` has just built them): copied, not linked, so that nothing the sandbox
    writes reaches the instructor's target. The sandbox sees the registry and the toolchain at the
    instructor's paths and builds them with the same profile, so their fingerprints hold and only
    our crate is compiled (a cold template: 128 s here, most of it nalgebra, clarabel and plotters
    at opt-level 2). Our own crate's artifacts are left out: the edition's tree differs."""
    source = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")) / "debug"
    if (target / "debug").exists() or not source.is_dir():
        return
    ours = {"uas", "uas_workbook"} | {
        f.stem.replace("-", "_") for d in ("tests", "examples", "benches") for f in (ROOT / d).glob("*.rs")}

    def crate(name):
        stem = name.split(".")[0]
        stem = stem[3:] if stem.startswith("lib") else stem
        return re.sub(r"-[0-9a-f]{16}$", "", stem).replace("-", "_")

    for sub in (".fingerprint", "build", "deps"):
        if not (source / sub).is_dir():
            continue
        (target / "debug" / sub).mkdir(parents=True, exist_ok=True)
        entries = [str(e) for e in (source / sub).iterdir() if crate(e.name) not in ours]
        for i in range(0, len(entries), 500):
            subprocess.run(["cp", "-a", "--", *entries[i:i + 500], str(target / "debug" / sub)], check=True)


# ---- the build and the runs of one submission ------------------------------------------------

class Grader:
    def __init__(self, config, submissions, out, jobs=2, keep=False):
        import task
        self.task = task
        self.table = task.load_table()
        self.config = config
        self.graded = config["graded"]
        self.limits = config["limits"]
        self.submissions = Path(submissions).resolve()
        self.out = Path(out).resolve()
        self.jobs = jobs
        self.keep = keep
        self.base = ROOT / "target" / "grade-template"
        self.work = ROOT / "target" / f"grade-work-{os.getpid()}"
        self.sysroot, self.cargo_home = toolchain()
        self.files = sorted({self.table[g]["file"] for g in self.graded})
        self.examples = sorted({e for g in self.graded for e in self.table[g]["shows_in"]})
        self.edition = edition_files(self.table, self.graded)
        self.checks = {}        # task -> the named checks the instructor's binary lists
        import queue
        self.slots = queue.Queue()
        for i in range(jobs):
            self.slots.put(i)

    def job(self, tree, mode, steps, upper=None, overwork=None, stop=False):
        return {"sysroot": self.sysroot, "cargo_home": self.cargo_home, "tree": str(tree),
                "registry": str(self.base / "registry"),
                "template": str(self.base / "target"), "target_mode": mode, "upper": upper and str(upper),
                "overwork": overwork and str(overwork), "steps": steps, "stop_on_failure": stop,
                "tmpfs_mb": 2048}

    def build_steps(self, opt):
        argv = ["cargo", "build", "--frozen", "--offline", "--message-format=json", "--test", "tasks"]
        for e in self.examples:
            if (e in SLOW_UNOPTIMISED) == (opt == "1"):
                argv += ["--example", e]
        return {"id": f"build-{opt}", "argv": argv, "seconds": self.limits["build_seconds"],
                "memory_gb": self.limits["build_memory_gb"], "fsize": 4 << 30,
                "stdout_cap": BUILD_STDOUT_CAP, "env": {"CARGO_PROFILE_DEV_OPT_LEVEL": opt}}

    def builds(self):
        steps = [self.build_steps("0")]
        if any(e in SLOW_UNOPTIMISED for e in self.examples):
            steps.append(self.build_steps("1"))
        return steps

    def prepare_template(self):
        """The class edition's tree, built once: the dependencies every submission reuses."""
        say(f"grade: the template (the class edition's tree, {len(self.graded)} graded tasks blank) …")
        t0 = time.monotonic()
        self.base.mkdir(parents=True, exist_ok=True)
        sync_tree(self.base / "tree", self.edition)
        self.sync_registry()
        target = self.base / "target"
        target.mkdir(exist_ok=True)
        seed_template(target)
        if target.stat().st_uid != NOBODY:
            subprocess.run(["chown", "-R", f"{NOBODY}:{NOBODY}", str(target)], check=True)
        steps = self.builds() + [{
            "id": "list", "argv": [f"{BOX_TARGET}/debug/deps/TASKS", "--list"], "seconds": 60,
            "memory_gb": 4, "fsize": 1 << 20, "stdout_cap": STDOUT_CAP}]
        # The tasks binary's path is known after the build: a first job builds, a second lists.
        res, err = sandbox(self.job(self.base / "tree", "rw", steps[:-1]), self.work / "template",
                           self.limits["build_seconds"] * 2 + 120)
        if err or any(r["code"] != 0 for r in res):
            detail = err or self.task.first_compiler_error(rendered(res[-1]["stdout"]) + res[-1]["stderr"])
            raise SystemExit(f"grade: the class edition's own tree does not build in the sandbox:\n{detail}")
        binary = tasks_binary(res[0]["stdout"])
        steps[-1]["argv"][0] = binary
        res, err = sandbox(self.job(self.base / "tree", "ro", steps[-1:]), self.work / "template", 180)
        if err or res[0]["code"] != 0:
            raise SystemExit(f"grade: the named checks cannot be listed: {err or res[0]['stderr'][-500:]}")
        listed = [line[:-len(": test")] for line in res[0]["stdout"].splitlines() if line.endswith(": test")]
        for name in self.graded:
            self.checks[name] = [c for c in listed if f"::{name}::" in f"::{c}"]
            if not self.checks[name]:
                raise SystemExit(f"grade: the tasks binary lists no named check of {name} "
                                 f"(tests/tasks/{self.table[name]['chapter']}.rs, mod {name})")
        self.template_binary = binary
        say(f"grade: the template is ready ({time.monotonic() - t0:.0f} s)")

    def sync_registry(self):
        """A copy of the registry that nobody can read (some crates' files are not world-readable),
        made again when Cargo.lock changes."""
        reg = self.base / "registry"
        stamp = self.base / "registry.stamp"
        lock = hashlib.sha256((ROOT / "Cargo.lock").read_bytes()).hexdigest()
        if reg.is_dir() and stamp.is_file() and stamp.read_text() == lock:
            return
        shutil.rmtree(reg, ignore_errors=True)
        subprocess.run(["cp", "-a", str(Path(self.cargo_home) / "registry"), str(reg)], check=True)
        subprocess.run(["chmod", "-R", "a+rX,go-w", str(reg)], check=True)
        stamp.write_text(lock)

    # -- one student --

    def take(self, entry, sid, kind, scratch):
        notes = []
        wanted = set(self.files)
        if kind == "repository":
            got = read_repository(entry, wanted, notes)
        elif kind == "tarball":
            got = read_tarball(entry, wanted, notes)
        else:
            got = read_patch(entry, wanted, self.edition, notes, scratch)
        return got, notes

    def grade_student(self, entry):
        sid, kind = student_id(entry)
        scratch = self.work / sid
        shutil.rmtree(scratch, ignore_errors=True)
        scratch.mkdir(parents=True)
        student = {"id": sid, "submission": entry.name, "kind": kind, "notes": [], "tasks": {}}
        try:
            self._grade(entry, sid, kind, scratch, student)
        except Exception as e:  # one submission's failure never stops the others
            for name in self.graded:
                student["tasks"].setdefault(name, {"verdict": "crashed", "detail": f"the grader failed on this submission: {e!r}", "seconds": 0.0})
            student["notes"].append(f"the grader failed: {e!r}")
        finally:
            if not self.keep:
                shutil.rmtree(scratch, ignore_errors=True)
        for name in self.graded:
            v = student["tasks"][name]
            say(f"grade: {sid}: {name}: {v['verdict']}" + (f" ({first_line(v['detail'])})" if v["verdict"] != "passed" else ""))
        return student

    def _grade(self, entry, sid, kind, scratch, student):
        t0 = time.monotonic()
        got, notes = self.take(entry, sid, kind, scratch)
        student["notes"] = notes
        verdicts = student["tasks"]
        files = {}
        for rel in self.files:
            data = got.get(rel)
            if data is None:
                continue
            try:
                files[rel] = data.decode("utf-8")
            except UnicodeDecodeError:
                notes.append(f"refused: {rel} (not UTF-8 text)")
        pending = []
        for name in self.graded:
            row = self.table[name]
            text = files.get(row["file"])
            if text is None:
                why = "the task file is missing" if row["file"] not in got else "the task file could not be used"
                verdicts[name] = {"verdict": "not started", "detail": f"{why} ({row['file']})", "seconds": 0.0}
                continue
            try:
                s, e = self.task._body_range(text, row["function"], row["file"])
                if self.task.TODO in text[s:e]:
                    verdicts[name] = {"verdict": "not started", "detail": f"fn {row['function']} in {row['file']} still says todo!()", "seconds": 0.0}
                    continue
            except SystemExit:
                pass    # a renamed or duplicated function: the build says what is wrong
            pending.append(name)
        if not pending:
            return
        say(f"grade: {sid}: building ({', '.join(pending)}) …")
        tree = scratch / "tree"
        shutil.copytree(self.base / "tree", tree, symlinks=True)    # copytree keeps the times
        # Only the files of tasks being graded; a file whose every task is not started stays blank.
        used = {self.table[n]["file"] for n in pending}
        now = time.time()
        for rel in used:
            (tree / rel).write_text(files[rel])
            os.utime(tree / rel, (now, now))
        upper, overwork = scratch / "upper", scratch / "overwork"
        upper.mkdir()
        overwork.mkdir()
        os.chown(upper, NOBODY, NOBODY)
        binary, build_seconds = None, 0.0
        while pending:
            res, err = sandbox(self.job(tree, "overlay", self.builds(), upper, overwork, stop=True),
                               scratch / "box", self.limits["build_seconds"] * 2 + 120)
            if err:
                for n in pending:
                    verdicts[n] = {"verdict": "crashed", "detail": err, "seconds": 0.0}
                return
            build_seconds += sum(r["seconds"] for r in res)
            last = res[-1]
            if last["timed_out"]:
                for n in pending:
                    verdicts[n] = {"verdict": "timed out", "detail": f"the build did not finish in {self.limits['build_seconds']} s", "seconds": round(build_seconds, 1)}
                return
            if last["code"] == 0 and len(res) == len(self.builds()):
                binary = tasks_binary(res[0]["stdout"])
                break
            # Which task files the first errors are in: those tasks do not build; the others are
            # built again with those files blank (as the edition hands them out).
            errors = diagnostics(last["stdout"])
            first = self.task.first_compiler_error("\n".join(r for r, _ in errors) + "\n" + last["stderr"]) if errors else \
                self.task.first_compiler_error(last["stderr"] or "the compiler stopped with no message (out of memory?)")
            if last["signal"] or last["capped"]:
                first = f"the build was stopped ({'signal ' + str(last['signal']) if last['signal'] else 'too much output'}): " + first
            bad = {f for _, spans in errors for f in spans if f in used}
            culprits = [n for n in pending if self.table[n]["file"] in bad]
            if not culprits:
                culprits = list(pending)
            for n in culprits:
                rel = self.table[n]["file"]
                own = [r for r, spans in errors if rel in spans]
                detail = self.task.first_compiler_error("\n".join(own)) if own else first
                verdicts[n] = {"verdict": "does not build", "detail": detail, "seconds": round(build_seconds, 1)}
            pending = [n for n in pending if n not in culprits]
            for rel in {self.table[n]["file"] for n in culprits}:
                (tree / rel).write_bytes(self.edition[rel])
                os.utime(tree / rel, (time.time(),) * 2)
            used = {self.table[n]["file"] for n in pending}
            if pending:
                say(f"grade: {sid}: building again without {', '.join(culprits)} …")
        student["build_seconds"] = round(build_seconds, 1)
        for name in pending:
            verdicts[name] = self.run_task(name, tree, upper, scratch, binary)
        student["seconds"] = round(time.monotonic() - t0, 1)

    def run_task(self, name, tree, upper, scratch, binary):
        row = self.table[name]
        # The runs of each sandbox slot go as a user of their own, so RLIMIT_NPROC (counted per
        # user) bounds this run alone, and no two students' processes share a user.
        slot = self.slots.get()
        try:
            return self._run_task(name, row, tree, upper, scratch, binary, RUN_UID + slot)
        finally:
            self.slots.put(slot)

    def _run_task(self, name, row, tree, upper, scratch, binary, uid):
        steps = [{"id": "checks", "argv": [binary, f"::{name}::", "--test-threads=1", "--color=never"],
                  "seconds": self.limits["check_seconds"], "memory_gb": self.limits["run_memory_gb"],
                  "fsize": 64 << 20, "stdout_cap": STDOUT_CAP, "nproc": RUN_NPROC, "uid": uid}]
        for e in row["shows_in"]:
            steps.append({"id": e, "argv": [f"{BOX_TARGET}/debug/examples/{e}", "--figures", f"/tmp/figures-{e}"],
                          "mkdir": f"/tmp/figures-{e}", "seconds": self.limits["run_seconds"],
                          "memory_gb": self.limits["run_memory_gb"], "fsize": 64 << 20,
                          "stdout_cap": STDOUT_CAP, "nproc": RUN_NPROC, "uid": uid})
        res, err = sandbox(self.job(tree, "ro", steps, upper, stop=True), scratch / f"run-{name}",
                           sum(s["seconds"] for s in steps) + 120)
        self.log(scratch.name, name, res or [])
        if err:
            return {"verdict": "crashed", "detail": err, "seconds": 0.0}
        seconds = round(sum(r["seconds"] for r in res), 1)
        v, detail = judge_checks(res[0], self.checks[name], row, self.limits["check_seconds"])
        if v:
            return {"verdict": v, "detail": detail, "seconds": seconds}
        for r in res[1:]:
            v, d = self.judge_example(r, name)
            if v:
                return {"verdict": v, "detail": d, "seconds": seconds}
        if len(res) < len(steps):
            return {"verdict": "crashed", "detail": "a run stopped and the rest did not run", "seconds": seconds}
        return {"verdict": "passed", "seconds": seconds,
                "detail": f"{len(self.checks[name])} named checks pass; the answers of "
                          f"{', '.join(row['shows_in'])} are the pinned ones"}

    def log(self, sid, name, results):
        """OUT/runs/STUDENT/TASK.STEP.stdout and .stderr: the start of what each run printed, for the
        instructor (the verdict's detail has the first differing line only)."""
        d = self.out / "runs" / sid
        d.mkdir(parents=True, exist_ok=True)
        for r in results:
            for stream in ("stdout", "stderr"):
                (d / f"{name}.{r['id']}.{stream}").write_text(r[stream][:LOG_CAP])

    def judge_example(self, r, name):
        e = r["id"]
        row = self.table[name]
        if r["timed_out"]:
            return "timed out", f"{e} did not finish in {self.limits['run_seconds']} s: does your function loop for ever?"
        if r["capped"]:
            return "crashed", f"{e} printed more than {STDOUT_CAP >> 20} MiB on {r['capped']}: stopped"
        if r["signal"]:
            return "crashed", f"{e} was killed by signal {r['signal']} ({signal_name(r['signal'])}){oom(r['stderr'])}"
        pinned = self.task.pinned_lines(e, ROOT)
        diff = self.task.compare_printed(e, pinned, r["code"], r["stdout"].splitlines(), r["stderr"], False, name)
        if diff is None:
            return None, None
        diff = [line for line in diff if "--show prints the pinned line" not in line]
        other = next((u for u in self.graded if u != name and f"not yet implemented: {u}" in r["stderr"]), None)
        if other:
            # Two graded tasks share this program: this one cannot be judged by it while the other
            # is blank (For instructors, "Teaching a class": grade tasks whose programs do not share).
            return "crashed", (f"{e} also goes through graded task {other}, which this submission leaves "
                               f"todo!(): {name} is judged by {e} once {other} is written")
        p = self.task.PANIC.search(r["stderr"])
        if r["code"] == 101 and p:
            where = p.group(1).replace("\\", "/")
            who = "your function" if where.endswith(row["file"]) else "the program"
            return "crashed", f"{e}: {who} panicked at {where}:{p.group(2)}: {p.group(3).strip()[:300]}"
        return "wrong", "\n".join(diff)

    # -- the class --

    def run(self):
        entries = []
        for entry in sorted(self.submissions.iterdir()):
            sid, kind = student_id(entry)
            if sid is None:
                say(f"grade: skipped {entry.name} (not a folder, .tar.gz, .tgz, .patch or .diff)")
                continue
            entries.append(entry)
        ids = [student_id(e)[0] for e in entries]
        dup = sorted({i for i in ids if ids.count(i) > 1})
        if dup:
            say(f"grade: more than one submission for {', '.join(dup)}: each is graded, under its file name")
        # One grading at a time uses the template (a rebuild under another's overlay would corrupt it).
        import fcntl
        self.base.mkdir(parents=True, exist_ok=True)
        lock = open(self.base / "lock", "w")
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            say("grade: another grading uses the template target folder: waiting for it …")
            fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            return self._run(entries, ids)
        finally:
            if not self.keep:
                shutil.rmtree(self.work, ignore_errors=True)

    def _run(self, entries, ids):
        shutil.rmtree(self.out / "runs", ignore_errors=True)
        self.prepare_template()
        t0 = time.monotonic()
        with concurrent.futures.ThreadPoolExecutor(self.jobs) as pool:
            students = list(pool.map(self.grade_student, entries))
        for s in students:
            if ids.count(s["id"]) > 1:
                s["id"] = s["submission"]
        students.sort(key=lambda s: s["id"])
        result = {"class": self.config["name"], "graded": self.graded,
                  "tasks": {n: {k: self.table[n][k] for k in ("page", "chapter", "function", "file")} for n in self.graded},
                  "students": students,
                  "seconds": round(time.monotonic() - t0, 1)}
        self.out.mkdir(parents=True, exist_ok=True)
        tmp = self.out / "verdicts.json.tmp"
        tmp.write_text(json.dumps(result, indent=1, ensure_ascii=False) + "\n")
        tmp.replace(self.out / "verdicts.json")
        counts = {v: sum(1 for s in students for t in s["tasks"].values() if t["verdict"] == v) for v in VERDICTS}
        say(f"grade: {len(students)} submissions graded in {result['seconds']:.0f} s: "
            + ", ".join(f"{n} {v}" for v, n in counts.items() if n) + f" → {self.out / 'verdicts.json'}")
        return 0


def rendered(stdout):
    return "\n".join(r for r, _ in diagnostics(stdout))


def diagnostics(stdout):
    """[(rendered error, {files of its spans})] of cargo's JSON messages, errors only."""
    out = []
    for line in stdout.splitlines():
        if not line.startswith("{"):
            continue
        try:
            msg = json.loads(line)
        except json.JSONDecodeError:
            continue
        m = msg.get("message") if msg.get("reason") == "compiler-message" else None
        if not m or m.get("level") not in ("error", "error: internal compiler error"):
            continue
        spans = set()
        for s in m.get("spans", []):
            spans.add(s.get("file_name", ""))
            e = s.get("expansion")
            while e:        # an error inside a macro: the file the macro was called in too
                spans.add(e.get("span", {}).get("file_name", ""))
                e = e.get("span", {}).get("expansion")
        out.append((m.get("rendered") or m.get("message", ""), spans))
    return out


def tasks_binary(stdout):
    for line in stdout.splitlines():
        try:
            msg = json.loads(line)
        except json.JSONDecodeError:
            continue
        if msg.get("reason") == "compiler-artifact" and msg.get("executable") and msg["target"]["name"] == "tasks":
            path = msg["executable"]
            if not path.startswith(BOX_TARGET + "/") or ".." in path:
                raise RuntimeError(f"the tasks binary is at an unexpected place: {path}")
            return path
    raise RuntimeError("cargo built no tasks test binary (tests/tasks.rs)")


RESULT = re.compile(r"^test (\S+) \.\.\. (ok|FAILED|ignored)$", re.M)


def judge_checks(r, expected, row, limit):
    """(verdict, detail) of the named checks' run, or (None, None) when every check passed."""
    import task
    name = row["name"]
    if r["timed_out"]:
        return "timed out", f"the named checks did not finish in {limit} s: does your function loop for ever?"
    if r["capped"]:
        return "crashed", f"the named checks printed more than {STDOUT_CAP >> 20} MiB on {r['capped']}: stopped"
    out = r["stdout"]
    reported = {}
    for m in RESULT.finditer(out):
        reported.setdefault(m.group(1), []).append(m.group(2))
    failed = [c for c in expected if reported.get(c) and "FAILED" in reported[c]]
    for c in failed:
        section = re.search(r"^---- " + re.escape(c) + r" stdout ----\n(.*?)(?=^---- |^failures:$)", out, re.M | re.S)
        text = section.group(1) if section else ""
        p = task.PANIC.search(text)
        if p:
            where, message = p.group(1).replace("\\", "/"), p.group(3).strip()
            if where.endswith(row["file"]):
                kind = "crashed" if "not yet implemented" not in message else "not started"
                return kind, f"{task.short(c)}: your function panicked at {where}:{p.group(2)}: {message[:400]}"
            return "wrong", f"{len(failed)} of {len(expected)} named checks fail; {task.short(c)}: {message[:400]}"
        return "wrong", f"{len(failed)} of {len(expected)} named checks fail; {task.short(c)}: {text.strip()[:400]}"
    if r["signal"]:
        return "crashed", f"the named checks were killed by signal {r['signal']} ({signal_name(r['signal'])}){oom(r['stderr'])}"
    missing = [c for c in expected if reported.get(c) != ["ok"]]
    summary = re.search(r"^test result: ok\. (\d+) passed; 0 failed", out, re.M)
    if r["code"] != 0 or missing or not summary or int(summary.group(1)) != len(expected):
        what = f"exit code {r['code']}" + (f", {task.short(missing[0])} did not report ok" if missing else "")
        return "crashed", f"the named checks stopped before they all reported ({what}){oom(r['stderr'])}"
    return None, None


def oom(stderr):
    m = re.search(r"memory allocation of \d+ bytes failed", stderr)
    if m:
        return f": out of memory ({m.group(0)})"
    m = re.search(r"has overflowed its stack", stderr)
    if m:
        return ": stack overflow"
    return ""


def signal_name(n):
    try:
        return signal.Signals(n).name
    except ValueError:
        return "?"


def first_line(text):
    return (text or "").strip().splitlines()[0][:160] if (text or "").strip() else ""


def main(argv):
    if argv[:1] == ["--inside"]:
        return inside(argv[1])
    ap = argparse.ArgumentParser(description="Grade a class's submissions (issue 25).")
    ap.add_argument("config")
    ap.add_argument("submissions")
    ap.add_argument("out")
    ap.add_argument("--jobs", type=int, default=2, help="submissions graded at once (default 2)")
    ap.add_argument("--keep", action="store_true", help="keep the sandboxes' folders (for debugging)")
    a = ap.parse_args(argv)
    import task
    try:
        config = load_config(a.config, task.load_table())
        if not Path(a.submissions).is_dir():
            raise ConfigError(f"{a.submissions}: no such folder (expected a folder of submissions: "
                              "a repository folder, a .tar.gz/.tgz or a .patch/.diff per student)")
    except (ConfigError, task.TaskError) as e:
        print(f"grade: {e}", file=sys.stderr)
        return 2
    if os.geteuid() != 0:
        print("grade: the sandbox needs root (unshare, mounts, chroot): run it as root", file=sys.stderr)
        return 2
    return Grader(config, a.submissions, a.out, a.jobs, a.keep).run()


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
