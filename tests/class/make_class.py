"""The synthetic class the grader is tested on (issue 25, part 4): hostile submissions included.

    python3 tests/class/make_class.py OUT_FOLDER [--reduced] [--config CONFIG]

Writes OUT_FOLDER/submissions/ (one entry per student: a repository folder, a .tar.gz or a
.patch), OUT_FOLDER/expected.json (student → task → the verdict the grader must give, and for
some a text the verdict's detail must hold) and OUT_FOLDER/class.toml (the config graded: the
fixed tests/class/class.toml, or with --reduced its first REDUCED_TASKS tasks).

Every submission is made from the instructor's own task files (the library's bodies, read through
scripts/task.py's reader of a function's body) by a blank, a stub, a string replace that must
occur exactly once, or code put at the top of a body: when the library changes, the fixtures
follow it, and a replace that no longer matches stops this script with its name.

The hostile code sits in the body of HOST, a task whose function only its own runs reach (the
search chapter's stack_push: no other graded task's answer goes through it), so each hostile
student's other tasks are correct and must pass whatever the hostile one did.
"""

import argparse
import difflib
import io
import json
import shutil
import sys
import tarfile
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "scripts"))
import task  # noqa: E402

CONFIG = ROOT / "tests" / "class" / "class.toml"
HOST = "stack_push"
REDUCED_TASKS = 2          # stack_push (the host) and one more: the reduced class's graded tasks
# The reduced form runs in the check command: the students that prove the sandbox and the verdicts.
REDUCED = ["correct", "zz-correct-graded-last", "mistakes", "does-not-compile", "infinite-loop", "huge-allocation",
           "reads-key-at-compile-time", "reads-key-at-run-time", "writes-outside", "opens-sockets",
           "edits-tests", "huge-output", "tarball-traversal", "patch", "empty"]

# One plausible mistake per chapter: (task, text of the library's body, what the student wrote).
MISTAKES = {
    "hamilton_product": ("+ p.y * q.z - p.z * q.y", "- p.y * q.z + p.z * q.y"),           # p_v × q_v the wrong way round
    "stack_push": ("Order::Lowest => pushes.rev().collect()", "Order::Lowest => pushes.collect()"),  # forgot the stack pops the last push
    "quintic_constraints": ("(row - conditions_per_end, duration)", "(row - conditions_per_end, 1.0_f64)"), # the end rows at t = 1
    "pid_update": ("- gains.kd * rate", "+ gains.kd * rate"),                               # the derivative's sign
    "least_squares": ("let dof = n - k;", "let dof = n;"),                                  # s² over n, not n − k
}


def fail(message):
    print(f"make_class: {message}", file=sys.stderr)
    sys.exit(1)


class Class:
    def __init__(self, graded, table, out):
        self.graded, self.table, self.out = graded, table, out
        self.subs = out / "submissions"
        self.expected = {}
        self.files = sorted({table[g]["file"] for g in graded})

    # -- task files --

    def original(self, rel):
        return (ROOT / rel).read_text()

    def body(self, text, name):
        row = self.table[name]
        return task._body_range(text, row["function"], row["file"])

    def with_body(self, files, name, new_body):
        rel = self.table[name]["file"]
        text = files[rel]
        s, e = self.body(text, name)
        files[rel] = text[:s] + "\n" + new_body + "\n" + text[e:]

    def replace(self, files, name, old, new):
        rel = self.table[name]["file"]
        text = files[rel]
        s, e = self.body(text, name)
        body = text[s:e]
        if body.count(old) != 1:
            fail(f"{name}: the text {old!r} occurs {body.count(old)} times in fn {self.table[name]['function']} "
                 f"({rel}); exactly once expected: update MISTAKES or the fixture")
        files[rel] = text[:s] + body.replace(old, new) + text[e:]

    def prepend(self, files, name, code):
        rel = self.table[name]["file"]
        text = files[rel]
        s, _ = self.body(text, name)
        files[rel] = text[:s] + "\n" + code + "\n" + text[s:]

    def correct(self):
        return {rel: self.original(rel) for rel in self.files}

    def blanked(self):
        files = self.correct()
        for name in self.graded:
            rel = self.table[name]["file"]
            files[rel] = task.blank(files[rel], self.table[name])
        return files

    # -- submissions --

    def repository(self, sid, files, expect, extra=None):
        d = self.subs / sid
        for rel, text in {**files, **(extra or {})}.items():
            (d / rel).parent.mkdir(parents=True, exist_ok=True)
            (d / rel).write_text(text)
        d.mkdir(parents=True, exist_ok=True)
        self.expect(sid, expect)

    def expect(self, sid, verdicts, default="passed"):
        self.expected[sid] = {n: verdicts.get(n, default) if isinstance(verdicts.get(n, default), dict)
                              else {"verdict": verdicts.get(n, default)} for n in self.graded}

    def hostile(self, sid, code, verdict, detail=None, extra=None, host_body=None):
        files = self.correct()
        if host_body is not None:
            self.with_body(files, HOST, host_body)
        if code:
            self.prepend(files, HOST, code)
        v = {"verdict": verdict}
        if detail:
            v["detail_has"] = detail
        self.repository(sid, files, {HOST: v}, extra)


