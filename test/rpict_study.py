#!/usr/bin/env python3
"""rpict_study.py -- docs/rpict-study.md from the committed reference runs.

For every stock rpict run in test/data/ref/rpict-runs.tsv (fixture scenes and
the built-in models, option sets a-e, 128 and 256 pixels): raycost's predicted
rays (raycost estimate's method: a pass of about 128x128 priced to full size)
against the counting rpict's, and the predicted CPU seconds against the stock
rpict's, with the rpict time constants fitted leaving out the scene predicted
(raycost calibrate --rpict --runs).  Timings are of the machine in
test/data/ref/machine.txt.  Run from the project root: make rpict-study.
"""
import json, os, subprocess, sys, tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REF = os.path.join(ROOT, "test", "data", "ref")
FIX = os.path.join(ROOT, "..", "shared", "fixtures")
RAYCOST = os.path.join(ROOT, "raycost")
SETS = {"a": "-ab 0", "b": "-ab 1", "c": "-ab 2 -aa .15 -ar 128 -ad 1024 -as 256",
        "d": "-ab 1 -aa 0 -ad 64 -as 0 -ps 1", "e": "-ab 0 -ps 1 -dt 0 -ds 0 -dr 0"}


def table(name):
    rows = []
    with open(os.path.join(REF, name)) as f:
        head = f.readline().rstrip("\n").split("\t")
        for line in f:
            rows.append(dict(zip(head, line.rstrip("\n").split("\t"))))
    return rows


def model_octrees(tmp):
    for m in table("models.tsv"):
        rad, oct = os.path.join(tmp, m["model"] + ".rad"), os.path.join(tmp, m["model"] + ".oct")
        subprocess.run([RAYCOST, "model", m["model"], "-o", rad], check=True)
        with open(oct, "wb") as f:
            subprocess.run([RAYCOST, "oconv", "-f", rad], stdout=f, check=True)


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "docs", "rpict-study.md")
    counts = {}
    for src, t in (("fixture", "rpict-counts-fixtures.tsv"), ("model", "rpict-counts-models.tsv")):
        for r in table(t):
            counts[(src, r["scene"], r["set"], r["res"])] = float(r["calls"])
    key = lambda r: (r["source"], r["scene"], r["set"], r["res"])
    runs = [r for r in table("rpict-runs.tsv") if r["build"] == "stock" and r["status"] == "done"
            and r["res"] in ("128", "256", "1024x768") and key(r) in counts]
    tmp = tempfile.mkdtemp(prefix="raycost-study-")
    model_octrees(tmp)
    lines = []
    for r in runs:
        words = r["command"].split()
        octname = os.path.basename(words[-1])
        oct = (os.path.join(FIX, "octrees", octname) if r["source"] == "fixture"
               else os.path.join(tmp, octname))
        lines.append("%s %s %s\n" % (r["cpu_s"], " ".join(words[:-1]), oct))
    runfile = os.path.join(tmp, "runs.txt")
    with open(runfile, "w") as f:
        f.writelines(lines)
    if os.environ.get("STUDY_FROM"):            # a fit saved by STUDY_JSON: no rerun
        fit = json.load(open(os.environ["STUDY_FROM"]))
        if len(fit["runs"]) != len(runs):
            sys.exit("%s: %d runs, the tables have %d" % (os.environ["STUDY_FROM"],
                                                           len(fit["runs"]), len(runs)))
        write(out, runs, counts, key, fit)
        return
    res = subprocess.run([RAYCOST, "calibrate", "--rpict", "rpict", "--runs", runfile, "--json",
                          "-o", os.path.join(tmp, "calib.json")], cwd=os.path.join(FIX, "scenes"),
                         capture_output=True, text=True)
    if res.returncode != 0:
        sys.exit("raycost calibrate failed: " + res.stderr)
    fit = json.loads(res.stdout)
    if os.environ.get("STUDY_JSON"):            # the fit and its features, for analysis
        with open(os.environ["STUDY_JSON"], "w") as f:
            f.write(res.stdout)
    write(out, runs, counts, key, fit)


