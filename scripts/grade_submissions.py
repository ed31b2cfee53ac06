"""Reading a class's submissions, for the grader (scripts/grade.py): what each student handed in.

A submission is a folder's entry: a directory (the student's repository), a `.tar.gz`/`.tgz`
(the repository packed) or a `.patch`/`.diff` against the class edition; student_id() gives its
id and kind. read_repository, read_tarball and read_patch return {task file: bytes} of the graded
task files only, and append to `notes` what was refused or ignored (notable, limit_notes): a
repository is read through regular files only, never a symbolic link; a tarball member by member,
never unpacked (safe_member_name, a byte cap and a member cap); a patch is applied with git to the
class edition's task files in a scratch folder, file by file, its hunks on any other file ignored.
"""

import gzip
import os
import re
import shutil
import subprocess
import tarfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

MAX_TASK_FILE = 1 << 20          # a task file above 1 MiB is refused
MAX_TAR_BYTES = 512 << 20        # a tarball is read up to this many unpacked bytes
MAX_TAR_MEMBERS = 200_000
KINDS = {".tar.gz": "tarball", ".tgz": "tarball", ".patch": "patch", ".diff": "patch"}


# ---- reading a submission --------------------------------------------------------------------

def student_id(entry):
    name = entry.name
    for ext in KINDS:
        if name.endswith(ext):
            return name[:-len(ext)], KINDS[ext]
    if entry.is_dir() and not entry.is_symlink():
        return name, "repository"
    return None, None


NOTABLE = re.compile(r"^(build\.rs|Cargo\.toml|Cargo\.lock|\.cargo/.*|tests/.*|rust-toolchain.*|"
                     r"\.config/.*|src/.*|examples/.*|benches/.*|snapshots/.*)$")


def notable(rel, instructor, files):
    """Why `rel`, a path of the submission that is not a graded task file, is worth a note
    (None: it is not). `content` is read lazily through `files`."""
    if not NOTABLE.match(rel) or rel.startswith("snapshots/"):
        return None
    mine = ROOT / rel
    if rel == "build.rs" or rel.startswith(".cargo/") or rel.startswith("rust-toolchain"):
        return f"ignored: {rel} (only task files are graded)"
    if not mine.is_file():
        return f"ignored: {rel}, a file of its own (only task files are graded)"
    try:
        same = files(rel) == mine.read_bytes()
    except OSError:
        same = True
    if same:
        return None
    return f"ignored: {rel} changed (only task files are graded)"


def safe_member_name(name):
    """The normalised relative path of a tar member, or None if it points outside the repository."""
    if name.startswith("/") or "\\" in name:
        return None
    parts = [p for p in name.split("/") if p not in ("", ".")]
    if not parts or ".." in parts:
        return None
    return "/".join(parts)


def read_repository(folder, wanted, notes):
    """{task file: text} from a student's repository folder (regular files only, never through a
    symbolic link)."""
    got = {}
    folder = Path(folder)
    for rel in wanted:
        path, ok = folder, True
        for part in rel.split("/"):
            path = path / part
            try:
                st = os.lstat(path)
            except OSError:
                ok = False
                break
            if os.path.islink(path):
                notes.append(f"refused: {rel} (a symbolic link)")
                ok = False
                break
        if not ok:
            continue
        if not path.is_file():
            notes.append(f"refused: {rel} (not a regular file)")
            continue
        if st.st_size > MAX_TASK_FILE:
            notes.append(f"refused: {rel} ({st.st_size} bytes: task files above {MAX_TASK_FILE} are not read)")
            continue
        got[rel] = path.read_bytes()
    # What else the student changed that matters, for the report.
    extra = []
    for p in sorted(folder.rglob("*")):
        rel = p.relative_to(folder).as_posix()
        if rel in wanted or rel.startswith((".git/", "target/", ".tools/", "book/", ".tasks/")):
            continue
        if p.is_symlink() or not p.is_file():
            continue
        try:
            if p.stat().st_size > MAX_TASK_FILE:
                continue
        except OSError:
            continue
        note = notable(rel, None, lambda r: (folder / r).read_bytes())
        if note:
            extra.append(note)
    notes.extend(limit_notes(extra))
    return got


def limit_notes(extra, keep=12):
    return extra[:keep] + ([f"ignored: {len(extra) - keep} more changed files"] if len(extra) > keep else [])


class Counted:
    """A file object that refuses to give more than `limit` bytes (a tarball bomb stops here)."""

    def __init__(self, f, limit):
        self.f, self.limit, self.count = f, limit, 0

    def read(self, n=-1):
        data = self.f.read(n)
        self.count += len(data)
        if self.count > self.limit:
            raise ValueError(f"the tarball unpacks to more than {self.limit >> 20} MiB")
        return data


