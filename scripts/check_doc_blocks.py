#!/usr/bin/env python3
"""check_doc_blocks.py - every code block of the documentation runs as a user copies it.

The blocks of README.md, docs/*.md and examples/*/README.md, by the fence's language and
the marker line `<!-- doc-block: KIND -->` right above the fence (docs/README.md,
"Code blocks"):

  ``` / ```sh / ```bash   shell: run by bash -e -o pipefail
  ```python               run by the virtual environment's python
  ```cpp                  a fragment: compiled (-fsyntax-only) against include/, its
                          #include lines at file scope and the rest inside a function
  ```cmake                a fragment of a consumer's CMakeLists.txt: every line is one of
                          examples/cpp/CMakeLists.txt (the linked target's name aside),
                          which install.example builds
  ```toml                 parsed (tomllib)
  ```math                 an equation, not code
  <!-- test_readme: -->   a transcript of `$ jibsim` commands, run by tests/test_readme.cpp
  output                  what the block above prints: when that block runs, each
                          line of this one is a line of its stdout (trailing spaces aside);
                          a `…` stands for one field that differs between runs (a run of
                          characters without spaces, such as a wall time)
  text / synopsis         a diagram, a synopsis with placeholders: not code
  not run: REASON         a command that cannot run in a test (root, Slurm, other hosts,
                          the build of the repository itself); REASON says why and what
                          covers it

Each block runs in a clean directory of its own, as after `bash scripts/setup.sh` and
`. .venv/bin/activate` at the repository's root: the directory holds links to the
repository's scenarios/, examples/, scripts/, bench/ and to the build directory as build/,
and a .venv whose python imports the built module and whose bin/ holds jibsim. Prints one
line a block, exits 1 if any block fails. A block that runs must leave in its directory
only what the repository's .gitignore covers (as a user's checkout would).

    python3 scripts/check_doc_blocks.py REPOSITORY BUILD_DIR WORK_DIR [FILE...]
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib
from pathlib import Path

MARKER = re.compile(r"^<!-- (doc-block|test_readme):\s*(.*?)\s*-->$")
NOT_CODE = {"text", "synopsis"}
SHELL = {"", "sh", "bash"}
LINKED = ["scenarios", "examples", "scripts", "bench"]
TIMEOUT = 600  # seconds a block


class Block:
    def __init__(self, path, line, lang, marker, text):
        self.path, self.line, self.lang, self.marker, self.text = path, line, lang, marker, text

    def where(self):
        return f"{self.path}:{self.line}"


def blocks_of(path, text):
    """The fenced blocks of one Markdown file, each with the marker above it (or None)."""
    out = []
    lines = text.split("\n")
    i = 0
    while i < len(lines):
        if lines[i].startswith("```"):
            lang = lines[i][3:].strip()
            m = MARKER.match(lines[i - 1]) if i > 0 else None
            marker = None if m is None else ("test_readme" if m.group(1) == "test_readme" else m.group(2))
            j = i + 1
            while j < len(lines) and not lines[j].startswith("```"):
                j += 1
            if j == len(lines):
                raise SystemExit(f"{path}:{i + 1}: a code block without its closing fence")
            out.append(Block(path, i + 1, lang, marker, "\n".join(lines[i + 1:j]) + "\n"))
            i = j
        i += 1
    return out


def documents(repo):
    names = ["README.md"] + sorted(f"docs/{p.name}" for p in (repo / "docs").glob("*.md"))
    names += sorted(str(p.relative_to(repo)) for p in (repo / "examples").glob("*/README.md"))
    return names


def kind(b):
    """What is done with a block: run-shell, run-python, compile-cpp, ... or a reason not to."""
    if b.marker == "test_readme":
        return "transcript"
    if b.marker is not None:
        if b.marker == "output":
            return "output"
        if b.marker in NOT_CODE:
            return "not-code"
        if b.marker.startswith("not run:") and len(b.marker) > len("not run:") + 3:
            return "not-run"
        raise ValueError(f"unknown marker <!-- doc-block: {b.marker} -->")
    if b.lang in SHELL:
        return "shell"
    if b.lang in ("python", "cpp", "cmake", "toml"):
        return b.lang
    if b.lang == "math":
        return "not-code"
    raise ValueError(f"a ```{b.lang} block: no rule for its language (mark it)")


def clean_directory(repo, build, parent):
    """A fresh directory as a user's checkout after set-up and activating .venv."""
    d = Path(tempfile.mkdtemp(prefix="block_", dir=parent))
    for name in LINKED:
        (d / name).symlink_to(repo / name)
    (d / "build").symlink_to(build)
    return d


def make_venv(parent, build):
    venv = parent / "venv"
    if not (venv / "bin" / "python").exists():
        subprocess.run(["/usr/bin/python3", "-m", "venv", "--system-site-packages", "--without-pip",
                        str(venv)], check=True)
        site = subprocess.run([str(venv / "bin" / "python"), "-c",
                               "import sysconfig; print(sysconfig.get_paths()['platlib'])"],
                              check=True, capture_output=True, text=True).stdout.strip()
        Path(site, "jibsim-build.pth").write_text(f"{build / 'python'}\n")
        (venv / "bin" / "jibsim").symlink_to(build / "jibsim")
    return venv


