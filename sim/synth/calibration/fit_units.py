#!/usr/bin/env python3
"""fit_units.py [--md] [--held a,b] [--factors FILE] LOBEFX [units/*.json] : the area model's per-kind factors
(core/rtl/area_model.hpp), fitted to the stages' areas the flow measured on
every named configuration and example plan (units.sh), and the model
against the flow for every unit.

The model's block areas for each measured plan come from `LOBEFX plan ...
--target asic-osu018 --json` at the same clock (timing.stages[].area_blocks_um2:
the block fits' sums by kind, before the factors); a plan whose pipeline is
not the one measured is left out of the fit and named (measure it again with
units.sh). plan takes no named configuration: for those, the model's
estimate in the flow's JSON (the lobefx that measured it).

The fit: every stage's measured area = sum over kinds of factor * block
area, least squares on the relative error (rows weighted 1 / area). Held
out: each unit is predicted by the factors fitted to the other units'
stages (leave one unit out, all its depths together), and by the factors
fitted without any of the HELD units (--held a,b,...; default the plans
glossmap-mixed, mixed, tuned).
--factors FILE: the factors fitted on all units written as CSV (kind,factor),
the file the build generates the area model's factors from
(area_factors.csv beside this script)."""
import glob, json, math, os, subprocess, sys

CONFIGS = ("default", "narrow", "minimal")
CHORD_CONFIGS = ("default", "narrow")  # minimal is dot mode
KINDS = ["mul", "cmul", "smul", "interp", "table", "adder", "compare", "reg", "square"]
# Kinds fitted (one factor each group); the others keep FIXED factors: a
# register bit is the calibrated flip-flop and enable mux, and the adders and
# comparisons are too small a part of any stage for the fit to tell apart.
GROUPS = [("mul",), ("cmul",), ("smul",), ("square",), ("interp",), ("table",)]
FIXED = {"adder": 1.0, "compare": 1.0, "reg": 1.0}

args = sys.argv[1:]
md = "--md" in args
if md: args.remove("--md")
held = ["glossmap-mixed", "mixed", "tuned"]
factors_out = None
if "--factors" in args:
    i = args.index("--factors"); factors_out = args[i + 1]; del args[i:i + 2]
if "--held" in args:
    i = args.index("--held"); held = args[i + 1].split(","); del args[i:i + 2]
lobefx = args[0]
here = os.path.dirname(os.path.abspath(__file__))
root = os.path.abspath(os.path.join(here, "../../.."))
files = sorted(args[1:] or glob.glob(os.path.join(here, "units", "*.json")))


def plan_json(j):
    cmd = [lobefx, "plan"]
    if j["scene"] and j["scene"] != "<built-in>":
        cmd.append(j["scene"] if os.path.isabs(j["scene"]) else os.path.join(root, j["scene"]))
    if j["pipeline"]:
        cmd += ["--clock-mhz", str(j["pipeline"]["clock_mhz"])]
    cmd += ["--target", "asic-osu018", "--json"]
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)


def same_pipeline(a, b):
    if not a or not b: return a == b
    return all(a[k] == b[k] for k in ("cuts", "skid_outputs", "slices"))


units = []  # {name, depth, stages: [(measured area, [block by kind], measured regs, model regs)], flow, model}
for f in files:
    j = json.load(open(f))
    base = os.path.basename(f)[:-5]
    name, depth = base.rsplit("_", 1)
    if j["scene"] is None and j["unit"] in CONFIGS:
        # plan takes no named configuration: the model's estimate the flow's JSON holds
        t = j["model"]
        if "area_blocks_um2" not in t["stages"][0]:
            print(f"# {base}: measured by a lobefx without the stages' block areas: left out (run units.sh again)")
            continue
    else:
        p = plan_json(j)
        if not same_pipeline(p["pipeline"], j["pipeline"]):
            print(f"# {base}: the plan's pipeline is not the one measured: left out (run units.sh again)")
            continue
        t = p["timing"]
    stages = []
    for s in j["stages"]:
        m = [e for e in t["stages"] if "u_" + e["name"] == s["name"]]
        if not m: continue  # lobefx_top's own cells
        m = m[0]
        b = dict(m["area_blocks_um2"])
        if "square" not in b and j["unit"] in CHORD_CONFIGS:
            # measured before the chord squares had a kind of their own: their smul is the squares
            b["square"], b["smul"] = b["smul"], 0.0
        stages.append({"name": s["name"], "area": s["area_um2"], "blocks": [b.get(k, 0.0) for k in KINDS],
                       "regs": s["registers"], "model_regs": m["register_bits"], "delay": s["delay_ns"],
                       "model_delay": m["delay_ns"]})
    units.append({"name": name, "depth": depth, "stages": stages, "area": j["area_um2"], "fmax": j["fmax_mhz"],
                  "model_fmax": t["fmax_mhz"], "model_area": t["area_um2"],
                  "top": j["area_um2"] - sum(s["area_um2"] for s in j["stages"] if any(x["name"] == s["name"] for x in stages))})


def lstsq(X, y):
    n = len(X[0])
    A = [[sum(x[i] * x[j] for x in X) for j in range(n)] for i in range(n)]
    b = [sum(x[i] * t for x, t in zip(X, y)) for i in range(n)]
    for i in range(n):
        p = max(range(i, n), key=lambda r: abs(A[r][i])); A[i], A[p] = A[p], A[i]; b[i], b[p] = b[p], b[i]
        if abs(A[i][i]) < 1e-12: continue
        for r in range(n):
            if r != i:
                m = A[r][i] / A[i][i]; A[r] = [a - m * c for a, c in zip(A[r], A[i])]; b[r] -= m * b[i]
    return [b[i] / A[i][i] if abs(A[i][i]) > 1e-12 else 1.0 for i in range(n)]