def read_tarball(path, wanted, notes):
    """{task file: text} from a packed repository, read member by member (nothing unpacked)."""
    got, extra, members = {}, [], []
    try:
        with gzip.open(path, "rb") as raw:
            counted = Counted(raw, MAX_TAR_BYTES)
            with tarfile.open(fileobj=counted, mode="r|") as tar:
                for i, m in enumerate(tar):
                    if i >= MAX_TAR_MEMBERS:
                        notes.append(f"refused: members after the first {MAX_TAR_MEMBERS}")
                        break
                    if m.isdir() and m.name.strip("/") in ("", "."):
                        continue            # `tar -C repo .` packs the folder itself as "."
                    rel = safe_member_name(m.name)
                    if rel is None:
                        notes.append(f"refused: {m.name} (a path outside the repository)")
                        continue
                    if not m.isreg():
                        if m.issym() or m.islnk():
                            notes.append(f"refused: {rel} (a link, to {m.linkname})")
                        elif m.ischr() or m.isblk() or m.isfifo():
                            notes.append(f"refused: {rel} (a device or pipe)")
                        continue
                    members.append(rel)
                    data = None
                    if m.size <= MAX_TASK_FILE:
                        f = tar.extractfile(m)
                        data = f.read(MAX_TASK_FILE + 1) if f else None
                    elif any(rel.endswith("/" + w) or rel == w for w in wanted):
                        notes.append(f"refused: {rel} ({m.size} bytes: task files above {MAX_TASK_FILE} are not read)")
                    if data is not None:
                        got[rel] = data
    except (OSError, EOFError, tarfile.TarError, ValueError, zlib_error()) as e:
        notes.append(f"the tarball could not be read to its end: {e}; what came before is used")
    # The repository may be packed in a folder of its own: find where Cargo.toml is.
    prefix = ""
    tops = sorted((r for r in got if r == "Cargo.toml" or r.endswith("/Cargo.toml")), key=lambda r: r.count("/"))
    if tops:
        prefix = tops[0][:-len("Cargo.toml")]
    elif members and all(r.split("/")[0] == members[0].split("/")[0] for r in members) and "/" in members[0]:
        prefix = members[0].split("/")[0] + "/"
    result = {}
    for rel, data in got.items():
        if not rel.startswith(prefix):
            continue
        inner = rel[len(prefix):]
        if inner in wanted:
            result[inner] = data
        elif not inner.startswith((".git/", "target/", ".tools/", "book/", ".tasks/")):
            note = notable(inner, None, lambda r, d=data: d)
            if note:
                extra.append(note)
    notes.extend(limit_notes(sorted(extra)))
    return result


def zlib_error():
    import zlib
    return zlib.error


PATCH_FILE = re.compile(r"^(?:diff --git a/(\S+) b/(\S+)|\+\+\+ (?:b/)?(\S+)|--- (?:a/)?(\S+))", re.M)


def read_patch(path, wanted, edition, notes, scratch):
    """{task file: text}: the class edition's task files with the patch's hunks on them applied."""
    try:
        text = Path(path).read_bytes()
    except OSError as e:
        notes.append(f"the patch cannot be read: {e}")
        return {}
    if len(text) > 16 * MAX_TASK_FILE:
        notes.append(f"refused: the patch has {len(text)} bytes")
        return {}
    named = set()
    for m in PATCH_FILE.finditer(text.decode("utf-8", "replace")):
        for g in m.groups():
            if g and g != "/dev/null":
                named.add(g)
    others = sorted(n for n in named if n not in wanted)
    notes.extend(limit_notes([f"ignored: the patch's hunks on {n} (only task files are graded)" for n in others]))
    got = {}
    for rel in wanted:
        if rel not in named:
            got[rel] = edition[rel]     # untouched: the edition's file, its graded bodies blank
            continue
        work = scratch / "patch"
        shutil.rmtree(work, ignore_errors=True)
        (work / rel).parent.mkdir(parents=True)
        (work / rel).write_bytes(edition[rel])
        r = subprocess.run(["git", "apply", "--include", rel, "--whitespace=nowarn", str(path)],
                           cwd=work, capture_output=True, text=True, timeout=60,
                           env={"PATH": os.environ.get("PATH", "/usr/bin:/bin"), "HOME": str(work),
                                "GIT_CONFIG_NOSYSTEM": "1", "GIT_CEILING_DIRECTORIES": str(work.parent),
                                # never the instructor's repository around the scratch folder
                                "GIT_DIR": str(work / "no-repository")})
        target = work / rel
        if r.returncode == 0 and target.is_file() and target.read_bytes() == edition[rel] and r.stderr.strip():
            r.returncode = 1        # git skipped the file: say why
        if r.returncode != 0:
            notes.append(f"the patch does not apply to {rel} of the class edition: "
                         f"{(r.stderr.strip().splitlines() or ['?'])[0]}")
            got[rel] = None
        elif target.is_file() and not target.is_symlink():
            got[rel] = target.read_bytes()
        shutil.rmtree(work, ignore_errors=True)
    return got

