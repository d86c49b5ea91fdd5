// Stage 3 (core/fixed/unit_model.hpp): w = s2 * theta2, the exact product rounded
// to w_r; w_r >= W_CUT (the generated (pi/2)^2) sets the cut flag and w = 0.
// One register stage, and the cuts CUT_S_* the pipeline planner chose
// (lobefx_pipe): after the partial products, after their sums in groups
// (lobefx_mul_tail), after w_r; the zero flag
// becomes t_le0 | cut.
module lobefx_stage_scale (
    input  logic                              clk,
    input  logic                              rst,
    input  logic                              in_valid,
    output logic                              in_ready,
    input  logic [lobefx_cfg_pkg::T_W-1:0]    theta2,
    input  logic                              zero_in,
    input  logic [lobefx_cfg_pkg::K_BITS-1:0] k_in,
    input  logic [lobefx_cfg_pkg::S2_W-1:0]   s2,
    input  logic [lobefx_cfg_pkg::COEF_W-1:0] coef_in,
    output logic                              out_valid,
    input  logic                              out_ready,
    output logic [lobefx_cfg_pkg::W_W-1:0]    w,
    output logic                              zero,
    output logic [lobefx_cfg_pkg::K_BITS-1:0] k,
    output logic [lobefx_cfg_pkg::COEF_W-1:0] coef
);
  localparam int T_W = lobefx_cfg_pkg::T_W;
  localparam int S2_W = lobefx_cfg_pkg::S2_W;
  localparam int W_W = lobefx_cfg_pkg::W_W;
  localparam int WS = lobefx_cfg_pkg::WS;
  localparam int P_W = S2_W + T_W;  // s2 * theta2, exact
  localparam int WR_W = P_W + 1 - WS;  // >= the spec's w_r width, so w_r is exact here
  localparam int NBS = lobefx_cfg_pkg::NB_S;
  localparam int PP_W = NBS * (S2_W + (T_W + NBS - 1) / NBS);

  // The fields that travel with the sample through stages 3 to 5 (the
  // stages' side band; one struct signal per level, fields read by name).
  typedef struct packed {
    logic                              zero;
    logic [lobefx_cfg_pkg::K_BITS-1:0] k;
    logic [lobefx_cfg_pkg::COEF_W-1:0] coef;
  } sb_zero_k_coef_t;

  sb_zero_k_coef_t sb0;  // zero = t_le0 here
`ifdef YOSYS  // Yosys 0.23 reads $bits of a signal only, Icarus 11 of a type only
  localparam int SB_W = $bits(sb0);
`else
  localparam int SB_W = $bits(sb_zero_k_coef_t);
`endif
  assign sb0.zero = zero_in;
  assign sb0.k = k_in;
  assign sb0.coef = coef_in;
  logic [PP_W-1:0] pp0;  // s2 * theta2 in partial products
  lobefx_mul_pp #(.WA(S2_W), .WB(T_W), .SA(1'b0), .SB(1'b0), .NB(NBS)) u_pp (
      .a(s2), .b(theta2), .pp(pp0));

  logic v1, rd1;
  sb_zero_k_coef_t sb1;
  logic [PP_W-1:0] pp1;
  lobefx_pipe #(.W(SB_W + PP_W), .MODE(lobefx_cfg_pkg::CUT_S_PP)) u_cut_pp (
      clk, rst, in_valid, in_ready, {sb0, pp0}, v1, rd1, {sb1, pp1});

  logic vs, rds;
  sb_zero_k_coef_t sbs;
  logic [P_W-1:0] prod;
  lobefx_mul_tail #(.WA(S2_W), .WB(T_W), .SA(1'b0), .SB(1'b0), .NB(NBS), .NG(lobefx_cfg_pkg::NG_S),
                    .W(SB_W), .MODE(lobefx_cfg_pkg::CUT_S_SUM)) u_sum (
      clk, rst, v1, rd1, sb1, pp1, vs, rds, sbs, prod);
  logic [WR_W-1:0] w_r1;
  lobefx_round #(
      .WI(P_W),
      .S(WS),
      .SIGNED(1'b0),
      .HALF_UP(lobefx_cfg_pkg::HALF_UP)
  ) u_rnd_w (
      .v(prod),
      .r(w_r1)
  );

  logic v2, rd2;
  sb_zero_k_coef_t sb2;
  logic [WR_W-1:0] w_r;
  lobefx_pipe #(.W(SB_W + WR_W), .MODE(lobefx_cfg_pkg::CUT_S_PROD)) u_cut_w (
      clk, rst, vs, rds, {sbs, w_r1}, v2, rd2, {sb2, w_r});

  logic cut;
  assign cut = w_r >= {{(WR_W - W_W) {1'b0}}, lobefx_cfg_pkg::W_CUT};
  logic [W_W-1:0] w_next;
  assign w_next = cut ? '0 : w_r[W_W-1:0];
  sb_zero_k_coef_t sb_next, sb_out;  // zero = t_le0 | cut from here on
  assign sb_next.zero = sb2.zero | cut;
  assign sb_next.k = sb2.k;
  assign sb_next.coef = sb2.coef;

  lobefx_pipe #(.W(SB_W + W_W), .MODE(lobefx_cfg_pkg::OUT_S)) u_out (
      clk, rst, v2, rd2, {sb_next, w_next}, out_valid, out_ready, {sb_out, w});
  assign zero = sb_out.zero;
  assign k = sb_out.k;
  assign coef = sb_out.coef;
endmodule
