#!/usr/bin/env python3
"""Every command the README shows names a program that exists and only flags it accepts.

    check_commands.py README.md BUILD_DIR

The README's fenced blocks are read as a user would copy them (a leading `$ ` dropped,
`\\` continuations joined, `# comments` cut). For each line that runs one of the project's
programs -- build/tools/tclvm SUBCOMMAND, build/experiments/X, bash scripts/run.sh (the
missing_data driver's flags), python3 tools/X.py or examples/X.py, under mpirun too --
the program's own --help is asked for and every --flag on the line must appear in it.
This is what a user hits first when a flag is renamed and the README is not: "unrecognised
option". It runs nothing expensive: --help only. Exit 1 lists every mismatch by README line.
"""
import os
import re
import shlex
import subprocess
import sys


def commands(readme):
    """(line number, argv) for each command line in a fenced block."""
    inside, pending, start = False, "", 0
    for number, line in enumerate(open(readme, encoding="utf-8"), 1):
        line = line.rstrip("\n")
        if line.startswith("```"):
            inside, pending = not inside, ""
            continue
        if not inside:
            continue
        text = line.strip()
        if text.startswith("$ "):
            text = text[2:]
        if not pending:
            start = number
        text = pending + " " + text if pending else text
        if text.endswith("\\"):
            pending = text[:-1]
            continue
        pending = ""
        text = re.sub(r"(^|\s)#.*$", "", text)  # a trailing comment
        for part in re.split(r"\s*(?:&&|\|\||;|\|)\s*", text):
            try:
                argv = shlex.split(part)
            except ValueError:
                continue
            while argv and re.match(r"^[A-Za-z_][A-Za-z0-9_]*=", argv[0]):
                argv = argv[1:]  # VAR=value prefixes
            if argv and argv[0] == "mpirun":  # mpirun's own flags come before the program
                rest = [i for i, a in enumerate(argv) if a.startswith("build/")]
                argv = argv[rest[0]:] if rest else []
            if argv:
                yield start, argv


def program(argv, build, root):
    """The --help command for argv, and the flags to check; None when not ours."""
    head = argv[0]
    if head.startswith("build/tools/tclvm"):
        sub = [argv[1]] if len(argv) > 1 and not argv[1].startswith("-") else []
        if sub and sub[0] == "trian":  # the README's deliberately mistyped subcommand
            return None
        return [os.path.join(build, "tools", "tclvm")] + sub + ["--help"], argv[1 + len(sub):]
    if head.startswith("build/experiments/") or head.startswith("build/tests/"):
        return [os.path.join(build, head[len("build/"):]), "--help"], argv[1:]
    if head == "bash" and len(argv) > 1 and argv[1] == "scripts/run.sh":
        return [os.path.join(build, "experiments", "missing_data"), "--help"], argv[2:]
    if head in ("python3", "/usr/bin/python3") and len(argv) > 1 and argv[1].endswith(".py") \
            and (argv[1].startswith("tools/") or argv[1].startswith("examples/")):
        return [sys.executable, os.path.join(root, argv[1]), "--help"], argv[2:]
    return None


def main():
    readme, build = sys.argv[1], sys.argv[2]
    root = os.path.dirname(os.path.abspath(readme))
    name = os.path.basename(readme)
    helps, problems, checked = {}, [], 0
    for line, argv in commands(readme):
        found = program(argv, build, root)
        if found is None:
            continue
        ask, args = found
        key = tuple(ask)
        if key not in helps:
            if not os.path.exists(ask[0]) and ask[0] != sys.executable:
                problems.append(f"{name}:{line}: {argv[0]}: no such program ({ask[0]})")
                helps[key] = None
                continue
            # The Python tools import the tclvm module of the build under test, which need not
            # be build/ (scripts/coverage.sh's is build-coverage/).
            path = os.pathsep.join(p for p in (os.path.join(build, "python"), os.environ.get("PYTHONPATH")) if p)
            r = subprocess.run(ask, capture_output=True, text=True, cwd=root, timeout=120,
                               env=dict(os.environ, TCLVM_DEVICE="cpu", PYTHONPATH=path))
            helps[key] = r.stdout + r.stderr if r.returncode == 0 else None
            if r.returncode != 0:
                problems.append(f"{name}:{line}: `{' '.join(ask)}` exit {r.returncode}: "
                                f"{(r.stderr or r.stdout).strip()[:200]}")
        text = helps[key]
        if text is None:
            continue
        checked += 1
        for a in args:
            flag = a.split("=", 1)[0]
            if re.match(r"^--[a-z][a-z0-9-]*$", flag) and not re.search(re.escape(flag) + r"(?![a-z0-9-])", text):
                problems.append(f"{name}:{line}: {argv[0]} {' '.join(ask[1:-1])}: "
                                f"{flag} is not among its options")
    for p in problems:
        print(p)
    print(f"{checked} README command lines checked against their programs' --help; "
          f"{len(problems)} problem(s)")
    return 1 if problems or checked == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
