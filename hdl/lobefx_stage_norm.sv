// Stage 6 (core/fixed/unit_model.hpp, normalise on): out = coef * y, the exact
// product rounded to uOUT_W.OF and saturated. One register stage holding y
// and out, and the cuts CUT_N_* (lobefx_pipe) the pipeline planner chose:
// before the product (after y's rounding), after the partial products,
// after their sums in groups (lobefx_mul_tail).
module lobefx_stage_norm (
    input  logic                              clk,
    input  logic                              rst,
    input  logic                              in_valid,
    output logic                              in_ready,
    input  logic [lobefx_cfg_pkg::Y_W-1:0]    y_in,
    input  logic [lobefx_cfg_pkg::COEF_W-1:0] coef,
    output logic                              out_valid,
    input  logic                              out_ready,
    output logic [lobefx_cfg_pkg::Y_W-1:0]    y,
    output logic [lobefx_cfg_pkg::OUT_W-1:0]  out
);
  localparam int Y_W = lobefx_cfg_pkg::Y_W;
  localparam int COEF_W = lobefx_cfg_pkg::COEF_W;
  localparam int OUT_W = lobefx_cfg_pkg::OUT_W;
  localparam int OS = lobefx_cfg_pkg::OS;
  localparam int P_W = COEF_W + Y_W;
  localparam int OR_W = P_W + 1 - OS;
  localparam int NBN = lobefx_cfg_pkg::NB_N;
  localparam int PP_W = NBN * (COEF_W + (Y_W + NBN - 1) / NBN);

  // y is rounded from the power chain's last register: CUT_N_Y keeps that
  // rounding out of the product's path.
  logic vy, rdy;
  logic [Y_W-1:0] y0;
  logic [COEF_W-1:0] coef0;
  lobefx_pipe #(.W(Y_W + COEF_W), .MODE(lobefx_cfg_pkg::CUT_N_Y)) u_cut_y (
      clk, rst, in_valid, in_ready, {y_in, coef}, vy, rdy, {y0, coef0});

  // What travels with the sample past the product's operands through stage
  // 6 to its output: y (one struct signal per level, read by name).
  typedef struct packed {
    logic [Y_W-1:0] y;
  } sb_y_t;
  sb_y_t sb0;
`ifdef YOSYS  // Yosys 0.23 reads $bits of a signal only, Icarus 11 of a type only
  localparam int SB_W = $bits(sb0);
`else
  localparam int SB_W = $bits(sb_y_t);
`endif
  assign sb0.y = y0;

  logic [PP_W-1:0] pp0;  // coef * y in partial products
  lobefx_mul_pp #(.WA(COEF_W), .WB(Y_W), .SA(1'b0), .SB(1'b0), .NB(NBN)) u_pp (
      .a(coef0), .b(y0), .pp(pp0));

  logic v1, rd1;
  sb_y_t sb1;
  logic [PP_W-1:0] pp1;
  lobefx_pipe #(.W(SB_W + PP_W), .MODE(lobefx_cfg_pkg::CUT_N_PP)) u_cut_pp (
      clk, rst, vy, rdy, {sb0, pp0}, v1, rd1, {sb1, pp1});

  logic vs, rds;
  sb_y_t sbs;
  logic [P_W-1:0] prod;
  lobefx_mul_tail #(.WA(COEF_W), .WB(Y_W), .SA(1'b0), .SB(1'b0), .NB(NBN), .NG(lobefx_cfg_pkg::NG_N),
                    .W(SB_W), .MODE(lobefx_cfg_pkg::CUT_N_SUM)) u_sum (
      clk, rst, v1, rd1, sb1, pp1, vs, rds, sbs, prod);
  logic [OR_W-1:0] o_r;
  lobefx_round #(
      .WI(P_W),
      .S(OS),
      .SIGNED(1'b0),
      .HALF_UP(lobefx_cfg_pkg::HALF_UP)
  ) u_rnd_o (
      .v(prod),
      .r(o_r)
  );
  logic [OUT_W-1:0] out_next;
  assign out_next = (|o_r[OR_W-1:OUT_W]) ? '1 : o_r[OUT_W-1:0];

  sb_y_t sb_out;
  lobefx_pipe #(.W(SB_W + OUT_W), .MODE(lobefx_cfg_pkg::OUT_N)) u_out (
      clk, rst, vs, rds, {sbs, out_next}, out_valid, out_ready, {sb_out, out});
  assign y = sb_out.y;
endmodule
