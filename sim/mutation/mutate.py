#!/usr/bin/env python3
"""Mutation run over hdl/: single-point mutants of the RTL, each verilated at
run time and co-simulated against the C++ golden model on four scene plans.

Each mutant is a copy of hdl/ with one edit (an operator swapped, a
saturation or clamp dropped, a shift or index off by one, a constant
changed, a handshake broken). For each mutant and plan it runs

    lobefx cosim --scene PLAN --directed --stall 0.2 --gap 0.1

(cosim's default length and its stage scoreboard: every stage's output is
compared, not only y and out; --vectors N shortens it) with LOBEFX_HDL_DIR
pointing at the mutant (runtime_verilate.hpp) and a private cache
directory. A mutant is killed by the first plan whose run fails (a
mismatch at a stage or at the outputs, a lost or an extra output, or a hang
the watchdog stops: exit code 1 with a result); it survives when every plan
passes. It prints each mutant's fate, the
score (killed / mutants that can change behaviour) and the survivors, and
lists the known-equivalent mutants with the reason each cannot change an
output (they are run too: one that is killed is reported as misjudged).

Exit code: 0 when every mutant that can change behaviour is killed, 1 when
one survives or a known-equivalent one is killed, 2 on a tool error (the
unmutated RTL fails, a mutant's edit does not apply or does not build).

    python3 sim/mutation/mutate.py --lobefx build/sim/lobefx [-j 2] [--only ID]
"""
import argparse
import concurrent.futures
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
# In the order they are tried (a killed mutant stops at its first failing
# plan): the dot plan first, as it has the most stages (per-pixel n, a full R
# table, normalise on) and kills most.
SCENES = [
    os.path.join(HERE, "dot.toml"),                              # dot mode, per-pixel n, R over [0, 2)
    os.path.join(ROOT, "sim", "scenes", "mixed.toml"),           # chord, 4 materials, k up to 4, R range cut
    os.path.join(ROOT, "sim", "scenes", "glossmap.toml"),        # chord, per-pixel n, coef and out saturate
    os.path.join(ROOT, "sim", "scenes", "extreme.toml"),         # chord, n = 40000, B = 24, a deep R range cut
]

