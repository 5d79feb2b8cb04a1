#!/usr/bin/env python3
"""Fails on an include that points the wrong way (docs/design.md, "Pipeline and modules").

Three rules over the modules' sources (the quoted includes of every .h and .cc):
  1. Modules: a file includes only headers of its own module or of a module below it, in the order
     evaluator < candidates < planner < drawing, io < scenario < records < apps, python (drawing and
     io side by side use neither the other; apps and python likewise).
  2. Headers: no cycle among the headers.
  3. Sources: no two sources depend on each other: a.cc reaching b.h (directly or through headers)
     while b.cc reaches a.h, where a.h is a.cc's own header (the same name in the same module).
     A header without a source of its own declares things its includers define, and so can only
     take part in a cycle through rule 2.

Usage: check-layers.py [SOURCE_DIR]     (default: the repository this script is in)
       check-layers.py --self-test      (the rules on small trees that break each of them)
Exit 0 if every rule holds, 1 with one line per violation otherwise.
"""
import os
import re
import sys
import tempfile

# Rank of each module: a file may include a module of its own rank or lower, never higher.
RANKS = {"evaluator": 0, "candidates": 1, "planner": 2, "drawing": 3, "io": 3,
         "scenario": 4, "records": 5, "apps": 6, "python": 6}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')
PUBLIC = re.compile(r"^pushgrasp/([a-z_]+)/")


def module_files(root):
    """(module, path relative to root) of every .h and .cc of the modules."""
    for module in RANKS:
        for folder, _, names in os.walk(os.path.join(root, module)):
            for name in sorted(names):
                if name.endswith((".h", ".cc")):
                    yield module, os.path.relpath(os.path.join(folder, name), root)


def check(root):
    files = dict((path, module) for module, path in module_files(root))
    # A quoted include names a public header ("pushgrasp/<module>/x.h", under <module>/include/) or
    # a private one beside the file.
    def resolve(path, module, name):
        public = PUBLIC.match(name)
        if public:
            target = os.path.join(public.group(1), "include", name)
        else:
            target = os.path.normpath(os.path.join(os.path.dirname(path), name))
        return target if target in files else None

    errors = []
    includes = {}
    for path, module in files.items():
        includes[path] = []
        with open(os.path.join(root, path), encoding="utf-8", errors="replace") as text:
            for number, line in enumerate(text, 1):
                match = INCLUDE.match(line)
                if not match:
                    continue
                name = match.group(1)
                public = PUBLIC.match(name)
                target_module = public.group(1) if public else module
                if target_module != module and RANKS.get(target_module, -1) >= RANKS[module]:
                    errors.append(f"upward: {path}:{number} includes {name}: module {module} is not above "
                                  f"{target_module} (evaluator < candidates < planner < drawing, io < "
                                  f"scenario < records < apps, python)")
                target = resolve(path, module, name)
                if target:
                    includes[path].append(target)

    headers = [p for p in files if p.endswith(".h")]
    # Rule 2: a depth-first search over the headers; a grey header met again closes a cycle.
    state = {}
    def visit(header, trail):
        state[header] = "grey"
        for target in includes[header]:
            if state.get(target) == "grey":
                cycle = trail[trail.index(target):] + [target]
                errors.append("header cycle: " + " -> ".join(cycle))
            elif target not in state:
                visit(target, trail + [target])
        state[header] = "black"
    for header in sorted(headers):
        if header not in state:
            visit(header, [header])

    # Rule 3.
    def reached(path):
        seen, todo = set(), list(includes[path])
        while todo:
            header = todo.pop()
            if header not in seen:
                seen.add(header)
                todo.extend(includes[header])
        return seen
    def own_header(source):
        stem = os.path.splitext(os.path.basename(source))[0] + ".h"
        module = files[source]
        for header in headers:
            if files[header] == module and os.path.basename(header) == stem:
                return header
        return None
    sources = sorted((p, own_header(p), reached(p)) for p in files if p.endswith(".cc"))
    for i, (a, a_header, a_reach) in enumerate(sources):
        for b, b_header, b_reach in sources[i + 1:]:
            if a_header and b_header and b_header in a_reach and a_header in b_reach:
                errors.append(f"mutual: {a} includes {b_header} and {b} includes {a_header} (directly or "
                              "through headers): one must not depend on the other, or the shared piece moves")
    return errors


def self_test():
    """Each rule, broken once in a small tree, must be reported; the tree without the breaks must pass."""
    cases = {  # name: (what the one error must say, or None for no error; the tree)
        "upward": ("upward", {"evaluator/include/pushgrasp/evaluator/a.h": '#include "pushgrasp/planner/b.h"\n',
                              "planner/include/pushgrasp/planner/b.h": ""}),
        "side by side": ("upward", {"io/src/r.cc": '#include "pushgrasp/drawing/d.h"\n',
                                    "drawing/include/pushgrasp/drawing/d.h": ""}),
        "header cycle": ("header cycle", {"io/src/x.h": '#include "y.h"\n', "io/src/y.h": '#include "x.h"\n'}),
        "mutual": ("mutual", {"evaluator/include/pushgrasp/evaluator/s.h": "",
                              "evaluator/src/s.cc": '#include "pushgrasp/evaluator/v.h"\n',
                              "evaluator/include/pushgrasp/evaluator/v.h": "",
                              "evaluator/src/v.cc": '#include "pushgrasp/evaluator/s.h"\n'}),
        "clean": (None, {"evaluator/include/pushgrasp/evaluator/s.h": "",
                         "evaluator/src/s.cc": '#include "pushgrasp/evaluator/s.h"\n',
                         "evaluator/include/pushgrasp/evaluator/v.h": '#include "pushgrasp/evaluator/s.h"\n',
                         "evaluator/src/v.cc": '#include "pushgrasp/evaluator/v.h"\n',
                         "planner/src/p.cc": '#include "pushgrasp/evaluator/v.h"\n'}),
    }
    failed = 0
    for name, (expected, tree) in cases.items():
        with tempfile.TemporaryDirectory() as root:
            for path, text in tree.items():
                os.makedirs(os.path.dirname(os.path.join(root, path)), exist_ok=True)
                with open(os.path.join(root, path), "w", encoding="utf-8") as out:
                    out.write(text)
            errors = check(root)
        ok = (not errors) if expected is None else (len(errors) == 1 and expected in errors[0])
        if not ok:
            failed += 1
            print(f"self-test {name}: got {errors}")
    return 1 if failed else 0


def main(argv):
    if argv[1:] == ["--self-test"]:
        return self_test()
    root = argv[1] if len(argv) > 1 else os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    errors = check(root)
    for error in errors:
        print(error)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
