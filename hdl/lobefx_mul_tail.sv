// The rest of p = a * b after its partial products (lobefx_mul_pp, the same
// parameters): their sums in NG groups (lobefx_mul_group), the cut MODE
// (lobefx_pipe: the multiplier's sum cut, CUT_*_SUM) carrying them with the
// W side-band bits that travel with the sample, and the groups' sum
// (lobefx_mul_sum). Exact at every NG and MODE; latency one cycle with
// MODE 1 or 2, zero with MODE 0.
module lobefx_mul_tail #(
    parameter int WA = 8,
    parameter int WB = 8,
    parameter bit SA = 1'b0,
    parameter bit SB = 1'b0,
    parameter int NB = 1,
    parameter int NG = 1,
    parameter int W = 1,
    parameter int MODE = 0,
    localparam int CB = (WB + NB - 1) / NB,
    localparam int GS = (NB + NG - 1) / NG,
    localparam int GP_W = NG * (WA + GS * CB)
) (
    input  logic                 clk,
    input  logic                 rst,
    input  logic                 in_valid,
    output logic                 in_ready,
    input  logic [W-1:0]         in_side,
    input  logic [NB*(WA+CB)-1:0] pp,
    output logic                 out_valid,
    input  logic                 out_ready,
    output logic [W-1:0]         out_side,
    output logic [WA+WB-1:0]     p
);
  logic [GP_W-1:0] gp0, gp1;
  lobefx_mul_group #(.WA(WA), .WB(WB), .SA(SA), .SB(SB), .NB(NB), .NG(NG)) u_grp (.pp(pp), .gp(gp0));
  lobefx_pipe #(.W(W + GP_W), .MODE(MODE)) u_cut_sum (
      clk, rst, in_valid, in_ready, {in_side, gp0}, out_valid, out_ready, {out_side, gp1});
  lobefx_mul_sum #(.WA(WA), .WB(WB), .SA(SA), .SB(SB), .NB(NG), .CB(GS * CB)) u_sum (.pp(gp1), .p(p));
endmodule