# (id, file, text, replacement, what). text must occur exactly once in file.
MUTANTS = [
    # lobefx_round.sv
    ("round-no-half", "lobefx_round.sv", "assign sum = {ext, v} + HALF;", "assign sum = {ext, v};",
     "every rounding truncates"),
    ("round-half-shift", "lobefx_round.sv", "1'b1} << (S - 1))", "1'b1} << S)",
     "half is one bit too high"),
    ("round-no-sign", "lobefx_round.sv", "assign ext = SIGNED ? v[WI-1] : 1'b0;", "assign ext = 1'b0;",
     "signed values rounded as unsigned"),
    # lobefx_stage_q.sv: stage 1
    ("q-chord-d0-sum", "lobefx_stage_q.sv", "assign d0 = enx - ehx;", "assign d0 = enx + ehx;",
     "N_x + H_x instead of N_x - H_x"),
    ("q-chord-no-d2", "lobefx_stage_q.sv", "assign q_full = d0 * d0 + d1 * d1 + d2 * d2;",
     "assign q_full = d0 * d0 + d1 * d1;", "the z term dropped from |N-H|^2"),
    ("q-chord-d1-cross", "lobefx_stage_q.sv", "d1 * d1 + d2 * d2", "d1 * d2 + d2 * d2",
     "d1 * d2 instead of d1^2"),
    ("q-dot-no-double", "lobefx_stage_q.sv", "assign two_m = TWO - ((p0 + p1 + p2) <<< 1);",
     "assign two_m = TWO - (p0 + p1 + p2);", "2 - N.H instead of 2 - 2 N.H"),
    ("q-dot-no-clamp", "lobefx_stage_q.sv", "assign q_full = two_m[PW-1] ? '0 : two_m;",
     "assign q_full = two_m;", "2 - 2 N.H < 0 not clamped to 0"),
    ("q-dot-p2-swap", "lobefx_stage_q.sv", "assign p2 = enz * ehz;", "assign p2 = enz * ehy;",
     "N_z H_y instead of N_z H_z"),
    ("q-two-const", "lobefx_stage_q.sv", "1'b1} << (2 * F + 1);", "1'b1} << (2 * F);",
     "the constant 2.0 is 1.0"),
    ("q-tle0-ge-gt", "lobefx_stage_q.sv", "assign t_le0_next = q_full >= TWO;",
     "assign t_le0_next = q_full > TWO;", "t_le0 misses q = 2 exactly"),
    ("q-tle0-dropped", "lobefx_stage_q.sv", "t_le0 <= t_le0_next | q_hi;", "t_le0 <= q_hi;",
     "t_le0 (q >= 2) never set"),
    ("q-no-saturation", "lobefx_stage_q.sv", "assign q_sat = (|q_r[QR_W-1:Q_W]) ? '1 : q_r[Q_W-1:0];",
     "assign q_sat = q_r[Q_W-1:0];", "q's saturation dropped: q rounded up to 2.0 wraps to 0"),
    ("q-range-no-flag", "lobefx_stage_q.sv", "t_le0 <= t_le0_next | q_hi;", "t_le0 <= t_le0_next;",
     "q past the R table's range not flagged"),
    ("q-range-off-by-one", "lobefx_stage_q.sv", "assign q_hi = |q_sat[Q_W-1-:RE];",
     "assign q_hi = |q_sat[Q_W-2-:RE];", "the range test one bit too low"),
    ("q-pp-coef-no-high", "lobefx_stage_q.sv",
     "assign coef_pp = csum[SUM_W-1] ? '0 : (|csum[SUM_W-2:COEF_W]) ? '1 : csum[COEF_W-1:0];",
     "assign coef_pp = csum[SUM_W-1] ? '0 : csum[COEF_W-1:0];",
     "a per-pixel coef past its maximum not clamped"),
    ("q-pp-s2-table", "lobefx_stage_q.sv", "assign s2_next = pp ? s2_pp : mword[COEF_W+:S2_W];",
     "assign s2_next = mword[COEF_W+:S2_W];", "a per-pixel material's s2 from the table"),
    ("q-pp-coef-table", "lobefx_stage_q.sv",
     "assign coef_next = (pp && lobefx_cfg_pkg::NORMALISE) ? coef_pp : mword[COEF_W-1:0];",
     "assign coef_next = mword[COEF_W-1:0];", "a per-pixel material's coef from the table"),
    ("q-k-field", "lobefx_stage_q.sv", "k <= mword[MAT_W-1-:K_BITS];", "k <= mword[MAT_W-2-:K_BITS];",
     "the material word's k field one bit off"),
    ("q-valid-no-ready", "lobefx_stage_q.sv", "else if (in_ready) v_q <= in_valid;",
     "else v_q <= in_valid;", "stage 1's valid bit ignores back-pressure"),
    # lobefx_stage_angle.sv: stage 2
    ("angle-r1-index", "lobefx_stage_angle.sv", "assign i_r1 = i_r + 1'b1;", "assign i_r1 = i_r;",
     "R not interpolated toward the next entry"),
    ("angle-r-no-interp", "lobefx_stage_angle.sv", "assign r = r_sum[R_W-1:0];", "assign r = r0;",
     "R's interpolation dropped"),
    ("angle-dr-swap", "lobefx_stage_angle.sv",
     "assign dr = $signed({{(DW - R_W) {1'b0}}, r1}) - $signed({{(DW - R_W) {1'b0}}, r0});",
     "assign dr = $signed({{(DW - R_W) {1'b0}}, r0}) - $signed({{(DW - R_W) {1'b0}}, r1});",
     "r0 - r1 instead of r1 - r0"),
    ("angle-theta2-q-only", "lobefx_stage_angle.sv", "assign prod = {{R_W{1'b0}}, q} * {{Q_W{1'b0}}, r};",
     "assign prod = {{R_W{1'b0}}, q} * {{Q_W{1'b0}}, r0};", "theta2 = q * R[i_r] (not interpolated)"),
    # lobefx_stage_scale.sv: stage 3
    ("scale-cut-no-flag", "lobefx_stage_scale.sv", "zero <= zero_in | cut;", "zero <= zero_in;",
     "the cut does not force the output to 0"),
    ("scale-no-tle0", "lobefx_stage_scale.sv", "zero <= zero_in | cut;", "zero <= cut;",
     "t_le0 dropped at stage 3"),
    ("scale-w-trunc", "lobefx_stage_scale.sv", ".HALF_UP(lobefx_cfg_pkg::HALF_UP)", ".HALF_UP(1'b0)",
     "w truncated instead of rounded"),
    # lobefx_stage_cos.sv: stage 4
    ("cos-c1-index", "lobefx_stage_cos.sv", "assign i_c1 = i_c + 1'b1;", "assign i_c1 = i_c;",
     "C not interpolated toward the next entry"),
    ("cos-c1-unsigned", "lobefx_stage_cos.sv", "{{(DW - CE_W) {c1[CE_W-1]}}, c1}", "{{(DW - CE_W) {1'b0}}, c1}",
     "C's next entry zero- instead of sign-extended"),
    ("cos-f-off", "lobefx_stage_cos.sv", "assign f_c = w[CS-1:0];", "assign f_c = {w[CS-2:0], 1'b0};",
     "the interpolation fraction doubled"),
    # lobefx_stage_power.sv: stage 5
    ("power-k-ge-gt", "lobefx_stage_power.sv", ">= J) ? pr[C_W-1:0]", "> J) ? pr[C_W-1:0]",
     "one multiplication fewer than k"),
    ("power-square", "lobefx_stage_power.sv",
     "assign prod = {{C_W{1'b0}}, p[(s)*C_W+:C_W]} * {{C_W{1'b0}}, cc[(s)*C_W+:C_W]};",
     "assign prod = {{C_W{1'b0}}, p[(s)*C_W+:C_W]} * {{C_W{1'b0}}, p[(s)*C_W+:C_W]};",
     "p_j = p_(j-1)^2 instead of p_(j-1) c"),
    ("power-no-zero", "lobefx_stage_power.sv", "assign y = z[NST] ? '0 : y_r[Y_W-1:0];",
     "assign y = y_r[Y_W-1:0];", "the zero flag (t_le0 | q_hi | cut) ignored"),
    ("power-y-plus-one", "lobefx_stage_power.sv", "      .v(p[(NST)*C_W+:C_W]),\n",
     "      .v(p[(NST)*C_W+:C_W] + {{(C_W-1){1'b0}}, 1'b1}),\n", "y rounded from p plus one ulp"),
    ("power-valid-no-ready", "lobefx_stage_power.sv", "else if (rdy[s]) v_q <= v[s];", "else v_q <= v[s];",
     "the power stages' valid bits ignore back-pressure"),
    # lobefx_stage_norm.sv: stage 6
    ("norm-no-sat", "lobefx_stage_norm.sv", "assign out_next = (|o_r[OR_W-1:OUT_W]) ? '1 : o_r[OUT_W-1:0];",
     "assign out_next = o_r[OUT_W-1:0];", "out's saturation dropped"),
    ("norm-y-reg", "lobefx_stage_norm.sv", "y   <= y_in;", "y   <= y_in ^ {{(Y_W-1){1'b0}}, coef[0]};",
     "y's lowest bit flipped by coef's"),
    ("norm-round-trunc", "lobefx_stage_norm.sv", ".HALF_UP(lobefx_cfg_pkg::HALF_UP)", ".HALF_UP(1'b0)",
     "out truncated instead of rounded"),
    # lobefx_pipe.sv: the registered stages' handshake
    ("pipe-ready-and", "lobefx_pipe.sv", "assign in_ready  = !v_q || out_ready;",
     "assign in_ready  = !v_q && out_ready;", "a full register never takes again: the handshake hangs"),
    # lobefx_top.sv: wiring
    ("top-norm-coef", "lobefx_top.sv", "          .coef(co5),\n", "          .coef(co5 | {{($bits(co5)-1){1'b0}}, 1'b1}),\n",
     "the normalise stage's coef with its lowest bit set"),
    ("top-norm-valid", "lobefx_top.sv", "          .in_valid(v5),\n", "          .in_valid(v5 & out_ready),\n",
     "the normalise stage takes a result only while out_ready is high (the power stage hands it over anyway)"),
]

