#!/usr/bin/env python3
"""gen.py KIND PARAMS... OUTDIR : write OUTDIR/cal.v (top module cal_top) for one
calibration case. Every case has registered inputs and a registered output, so
the one reg->reg path is clk->Q + logic + setup.
  mul W [W2]      unsigned W x W2 product (2W bits)
  smul W [W2]     signed x unsigned (as the interpolation: dr * f)
  add W           W + W -> W+1
  cmp W           a >= b (both W bits, unsigned)
  cmpc W          a >= constant (0.6168.. * 2^W, as W_CUT / TWO compares)
  rom A D         2^A + 1 entries of D bits ($readmemh), read at i (no interp)
  romi A D S      stage-table lookup: i = x >> S, f = x[S-1:0], r0 = T[i],
                  r1 = T[i+1], r = r0 + rnd((r1 - r0) * f, S)   (as lobefx_stage_cos)
  shr W E Y       the Blinn exp stage's end: s = (W - Y) + e (e of E bits),
                  y = (a + 2^(s-1)) >> s in Y bits (no half when s = 0), a of W bits
  reg W           W-bit register -> register (nothing between)
  rege W          W-bit register -> register with load enable (as the stages)
"""
import math, os, sys

kind = sys.argv[1]; out = sys.argv[-1]; p = [int(x) for x in sys.argv[2:-1]]
os.makedirs(out, exist_ok=True)
v = []

def table(A, D):
    # cos(sqrt(w)) over w in [0, (pi/2)^2] (like the C table), u1.(D-1)
    n = 2 ** A + 1
    vals = [round((2 ** (D - 1)) * math.cos(math.sqrt(i * (math.pi / 2) ** 2 / 2 ** A))) for i in range(n)]
    vals = [min(x, 2 ** D - 1) for x in vals]
    path = os.path.abspath(os.path.join(out, "t.memh"))
    with open(path, "w") as f:
        for x in vals: f.write("%x\n" % x)
    return n, path

if kind in ("mul", "smul"):
    W = p[0]; W2 = p[1] if len(p) > 1 else W
    if kind == "mul":
        v.append(f"""module cal_top(input clk, input [{W-1}:0] a, input [{W2-1}:0] b, output reg [{W+W2-1}:0] y);
  reg [{W-1}:0] a_q; reg [{W2-1}:0] b_q;
  always @(posedge clk) begin a_q <= a; b_q <= b; y <= a_q * b_q; end
endmodule""")
    else:
        v.append(f"""module cal_top(input clk, input signed [{W-1}:0] a, input [{W2-1}:0] b, output reg signed [{W+W2}:0] y);
  reg signed [{W-1}:0] a_q; reg [{W2-1}:0] b_q;
  always @(posedge clk) begin a_q <= a; b_q <= b; y <= a_q * $signed({{1'b0, b_q}}); end
endmodule""")
elif kind == "add":
    W = p[0]
    v.append(f"""module cal_top(input clk, input [{W-1}:0] a, b, output reg [{W}:0] y);
  reg [{W-1}:0] a_q, b_q;
  always @(posedge clk) begin a_q <= a; b_q <= b; y <= a_q + b_q; end
endmodule""")
elif kind == "cmp":
    W = p[0]
    v.append(f"""module cal_top(input clk, input [{W-1}:0] a, b, output reg y);
  reg [{W-1}:0] a_q, b_q;
  always @(posedge clk) begin a_q <= a; b_q <= b; y <= a_q >= b_q; end
endmodule""")
elif kind == "cmpc":
    W = p[0]; c = int(0.6168502750680849 * 2 ** W)
    v.append(f"""module cal_top(input clk, input [{W-1}:0] a, output reg y);
  reg [{W-1}:0] a_q;
  always @(posedge clk) begin a_q <= a; y <= a_q >= {W}'d{c}; end
endmodule""")
elif kind == "rom":
    A, D = p
    n, path = table(A, D)
    v.append(f"""module cal_top(input clk, input [{A}:0] x, output reg [{D-1}:0] y);
  reg [{D-1}:0] t [0:{n-1}];
  initial $readmemh("{path}", t);
  reg [{A}:0] x_q;
  always @(posedge clk) begin x_q <= x; y <= t[x_q]; end
endmodule""")
elif kind == "romi":
    A, D, S = p
    n, path = table(A, D)
    DW = D + 1 + S
    v.append(f"""module cal_top(input clk, input [{A+S-1}:0] x, output reg [{D}:0] y);
  reg [{D-1}:0] t [0:{n-1}];
  initial $readmemh("{path}", t);
  reg [{A+S-1}:0] x_q;
  wire [{A}:0] i = {{1'b0, x_q[{A+S-1}:{S}]}};
  wire [{A}:0] i1 = i + 1'b1;
  wire [{S-1}:0] f = x_q[{S-1}:0];
  wire [{D-1}:0] r0 = t[i], r1 = t[i1];
  wire signed [{DW-1}:0] dr = $signed({{{{({DW}-{D}){{1'b0}}}}, r1}}) - $signed({{{{({DW}-{D}){{1'b0}}}}, r0}});
  wire signed [{DW-1}:0] dp = dr * $signed({{{{({DW}-{S}){{1'b0}}}}, f}});
  wire signed [{DW}:0] ds = {{dp[{DW-1}], dp}} + ({DW+1}'d1 << {S-1});
  wire signed [{DW-S}:0] dq = ds[{DW}:{S}];
  always @(posedge clk) begin x_q <= x; y <= {{1'b0, r0}} + dq[{D}:0]; end
endmodule""")
elif kind == "shr":
    W, E, Y = p
    v.append(f"""module cal_top(input clk, input [{W-1}:0] a, input [{E-1}:0] e, output reg [{Y-1}:0] y);
  reg [{W-1}:0] a_q; reg [{E-1}:0] e_q;
  wire [7:0] s = 8'd{W - Y} + {{{{(8-{E}){{1'b0}}}}, e_q}};
  wire [{W}:0] half = s != 8'd0 ? ({W+1}'d1 << (s - 8'd1)) : {W+1}'d0;
  wire [{W}:0] sum = {{1'b0, a_q}} + half;
  wire [{W}:0] sh = sum >> s;
  always @(posedge clk) begin a_q <= a; e_q <= e; y <= sh[{Y-1}:0]; end
endmodule""")
elif kind == "reg":
    W = p[0]
    v.append(f"""module cal_top(input clk, input [{W-1}:0] a, output reg [{W-1}:0] y);
  reg [{W-1}:0] a_q;
  always @(posedge clk) begin a_q <= a; y <= a_q; end
endmodule""")
elif kind == "rege":
    W = p[0]
    v.append(f"""module cal_top(input clk, input en, input [{W-1}:0] a, output reg [{W-1}:0] y);
  reg [{W-1}:0] a_q; reg en_q;
  always @(posedge clk) begin a_q <= a; en_q <= en; if (en_q) y <= a_q; end
endmodule""")
else:
    sys.exit("unknown kind " + kind)
open(os.path.join(out, "cal.v"), "w").write("\n".join(v) + "\n")
