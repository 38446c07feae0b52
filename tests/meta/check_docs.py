#!/usr/bin/env python3
"""Fails when the user-facing text names what is not there, or reads as a lab notebook.

Usage: check_docs.py SOURCE_DIR [--mra MRA] [--load-configs LOAD_CONFIGS]

Checks, over README.md and docs/*.md:
- every repository path quoted (configs/..., scripts/..., tests/..., docs/..., plugins/...,
  core/..., host/...) exists; `{a,b}` is expanded, `*` and `<name>` match at least one file;
- every relative Markdown link points at a file that exists, and its #anchor at a heading;
- every `build/bin/mra COMMAND` (or a code span `mra COMMAND ...`) names a command of the host;
  with --mra, every `--option` it quotes is one that `mra COMMAND --help` lists;
- with --load-configs, every quoted configs/....yaml loads as the host reads it (an experiment
  through the host's experiment reader, any other YAML file parses).
Over README.md, docs/ and configs/ (text files): no line names a work period, a session, a
helper or an engineer, and no Markdown heading carries a date. A page of docs/ is at most 400
lines, docs/benchmarks.md and docs/pr2arm.md at most 600, and the few longer references say why
(LINE_LIMITS).

Each problem is one line naming the file, the line and what is wrong; exit status 1 if any.
"""
import argparse
import glob
import itertools
import os
import re
import subprocess
import sys

PREFIXES = ("configs", "scripts", "tests", "docs", "plugins", "core", "host")
# A path starts at one of the prefixes, not inside another path or a URL.
PATH_RE = re.compile(r"(?<![\w./{}<>-])((?:%s)/[\w./{},<>*+-]*)" % "|".join(PREFIXES))
# Built plugins (`plugins/*.so`) are build products, not source files.
BUILD_PRODUCT_SUFFIXES = (".so",)
LINK_RE = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")
MRA_COMMAND_RE = re.compile(r"build/bin/mra ([a-z][\w-]*)|`mra ([a-z][\w-]*)[^`]*`")
# Words that date a text to the work that produced it rather than describe the project.
WORK_PERIOD_RE = re.compile(
    r"\bsessions?\b|\bhelpers?\b|\bengineers?\b|\bwork periods?\b"
    r"|\b(?:this|last|next|previous|earlier|later|first|second|third|fourth|fifth|sixth|seventh"
    r"|eighth|ninth|tenth) (?:pass|passes|round|rounds|session|sprint)\b"
    r"|\b(?:pass|round) [0-9]+\b|\bbefore this (?:pass|round|change)\b",
    re.IGNORECASE)
DATE_RE = re.compile(r"\b20[0-9]{2}-[0-9]{2}-[0-9]{2}\b")
DEFAULT_LINE_LIMIT = 400
LINE_LIMITS = {
    "docs/benchmarks.md": 600,
    "docs/pr2arm.md": 600,
    # The reference of every experiment key, one table per section: split, it would send a reader
    # across pages for one file's keys.
    "docs/experiment-yaml.md": 500,
}
OPTION_RE = re.compile(r"(?<![\w-])(--[a-z][\w-]*)")
TEXT_SUFFIXES = (".md", ".yaml", ".yml", ".txt", ".py", ".sh")


def expand_braces(text):
    """configs/{a,b}.yaml -> [configs/a.yaml, configs/b.yaml] (no nesting: the docs need none)."""
    parts = re.split(r"(\{[^{}]*\})", text)
    choices = [p[1:-1].split(",") if p.startswith("{") and p.endswith("}") else [p] for p in parts]
    return ["".join(c) for c in itertools.product(*choices)]


def generated_maps(root):
    """The maps the build generates (scripts/make_maps.py), which configs/maps/SHA256SUMS lists."""
    with open(os.path.join(root, "configs/maps/SHA256SUMS"), encoding="utf-8") as f:
        return {"configs/maps/" + line.split()[-1].lstrip("*") for line in f if line.strip()}


def path_exists(root, path, generated):
    if path in generated or path.endswith(BUILD_PRODUCT_SUFFIXES):
        return True
    pattern = re.sub(r"<[^<>]*>", "*", path)
    if "*" in pattern:
        return bool(glob.glob(os.path.join(root, pattern)))
    return os.path.exists(os.path.join(root, path))


def clean_path(raw):
    # Sentence punctuation is not part of a path.
    path = raw.rstrip(".,;:")
    if path.count("{") != path.count("}"):
        return None
    return path