# Mutants that cannot change an output, each with the reason. They are run:
# one that is killed was misjudged.
EQUIVALENT = [
    ("eq-q-range-clamp-to-0", "lobefx_stage_q.sv", "q_hi ? {(Q_W - RE) {1'b1}} : q_sat", "q_hi ? {(Q_W - RE) {1'b0}} : q_sat",
     "q past the R table's range clamped to 0 instead of q_lim: q_hi forces the output to 0, q's value is not used"),
    ("eq-q-range-no-clamp", "lobefx_stage_q.sv",
     "assign q_next = {{RE{1'b0}}, q_hi ? {(Q_W - RE) {1'b1}} : q_sat[Q_W-RE-1:0]};",
     "assign q_next = q_sat;",
     "q past the R table's range not clamped (the R index wraps): q_hi forces the output to 0, q's value is not used"),
    ("eq-q-pp-s2-no-sat", "lobefx_stage_q.sv", "assign s2_pp = (|s2_r[R2_W-1:S2_W]) ? '1 : s2_r[S2_W-1:0];",
     "assign s2_pp = s2_r[S2_W-1:0];",
     "a per-pixel s2's saturation dropped: in these plans s2 holds n * 0.95/k for every n code up to the top "
     "(CosimCorners judges the saturation out of reach)"),
    ("eq-q-pp-coef-no-low", "lobefx_stage_q.sv",
     "assign coef_pp = csum[SUM_W-1] ? '0 : (|csum[SUM_W-2:COEF_W]) ? '1 : csum[COEF_W-1:0];",
     "assign coef_pp = (|csum[SUM_W-2:COEF_W]) ? '1 : csum[COEF_W-1:0];",
     "a per-pixel coef below 0 not clamped: in these plans the line's offset is >= 0, so coef >= 0 at every "
     "n code (CosimCorners judges the clamp out of reach)"),
    ("eq-q-pp-offset-unsigned", "lobefx_stage_q.sv", "{{(SUM_W - CO_W) {coff[CO_W-1]}}, coff}",
     "{{(SUM_W - CO_W) {1'b0}}, coff}",
     "the coef offset zero- instead of sign-extended: in these plans the offset is >= 0"),
    ("eq-scale-cut-ge-gt", "lobefx_stage_scale.sv", "assign cut = w_r >= {", "assign cut = w_r > {",
     "w = W_CUT exactly not cut: there C(w) = cos(pi/2) within the table's error, so y rounds to 0 either way"),
    ("eq-cos-no-low-clamp", "lobefx_stage_cos.sv",
     "assign c_next = c_i[CE_W+1] ? '0 : (c_i > ONE ? ONE[C_W-1:0] : c_i[C_W-1:0]);",
     "assign c_next = c_i > ONE ? ONE[C_W-1:0] : c_i[C_W-1:0];",
     "c below 0 not clamped: cos(sqrt(w)) is convex near (pi/2)^2, so the interpolation lies above it and "
     "stays >= 0 below the cut (CosimCorners judges the clamp out of reach in these plans)"),
    ("eq-theta2-no-sat", "lobefx_stage_angle.sv", "assign theta2_next = (|t_r[TR_W-1:T_W]) ? '1 : t_r[T_W-1:0];",
     "assign theta2_next = t_r[T_W-1:0];",
     "theta2's saturation dropped: theta2 < (pi/2)^2 + table error < 2.47 < 4, the format's range"),
    ("eq-cos-no-high-clamp", "lobefx_stage_cos.sv",
     "assign c_next = c_i[CE_W+1] ? '0 : (c_i > ONE ? ONE[C_W-1:0] : c_i[C_W-1:0]);",
     "assign c_next = c_i[CE_W+1] ? '0 : c_i[C_W-1:0];",
     "c above 1 not clamped: C[0] = 1.0 exactly and C decreases, so the interpolation never exceeds 1"),
    ("eq-scale-w-when-cut", "lobefx_stage_scale.sv", "w <= cut ? '0 : w_r[W_W-1:0];", "w <= w_r[W_W-1:0];",
     "w kept when cut: the cut forces the output to 0, w's value is not used"),
    ("eq-q-data-enable", "lobefx_stage_q.sv", "if (in_valid && in_ready) begin", "if (in_ready) begin",
     "stage 1's data registers load without a valid input: the valid bit is low, nothing reads them"),
    ("eq-q-ready-no-bubble", "lobefx_stage_q.sv", "assign in_ready  = !v_q || out_ready;",
     "assign in_ready  = out_ready;",
     "stage 1 no longer fills a bubble while the next stage stalls: slower, the same results in the same order"),
]


