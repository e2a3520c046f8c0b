"""Runs every command block of docs/*.md marked as runnable, so that the commands the manual
shows keep working (ctest: docs.runnable_commands).

A block is runnable when the line before its opening fence is the HTML comment
<!-- runnable --> (invisible in the rendered page). Each block runs as one bash script with
`set -euo pipefail`, in a scratch copy of the repository's layout: data/, calibration/,
docs/, tests/ and scripts/ are links to the source tree's, build/ to the build tree, and
../shared to the reference data beside the source tree, so that a command's relative paths
resolve as they do for a user in the repository's folder, while its --out folders land in
the scratch folder. `dissel` and `build/bin/dissel` are the program of this build.

Usage: run_doc_commands.py SOURCE_DIR BUILD_DIR. Exit 0 when every block exits 0; otherwise
each failing block is named (file and line) with its output, and the exit code is 1. Fewer
runnable blocks than MIN_BLOCKS is a failure too, so that the check cannot pass on nothing.
"""
import os
import pathlib
import re
import subprocess
import sys
import tempfile
import time

MIN_BLOCKS = 8
MARK = "<!-- runnable -->"


def runnable_blocks(docs):
    for path in sorted(docs.glob("*.md")):
        lines = path.read_text().splitlines()
        i = 0
        while i < len(lines):
            if lines[i].strip() == MARK:
                fence = i + 1
                if fence >= len(lines) or not re.match(r"^```(sh|bash)\s*$", lines[fence]):
                    yield path, i + 1, None, "the runnable mark is not followed by a ```sh fence"
                    i += 1
                    continue
                end = fence + 1
                while end < len(lines) and not lines[end].startswith("```"):
                    end += 1
                if end == len(lines):
                    yield path, fence + 1, None, "the block has no closing fence"
                    break
                yield path, fence + 1, "\n".join(lines[fence + 1:end]), None
                i = end
            i += 1


def main():
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    source = pathlib.Path(sys.argv[1]).resolve()
    build = pathlib.Path(sys.argv[2]).resolve()
    program = build / "bin" / "dissel"
    if not program.is_file():
        print(f"{program}: no dissel program in the build tree", file=sys.stderr)
        return 2
    failures, count = [], 0
    with tempfile.TemporaryDirectory(prefix="dissel-docs-") as scratch:
        root = pathlib.Path(scratch)
        repo = root / "repo"
        repo.mkdir()
        for name in ("data", "calibration", "docs", "tests", "scripts"):
            (repo / name).symlink_to(source / name)
        (repo / "build").symlink_to(build)
        shared = source.parent / "shared"
        if shared.exists():
            (root / "shared").symlink_to(shared)
        env = dict(os.environ)
        env["PATH"] = f"{build / 'bin'}{os.pathsep}{env.get('PATH', '')}"
        for path, line, script, problem in runnable_blocks(source / "docs"):
            where = f"{path.relative_to(source)}:{line}"
            if problem:
                failures.append(f"{where}: {problem}")
                continue
            count += 1
            start = time.monotonic()
            run = subprocess.run(["bash", "-c", "set -euo pipefail\n" + script], cwd=repo, env=env,
                                 capture_output=True, text=True, timeout=600)
            seconds = time.monotonic() - start
            print(f"{where}: exit {run.returncode} in {seconds:.1f} s")
            if run.returncode != 0:
                failures.append(f"{where}: exit {run.returncode}\n--- block ---\n{script}\n--- stderr ---\n"
                                f"{run.stderr[-4000:]}")
    if count < MIN_BLOCKS:
        failures.append(f"docs/: {count} runnable blocks, expected at least {MIN_BLOCKS}")
    for f in failures:
        print(f, file=sys.stderr)
    print(f"{count} runnable blocks, {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
