#!/usr/bin/env python3
"""check_layers.py - the rule of the layers (docs/ARCHITECTURE.md), checked on the tree.

Every source and header under src/<layer>/ and include/jibsim/<layer>/ includes only
headers of its own layer or of the layers below it; cli/ and python/src/ include only
public headers (jibsim/...) and their own; a public header has a source file of its
name in src/<layer>/. Prints one line per violation and exits 1 if there is any.

    python3 scripts/check_layers.py [REPOSITORY]
"""
import os
import re
import sys

# bottom up; the studies share a rank (one study may use another's public header), each
# in a folder of its own (include/jibsim/studies/sweep.hpp, src/studies/sweep/)
LAYERS = ["util", "model", "ode", "measures", "sim", "studies", "io", "report"]
RANK = {name: i for i, name in enumerate(LAYERS)}
TOP = len(LAYERS)  # cli/ and python/
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)


def layer_of_path(rel):
    """The layer of a repository file, or None for files outside the layered tree."""
    parts = rel.split("/")
    if parts[0] == "src" and len(parts) > 2 and parts[1] in RANK:
        return parts[1]
    if parts[:2] == ["include", "jibsim"] and len(parts) > 3 and parts[2] in RANK:
        return parts[2]
    return None


def layer_of_include(name):
    """The layer of an included header: "jibsim/<layer>/..." (public) or "<layer>/..." (internal)."""
    parts = name.split("/")
    if parts[0] == "jibsim" and len(parts) > 2 and parts[1] in RANK:
        return parts[1], True
    if len(parts) > 1 and parts[0] in RANK:
        return parts[0], False
    return None, False


def violations(root):
    found = []
    for top in ("src", "include", "cli", os.path.join("python", "src")):
        for dirpath, _, files in os.walk(os.path.join(root, top)):
            for f in sorted(files):
                if not f.endswith((".cpp", ".hpp")):
                    continue
                rel = os.path.relpath(os.path.join(dirpath, f), root).replace(os.sep, "/")
                own = layer_of_path(rel)
                on_top = rel.startswith(("cli/", "python/"))
                if rel == "include/jibsim/jibsim.hpp":  # the umbrella header names every public header
                    continue
                if own is None and not on_top:
                    found.append(f"{rel}: outside every layer folder ({', '.join(LAYERS)})")
                    continue
                rank = TOP if on_top else RANK[own]
                text = open(os.path.join(root, rel), encoding="utf-8").read()
                for name in INCLUDE.findall(text):
                    layer, public = layer_of_include(name)
                    if on_top:
                        local = os.path.exists(os.path.join(dirpath, name))
                        if not public and not local and name != "jibsim/jibsim.hpp":
                            found.append(f'{rel}: includes "{name}", not a public header')
                    elif layer is not None and RANK[layer] > rank:
                        found.append(f'{rel}: includes "{name}" of layer {layer}, above its own layer {own}')
                    elif rel.startswith("include/") and not public and name != "jibsim/jibsim.hpp":
                        found.append(f'{rel}: a public header includes "{name}", not a public header')
    # a public header has a source of its name
    inc = os.path.join(root, "include", "jibsim")
    for dirpath, _, files in os.walk(inc):
        for f in sorted(files):
            if not f.endswith(".hpp") or dirpath == inc:
                continue
            rel = os.path.relpath(os.path.join(dirpath, f), inc).replace(os.sep, "/")
            stem = rel[: -len(".hpp")]
            if stem.startswith("studies/"):  # a study has a folder: src/studies/sweep/sweep.cpp
                stem = stem + "/" + stem.split("/")[-1]
            if not os.path.exists(os.path.join(root, "src", stem + ".cpp")):
                found.append(f"include/jibsim/{rel}: no source src/{stem}.cpp of its name")
    return found


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    found = violations(root)
    for line in found:
        print(line)
    print(f"{len(found)} violation(s) of the layers")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
