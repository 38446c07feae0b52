#!/usr/bin/env python3
"""Fails when a ctest entry has no label, or when a Catch2 entry's arguments select no test case.

Usage: check_ctest_entries.py CTEST BUILD_DIR

A Catch2 binary is recognised by `--libidentify`. Each of its entries is asked, with the entry's
own arguments, to list the test cases it would run (`--list-test-names-only`); none is an error.
"""
import json
import re
import subprocess
import sys


def is_catch_binary(exe, cache):
    if exe not in cache:
        try:
            out = subprocess.run([exe, "--libidentify"], capture_output=True, text=True,
                                 timeout=60).stdout
        except (OSError, subprocess.TimeoutExpired):
            out = ""
        cache[exe] = re.search(r"^framework:\s+Catch Test", out, re.MULTILINE) is not None
    return cache[exe]


def main():
    ctest, build_dir = sys.argv[1], sys.argv[2]
    listing = subprocess.run([ctest, "--test-dir", build_dir, "--show-only=json-v1"],
                             capture_output=True, text=True, check=True).stdout
    tests = json.loads(listing)["tests"]
    problems, catch_entries, cache = [], 0, {}
    for test in tests:
        name = test["name"]
        properties = {p["name"]: p["value"] for p in test.get("properties", [])}
        if not properties.get("LABELS"):
            problems.append(f"{name}: no LABELS")
        command = test.get("command") or []
        if not command or not is_catch_binary(command[0], cache):
            continue
        catch_entries += 1
        args = [a for a in command[1:] if a not in ("--warn", "NoTests")]
        listed = subprocess.run([command[0], *args, "--list-test-names-only"],
                                capture_output=True, text=True, timeout=60,
                                cwd=properties.get("WORKING_DIRECTORY") or build_dir).stdout
        names = [line for line in listed.splitlines() if line.strip()]
        if not names:
            problems.append(f"{name}: its arguments {command[1:]} select no test case")
        if "--warn" not in command or "NoTests" not in command:
            problems.append(f"{name}: not registered with --warn NoTests (use mra_catch_tests)")
    for line in problems:
        print(line)
    print(f"{len(tests)} ctest entries, {catch_entries} of them Catch2 test cases; "
          f"{len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