def run(cmd, cwd, env):
    """(None, stdout) when the command succeeds, else (what went wrong, stdout)."""
    try:
        r = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=TIMEOUT)
    except subprocess.TimeoutExpired:
        return f"timed out after {TIMEOUT} s", ""
    if r.returncode != 0:
        return f"exit {r.returncode}\n--- stdout\n{r.stdout[-3000:]}\n--- stderr\n{r.stderr[-3000:]}", r.stdout
    return None, r.stdout


WILDCARD = "\u2026"  # `…` in an output block: one field that differs between runs


def quoted_line(line):
    """A quoted line as a pattern: verbatim, each `…` one run of characters without spaces."""
    return re.compile("\\S+".join(re.escape(part) for part in line.split(WILDCARD)))


def missing_lines(expected, stdout):
    """The lines of an output block that the block above did not print."""
    printed = [line.rstrip() for line in stdout.splitlines()]
    lost = []
    for line in (q.rstrip() for q in expected.splitlines() if q.strip()):
        pattern = quoted_line(line)
        if not any(pattern.fullmatch(p) for p in printed):
            lost.append(line)
    return lost


def cpp_unit(text):
    """The fragment as a translation unit: includes at file scope, the rest in a function."""
    head = [line for line in text.splitlines() if line.startswith("#include")]
    body = [line for line in text.splitlines() if not line.startswith("#include")]
    return "\n".join(head + ["#include <algorithm>", "#include <memory>", "#include <vector>",
                             "void block() {"] + body + ["}", ""])


def not_ignored(repo, d, own):
    """What a block wrote into its directory that the repository's .gitignore lets in."""
    if not (repo / ".git").exists():
        return []  # not a git checkout: nothing to check against
    names = [p.name + ("/" if p.is_dir() else "") for p in sorted(d.iterdir()) if p.name not in own]
    out = []
    for name in names:
        r = subprocess.run(["git", "-C", str(repo), "check-ignore", "--no-index", "-q", "--", name])
        if r.returncode != 0:
            out.append(name)
    return out


def cmake_line(line):
    """A line of CMake with its spacing and the name of the target it links normalised."""
    return re.sub(r"^target_link_libraries\(\S+", "target_link_libraries(TARGET", " ".join(line.split()))


def check(b, repo, build, work, venv, above):
    """(None when the block passes, else what went wrong; its stdout when it ran)."""
    k = kind(b)
    if k == "output":
        if above is None:
            return None, None  # the block above is not run here: its own marker says why
        lost = missing_lines(b.text, above)
        return (None if not lost else "not printed by the block above: " + " | ".join(lost)), None
    if k in ("transcript", "not-code", "not-run"):
        return None, None
    d = clean_directory(repo, build, work)
    env = dict(os.environ, VIRTUAL_ENV=str(venv), PATH=f"{venv / 'bin'}:{os.environ['PATH']}")
    env.pop("PYTHONPATH", None)
    # the directory's .venv is the test's one (as `. .venv/bin/activate` leaves it)
    (d / ".venv").symlink_to(venv)
    if k in ("shell", "python"):
        script = d / ("block.sh" if k == "shell" else "block.py")
        script.write_text(b.text)
        interpreter = ["bash", "-e", "-o", "pipefail"] if k == "shell" else [str(venv / "bin" / "python")]
        why, stdout = run(interpreter + [script.name], d, env)
        if why is None:
            tracked = not_ignored(repo, d, {script.name, ".venv", "build", *LINKED})
            if tracked:
                why = "writes what .gitignore does not cover: " + ", ".join(tracked)
        return why, stdout
    if k == "cpp":
        (d / "block.cpp").write_text(cpp_unit(b.text))
        cxx = os.environ.get("CXX", "g++")
        return run([cxx, "-std=c++20", "-fsyntax-only", "-Wall", "-Wno-unused-variable",
                    "-I", str(repo / "include"), "-I", "/usr/include/eigen3", "block.cpp"], d, env)[0], None
    if k == "cmake":
        consumer = (repo / "examples" / "cpp" / "CMakeLists.txt").read_text()
        have = {cmake_line(line) for line in consumer.splitlines()}
        missing = [line for line in b.text.splitlines() if line.strip() and cmake_line(line) not in have]
        return (None if not missing else "not in examples/cpp/CMakeLists.txt: " + "; ".join(missing)), None
    if k == "toml":
        try:
            tomllib.loads(b.text)
        except tomllib.TOMLDecodeError as e:
            return f"not TOML: {e}", None
        return None, None
    raise AssertionError(k)


def main(argv):
    if len(argv) < 4:
        print(__doc__, file=sys.stderr)
        return 2
    repo, build, work = (Path(a).resolve() for a in argv[1:4])
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    venv = make_venv(work, build)
    failed = 0
    for name in argv[4:] or documents(repo):
        above = None  # the stdout of the block above, when it ran
        for b in blocks_of(name, (repo / name).read_text()):
            start = time.monotonic()
            try:
                why, above = check(b, repo, build, work, venv, above)
                what = kind(b)
            except ValueError as e:
                why, what, above = str(e), "?", None
            if why is None:
                print(f"ok:   {b.where()} ({what}, {time.monotonic() - start:.1f} s)", flush=True)
            else:
                failed += 1
                print(f"FAIL: {b.where()} ({what}, {time.monotonic() - start:.1f} s): {why}", flush=True)
    print(f"{failed} of the blocks failed" if failed else "every block passes")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
