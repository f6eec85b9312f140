#!/usr/bin/env python3
"""Fails when a source file includes a project folder that its own folder may not use.

The rules are the dependency table of ../shared/docs/architecture.md: arrows point down only.
Usage: check_layering.py [ROOT]   (exit 0 = clean, 1 = violations, 2 = usage error)
"""
import os
import re
import sys

# folder -> project folders it may include (besides itself). Layer in the comment.
ALLOWED = {
    "core": set(),                                                         # L0
    "optim": {"core"},                                                     # L1 (optimisers: CMA-ES)
    "simserver_client": {"core"},                                          # L1
    "simserver": {"core", "simserver_client"},                             # L1
    "locomotion": {"core"},                                                # L1
    "field2d": {"core"},                                                   # L1
    "bus": {"core"},                                                       # L1
    "strategy": {"core", "field2d"},                                       # L2
    "agent": {"core", "locomotion", "strategy", "field2d", "bus"},         # L3
    "coach": {"core", "strategy", "bus"},                                  # L3
}
# Headers a folder may not include although their folder is allowed: the simulator uses the client's
# codec only, never its connections (an agent over TCP belongs in tools or tests).
FORBIDDEN = {
    "simserver": {
        "nomo/simserver_client/agent_link.h",
        "nomo/simserver_client/tcp_connection.h",
        "nomo/simserver_client/monitor_client.h",
        "nomo/simserver_client/replay_channel.h",
        "nomo/simserver_client/channel.h",
    },
}
TOP = {"tools", "tests"}  # L4: executables and tests may use everything below
SOURCE_EXT = (".h", ".hh", ".hpp", ".cc", ".cpp", ".cxx", ".inc")
INCLUDE_RE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]')


def closure(folder):
    """Everything a folder may reach, directly or through the folders it may use."""
    seen, todo = set(), [folder]
    while todo:
        f = todo.pop()
        for dep in ALLOWED.get(f, ()):
            if dep not in seen:
                seen.add(dep)
                todo.append(dep)
    return seen


def allowed_for(rel_path):
    parts = rel_path.split(os.sep)
    top = parts[0]
    if top in ALLOWED:
        return top, {top} | ALLOWED[top]
    if top == "tests" and len(parts) > 2 and parts[1] in ALLOWED:
        # tests/<folder>/...: the folder under test and everything below it
        under_test = parts[1]
        return f"tests/{under_test}", {under_test} | closure(under_test)
    if top in TOP:
        return top, None  # anything
    return None, None


def check(root):
    violations = []
    for dirpath, dirnames, filenames in os.walk(root):
        rel_dir = os.path.relpath(dirpath, root)
        if rel_dir.split(os.sep)[0] in ("build", ".git", "third_party"):
            dirnames[:] = []
            continue
        for name in filenames:
            if not name.endswith(SOURCE_EXT):
                continue
            rel = os.path.normpath(os.path.join(rel_dir, name))
            owner, allowed = allowed_for(rel)
            if owner is None:
                continue
            with open(os.path.join(root, rel), encoding="utf-8", errors="replace") as fh:
                for lineno, line in enumerate(fh, 1):
                    m = INCLUDE_RE.match(line)
                    if not m:
                        continue
                    inc = m.group(1)
                    if "../" in inc:
                        violations.append(f"{rel}:{lineno}: relative include '{inc}' escapes its folder")
                        continue
                    im = re.match(r"nomo/([A-Za-z0-9_]+)/", inc)
                    if not im or allowed is None:
                        continue
                    target = im.group(1)
                    if inc in FORBIDDEN.get(owner, ()):
                        violations.append(f"{rel}:{lineno}: {owner} may use {target}'s codec only, not '{inc}'")
                        continue
                    if target not in ALLOWED:
                        violations.append(f"{rel}:{lineno}: include of unknown project folder '{target}'")
                    elif target not in allowed:
                        violations.append(
                            f"{rel}:{lineno}: {owner} may not include {target} ('{inc}'); "
                            f"allowed: {', '.join(sorted(allowed))}")
    return violations


def main(argv):
    if len(argv) > 2:
        print("usage: check_layering.py [ROOT]", file=sys.stderr)
        return 2
    root = argv[1] if len(argv) == 2 else "."
    if not os.path.isdir(root):
        print(f"check_layering: {root}: not a directory", file=sys.stderr)
        return 2
    violations = check(root)
    for v in violations:
        print(v, file=sys.stderr)
    if violations:
        print(f"check_layering: {len(violations)} violation(s)", file=sys.stderr)
        return 1
    print("check_layering: clean")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
