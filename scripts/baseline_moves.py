#!/usr/bin/env python3
"""How far a re-blessed output baseline moved (docs/reproducibility.md, rule 2).

    python3 scripts/baseline_moves.py [REV] [ROOT]

compares data/baseline at git revision REV (default HEAD) with the work
tree: every non-numeric token (statuses, reasons, keys) must be identical;
every JSON number whose key names a quantity with an error estimate in the
same document is reported as |new - old| / estimate (the rule: <= 1e-3),
the other numbers by their relative change (TOP=N lists the N largest)."""
import json, re, subprocess, sys, os

rev = sys.argv[1] if len(sys.argv) > 1 else "HEAD"
root = sys.argv[2] if len(sys.argv) > 2 else "."
NUM = re.compile(r"-?\d+\.?\d*(?:[eE][-+]?\d+)?")

def old_text(path):
    r = subprocess.run(["git", "-C", root, "show", f"{rev}:{path}"], capture_output=True, text=True)
    return r.stdout if r.returncode == 0 else None

def jsons(text):
    """Top-level JSON objects in a recorded text."""
    out, dec, i = [], json.JSONDecoder(), 0
    while True:
        j = text.find("{", i)
        if j < 0:
            return out
        try:
            obj, end = dec.raw_decode(text[j:])
            out.append(obj)
            i = j + end
        except ValueError:
            i = j + 1

def est_of(doc):
    e = doc.get("errors") if isinstance(doc, dict) else None
    if not isinstance(e, dict):
        return {}
    return {k: v for k, v in e.items() if isinstance(v, (int, float)) and not isinstance(v, bool)}

worst_rule, worst_rel, moved, files_changed = [], [], 0, 0
bad_structure = []

def walk(a, b, path, est, fname):
    global moved
    if isinstance(a, dict) and isinstance(b, dict):
        if sorted(a) != sorted(b):
            bad_structure.append((fname, path, "keys"))
            return
        for k in a:
            walk(a[k], b[k], path + [k], est, fname)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            bad_structure.append((fname, path, "len"))
            return
        for i, (x, y) in enumerate(zip(a, b)):
            walk(x, y, path + [str(i)], est, fname)
    elif isinstance(a, str) and isinstance(b, str) and a != b and NUM.sub("#", a) == NUM.sub("#", b):
        # a reason whose printed numbers moved: same kind, numbers compared
        for x, y in zip(NUM.findall(a), NUM.findall(b)):
            if x != y:
                moved += 1
                fx, fy = float(x), float(y)
                worst_rel.append((abs(fx - fy) / max(abs(fx), abs(fy), 1e-300), fname, "/".join(path), fx, fy))
    elif isinstance(a, bool) or isinstance(b, bool) or isinstance(a, str) or a is None or b is None:
        if a != b:
            bad_structure.append((fname, path, f"{a!r} -> {b!r}"))
    elif isinstance(a, (int, float)) and isinstance(b, (int, float)):
        if a == b:
            return
        moved += 1
        d = abs(a - b)
        key = path[-1]
        under_errors = "errors" in path
        if key in est and not under_errors and path[0] != "errors":
            e = est[key]
            r = d / e if e > 0 else (d / max(abs(a), 1e-300) / 1e-12)
            worst_rule.append((r, fname, "/".join(path), a, b, e))
        else:
            worst_rel.append((d / max(abs(a), abs(b), 1e-300), fname, "/".join(path), a, b))
    else:
        bad_structure.append((fname, path, f"type {a!r} -> {b!r}"))

files = subprocess.run(["git", "-C", root, "ls-files", "data/baseline"], capture_output=True, text=True).stdout.split()
new_files = []
for dp, _, fs in os.walk(os.path.join(root, "data/baseline")):
    new_files += [os.path.relpath(os.path.join(dp, f), root) for f in fs]
if sorted(files) != sorted(new_files):
    print("FILE SETS DIFFER", set(files) ^ set(new_files))
for f in sorted(files):
    a = old_text(f)
    p = os.path.join(root, f)
    if a is None or not os.path.exists(p):
        continue
    b = open(p).read()
    if a == b:
        continue
    files_changed += 1
    # structure: text with numbers masked
    if NUM.sub("#", a) != NUM.sub("#", b):
        bad_structure.append((f, [], "text with its numbers masked differs"))
    ja, jb = jsons(a), jsons(b)
    if ja and len(ja) == len(jb):
        for x, y in zip(ja, jb):
            walk(x, y, [], est_of(x), f)
    else:
        # plain text: token-wise relative changes
        ta, tb = NUM.findall(a), NUM.findall(b)
        for x, y in zip(ta, tb):
            if x != y:
                moved += 1
                fx, fy = float(x), float(y)
                worst_rel.append((abs(fx - fy) / max(abs(fx), abs(fy), 1e-300), f, "text", fx, fy))

print(f"files changed: {files_changed}, numbers moved: {moved}")
print(f"structure/status differences: {len(bad_structure)}")
for s in bad_structure[:40]:
    print("  STRUCT", s)
worst_rule.sort(reverse=True)
over = [w for w in worst_rule if w[0] > 1e-3]
print(f"values with an estimate moved: {len(worst_rule)}, over 1e-3 of the estimate: {len(over)}")
for w in worst_rule[:int(os.environ.get("TOP","25"))]:
    print("  %.3g  %s  %s  %r -> %r (est %.3g)" % w)
worst_rel.sort(reverse=True)
print(f"other numbers moved: {len(worst_rel)}; largest relative changes:")
for w in worst_rel[:int(os.environ.get("TOP","25"))]:
    print("  %.3g  %s  %s  %r -> %r" % w)