def by_group(runs, fit, key):
    """The CPU errors' median by scene and by option set: where they go."""
    groups = {}
    for r, p in zip(runs, fit["runs"]):
        dt = p["predicted_seconds"] / float(r["cpu_s"]) - 1
        groups.setdefault(("scene", r["source"] + " " + r["scene"]), []).append(dt)
        groups.setdefault(("set", r["set"]), []).append(dt)
    text = "| by | group | runs | median CPU error | within 25 % |\n|---|---|---|---|---|\n"
    for (by, name), v in sorted(groups.items()):
        v.sort()
        text += "| %s | %s | %d | %+.1f %% | %d |\n" % (by, name, len(v), 100 * v[len(v) // 2],
                                                      sum(1 for x in v if abs(x) <= 0.25))
    return text + "\n"


def write(out, runs, counts, key, fit):
    rows, nr, nt, errs, big = [], 0, 0, [], []
    for r, p in zip(runs, fit["runs"]):
        meas = counts[key(r)]
        dr = p["rays"] / meas - 1
        dt = p["predicted_seconds"] / float(r["cpu_s"]) - 1
        nr += abs(dr) <= 0.15
        nt += abs(dt) <= 0.25
        errs.append(abs(dt))
        est = p.get("estimate_seconds", 0)
        share = est / float(r["cpu_s"])
        if r["res"] == "1024x768":
            big.append(share)
        rows.append("| %s | %s | %s | %dx%d | %.0f | %.0f | %+.1f %% %s | %.3f | %.3f | %+.1f %% %s "
                    "| %.3f | %.1f %% %s |"
                    % (r["source"], r["scene"], r["set"], p["xres"], p["yres"], meas, p["rays"],
                       100 * dr, "" if abs(dr) <= 0.15 else "**miss**", float(r["cpu_s"]),
                       p["predicted_seconds"], 100 * dt, "" if abs(dt) <= 0.25 else "**miss**",
                       est, 100 * share,
                       "**over**" if r["res"] == "1024x768" and share > 0.02 else ""))
    errs.sort()
    med = errs[len(errs) // 2] if errs else 0
    with open(out, "w") as f:
        f.write("# Predicting rpict: rays and CPU seconds against real renders\n\n")
        f.write("Made by `make rpict-study` (test/rpict_study.py) from the committed reference "
                "runs in test/data/ref/ (their README says how they were made: a counting and a "
                "stock build of Radiance %s). Machine: see test/data/ref/machine.txt.\n\n"
                % open(os.path.join(REF, "radiance.txt")).readline().strip())
        f.write("Predicted rays: `raycost estimate`'s method (docs/calibration.md, \"Predicting "
                "rpict\"). Predicted seconds: this machine's rpict constants fitted on all the "
                "other scenes' runs (leave-one-scene-out), applied to the predicted counts.\n\n")
        f.write("Option sets: " + "; ".join("%s `%s`" % (k, v) for k, v in SETS.items()) + ".\n\n")
        f.write("Rays within 15 %%: %d of %d; CPU seconds within 25 %%: %d of %d; median CPU "
                "error %.1f %%. Fit on all runs: CPU s = %.3g + %.3g/primary + %.3g/shadow + "
                "%.3g/diffuse + %.3g/other ray + %.3g/cell + %.3g/test + %.3g/record + "
                "%.3g/potential + %.3g/scene word + %.3g/pixel sample + %.3g/lookup + "
                "%.3g/instance entered.\n\n"
                % (nr, len(rows), nt, len(rows), 100 * med, fit["c0"], fit["c_primary"],
                   fit["c_shadow"], fit["c_diffuse"], fit["c_other"], fit["c_cell"], fit["c_test"],
                   fit["c_record"], fit["c_potential"], fit.get("c_word", 0),
                   fit.get("c_input", 0), fit.get("c_lookup", 0), fit.get("c_instance", 0)))
        f.write("rpict's CPU seconds are the least of every timing of the run on record: the "
                "first (test/data/ref/rpict-runs.tsv) and the later ones of "
                "test/data/ref/rpict-retime.tsv (test/ref/retime.py), made because timings "
                "beside other jobs ran up to 1.7 times the quiet figure.\n\n")
        f.write(by_group(runs, fit, key))
        big.sort()
        if big:
            f.write("The estimate's own time (the last two columns: seconds, and their share of "
                    "rpict's CPU seconds) at 1024x768: at most 2 %% in %d of %d runs, median "
                    "%.1f %%; **over** marks the others.  Timed on the same shared machine as "
                    "the study ran, beside other jobs.\n\n"
                    % (sum(1 for b in big if b <= 0.02), len(big), 100 * big[len(big) // 2]))
        f.write("| source | scene | set | size | rpict rays | predicted | error | rpict CPU s "
                "| predicted | error | estimate s | of rpict |\n"
                "|---|---|---|---|---|---|---|---|---|---|---|---|\n")
        f.write("\n".join(rows) + "\n")
    print("wrote %s: rays %d/%d within 15 %%, seconds %d/%d within 25 %%, median %.1f %%"
          % (out, nr, len(rows), nt, len(rows), 100 * med))


if __name__ == "__main__":
    main()
