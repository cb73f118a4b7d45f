#!/usr/bin/python3
"""Runs a command and checks both its exit code and its standard output.

    expect_exit_and_output.py --exit-code N [--stdout-regex REGEX ...] -- COMMAND [ARG ...]

ctest's WILL_FAIL passes on any non-zero exit, a crash included, and PASS_REGULAR_EXPRESSION ignores the exit
code; a test that must fail in one particular way (or succeed and print one particular thing) needs both.
Exit 0 when COMMAND exited with exactly N (a signal never matches) and every REGEX (Python re, MULTILINE:
^ and $ match at each line) is found in its standard output; 1 otherwise, saying what differed. The command's
standard output and error are passed through.
"""
import argparse
import re
import subprocess
import sys


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--exit-code", type=int, required=True, help="the exit code COMMAND must end with")
    parser.add_argument("--stdout-regex", action="append", default=[], help="must be found in stdout (repeatable)")
    parser.add_argument("command", nargs=argparse.REMAINDER, help="-- COMMAND [ARG ...]")
    args = parser.parse_args()
    command = args.command[1:] if args.command[:1] == ["--"] else args.command
    if not command:
        parser.error("no COMMAND after --")
    done = subprocess.run(command, stdout=subprocess.PIPE, text=True, errors="replace")
    sys.stdout.write(done.stdout)
    problems = []
    if done.returncode < 0:
        problems.append(f"killed by signal {-done.returncode}, expected exit code {args.exit_code}")
    elif done.returncode != args.exit_code:
        problems.append(f"exit code {done.returncode}, expected {args.exit_code}")
    for pattern in args.stdout_regex:
        if not re.search(pattern, done.stdout, re.MULTILINE):
            problems.append(f"stdout has no match for {pattern!r}")
    for problem in problems:
        print(f"expect_exit_and_output: FAIL: {problem}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