def apply(hdl, dst, mutant):
    mid, fname, text, repl, _ = mutant
    shutil.copytree(hdl, dst)
    path = os.path.join(dst, fname)
    with open(path) as f:
        src = f.read()
    n = src.count(text)
    if n != 1:
        raise RuntimeError(f"{mid}: the text to mutate occurs {n} times in {fname} (must be once)")
    with open(path, "w") as f:
        f.write(src.replace(text, repl))


def cosim(args, hdl, scene, cache, trace):
    env = dict(os.environ, LOBEFX_HDL_DIR=hdl)
    cmd = [args.lobefx, "cosim", "--scene", scene, "--directed", "--stall", "0.2", "--gap", "0.1", "--seed", "7",
           "--cache-dir", cache, "--mismatch-trace", trace, "--hang-trace", trace + ".hang.fst"]
    if args.vectors is not None:
        cmd += ["--vectors", str(args.vectors)]
    try:
        p = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=args.timeout)
    except subprocess.TimeoutExpired:
        return "killed", "timed out (a hang)"
    counts = dict(re.findall(r"^(mismatches|stage_mismatches|lost|extra) = (\d+)$", p.stdout, re.M))
    hang = re.search(r"^HANG in cycle (\d+)", p.stderr, re.M)
    if p.returncode == 1 and hang:
        return "killed", f"a hang in cycle {hang.group(1)} (the watchdog)"
    if len(counts) == 4:
        bad = {k: int(v) for k, v in counts.items() if int(v) > 0}
        if p.returncode == 1 and bad:
            return "killed", ", ".join(f"{k} {v}" for k, v in bad.items())
        if p.returncode == 0 and not bad:
            return "passed", ""
    return "error", f"exit {p.returncode}: " + (p.stderr.strip().splitlines() or ["(no output)"])[-1]


