#!/usr/bin/env python3
"""The bash completion and the man page mra writes from its option tables, checked against what
`mra <command> --help` and `mra plugins` print.

    check_shell.py MRA_BINARY BUILD_DIR CASE      CASE: completion, man, help, install
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

MRA, BUILD = sys.argv[1], sys.argv[2]


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def check(condition, message):
    if not condition:
        fail(message)


def mra(*args):
    p = subprocess.run([MRA] + list(args), capture_output=True, text=True)
    check(p.returncode == 0, "mra %s: exit %d: %s" % (" ".join(args), p.returncode, p.stderr))
    return p.stdout


def commands():
    """The commands `mra --help` lists (`help` aside: it has no option table)."""
    names = []
    for line in mra("--help").splitlines():
        m = re.match(r"  ([a-z]+) ", line)
        if m and m.group(1) != "help":
            names.append(m.group(1))
    check(len(names) >= 5, "mra --help lists commands %r" % names)
    return names


def options(command):
    """(short, long, value name) of every option `mra COMMAND --help` lists."""
    found = []
    for line in mra(command, "--help").splitlines():
        m = re.match(r"\s+(?:(-\w) \[ )?--([a-z][a-z0-9-]*)(?: \])?(?: (\S+))?", line)
        if m:
            found.append(m.groups())
    check(any(long == "help" for _, long, _ in found), "%s --help: options %r" % (command, found))
    return found


def plugin_ids():
    ids = set()
    for line in mra("plugins").splitlines()[1:]:
        if line.startswith(" ") or line.startswith("(broken)"):
            continue
        ids.add(line.split()[0])
    return ids


COMPLETION = os.path.join(BUILD, "share", "bash-completion", "completions", "mra")
MAN = os.path.join(BUILD, "share", "man", "man1", "mra.1")


def complete(words, cwd):
    """COMPREPLY of the completion script for `mra WORDS...`, the last word being completed."""
    quoted = " ".join("'%s'" % w.replace("'", "'\\''") for w in [MRA] + words)
    script = ("source '%s'; COMP_WORDS=(%s); COMP_CWORD=%d; COMP_LINE=\"${COMP_WORDS[*]}\"; "
              "_mra; printf '%%s\\n' \"${COMPREPLY[@]}\"" % (COMPLETION, quoted, len(words)))
    p = subprocess.run(["bash", "--norc", "--noprofile", "-c", script], capture_output=True,
                       text=True, cwd=cwd)
    check(p.returncode == 0, "bash: %s" % p.stderr)
    return [line for line in p.stdout.split("\n") if line]


def completion(tmp):
    check(os.path.isfile(COMPLETION), COMPLETION + " was not built")
    check(open(COMPLETION).read() == mra("completion", "bash"),
          "the built completion script differs from `mra completion bash`")
    os.makedirs(os.path.join(tmp, "sub"))
    for name in ("a.yaml", "b.txt", "c.yml"):
        open(os.path.join(tmp, name), "w").close()
    names = commands()
    ids = plugin_ids()
    check(ids, "mra plugins finds no plugin: build the plugins (or set MRA_PLUGIN_PATH)")
    cases = [
        ([""], set(names) | {"help", "--help", "--version"}),
        (["ru"], {"run"}),
        (["re"], {"report"}),
        (["help", "va"], {"validate"}),
        (["run", "--log-level", ""], {"error", "warning", "info", "debug"}),
        (["run", "--log-level", "in"], {"info"}),
        (["run", "-j", ""], {"auto"}),
        (["run", "--re"], {"--resume", "--retry-failed", "--report"}),
        (["report", "--formats", ""], {"png", "svg", "pdf", "png,svg,pdf"}),
        (["report", "--slice", ""], {"w1=", "w2="}),
        (["run", ""], {"a.yaml", "c.yml", "sub"}),
        (["report", ""], {"sub"}),
        (["merge", "in", "--output", ""], {"sub"}),
        (["validate", ""], ids | {"a.yaml", "b.txt", "c.yml", "sub"}),
    ]
    for command in names:
        cases.append(([command, "--"], {"--" + long for _, long, _ in options(command)}))
    for prefix in sorted({i[:2] for i in ids}):
        cases.append((["validate", prefix], {i for i in ids if i.startswith(prefix)} |
                      {f for f in ("a.yaml", "b.txt", "c.yml", "sub") if f.startswith(prefix)}))
    for words, want in cases:
        got = set(complete(words, tmp))
        check(got == want, "mra %s<TAB>: %r, expected %r" % (" ".join(words), sorted(got),
                                                             sorted(want)))
    hidden = complete([""], tmp)
    check("__complete" not in hidden and "completion" not in hidden, "hidden commands offered")


def plain(roff_text):
    # Plain UTF-8 text, unhyphenated; groff's typographic hyphens and quotes read as ASCII.
    p = subprocess.run(["groff", "-man", "-Tutf8", "-P-cbou", "-ww", "-rHY=0"], input=roff_text,
                       capture_output=True, text=True)
    check(p.returncode == 0, "groff: " + p.stderr)
    check(p.stderr == "", "groff warns: " + p.stderr)
    text = re.sub(r"[\u2010\u2212]", "-", p.stdout)
    return text.replace("\u2019", "'").replace("\u2018", "`")


def man(tmp):
    check(os.path.isfile(MAN), MAN + " was not built")
    text = open(MAN).read()
    check(text == mra("help", "--man"), "the built man page differs from `mra help --man`")
    check(text.startswith(".TH MRA 1 "), "not a man page: %r" % text[:40])
    check(shutil.which("groff") is not None, "groff is not installed (Debian: groff-base)")
    page = plain(text)
    flat = " ".join(page.split())
    for section in ("NAME", "SYNOPSIS", "DESCRIPTION", "COMMANDS", "ENVIRONMENT", "EXIT STATUS"):
        check(re.search(r"^%s$" % section, page, re.M), "no section " + section)
    for command in commands():
        synopsis = [l for l in mra("--help").splitlines() if l.startswith("  %s " % command)][0]
        synopsis = re.split(r"\s{2,}", synopsis.strip())[0]
        check("mra " + synopsis in flat, "the man page lacks 'mra %s'" % synopsis)
        section = flat[flat.index("mra " + synopsis):]
        for short, long, value in options(command):
            entry = ("%s, " % short if short else "") + "--" + long + (" " + value if value else "")
            check(entry in section, "the man page lacks %r of %s" % (entry, command))
        help_text = " ".join(mra(command, "--help").split())
        for _, long, value in options(command):
            described = re.search(r"--%s(?: \])?%s (\S+(?: \S+){0,2})" % (
                re.escape(long), " " + re.escape(value) if value else ""), help_text)
            check(described and described.group(1) in section,
                  "the man page lacks the description of %s --%s" % (command, long))


def help_command(tmp):
    """`mra help COMMAND` is `mra COMMAND --help`; `mra help` the usage; other shells refused."""
    for command in commands():
        check(mra("help", command) == mra(command, "--help"), "mra help %s" % command)
    check(mra("help") == mra("--help"), "mra help is the usage")
    check(mra("help", "--help") == mra("--help") == mra("help", "-h"), "mra help --help")
    check("help [COMMAND | --man]" in mra("--help"), "the usage names help")
    # A command help does not know is refused, naming it and the nearest command.
    for args, message in (
            (["help", "rnu"], "mra: help: unknown command 'rnu'; did you mean 'run'?\n"),
            (["help", "frobnicate"], "mra: help: unknown command 'frobnicate'\n"),
            (["help", "run", "merge"],
             "mra: help: too many arguments (usage: mra help [COMMAND | --man])\n")):
        p = subprocess.run([MRA] + args, capture_output=True, text=True)
        check(p.returncode == 2 and p.stdout == "" and p.stderr == message,
              "mra %s: exit %d, %r" % (" ".join(args), p.returncode, p.stderr))
    # An unknown command suggests the nearest command or top-level option.
    p = subprocess.run([MRA, "--verison"], capture_output=True, text=True)
    check(p.returncode == 2 and
          p.stderr.startswith("mra: unknown command '--verison'; did you mean '--version'?\n"),
          "mra --verison: exit %d, %r" % (p.returncode, p.stderr))
    p = subprocess.run([MRA, "completion", "zsh"], capture_output=True, text=True)
    check(p.returncode == 2 and p.stdout == "" and
          p.stderr == "mra: completion: usage: mra completion bash (the only shell supported)\n",
          "mra completion zsh: exit %d, %r" % (p.returncode, p.stderr))


def install(tmp):
    prefix = os.path.join(tmp, "prefix")
    p = subprocess.run(["cmake", "--install", BUILD, "--prefix", prefix, "--component", "shell"],
                       capture_output=True, text=True)
    check(p.returncode == 0, "cmake --install: " + p.stderr)
    for rel, built in (("share/bash-completion/completions/mra", COMPLETION),
                       ("share/man/man1/mra.1", MAN)):
        path = os.path.join(prefix, rel)
        check(os.path.isfile(path), rel + " is not installed")
        check(open(path).read() == open(built).read(), rel + " differs from the built one")


def main():
    case = sys.argv[3]
    with tempfile.TemporaryDirectory() as tmp:
        {"completion": completion, "man": man, "help": help_command,
         "install": install}[case](tmp)
    print("ok: " + case)


main()
