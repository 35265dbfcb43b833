#!/usr/bin/env python3
"""Each module's direct dependencies, read from its #include lines.

A *module* is a directory under control/, drivers/, hil/, firmware/ or
platform/ with sources, or a header-only helper folder (tests/counting_allocator, ...).
A *program* is a tool (tools/<name>/), a test group (tests/unit/<group>/), a
benchmark (tests/bench/<name>/) or the robot binary (firmware/main/).
Every module and program declares the modules it uses directly in a file
named DEPS (one per line, # comments); the Makefile links the closure.

  module_deps.py --check   compare every DEPS file with the #include lines
                           (exit 1 with the differences)
  module_deps.py --write   rewrite every DEPS file from the #include lines
  module_deps.py DIR...    print the derived direct dependencies of DIR

An #include of a header that lives in another program's folder (a test rig
shared by two test groups, a tool's text format read by a benchmark) is not
a dependency on that program: the modules that header includes are.
"""
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
LIB_TOPS = ("interface", "control", "drivers", "hil", "firmware", "platform")
HELPER_DIRS = ("tests/counting_allocator", "tests/bench/harness")
PROGRAM_PARENTS = ("tools", "tests/unit", "tests/bench")
ROBOT_MAIN = "firmware/main"
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)
SOURCE_EXT = (".cpp", ".hpp", ".h")


def has_sources(d):
    p = os.path.join(ROOT, d)
    return os.path.isdir(p) and any(f.endswith(SOURCE_EXT) for f in os.listdir(p))


def nodes():
    """(modules, programs): sorted lists of repository-relative folders."""
    modules, programs = [], []
    for top in LIB_TOPS:
        if has_sources(top):
            modules.append(top)
        for sub in sorted(os.listdir(os.path.join(ROOT, top))):
            d = f"{top}/{sub}"
            if os.path.isdir(os.path.join(ROOT, d)) and has_sources(d):
                (programs if d == ROBOT_MAIN else modules).append(d)
    modules += [d for d in HELPER_DIRS if has_sources(d)]
    for parent in PROGRAM_PARENTS:
        for sub in sorted(os.listdir(os.path.join(ROOT, parent))):
            d = f"{parent}/{sub}"
            if not os.path.isdir(os.path.join(ROOT, d)):
                continue
            if d not in HELPER_DIRS and any(f.endswith(".cpp") for f in os.listdir(os.path.join(ROOT, d))
                                            if os.path.isfile(os.path.join(ROOT, d, f))):
                programs.append(d)
    return sorted(modules), sorted(programs)


def includes_of(path):
    with open(os.path.join(ROOT, path), encoding="utf-8", errors="replace") as f:
        return INCLUDE.findall(f.read())


def derived(d, modules):
    """Modules whose headers d's own files include (through other programs' headers)."""
    found, seen = set(), set()
    todo = [f"{d}/{f}" for f in sorted(os.listdir(os.path.join(ROOT, d))) if f.endswith(SOURCE_EXT)]
    while todo:
        src = todo.pop()
        if src in seen:
            continue
        seen.add(src)
        for inc in includes_of(src):
            target = inc if "/" in inc and os.path.isfile(os.path.join(ROOT, inc)) else None
            if target is None:
                continue  # same-folder header, config header or system header
            owner = os.path.dirname(target)
            if owner == d:
                continue
            if owner in modules:
                found.add(owner)
            else:
                todo.append(target)  # a header in another program's folder
    return sorted(found)


def declared(d):
    p = os.path.join(ROOT, d, "DEPS")
    if not os.path.exists(p):
        return None
    with open(p, encoding="utf-8") as f:
        return sorted(w for line in f for w in line.split("#")[0].split())


def main(argv):
    modules, programs = nodes()
    if argv[:1] == ["--check"] or argv[:1] == ["--write"]:
        bad = 0
        for d in modules + programs:
            want = derived(d, set(modules))
            have = declared(d)
            if argv[0] == "--write":
                if have != want:
                    with open(os.path.join(ROOT, d, "DEPS"), "w", encoding="utf-8") as f:
                        f.write("".join(m + "\n" for m in want))
                continue
            if have is None:
                print(f"{d}/DEPS: missing (its #includes say: {' '.join(want) or 'nothing'})")
                bad += 1
            elif have != want:
                extra = sorted(set(have) - set(want))
                missing = sorted(set(want) - set(have))
                print(f"{d}/DEPS: " + "; ".join(
                    ([f"not included, remove: {' '.join(extra)}"] if extra else []) +
                    ([f"included, add: {' '.join(missing)}"] if missing else [])))
                bad += 1
        if argv[0] == "--check":
            print(f"{len(modules)} modules, {len(programs)} programs, {bad} DEPS files differ from their #includes")
        return 1 if bad else 0
    if not argv or argv[0] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if argv else 2
    for d in argv:
        d = d.rstrip("/")
        print(f"{d}: {' '.join(derived(d, set(modules)))}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