def run_mutant(args, work, mutant):
    mid = mutant[0]
    d = os.path.join(work, mid)
    os.makedirs(d)
    hdl = os.path.join(d, "hdl")
    apply(args.hdl, hdl, mutant)
    t0 = time.time()
    for scene in args.scenes:
        fate, why = cosim(args, hdl, scene, os.path.join(d, "cache"), os.path.join(d, "mismatch.fst"))
        if fate != "passed":
            shutil.rmtree(d, ignore_errors=True)
            return mid, fate, f"{os.path.basename(scene)}: {why}", time.time() - t0
    shutil.rmtree(d, ignore_errors=True)
    return mid, "survived", "every plan passed", time.time() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--lobefx", required=True, help="the lobefx executable")
    ap.add_argument("--hdl", default=os.path.join(ROOT, "hdl"), help="the RTL to mutate (default: hdl/)")
    ap.add_argument("--vectors", type=int, default=None,
                    help="random vectors per plan after the directed ones (default: cosim's, about a second)")
    ap.add_argument("--timeout", type=float, default=900, help="seconds per co-simulation (past it: a hang, killed)")
    ap.add_argument("-j", "--jobs", type=int, default=1, help="mutants at once")
    ap.add_argument("--only", action="append", help="run only this mutant id (repeatable)")
    ap.add_argument("--list", action="store_true", help="list the mutants and exit")
    args = ap.parse_args()
    args.scenes = SCENES
    args.lobefx = os.path.abspath(args.lobefx)
    everything = MUTANTS + EQUIVALENT
    if args.list:
        for m in MUTANTS:
            print(f"{m[0]:24} {m[1]:24} {m[4]}")
        for m in EQUIVALENT:
            print(f"{m[0]:24} {m[1]:24} equivalent: {m[4]}")
        return 0
    ids = [m[0] for m in everything]
    if len(set(ids)) != len(ids):
        print("mutate: duplicate mutant ids", file=sys.stderr)
        return 2
    chosen = [m for m in everything if not args.only or m[0] in args.only]
    if args.only and len(chosen) != len(set(args.only)):
        print("mutate: unknown --only id; --list names them", file=sys.stderr)
        return 2
    t_start = time.time()
    work = tempfile.mkdtemp(prefix="lobefx_mutation_")
    try:
        # The unmutated RTL must pass every plan (and its edit-free copy
        # checks the harness, the plans and the tool itself).
        base = ("unmutated", "lobefx_top.sv", "module lobefx_top", "module lobefx_top", "")
        _, fate, why, sec = run_mutant(args, work, base)
        print(f"unmutated RTL: {'passed' if fate == 'survived' else fate} ({why}, {sec:.0f} s)", flush=True)
        if fate != "survived":
            return 2
        results = {}
        with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as ex:
            futs = [ex.submit(run_mutant, args, work, m) for m in chosen]
            for f in concurrent.futures.as_completed(futs):
                mid, fate, why, sec = f.result()
                results[mid] = (fate, why)
                print(f"  {mid:24} {fate.upper():9} {why} ({sec:.0f} s)", flush=True)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    eq_ids = {m[0] for m in EQUIVALENT}
    live = [m for m in chosen if m[0] not in eq_ids]
    eqs = [m for m in chosen if m[0] in eq_ids]
    killed = [m for m in live if results[m[0]][0] == "killed"]
    survivors = [m for m in live if results[m[0]][0] == "survived"]
    errors = [m for m in chosen if results[m[0]][0] == "error"]
    misjudged = [m for m in eqs if results[m[0]][0] == "killed"]
    print()
    print(f"mutants: {len(chosen)} ({len(live)} that can change behaviour, {len(eqs)} known equivalent)")
    print(f"score: {len(killed)} / {len(live)} killed"
          + (f" ({100.0 * len(killed) / len(live):.1f} %)" if live else ""))
    for m in survivors:
        print(f"SURVIVED {m[0]} ({m[1]}): {m[4]}")
    for m in errors:
        print(f"ERROR    {m[0]} ({m[1]}): {results[m[0]][1]}")
    if eqs:
        print("known equivalent (cannot change an output):")
        for m in eqs:
            mark = "KILLED: misjudged" if m in misjudged else results[m[0]][0]
            print(f"  {m[0]} ({m[1]}, {mark}): {m[4]}")
    print(f"wall time: {time.time() - t_start:.0f} s")
    if errors:
        return 2
    return 1 if survivors or misjudged else 0


if __name__ == "__main__":
    sys.exit(main())
