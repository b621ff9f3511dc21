"""same_tree.py REF OUT: the two report trees hold the same files with the
same bytes, but timing.json (wall times, by design) and, in the sensitivity
report's run directories (those with a sensitivity.csv), the keys of
summary.json that describe the process that ran the run: its wall times, the
compile cache's hit and the absolute path of the controller header it loaded
(docs/scale-out.md, "Merge"). Prints the number of files compared; exit 1
naming the first difference."""
import json
import os
import sys


def files(root):
    return sorted(os.path.relpath(os.path.join(d, f), root) for d, _, fs in os.walk(root) for f in fs)


def summary(path):  # a run of the sensitivity report: without what describes its process
    j = json.load(open(path))
    for k in ("wall_seconds", "sim_seconds_per_wall_second"):
        j.get("run", {}).pop(k, None)
    for k in ("cache_hit", "compile_seconds", "header"):
        j.get("controller", {}).pop(k, None)
    return j


def main(ref, out):
    for d in (ref, out):
        if not os.path.isdir(d):
            print("not a directory:", d)
            return 1
    a, b = files(ref), files(out)
    if a != b:
        print("files differ:", sorted(set(a) ^ set(b)))
        return 1
    n = 0
    for f in a:
        if os.path.basename(f) == "timing.json":
            continue
        p, q = os.path.join(ref, f), os.path.join(out, f)
        if os.path.basename(f) == "summary.json" and os.path.exists(os.path.join(os.path.dirname(p), "sensitivity.csv")):
            if summary(p) != summary(q):
                print("differs:", f)
                return 1
        elif open(p, "rb").read() != open(q, "rb").read():
            print("differs:", f)
            return 1
        n += 1
    print(n)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
