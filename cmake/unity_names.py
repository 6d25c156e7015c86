#!/usr/bin/env python3
"""Checks that a target's .cc files can share one unity translation unit.

A unity build (CMAKE_UNITY_BUILD, cmake/AxzbBuild.cmake) compiles several .cc
files of one target as one file, so two of them must not both define, with
internal linkage, the same name in the same namespace: a function, class,
struct, enum, type alias or variable in an anonymous namespace or declared
`static` at namespace scope, or a macro. Nor may such a name repeat one that
a project header declares in the same namespace (axzb::kPi of core/so3.h,
say): the header may come in through another file of the batch, and the
name is then ambiguous. Which files share a batch depends on their order, so
this checks every file of the target, not only the batches of today.

Usage: unity_names.py LIST...   each LIST a file holding one target's sources,
                                separated by ';' or newlines (CMake writes them)
Exits 1 and names each clash (name, files) if there is any. Needs
universal-ctags (Debian: universal-ctags).
"""
import collections
import json
import os
import re
import subprocess
import sys

KINDS = {"function", "class", "struct", "union", "enum", "typedef", "variable", "macro",
         "enumerator", "alias"}
ANON = re.compile(r"__anon[0-9a-f]+")


def ctags(paths):
    """The tags of `paths`, one ctags run, by path."""
    out = subprocess.run(
        [os.environ.get("AXZB_CTAGS", "ctags"), "--output-format=json", "--language-force=C++",
         "--kinds-C++=+Apx", "--fields=+sSKZEf", "-o", "-"] + sorted(paths),
        check=True, capture_output=True, text=True).stdout
    tags = collections.defaultdict(list)
    for line in out.splitlines():
        tag = json.loads(line)
        if tag.get("_type") == "tag":
            tags[tag["path"]].append(tag)
    return tags


def internal_names(tags):
    """(scope, name, kind, alias) of every file-scope name with internal linkage."""
    names = set()
    for tag in tags:
        if tag.get("kind") not in KINDS:
            continue
        name = tag["name"]
        if name.startswith("__anon") or name in ("TEST", "TEST_F", "TEST_P"):
            continue
        scope = tag.get("scope", "")
        scope_kind = tag.get("scopeKind", "")
        if scope_kind not in ("", "namespace") and tag["kind"] != "enumerator":
            continue  # members and locals are not visible beside other files
        if tag["kind"] == "enumerator":
            # an unscoped enum's values live in the enum's enclosing scope
            if "__anon" not in scope:
                continue
            scope = scope.rsplit("::", 1)[0] if "::" in scope else ""
        in_anon = "__anon" in scope
        # ctags marks `static` at namespace scope as file-restricted ("file")
        is_static = (tag.get("file", False) and tag["kind"] in ("function", "variable")
                     and scope_kind in ("", "namespace"))
        if tag["kind"] != "macro" and not in_anon and not is_static:
            continue
        # A type alias may be declared again for the same type: not a clash.
        same = tag.get("typeref", "") if tag["kind"] == "typedef" else None
        names.add((ANON.sub("{anonymous}", scope), name, tag["kind"], same))
    return names


def header_names(root):
    """(scope, name) of every name declared at namespace scope in the project's headers."""
    headers = []
    for top in ("src", "tests", "tools", "python/src"):
        for folder, _, files in os.walk(os.path.join(root, top)):
            headers += [os.path.join(folder, f) for f in files if f.endswith(".h")]
    if not headers:
        return {}
    names = {}
    for tags in ctags(headers).values():
        for tag in tags:
            if tag.get("scopeKind", "namespace") != "namespace":
                continue
            if tag.get("kind") not in KINDS | {"prototype", "externvar"} or tag["kind"] == "macro":
                continue
            scope = tag.get("scope", "")
            if "__anon" in scope or tag["name"].startswith("__anon"):
                continue
            names.setdefault((scope, tag["name"]), os.path.relpath(tag["path"], root))
    return names


INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)


def project_includes(path, root, seen=None):
    """The project headers that `path` includes, directly or through others."""
    seen = set() if seen is None else seen
    try:
        with open(path) as f:
            text = f.read()
    except OSError:
        return seen
    for name in INCLUDE.findall(text):
        for base in (os.path.dirname(path), os.path.join(root, "src"), os.path.join(root, "tests"),
                     os.path.join(root, "tools"), os.path.join(root, "python", "src")):
            candidate = os.path.normpath(os.path.join(base, name))
            if os.path.isfile(candidate):
                rel = os.path.relpath(candidate, root)
                if rel not in seen:
                    seen.add(rel)
                    project_includes(candidate, root, seen)
                break
    return seen


def main(lists):
    clashes = []
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    public = header_names(root)
    targets = {}
    for list_file in lists:
        with open(list_file) as f:
            targets[list_file] = sorted({s.strip() for s in re.split(r"[;\n]", f.read())
                                         if s.strip().endswith(".cc")})
    tags = ctags({p for files in targets.values() for p in files})
    for list_file, files in targets.items():
        where = collections.defaultdict(list)
        for path in files:
            for scope, name, kind, same in internal_names(tags.get(path, [])):
                key = name if kind == "macro" else (scope.replace("{anonymous}::", "")
                                                    .replace("::{anonymous}", "")
                                                    .replace("{anonymous}", ""), name)
                where[key].append((path, same))
        for key, found in sorted(where.items(), key=lambda kv: str(kv[0])):
            paths = [p for p, _ in found]
            if not isinstance(key, str) and key in public:
                # a batch-mate may include the header: the names are then ambiguous
                # (unless every file that defines the name includes it already)
                if all(public[key] in project_includes(p, root) for p in paths):
                    continue
                clashes.append(f"{list_file}: {'::'.join(k for k in key if k)} in "
                               f"{', '.join(paths)} is also declared in {public[key]}")
                continue
            aliases = {same for _, same in found}
            if len(paths) > 1 and not (len(aliases) == 1 and None not in aliases):
                name = key if isinstance(key, str) else "::".join(p for p in key if p)
                clashes.append(f"{list_file}: {name} in {', '.join(paths)}")
    for c in clashes:
        print(c)
    print(f"unity_names: {sum(1 for _ in lists)} targets checked")
    if clashes:
        print(f"{len(clashes)} file-local names that a unity batch would see twice: give each "
              "a name of its own file (e.g. PnPFailure, not Failure), or keep the file out of "
              "unity batches with axzb_no_unity() (cmake/AxzbBuild.cmake)")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
