#!/usr/bin/env python3
"""retime.py -- time the stock rpict's reference runs again; keep the least.

    RADBIN=<stock bin> python3 test/ref/retime.py [PASS-NAME] [--sets abcde] [--max S]

CPU seconds measured on a shared machine are inflated by whatever else runs
beside them (caches, the host's other threads): the same render has been
measured at 1.4-1.7 times its quiet time.  Contention only ever adds time, so
the least of several timings made at different moments is the best figure.
This script runs every stock row of test/data/ref/rpict-runs.tsv at the study's
sizes again (same command, same folder, one at a time, the child's rusage from
cputime.c), appends each timing to test/data/ref/rpict-retime.tsv (pass name,
date, the 1-minute load average before the run), and lowers cpu_s, user_s and
sys_s in rpict-runs.tsv and the rpict-cpu-*.tsv tables where the new timing is
less.  Model octrees are made with RAYCOST's oconv (byte-identical to real
oconv's; test/data/ref/models.tsv has their hashes).  Resumable: a row timed in
this pass already is skipped.
"""
import os, subprocess, sys, tempfile, time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
REF = os.path.join(ROOT, "test", "data", "ref")
FIX = os.path.join(ROOT, "..", "shared", "fixtures")
RAYCOST = os.environ.get("RAYCOST", os.path.join(ROOT, "raycost"))
SIZES = ("128", "256", "1024x768")


def read(name):
    with open(os.path.join(REF, name)) as f:
        head = f.readline().rstrip("\n").split("\t")
        return head, [dict(zip(head, l.rstrip("\n").split("\t"))) for l in f]


def write(name, head, rows):
    tmp = os.path.join(REF, name + ".new")
    with open(tmp, "w") as f:
        f.write("\t".join(head) + "\n")
        for r in rows:
            f.write("\t".join(r[h] for h in head) + "\n")
    os.replace(tmp, os.path.join(REF, name))


def model_dir(work):
    for m in read("models.tsv")[1]:
        rad, oct = os.path.join(work, m["model"] + ".rad"), os.path.join(work, m["model"] + ".oct")
        subprocess.run([RAYCOST, "model", m["model"], "-o", rad], check=True)
        with open(oct, "wb") as f:
            subprocess.run([RAYCOST, "oconv", "-f", rad], stdout=f, check=True)
    return work


def time_one(cputime, radbin, cwd, words, work):
    out = os.path.join(work, "t")
    with open(os.devnull, "wb") as null:
        subprocess.run([cputime, out, os.path.join(radbin, words[0])] + words[1:], cwd=cwd,
                       stdout=null, stderr=null, check=False)
    user, sys_, wall, status = open(out).read().split()[:4]
    if int(status) != 0:
        return None
    return float(user), float(sys_), float(wall)


def main():
    args = sys.argv[1:]
    name = args[0] if args and not args[0].startswith("--") else time.strftime("%Y-%m-%dT%H")
    sets = args[args.index("--sets") + 1] if "--sets" in args else "abcde"
    most = float(args[args.index("--max") + 1]) if "--max" in args else 1e9
    radbin = os.environ.get("RADBIN")
    if not radbin:
        sys.exit("retime.py: set RADBIN to the stock Radiance bin folder")
    os.environ["RAYPATH"] = os.environ.get("RAYPATH", ".:" + os.path.join(radbin, "..", "lib"))
    work = tempfile.mkdtemp(prefix="retime-")
    cputime = os.path.join(work, "cputime")
    subprocess.run(["cc", "-O2", "-std=c11", "-o", cputime,
                    os.path.join(ROOT, "test", "ref", "cputime.c")], check=True)
    models = model_dir(work)
    logname = os.path.join(REF, "rpict-retime.tsv")
    done = set()
    if not os.path.exists(logname):
        with open(logname, "w") as f:
            f.write("pass\tdate\tload1\tsource\tscene\tset\tres\tuser_s\tsys_s\tcpu_s\twall_s\n")
    for r in read("rpict-retime.tsv")[1]:
        if r["pass"] == name:
            done.add((r["source"], r["scene"], r["set"], r["res"]))
    head, runs = read("rpict-runs.tsv")
    todo = [r for r in runs if r["build"] == "stock" and r["status"] == "done"
            and r["res"] in SIZES and r["set"] in sets and float(r["cpu_s"]) <= most
            and (r["source"], r["scene"], r["set"], r["res"]) not in done]
    for r in todo:
        words = r["command"].split()
        cwd = os.path.join(FIX, "scenes") if r["source"] == "fixture" else models
        load = os.getloadavg()[0]
        t = time_one(cputime, radbin, cwd, words, work)
        if t is None:
            print("retime.py: failed: %s" % r["command"], file=sys.stderr)
            continue
        with open(logname, "a") as f:
            f.write("%s\t%s\t%.2f\t%s\t%s\t%s\t%s\t%.6f\t%.6f\t%.6f\t%.6f\n" % (
                name, time.strftime("%Y-%m-%dT%H:%M"), load, r["source"], r["scene"], r["set"],
                r["res"], t[0], t[1], t[0] + t[1], t[2]))
        print("%-8s %-10s %s %-8s %9.3f -> %9.3f (load %.1f)" % (
            r["source"], r["scene"], r["set"], r["res"], float(r["cpu_s"]), t[0] + t[1], load),
            flush=True)
    least()


def least():
    """Lower every table's CPU figures to the least timing on record."""
    best = {}
    for r in read("rpict-retime.tsv")[1]:
        k = (r["source"], r["scene"], r["set"], r["res"])
        if k not in best or float(r["cpu_s"]) < best[k][2]:
            best[k] = (float(r["user_s"]), float(r["sys_s"]), float(r["cpu_s"]))
    head, runs = read("rpict-runs.tsv")
    for r in runs:
        k = (r["source"], r["scene"], r["set"], r["res"])
        if r["build"] == "stock" and r["status"] == "done" and k in best \
                and best[k][2] < float(r["cpu_s"]):
            r["cpu_s"] = "%.6f" % best[k][2]
    write("rpict-runs.tsv", head, runs)
    for src, name in (("fixture", "rpict-cpu-fixtures.tsv"), ("model", "rpict-cpu-models.tsv")):
        head, rows = read(name)
        for r in rows:
            k = (src, r["scene"], r["set"], r["res"])
            if k in best and best[k][2] < float(r["cpu_s"]):
                r["user_s"], r["sys_s"], r["cpu_s"] = ("%.6f" % v for v in best[k])
        write(name, head, rows)


if __name__ == "__main__":
    main()
