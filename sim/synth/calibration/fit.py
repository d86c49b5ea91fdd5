#!/usr/bin/env python3
"""fit.py [cal.csv] : least-squares fits of the osu018 calibration.
delay_ns = min period of the one reg->reg path (clk->Q + logic + setup);
comb area um^2 = area less the DFFs (96 um^2 each). Fits minimise the
relative error (rows weighted by 1/y); each line gives the coefficients and
the error: rms and max relative, and the max absolute error."""
import csv, math, sys

rows = list(csv.DictReader(open(sys.argv[1] if len(sys.argv) > 1 else "cal.csv")))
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
    return c

def powfit(name, sel, feats, fnames, target, label):
    """log y = log c + sum a_i log x_i"""
    pts = [r for r in rows if sel(r) and f(r, target)]
    X = [[1.0] + [math.log(v) for v in feats(r)] for r in pts]; y = [f(r, target) for r in pts]
    c = lstsq(X, [math.log(t) for t in y])
    pred = [math.exp(sum(ci * xi for ci, xi in zip(c, x))) for x in X]
    report(name, label, f"{math.exp(c[0]):.4g}" + "".join(f" * {fn}^{ci:.3f}" for ci, fn in zip(c[1:], fnames)), pred, y, len(pts))

K = lambda *k: (lambda r: r["kind"] in k)
W1 = lambda r: f(r, "p1"); W2 = lambda r: f(r, "p2") or f(r, "p1")
lg = math.log2
print("# multipliers (W1 x W2 unsigned 'mul', signed x unsigned 'smul'; W = sqrt(W1*W2))")
for ks in (("mul",), ("smul",), ("mul", "smul")):
    nm = "+".join(ks)
    fit(nm, K(*ks), lambda r: [1, lg(W1(r) * W2(r)) / 2], ["1", "log2(W)"], "delay_ns", "delay")
    fit(nm, K(*ks), lambda r: [1, math.sqrt(W1(r) * W2(r))], ["1", "W"], "delay_ns", "delay")
    fit(nm, K(*ks), lambda r: [W1(r) * W2(r)], ["W1*W2"], "comb_area_um2", "area")
    fit(nm, K(*ks), lambda r: [W1(r) * W2(r), W1(r) + W2(r)], ["W1*W2", "(W1+W2)"], "comb_area_um2", "area")
fit("mul>=8", lambda r: r["kind"] == "mul" and W1(r) >= 8, lambda r: [1, lg(W1(r) * W2(r)) / 2], ["1", "log2(W)"], "delay_ns", "delay")
print("# adders (W + W -> W+1), comparators a >= b, a >= constant")
for k in ("add", "cmp", "cmpc"):
    fit(k, K(k), lambda r: [1, lg(W1(r))], ["1", "log2(W)"], "delay_ns", "delay")
    fit(k, K(k), lambda r: [W1(r)], ["W"], "comb_area_um2", "area")
A = lambda r: f(r, "p1"); D = lambda r: f(r, "p2"); S = lambda r: f(r, "p3") or 0
print("# ROM, 2^A + 1 entries x D bits of a smooth function (cos sqrt), one read")
fit("rom", K("rom"), lambda r: [1, A(r)], ["1", "A"], "delay_ns", "delay")
fit("rom", K("rom"), lambda r: [1, A(r), lg(D(r))], ["1", "A", "log2(D)"], "delay_ns", "delay")
fit("rom", K("rom"), lambda r: [2 ** A(r) * D(r)], ["2^A*D"], "comb_area_um2", "area")
powfit("rom", K("rom"), lambda r: [2 ** A(r), D(r)], ["(2^A)", "D"], "comb_area_um2", "area")
print("# stage table: two reads T[i], T[i+1] + (r1-r0)*f (signed (D+1) x S) + round + add")
fit("romi", K("romi"), lambda r: [1, A(r), lg(max(D(r), S(r)))], ["1", "A", "log2(max(D,S))"], "delay_ns", "delay")
fit("romi", K("romi"), lambda r: [2 ** A(r) * D(r), D(r) * S(r)], ["2^A*D", "D*S"], "comb_area_um2", "area")
powfit("romi", K("romi"), lambda r: [2 ** A(r), D(r), S(r)], ["(2^A)", "D", "S"], "comb_area_um2", "area")
print("# the Blinn exp stage's end: a + 2^(s-1), >> s, s = (W - Y) + e (W-bit a, E-bit e, Y-bit y)")
fit("shr", K("shr"), lambda r: [1, lg(W1(r))], ["1", "log2(W)"], "delay_ns", "delay")
fit("shr", K("shr"), lambda r: [W1(r) * lg(W1(r))], ["W*log2(W)"], "comb_area_um2", "area")
print("# registers")
for r in rows:
    if r["kind"] in ("reg", "rege"):
        print(f"{r['kind']:6s} W={r['p1']}: reg->reg min period {r['delay_ns']} ns; {r['dff']} DFF, comb {r['comb_area_um2']} um^2")
tot = sum(f(r, "syn_wall_s") + f(r, "sta_wall_s") for r in rows)
print(f"# {len(rows)} cases, total wall {tot:.0f} s (yosys {sum(f(r, 'syn_wall_s') for r in rows):.0f} s, sta {sum(f(r, 'sta_wall_s') for r in rows):.0f} s); "
      f"slowest: " + ", ".join(f"{r['kind']} {r['p1']} {r['p2']} {r['p3']} {r['syn_wall_s']} s" for r in sorted(rows, key=lambda r: -f(r, 'syn_wall_s'))[:3]))
