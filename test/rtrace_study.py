#!/usr/bin/env python3
"""rtrace_study.py -- docs/rtrace-study.md from the committed rtrace reference runs.

For every row of test/data/ref/rtrace-counts.tsv (fixture scenes, sensor grids
and view rays, option sets I0 I1 I2 hb/hbl v0 v1; made by test/ref/rtrace.sh):
raycost's predicted rays (raycost estimate --rtrace's method: samples of the
input rays traced with the policy, records extrapolated) against the counting
rtrace's, and the predicted CPU seconds against the stock rtrace's
(test/data/ref/rtrace-cpu.tsv), with the rtrace time constants fitted leaving
out the scene predicted (raycost calibrate --rtrace --runs) on the other
scenes' runs and the built-in models' calibration runs
(test/data/ref/rtrace-cpu-models.tsv: what `raycost calibrate --rtrace`
runs on this machine).  Timings are of
the machine in test/data/ref/machine.txt.  Run from the project root:
make rtrace-study.
"""
import json, os, subprocess, sys, tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REF = os.path.join(ROOT, "test", "data", "ref")
PTS = os.path.join(ROOT, "test", "data", "rtrace")
FIX = os.path.join(ROOT, "..", "shared", "fixtures")
RAYCOST = os.path.join(ROOT, "raycost")
RAYS_TOL, CPU_TOL = 0.15, 0.25


def table(name):
    with open(os.path.join(REF, name)) as f:
        head = f.readline().rstrip("\n").split("\t")
        return [dict(zip(head, line.rstrip("\n").split("\t"))) for line in f if line.strip()]


def job(r):
    """The rtrace options, octree and points of a row (absolute paths)."""
    return (r["options"], os.path.join(FIX, "octrees", r["scene"] + ".oct"),
            os.path.join(PTS, "%s.%s" % (r["scene"], r["input"])))


def predicted_rays(r):
    """raycost estimate --rtrace for a row the fit has no timing of."""
    opts, oct, pts = job(r)
    res = subprocess.run([RAYCOST, "estimate", "--rtrace"] + opts.split() +
                         ["-c", "/dev/null", oct, "--points", pts, "--json", "-q"],
                         capture_output=True, text=True, check=True)
    return json.loads(res.stdout)["render"]["rays"]


def model_lines(tmp):
    """The built-in models' calibration runs as --runs lines (inputs made anew)."""
    res = subprocess.run([RAYCOST, "calibrate", "--rtrace", "rtrace", "--inputs",
                          os.path.join(tmp, "models")], capture_output=True, text=True)
    if res.returncode != 0:
        sys.exit("raycost calibrate --inputs failed: " + res.stderr)
    d = res.stdout.strip()
    return ["%s rtrace -h %s %s/%s.oct < %s/%s.%s.pts\n" % (m["cpu_s"], m["options"], d, m["model"],
                                                          d, m["model"], m["input"])
            for m in table("rtrace-cpu-models.tsv")]


def fit(timed, tmp):
    lines = []
    for r, c in timed:
        opts, oct, pts = job(r)
        lines.append("%s rtrace %s %s < %s\n" % (c["cpu_s"], opts, oct, pts))
    lines += model_lines(tmp)
    runfile = os.path.join(tmp, "runs.txt")
    with open(runfile, "w") as f:
        f.writelines(lines)
    res = subprocess.run([RAYCOST, "calibrate", "--rtrace", "rtrace", "--runs", runfile,
                          "--json", "-o", os.path.join(tmp, "calib.json")],
                         capture_output=True, text=True)
    if res.returncode != 0:
        sys.exit("raycost calibrate failed: " + res.stderr)
    return json.loads(res.stdout)


