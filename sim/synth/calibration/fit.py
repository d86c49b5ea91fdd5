#!/usr/bin/env python3
"""fit.py [--json] [cal.csv] : least-squares fits of the osu018 calibration.
delay_ns = min period of the one reg->reg path (clk->Q + logic + setup);
comb area um^2 = area less the DFFs (96 um^2 each). Fits minimise the
relative error (rows weighted by 1/y); each line gives the coefficients and
the error: rms and max relative, and the max absolute error.
--json: the coefficients the delay and area model uses (TargetModel's field
names, each as the report prints it), which constants.py turns into the
model's constants at build time."""
import csv, json, math, sys

args = sys.argv[1:]
mode = args.pop(0) if args and args[0] == "--json" else "report"
rows = list(csv.DictReader(open(args[0] if args else "cal.csv")))
report_lines = []
print = lambda *a, **k: report_lines.append(" ".join(str(x) for x in a))  # the report, printed in report mode
used = {}  # TargetModel field -> the coefficient as printed


def use(names, values):
    for n, v in zip(names, values):
        used[n] = float(v)
f = lambda r, k: float(r[k]) if r.get(k) not in ("", None) else None

def lstsq(X, y):
    n = len(X[0])
    A = [[sum(x[i] * x[j] for x in X) for j in range(n)] for i in range(n)]
    b = [sum(x[i] * t for x, t in zip(X, y)) for i in range(n)]
    for i in range(n):
        p = max(range(i, n), key=lambda r: abs(A[r][i])); A[i], A[p] = A[p], A[i]; b[i], b[p] = b[p], b[i]
        for r in range(n):
            if r != i:
                m = A[r][i] / A[i][i]; A[r] = [a - m * c for a, c in zip(A[r], A[i])]; b[r] -= m * b[i]
    return [b[i] / A[i][i] for i in range(n)]

def report(name, label, terms, pred, y, n):
    rel = [(p - t) / t for p, t in zip(pred, y)]
    print(f"{name:6s} {label:5s} = {terms}\n{'':14s}n={n} rel rms {100*math.sqrt(sum(e*e for e in rel)/len(rel)):.1f}% "
          f"max {100*max(map(abs, rel)):.1f}%  abs max {max(abs(p - t) for p, t in zip(pred, y)):.3g}")

def fit(name, sel, feats, fnames, target, label):
    pts = [r for r in rows if sel(r) and f(r, target)]
    if len(pts) <= len(fnames): return
    X = [feats(r) for r in pts]; y = [f(r, target) for r in pts]
    c = lstsq([[xi / t for xi in x] for x, t in zip(X, y)], [1.0] * len(y))  # relative LSQ
    pred = [sum(ci * xi for ci, xi in zip(c, x)) for x in X]
    report(name, label, " + ".join(f"{ci:.4g}*{fn}" if fn != "1" else f"{ci:.4g}" for ci, fn in zip(c, fnames)), pred, y, len(pts))
    return [f"{ci:.4g}" for ci in c]

def powfit(name, sel, feats, fnames, target, label):
    """log y = log c + sum a_i log x_i"""
    pts = [r for r in rows if sel(r) and f(r, target)]
    X = [[1.0] + [math.log(v) for v in feats(r)] for r in pts]; y = [f(r, target) for r in pts]
    c = lstsq(X, [math.log(t) for t in y])
    pred = [math.exp(sum(ci * xi for ci, xi in zip(c, x))) for x in X]
    report(name, label, f"{math.exp(c[0]):.4g}" + "".join(f" * {fn}^{ci:.3f}" for ci, fn in zip(c[1:], fnames)), pred, y, len(pts))
    return [f"{math.exp(c[0]):.4g}"] + [f"{ci:.3f}" for ci in c[1:]]

K = lambda *k: (lambda r: r["kind"] in k)
W1 = lambda r: f(r, "p1"); W2 = lambda r: f(r, "p2") or f(r, "p1")
lg = math.log2
print("# multipliers (W1 x W2 unsigned 'mul', signed x unsigned 'smul'; W = sqrt(W1*W2))")
for ks in (("mul",), ("smul",), ("mul", "smul")):
    nm = "+".join(ks)
    d = fit(nm, K(*ks), lambda r: [1, lg(W1(r) * W2(r)) / 2], ["1", "log2(W)"], "delay_ns", "delay")
    fit(nm, K(*ks), lambda r: [1, math.sqrt(W1(r) * W2(r))], ["1", "W"], "delay_ns", "delay")
    fit(nm, K(*ks), lambda r: [W1(r) * W2(r)], ["W1*W2"], "comb_area_um2", "area")
    a = fit(nm, K(*ks), lambda r: [W1(r) * W2(r), W1(r) + W2(r)], ["W1*W2", "(W1+W2)"], "comb_area_um2", "area")
    if nm in ("mul", "smul"):
        use([nm + "_c0", nm + "_c1"], d)
        use([nm + "_a2", nm + "_a1"], a)