def slug(heading):
    """The anchor GitHub gives a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = re.sub(r"[`*_\\]", "", heading.strip().lower())
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def anchors(path, cache):
    if path not in cache:
        found, counts = set(), {}
        with open(path, encoding="utf-8") as f:
            fenced = False
            for line in f:
                if line.startswith("```"):
                    fenced = not fenced
                m = None if fenced else re.match(r"#{1,6} (.*)", line)
                if m:
                    base = slug(m.group(1))
                    n = counts.get(base, 0)
                    counts[base] = n + 1
                    found.add(base if n == 0 else f"{base}-{n}")
        cache[path] = found
    return cache[path]


def host_commands(root):
    with open(os.path.join(root, "host/src/main.cpp"), encoding="utf-8") as f:
        return set(re.findall(r'command == "([a-z][\w-]*)"', f.read()))


def help_text(mra, command):
    """What `mra COMMAND --help` prints (`help`'s help is the usage, which names --man)."""
    done = subprocess.run([mra, command, "--help"], capture_output=True, text=True, check=False)
    return done.stdout


def check_markdown(root, rel, commands, generated, problems, anchor_cache, mra, helps,
                   quoted_configs):
    full = os.path.join(root, rel)
    with open(full, encoding="utf-8") as f:
        lines = f.read().splitlines()
    for number, line in enumerate(lines, 1):
        where = f"{rel}:{number}"
        for raw in PATH_RE.findall(line):
            path = clean_path(raw)
            if not path:
                continue
            for one in expand_braces(path):
                if not path_exists(root, one, generated):
                    problems.append(f"{where}: names {one}, which does not exist")
        for target in LINK_RE.findall(line):
            if re.match(r"[a-z]+:", target):
                continue  # a URL
            file_part, _, anchor = target.partition("#")
            linked = os.path.normpath(os.path.join(os.path.dirname(full), file_part)) \
                if file_part else full
            if not os.path.exists(linked):
                problems.append(f"{where}: links {target}, whose file does not exist")
            elif anchor and linked.endswith(".md") and anchor not in anchors(linked, anchor_cache):
                problems.append(f"{where}: links {target}, but no heading has that anchor")
        for m in MRA_COMMAND_RE.finditer(line):
            command = m.group(1) or m.group(2)
            if command not in commands:
                problems.append(f"{where}: `mra {command}` is not a command of host/src/main.cpp")
            elif helps is not None:
                # The options of this command line: a code span's, or the rest of the line up to a
                # comment or the end of the span.
                quoted = m.group(0) if m.group(2) else re.split(r"`|\s#", line[m.end():])[0]
                for option in OPTION_RE.findall(quoted):
                    if option not in helps.setdefault(command, help_text(mra, command)):
                        problems.append(f"{where}: `mra {command}` has no option {option}")
        for raw in PATH_RE.findall(line):
            path = clean_path(raw)
            if path and path.startswith("configs/") and path.endswith(".yaml"):
                quoted_configs.update(expand_braces(path))


def check_wording(root, rel, problems):
    with open(os.path.join(root, rel), encoding="utf-8", errors="replace") as f:
        lines = f.read().splitlines()
    fenced = False
    for number, line in enumerate(lines, 1):
        m = WORK_PERIOD_RE.search(line)
        if m:
            problems.append(f"{rel}:{number}: names a work period or a person ('{m.group(0)}')")
        if rel.endswith(".md"):
            if line.startswith("```"):
                fenced = not fenced
            if not fenced and line.startswith("#") and DATE_RE.search(line):
                problems.append(f"{rel}:{number}: a heading carries a date")
    limit = LINE_LIMITS.get(rel, DEFAULT_LINE_LIMIT if rel.startswith("docs/") and
                            rel.endswith(".md") else None)
    if limit is not None and len(lines) > limit:
        problems.append(f"{rel}: {len(lines)} lines, more than {limit}")


def text_files(root):
    yield "README.md"
    for folder in ("docs", "configs"):
        for base, _, files in os.walk(os.path.join(root, folder)):
            for name in sorted(files):
                if name.endswith(TEXT_SUFFIXES):
                    yield os.path.relpath(os.path.join(base, name), root)


def main():
    parser = argparse.ArgumentParser(description="Checks README.md, docs/ and configs/.")
    parser.add_argument("root")
    parser.add_argument("--mra", help="the built mra, to check quoted options")
    parser.add_argument("--load-configs", help="the built load_configs, to load quoted configs")
    args = parser.parse_args()
    root = args.root
    commands, generated = host_commands(root), generated_maps(root)
    markdown = ["README.md"] + sorted(
        os.path.relpath(p, root) for p in glob.glob(os.path.join(root, "docs", "*.md")))
    problems, anchor_cache, quoted_configs = [], {}, set()
    helps = {} if args.mra else None
    for rel in markdown:
        check_markdown(root, rel, commands, generated, problems, anchor_cache, args.mra, helps,
                       quoted_configs)
    loaded = sorted(c for c in quoted_configs
                    if "*" not in c and "<" not in c and os.path.isfile(os.path.join(root, c)))
    if args.load_configs and loaded:
        done = subprocess.run([args.load_configs] + loaded, cwd=root, capture_output=True,
                              text=True, check=False)
        problems += [f"{line} (quoted in README.md or docs/)"
                     for line in done.stdout.splitlines() if line.strip()]
        if done.returncode != 0 and not done.stdout.strip():
            problems.append(f"load_configs failed: {done.stderr.strip()}")
    scanned = 0
    for rel in text_files(root):
        check_wording(root, rel, problems)
        scanned += 1
    for line in problems:
        print(line)
    print(f"{len(markdown)} Markdown files checked for paths, links and commands"
          f"{' (options too)' if args.mra else ''}, "
          f"{len(loaded) if args.load_configs else 0} quoted configs loaded, {scanned} text "
          f"files for wording; {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