def grouped(blocks):
    return [sum(blocks[KINDS.index(k)] for k in g) for g in GROUPS]


def fixed(blocks):
    return sum(f * blocks[KINDS.index(k)] for k, f in FIXED.items())


def fit(us):
    X, y = [], []
    for u in us:
        for s in u["stages"]:
            # Rows weighted by the unit's area over the stage's: each unit's total counts alike.
            w = 1.0 / u["area"]
            X.append([v * w for v in grouped(s["blocks"])]); y.append((s["area"] - fixed(s["blocks"])) * w)
    return lstsq(X, y)


def stage_pred(s, c):
    return sum(ci * v for ci, v in zip(c, grouped(s["blocks"]))) + fixed(s["blocks"])


def predict(u, c):
    return sum(stage_pred(s, c) for s in u["stages"])


c_all = fit(units)
names = sorted({u["name"] for u in units})
loo = {n: fit([u for u in units if u["name"] != n]) for n in names}
c_held = fit([u for u in units if u["name"] not in held])

if factors_out:
    with open(factors_out, "w") as out:
        out.write("kind,factor\n")
        for g, ci in zip(GROUPS, c_all):
            for k in g:
                out.write(f"{k},{ci:.3f}\n")
        for k, v in FIXED.items():
            out.write(f"{k},{v:.3f}\n")
print("# factors (area_model.hpp kinds; measured stage area = sum factor * block fits), all units:")
for g, ci in zip(GROUPS, c_all):
    print(f"  {'+'.join(g):16s} {ci:.4f}")
for k, v in FIXED.items():
    print(f"  {k:16s} {v:.4f} (fixed)")
print(f"# fitted without {', '.join(held)}: " + ", ".join(f"{'+'.join(g)} {ci:.3f}" for g, ci in zip(GROUPS, c_held)))
print(f"# {len(units)} measured units ({sum(len(u['stages']) for u in units)} stages)")
print("# per unit: measured area; the model today (the JSON's plan, the factors in the code); the fit on all units"
      " (in sample), on the others (leave one out), without the held units; registers measured / model")
print(f"{'unit':16s} {'depth':>7s} {'flow um2':>9s} {'code':>7s} {'all':>7s} {'loo':>7s} {'held':>7s}  {'regs':>9s}"
      f"  {'flow MHz':>8s} {'model':>7s}")
worst = {"code": 0, "all": 0, "loo": 0, "held_out": 0, "fmax": 0}
for u in units:
    top = u["top"]
    e = lambda a: 100 * (a - u["area"]) / u["area"]
    code, a_all, a_loo, a_held = u["model_area"], predict(u, c_all) + top, predict(u, loo[u["name"]]) + top, predict(u, c_held) + top
    rf, rm = sum(s["regs"] for s in u["stages"]), sum(s["model_regs"] for s in u["stages"])
    fe = 100 * (u["model_fmax"] - u["fmax"]) / u["fmax"]
    worst["code"] = max(worst["code"], abs(e(code))); worst["all"] = max(worst["all"], abs(e(a_all)))
    worst["loo"] = max(worst["loo"], abs(e(a_loo))); worst["fmax"] = max(worst["fmax"], abs(fe))
    if u["name"] in held: worst["held_out"] = max(worst["held_out"], abs(e(a_held)))
    print(f"{u['name']:16s} {u['depth']:>7s} {u['area']:9.0f} {e(code):+6.1f}% {e(a_all):+6.1f}% {e(a_loo):+6.1f}% "
          f"{e(a_held):+6.1f}%{'*' if u['name'] in held else ' '} {rf:4d}/{rm:4d}  {u['fmax']:8.1f} {fe:+6.1f}%")
print("# worst |error|: " + ", ".join(f"{k} {v:.1f}%" for k, v in worst.items()) + "  (* held out of the 'held' fit)")
if md:  # the README's table: the model as the code has it against the flow
    print("| unit | depth | area µm²: flow | model | error | fmax MHz: flow | model | error |")
    print("|---|---|---|---|---|---|---|---|")
    for u in units:
        ea, ef = 100 * (u["model_area"] - u["area"]) / u["area"], 100 * (u["model_fmax"] - u["fmax"]) / u["fmax"]
        print(f"| {u['name']} | {u['depth']} | {u['area']:.0f} | {u['model_area']:.0f} | {ea:+.1f} % | {u['fmax']:.1f} | "
              f"{u['model_fmax']:.1f} | {ef:+.1f} % |")
    sys.exit(0)
print("# per stage, kind by kind (block fits' sums, um^2) and the measured area, for the kinds the model gets wrong:")
for u in units:
    for s in u["stages"]:
        pred = stage_pred(s, c_all)
        print(f"  {u['name']:14s} {u['depth']:>7s} {s['name']:8s} flow {s['area']:9.0f} fit {100*(pred-s['area'])/s['area']:+6.1f}%  "
              f"regs {s['regs']:4d}/{s['model_regs']:4d}  delay {s['delay'] or 0:6.3f}/{s['model_delay']:6.3f}  "
              + " ".join(f"{k}={v:.0f}" for k, v in zip(KINDS, s["blocks"]) if v))