def pct(x):
    return "%+.1f %%" % (100 * x)


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "docs", "rtrace-study.md")
    if not os.path.isdir(os.path.join(FIX, "octrees")):
        sys.exit("rtrace_study.py: ../shared/fixtures/octrees not found")
    cpu = {(c["case"], c["scene"]): c for c in table("rtrace-cpu.tsv")}
    # the fixture scenes' rows only: a built-in model's (conference) has no
    # fixture octree, and the fit leaves whole fixture scenes out
    rows = [r for r in table("rtrace-counts.tsv") if os.path.exists(job(r)[1])]
    timed = [(r, cpu[(r["case"], r["scene"])]) for r in rows
             if cpu.get((r["case"], r["scene"]), {}).get("status") == "done"
             and float(cpu[(r["case"], r["scene"])]["cpu_s"]) > 0]
    tmp = tempfile.mkdtemp(prefix="raycost-rtstudy-")
    res = fit(timed, tmp)
    if "--fit-json" in sys.argv:
        open(sys.argv[sys.argv.index("--fit-json") + 1], "w").write(json.dumps(res))
    by_row = {(r["case"], r["scene"]): p for (r, _), p in zip(timed, res["runs"])}
    models = res["runs"][len(timed):]
    lines, nr, nt, ntimed, errs = [], 0, 0, 0, []
    for r in rows:
        key = (r["case"], r["scene"])
        p = by_row.get(key)
        meas = float(r["calls"])
        rays = p["rays"] if p else predicted_rays(r)
        if meas > 0:
            dr = rays / meas - 1
            rok = abs(dr) <= RAYS_TOL
            rtext = pct(dr)
        else:
            rok = rays == 0
            rtext = "(both none)" if rok else "(rtrace none)"
        nr += rok
        c = cpu.get(key)
        if p:
            dt = p["predicted_seconds"] / p["cpu_seconds"] - 1
            tok = abs(dt) <= CPU_TOL
            nt += tok
            ntimed += 1
            errs.append(abs(dt))
            ctext = "%.3f | %.3f | %s%s" % (p["cpu_seconds"], p["predicted_seconds"], pct(dt),
                                            "" if tok else " **miss**")
        else:
            ctext = "%s | | " % (c["status"] if c else "not run")
        lines.append("| %s | %s | %s | %.0f | %.0f | %s%s | %s |"
                     % (r["scene"], r["case"], r["input"], meas, rays, rtext,
                        "" if rok else " **miss**", ctext))
    errs.sort()
    med = errs[len(errs) // 2] if errs else 0
    mlines, nm = [], 0
    for m, p in zip(table("rtrace-cpu-models.tsv"), models):
        dt = p["predicted_seconds"] / p["cpu_seconds"] - 1
        nm += abs(dt) <= CPU_TOL
        mlines.append("| %s | %s | %s %s | %.0f | %.3f | %.3f | %s%s |"
                      % (m["model"], m["options"], m["input"], m["input_rays"], p["rays"],
                         p["cpu_seconds"], p["predicted_seconds"], pct(dt),
                         "" if abs(dt) <= CPU_TOL else " **miss**"))
    radiance = "master"
    for line in open(os.path.join(REF, "radiance.txt")):
        if line.startswith("commit"):
            radiance = line.split()[1][:12]
    with open(out, "w") as f:
        f.write("# Predicting rtrace: rays and CPU seconds against real runs\n\n")
        f.write("Made by `make rtrace-study` (test/rtrace_study.py) from the committed "
                "reference runs: rays from test/data/ref/rtrace-counts.tsv (the counting "
                "rtrace), CPU seconds from test/data/ref/rtrace-cpu.tsv (the stock rtrace, "
                "child rusage, under nice -n 19, one run at a time); both made by "
                "test/ref/rtrace.sh with Radiance %s on the machine of "
                "test/data/ref/machine.txt. Inputs: the sensor grids and view rays of "
                "test/data/rtrace/ (docs/rtrace.md says how they are made).\n\n" % radiance)
        f.write("Predicted rays: `raycost estimate --rtrace`'s method (docs/rtrace.md, "
                "\"Prediction\"). Predicted seconds: rtrace constants fitted by `raycost "
                "calibrate --rtrace --runs` on the other scenes' runs and the built-in models' "
                "calibration runs (leave-one-scene-out), applied to the predicted counts. Targets: rays within %d %%, CPU within "
                "%d %%, median CPU error at most 10 %%.\n\n" % (100 * RAYS_TOL, 100 * CPU_TOL))
        f.write("**Rays within %d %%: %d of %d; CPU seconds within %d %%: %d of %d; median CPU "
                "error %.1f %%.** Fit on all runs: CPU s = %.3g + %.3g/primary + %.3g/shadow + "
                "%.3g/diffuse + %.3g/other ray + %.3g/cell + %.3g/test + %.3g/record + "
                "%.3g/potential + %.3g/scene word + %.3g/input ray + %.3g/ambient lookup.\n\n"
                % (100 * RAYS_TOL, nr, len(rows), 100 * CPU_TOL, nt, ntimed, 100 * med,
                   res["c0"], res["c_primary"], res["c_shadow"], res["c_diffuse"],
                   res["c_other"], res["c_cell"], res["c_test"], res["c_record"],
                   res["c_potential"], res["c_word"], res["c_input"], res["c_lookup"]))
        f.write("| scene | case | input | rtrace rays | predicted | error | rtrace CPU s "
                "| predicted | error |\n|---|---|---|---:|---:|---:|---:|---:|---:|\n")
        f.write("\n".join(lines) + "\n")
        f.write("\n## The built-in models' calibration runs\n\n"
                "What `raycost calibrate --rtrace rtrace` runs on this machine "
                "(test/data/ref/rtrace-cpu-models.tsv), in the same fit, each predicted "
                "leaving its model out: %d of %d within %d %%. Rays here are predicted "
                "from samples, as for a --runs job.\n\n" % (nm, len(mlines), 100 * CPU_TOL))
        f.write("| model | options | input | predicted rays | rtrace CPU s | predicted | error "
                "|\n|---|---|---|---:|---:|---:|---:|\n")
        f.write("\n".join(mlines) + "\n")
    print("wrote %s: rays %d/%d within %d %%, seconds %d/%d within %d %%, median %.1f %%"
          % (out, nr, len(rows), 100 * RAYS_TOL, nt, ntimed, 100 * CPU_TOL, 100 * med))


if __name__ == "__main__":
    main()