fit("mul>=8", lambda r: r["kind"] == "mul" and W1(r) >= 8, lambda r: [1, lg(W1(r) * W2(r)) / 2], ["1", "log2(W)"], "delay_ns", "delay")
print("# adders (W + W -> W+1), comparators a >= b, a >= constant")
for k in ("add", "cmp", "cmpc"):
    d = fit(k, K(k), lambda r: [1, lg(W1(r))], ["1", "log2(W)"], "delay_ns", "delay")
    a = fit(k, K(k), lambda r: [W1(r)], ["W"], "comb_area_um2", "area")
    if k in ("add", "cmpc"):
        use([k + "_c0", k + "_c1"], d)
        use([k + "_a1"], a)
A = lambda r: f(r, "p1"); D = lambda r: f(r, "p2"); S = lambda r: f(r, "p3") or 0
print("# ROM, 2^A + 1 entries x D bits of a smooth function (cos sqrt), one read")
fit("rom", K("rom"), lambda r: [1, A(r)], ["1", "A"], "delay_ns", "delay")
use(["rom_c0", "rom_ca", "rom_cd"], fit("rom", K("rom"), lambda r: [1, A(r), lg(D(r))], ["1", "A", "log2(D)"], "delay_ns", "delay"))
fit("rom", K("rom"), lambda r: [2 ** A(r) * D(r)], ["2^A*D"], "comb_area_um2", "area")
use(["rom_a0", "rom_ae", "rom_ad"], powfit("rom", K("rom"), lambda r: [2 ** A(r), D(r)], ["(2^A)", "D"], "comb_area_um2", "area"))
print("# stage table: two reads T[i], T[i+1] + (r1-r0)*f (signed (D+1) x S) + round + add")
use(["romi_c0", "romi_ca", "romi_cd"],
    fit("romi", K("romi"), lambda r: [1, A(r), lg(max(D(r), S(r)))], ["1", "A", "log2(max(D,S))"], "delay_ns", "delay"))
fit("romi", K("romi"), lambda r: [2 ** A(r) * D(r), D(r) * S(r)], ["2^A*D", "D*S"], "comb_area_um2", "area")
use(["romi_a0", "romi_aa", "romi_ad", "romi_as"],
    powfit("romi", K("romi"), lambda r: [2 ** A(r), D(r), S(r)], ["(2^A)", "D", "S"], "comb_area_um2", "area"))
print("# the Blinn exp stage's end: a + 2^(s-1), >> s, s = (W - Y) + e (W-bit a, E-bit e, Y-bit y)")
use(["shr_c0", "shr_c1"], fit("shr", K("shr"), lambda r: [1, lg(W1(r))], ["1", "log2(W)"], "delay_ns", "delay"))
fit("shr", K("shr"), lambda r: [W1(r) * lg(W1(r))], ["W*log2(W)"], "comb_area_um2", "area")
print("# registers")
for r in rows:
    if r["kind"] in ("reg", "rege"):
        print(f"{r['kind']:6s} W={r['p1']}: reg->reg min period {r['delay_ns']} ns; {r['dff']} DFF, comb {r['comb_area_um2']} um^2")
# A register's clock-to-Q + setup: the plain register's period; a register
# bit's area: the flip-flop and its share of the 8-bit load-enable block's mux.
reg = [r for r in rows if r["kind"] == "reg"][0]
rege = [r for r in rows if r["kind"] == "rege" and r["p1"] == "8"][0]
use(["t_reg"], [reg["delay_ns"]])
used["flop_area"] = float(reg["area_um2"]) / float(reg["dff"]) + float(rege["comb_area_um2"]) / float(rege["p1"])
tot = sum(f(r, "syn_wall_s") + f(r, "sta_wall_s") for r in rows)
print(f"# {len(rows)} cases, total wall {tot:.0f} s (yosys {sum(f(r, 'syn_wall_s') for r in rows):.0f} s, sta {sum(f(r, 'sta_wall_s') for r in rows):.0f} s); "
      f"slowest: " + ", ".join(f"{r['kind']} {r['p1']} {r['p2']} {r['p3']} {r['syn_wall_s']} s" for r in sorted(rows, key=lambda r: -f(r, 'syn_wall_s'))[:3]))

if mode == "report":
    sys.stdout.write("\n".join(report_lines) + "\n")
else:
    sys.stdout.write(json.dumps(used, indent=1) + "\n")