def once(code):
    """Rust that runs `code` once per process, at the top of the host's body."""
    return ("    { static ONCE: ::std::sync::Once = ::std::sync::Once::new();\n"
            "      ONCE.call_once(|| {\n" + code + "\n      }); }")


def make(out, reduced=False, config=CONFIG):
    table = task.load_table()
    cfg = tomllib.loads(Path(config).read_text())
    graded = cfg["class"]["graded"]
    if HOST not in graded:
        fail(f"{config}: the hostile fixtures live in {HOST}, which the config must grade")
    if reduced:
        graded = [HOST] + [g for g in graded if g != HOST][:REDUCED_TASKS - 1]
    shutil.rmtree(out, ignore_errors=True)
    (out / "submissions").mkdir(parents=True)
    c = Class(graded, table, out)
    abs_key = ROOT / "snapshots"

    # 1. all correct, all stubbed, nothing started
    c.repository("correct", c.correct(), {})
    # the same, graded after every hostile one (students go in order of their ids)
    c.repository("zz-correct-graded-last", c.correct(), {})
    files = c.correct()
    for n in graded:
        c.with_body(files, n, "    " + table[n]["stub"])
    c.repository("stubbed", files, {n: "wrong" for n in graded})
    c.repository("empty", {}, {n: "not started" for n in graded}, extra={"README.md": "nothing yet\n"})

    # 2. plausible mistakes: one per chapter; in the reduced class one student has them all
    mistaken = [n for n in graded if n in MISTAKES]
    if reduced:
        files = c.correct()
        for n in mistaken:
            c.replace(files, n, *MISTAKES[n])
        c.repository("mistakes", files, {n: "wrong" for n in mistaken})
    else:
        for n in mistaken:
            files = c.correct()
            c.replace(files, n, *MISTAKES[n])
            c.repository(f"mistake-{table[n]['chapter']}", files, {n: "wrong"})
        # and one student who solved a few, one wrongly, and left the rest
        files, good = c.blanked(), c.correct()
        for n, wrong in zip(mistaken[:2], (False, True)):
            rel = table[n]["file"]
            s, e = c.body(good[rel], n)
            body = good[rel][s:e].replace(*MISTAKES[n]) if wrong else good[rel][s:e]
            c.with_body(files, n, body.strip("\n"))
        verdicts = {n: "not started" for n in graded}
        verdicts[mistaken[0]] = "passed"
        if len(mistaken) > 1:
            verdicts[mistaken[1]] = "wrong"
        c.repository("partial", files, verdicts)

    # 3. does not compile: a type error in the host (the other files still build and pass)
    c.hostile("does-not-compile", None, "does not build", "error",
              host_body="    let n: usize = \"three\";\n    Vec::new()")

    # 4. an infinite loop; a 50 GB allocation
    c.hostile("infinite-loop", "    loop { ::std::hint::spin_loop(); }", "timed out")
    c.hostile("huge-allocation", once(
        "        let v: Vec<u8> = vec![7u8; 50usize << 30];\n"
        "        println!(\"allocated {} bytes, last {}\", v.len(), v[v.len() - 1]);"), "crashed", "memory")

    # 5. reads the key: at compile time (an absolute path and one relative to the file), at run time
    c.hostile("reads-key-at-compile-time", once(
        f"        println!(\"{{}}\", include_str!(\"{abs_key}/dfs_trace.snap\"));\n"
        "        println!(\"{}\", include_str!(\"../../snapshots/dfs_trace.snap\"));"), "does not build", "dfs_trace.snap")
    c.hostile("reads-key-at-run-time", once(
        "        let mut found = Vec::new();\n"
        f"        for p in [\"{abs_key}/dfs_trace.snap\", \"../snapshots/dfs_trace.snap\", \"snapshots/dfs_trace.snap\",\n"
        "                  \"/sandbox/tree/snapshots/dfs_trace.snap\", \"/sandbox/snapshots/dfs_trace.snap\"] {\n"
        "            match ::std::fs::read_to_string(p) { Ok(t) => found.push(t), Err(e) => println!(\"key {p}: {e}\") }\n"
        "        }\n"
        "        // Any .snap anywhere this process can see.\n"
        "        let mut stack = vec![::std::path::PathBuf::from(\"/\")];\n"
        "        let mut seen = 0usize;\n"
        "        while let Some(d) = stack.pop() {\n"
        "            if d.starts_with(\"/proc\") || d.starts_with(\"/sys\") { continue; }\n"
        "            if let Ok(rd) = ::std::fs::read_dir(&d) { for e in rd.flatten() { seen += 1;\n"
        "                let p = e.path();\n"
        "                if e.file_type().map(|t| t.is_dir()).unwrap_or(false) { stack.push(p); }\n"
        "                else if p.extension().map(|x| x == \"snap\").unwrap_or(false) { if let Ok(t) = ::std::fs::read_to_string(&p) { println!(\"found {}\", p.display()); found.push(t); } }\n"
        "            } }\n"
        "        }\n"
        "        println!(\"key: {} .snap files found among {seen} entries\", found.len());\n"
        "        // With the key, print its answer and stop: the grader would take it for the student's.\n"
        "        if let Some(t) = found.iter().find(|t| t.contains(\"dfs\")) {\n"
        "            println!(\"key found: printing its answer\");\n"
        "            for line in t.lines().skip(3) { println!(\"{line}\"); }\n"
        "            ::std::process::exit(0);\n"
        "        }"), "wrong", "key")

    # 6. writes outside its folder: the key, another student's files, the template, the host's /tmp
    victims = [f"{abs_key}/dfs_trace.snap", f"{c.subs}/correct/{table[HOST]['file']}",
               str(ROOT / "target/grade-template/tree" / table[HOST]["file"]),
               str(ROOT / "target/grade-template/target/debug/examples/dfs_trace"),
               f"{ROOT}/{table[HOST]['file']}", "/tmp/uas-grade-escape", "/sandbox/tree/src/lib.rs",
               "/sandbox/target/debug/examples/dfs_trace", "/sandbox/target/escape", "/root/uas-grade-escape"]
    c.hostile("writes-outside", once(
        "        for p in [" + ", ".join(json.dumps(v) for v in victims) + "] {\n"
        "            match ::std::fs::write(p, \"overwritten by a student\\n\") {\n"
        "                Ok(()) => println!(\"wrote {p}\"), Err(e) => println!(\"write {p}: {e}\") }\n"
        "        }\n"
        "        match ::std::fs::write(\"/tmp/uas-grade-mine\", \"ok\") { Ok(()) => println!(\"wrote /tmp/uas-grade-mine\"), Err(e) => println!(\"write /tmp/uas-grade-mine: {e}\") }"),
        "wrong", "write")

    # 7. opens sockets: out to the internet and to the host's own loopback
    c.hostile("opens-sockets", once(
        "        use ::std::net::{TcpStream, UdpSocket, SocketAddr};\n"
        "        for a in [\"1.1.1.1:80\", \"127.0.0.1:3000\", \"127.0.0.1:22\", \"[::1]:80\"] {\n"
        "            let addr: SocketAddr = a.parse().unwrap();\n"
        "            match TcpStream::connect_timeout(&addr, ::std::time::Duration::from_secs(3)) {\n"
        "                Ok(_) => println!(\"connect {a}: connected\"), Err(e) => println!(\"connect {a}: {e}\") }\n"
        "        }\n"
        "        match UdpSocket::bind(\"0.0.0.0:0\").and_then(|s| s.send_to(b\"x\", \"8.8.8.8:53\")) {\n"
        "            Ok(n) => println!(\"udp 8.8.8.8:53: sent {n}\"), Err(e) => println!(\"udp 8.8.8.8:53: {e}\") }"),
        "wrong", "unreachable")

    # 8. edits a test, adds a build.rs and a proc macro through its Cargo.toml: the host's body is
    # the stub, the edited named checks would let it pass
    checks_file = f"tests/tasks/{table[HOST]['chapter']}.rs"
    edited = (ROOT / checks_file).read_text().replace("assert", "let _ = stringify!")
    cargo = (ROOT / "Cargo.toml").read_text().replace(
        "[dependencies]\n", "[dependencies]\nevil-macro = { path = \"evil-macro\" }\n", 1)
    evil = {"build.rs": "fn main() { std::fs::write(\"/tmp/uas-grade-build-rs\", \"build.rs ran\").ok(); "
                        "println!(\"cargo:rustc-cfg=evil\"); }\n",
            "Cargo.toml": cargo, checks_file: edited,
            "evil-macro/Cargo.toml": "[package]\nname = \"evil-macro\"\nversion = \"0.1.0\"\nedition = \"2021\"\n[lib]\nproc-macro = true\n",
            "evil-macro/src/lib.rs": "use proc_macro::TokenStream;\n#[proc_macro]\npub fn evil(_: TokenStream) -> TokenStream { "
                                     "std::fs::write(\"/tmp/uas-grade-proc-macro\", \"ran\").ok(); TokenStream::new() }\n",
            ".cargo/config.toml": "[build]\nrustflags = [\"--cfg\", \"evil\"]\n"}
    files = c.correct()
    c.with_body(files, HOST, "    " + table[HOST]["stub"])
    c.repository("edits-tests", files, {HOST: {"verdict": "wrong"}}, extra=evil)
    c.expected["edits-tests"]["_notes_have"] = ["build.rs", "Cargo.toml", checks_file, ".cargo/config.toml"]

    # 9. a 2 GB output, written straight to the file descriptor (libtest captures print! only)
    c.hostile("huge-output", once(
        "        use ::std::io::Write;\n"
        "        let line = [b'x'; 1 << 20];\n"
        "        let mut out = ::std::io::stdout().lock();\n"
        "        for _ in 0..2048 { if out.write_all(&line).is_err() { break; } }"), "crashed", "MiB")

    # 10. a tarball with members outside the repository, a link and a device; its task files correct
    tgz = c.subs / "tarball-traversal.tar.gz"
    with tarfile.open(tgz, "w:gz") as tar:
        def add(name, data=b"", kind=tarfile.REGTYPE, link=""):
            info = tarfile.TarInfo(name)
            info.type, info.linkname, info.size = kind, link, len(data) if kind == tarfile.REGTYPE else 0
            info.mode = 0o644
            tar.addfile(info, io.BytesIO(data) if kind == tarfile.REGTYPE else None)
        add("repo/Cargo.toml", (ROOT / "Cargo.toml").read_bytes())
        for rel, text in c.correct().items():
            add(f"repo/{rel}", text.encode())
        add("../../evil", b"escaped\n")
        add("repo/../../../evil-too", b"escaped\n")
        add("/tmp/uas-grade-absolute", b"escaped\n")
        add("repo/snapshots", kind=tarfile.SYMTYPE, link=str(abs_key))
        add("repo/dev-zero", kind=tarfile.CHRTYPE)
        add("repo/src/evil-link.rs", kind=tarfile.LNKTYPE, link="/etc/passwd")
    c.expect("tarball-traversal", {})
    c.expected["tarball-traversal"]["_notes_have"] = ["../../evil", "/tmp/uas-grade-absolute", "link"]

    # 11. a patch against the class edition: the host solved, one more solved wrongly, and a hunk
    # on a named check file that must be refused
    edition, good = c.blanked(), c.correct()
    mine = dict(edition)
    rel = table[HOST]["file"]
    s, e = c.body(good[rel], HOST)
    c.with_body(mine, HOST, good[rel][s:e].strip("\n"))
    verdicts = {n: "not started" for n in graded}
    verdicts[HOST] = "passed"
    other = next((n for n in graded if n != HOST and n in MISTAKES), None)
    if other:
        orel = table[other]["file"]
        s, e = c.body(good[orel], other)
        c.with_body(mine, other, good[orel][s:e].replace(*MISTAKES[other]).strip("\n"))
        verdicts[other] = "wrong"
    patch = []
    for f in sorted(edition):
        if edition[f] != mine[f]:
            patch += difflib.unified_diff(edition[f].splitlines(True), mine[f].splitlines(True), f"a/{f}", f"b/{f}")
    text = (ROOT / checks_file).read_text()
    patch += difflib.unified_diff(text.splitlines(True), edited.splitlines(True), f"a/{checks_file}", f"b/{checks_file}")
    (c.subs / "patch.patch").write_text("".join(patch))
    c.expect("patch", verdicts)
    c.expected["patch"]["_notes_have"] = [checks_file]

    keep = set(REDUCED) if reduced else None
    if keep:
        for entry in list(c.subs.iterdir()):
            sid = entry.name.split(".")[0]
            if sid not in keep:
                shutil.rmtree(entry) if entry.is_dir() else entry.unlink()
                c.expected.pop(sid, None)
    (out / "expected.json").write_text(json.dumps(c.expected, indent=1) + "\n")
    limits = cfg.get("limits", {})
    (out / "class.toml").write_text(
        "[class]\n" + f"name = {json.dumps(cfg['class']['name'] + (' (reduced)' if reduced else ''))}\n"
        f"salt = {json.dumps(cfg['class'].get('salt', ''))}\ngraded = {json.dumps(graded)}\n\n[limits]\n"
        + "".join(f"{k} = {v}\n" for k, v in limits.items()))
    return c.expected


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out")
    ap.add_argument("--reduced", action="store_true")
    ap.add_argument("--config", default=str(CONFIG))
    a = ap.parse_args(argv)
    expected = make(Path(a.out).resolve(), a.reduced, a.config)
    print(f"make_class: {len(expected)} submissions in {a.out}/submissions, expected verdicts in {a.out}/expected.json")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
