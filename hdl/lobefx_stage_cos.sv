// Stage 4 (core/fixed/unit_model.hpp): c = C(w) = cos(sqrt(w)). C is read from the
// generated C table at i_c = w >> CS and i_c + 1, interpolated with the CS
// low bits f_c (signed entries), then clamped to [0, 1]. One register stage,
// and the cuts CUT_C_* the pipeline planner chose (lobefx_pipe): after the
// table reads, after c1 - c0, after the interpolation's partial products,
// after the interpolated value (before the clamp).
module lobefx_stage_cos (
    input  logic                              clk,
    input  logic                              rst,
    input  logic                              in_valid,
    output logic                              in_ready,
    input  logic [lobefx_cfg_pkg::W_W-1:0]    w,
    input  logic                              zero_in,
    input  logic [lobefx_cfg_pkg::K_BITS-1:0] k_in,
    input  logic [lobefx_cfg_pkg::COEF_W-1:0] coef_in,
    output logic                              out_valid,
    input  logic                              out_ready,
    output logic [lobefx_cfg_pkg::C_W-1:0]    c,
    output logic                              zero,
    output logic [lobefx_cfg_pkg::K_BITS-1:0] k,
    output logic [lobefx_cfg_pkg::COEF_W-1:0] coef
);
  localparam int W_W = lobefx_cfg_pkg::W_W;
  localparam int CA = lobefx_cfg_pkg::CA;
  localparam int CS = lobefx_cfg_pkg::CS;
  localparam int CF = lobefx_cfg_pkg::CF;
  localparam int CE_W = lobefx_cfg_pkg::CE_W;
  localparam int C_W = lobefx_cfg_pkg::C_W;
  localparam int DW = CE_W + 1 + CS;  // (c1 - c0) * f_c, signed, exact
  localparam int NBI = lobefx_cfg_pkg::NB_CI;
  localparam int IPP_W = NBI * (CE_W + 1 + (CS + NBI - 1) / NBI);

  logic [CE_W-1:0] c_rom[lobefx_cfg_pkg::C_ENTRIES];
  initial $readmemh(lobefx_cfg_pkg::C_FILE, c_rom);

  // The fields that travel with the sample through stages 3 to 5 (the
  // stages' side band; one struct signal per level, fields read by name).
  typedef struct packed {
    logic                              zero;
    logic [lobefx_cfg_pkg::K_BITS-1:0] k;
    logic [lobefx_cfg_pkg::COEF_W-1:0] coef;
  } sb_zero_k_coef_t;

  sb_zero_k_coef_t sb0;  // zero = t_le0 | cut
`ifdef YOSYS  // Yosys 0.23 reads $bits of a signal only, Icarus 11 of a type only
  localparam int SB_W = $bits(sb0);
`else
  localparam int SB_W = $bits(sb_zero_k_coef_t);
`endif
  assign sb0.zero = zero_in;
  assign sb0.k = k_in;
  assign sb0.coef = coef_in;

  localparam int C_IDX_W = lobefx_cfg_pkg::C_IDX_W;
  // w < W_CUT keeps i_c + 1 below C_ENTRIES: the index needs C_IDX_W bits only.
  /* verilator lint_off UNUSEDSIGNAL */
  logic [CA:0] i_c, i_c1;
  /* verilator lint_on UNUSEDSIGNAL */
  logic [CS-1:0] f_c0;
  assign i_c = {1'b0, w[W_W-1:CS]};
  assign i_c1 = i_c + 1'b1;
  assign f_c0 = w[CS-1:0];

  logic [CE_W-1:0] c0_0, c1_0;  // sCE_W.CF
  assign c0_0 = c_rom[i_c[C_IDX_W-1:0]];
  assign c1_0 = c_rom[i_c1[C_IDX_W-1:0]];

  logic v1, rd1;
  sb_zero_k_coef_t sb1;
  logic [CS-1:0] f_c1;
  logic [CE_W-1:0] c0_1, c1_1;
  lobefx_pipe #(.W(SB_W + CS + 2 * CE_W), .MODE(lobefx_cfg_pkg::CUT_C_ROM)) u_cut_rom (
      clk, rst, in_valid, in_ready, {sb0, f_c0, c0_0, c1_0}, v1, rd1, {sb1, f_c1, c0_1, c1_1});

  logic [CE_W:0] dc1;  // c1 - c0, signed
  assign dc1 = $signed({c1_1[CE_W-1], c1_1}) - $signed({c0_1[CE_W-1], c0_1});

  logic v2, rd2;
  sb_zero_k_coef_t sb2;
  logic [CS-1:0] f_c2;
  logic [CE_W-1:0] c0_2;
  logic [CE_W:0] dc2;
  lobefx_pipe #(.W(SB_W + CS + CE_W + CE_W + 1), .MODE(lobefx_cfg_pkg::CUT_C_DC)) u_cut_dc (
      clk, rst, v1, rd1, {sb1, f_c1, c0_1, dc1}, v2, rd2, {sb2, f_c2, c0_2, dc2});

  logic [IPP_W-1:0] ipp2;  // (c1 - c0) * f_c in partial products
  lobefx_mul_pp #(.WA(CE_W + 1), .WB(CS), .SA(1'b1), .SB(1'b0), .NB(NBI)) u_ipp (
      .a(dc2), .b(f_c2), .pp(ipp2));

  logic v3, rd3;
  sb_zero_k_coef_t sb3;
  logic [CE_W-1:0] c0_3;
  logic [IPP_W-1:0] ipp3;
  lobefx_pipe #(.W(SB_W + CE_W + IPP_W), .MODE(lobefx_cfg_pkg::CUT_C_IPP)) u_cut_ipp (
      clk, rst, v2, rd2, {sb2, c0_2, ipp2}, v3, rd3, {sb3, c0_3, ipp3});

  logic v3s, rd3s;
  sb_zero_k_coef_t sb3s;
  logic [CE_W-1:0] c0_3s;
  logic [DW-1:0] dprod;
  lobefx_mul_tail #(.WA(CE_W + 1), .WB(CS), .SA(1'b1), .SB(1'b0), .NB(NBI), .NG(lobefx_cfg_pkg::NG_CI),
                    .W(SB_W + CE_W), .MODE(lobefx_cfg_pkg::CUT_C_ISUM)) u_isum (
      clk, rst, v3, rd3, {sb3, c0_3}, ipp3, v3s, rd3s, {sb3s, c0_3s}, dprod);
  logic [DW-CS:0] dc_rnd;  // s(CE_W+2): rnd((c1 - c0) * f_c, CS)
  lobefx_round #(
      .WI(DW),
      .S(CS),
      .SIGNED(1'b1),
      .HALF_UP(lobefx_cfg_pkg::HALF_UP)
  ) u_rnd_c (
      .v(dprod),
      .r(dc_rnd)
  );
  logic signed [CE_W+1:0] c_i3;  // c0 + rnd(...): between c0 and c1
  assign c_i3 = $signed({{2{c0_3s[CE_W-1]}}, c0_3s}) + $signed(dc_rnd);

  logic v4, rd4;
  sb_zero_k_coef_t sb4;
  logic signed [CE_W+1:0] c_i;
  lobefx_pipe #(.W(SB_W + CE_W + 2), .MODE(lobefx_cfg_pkg::CUT_C_CI)) u_cut_ci (
      clk, rst, v3s, rd3s, {sb3s, c_i3}, v4, rd4, {sb4, c_i});

  localparam logic signed [CE_W+1:0] ONE = {{(CE_W + 1) {1'b0}}, 1'b1} << CF;
  logic [C_W-1:0] c_next;  // clamp(c_i, 0, 2^CF)
  assign c_next = c_i[CE_W+1] ? '0 : (c_i > ONE ? ONE[C_W-1:0] : c_i[C_W-1:0]);

  sb_zero_k_coef_t sb_out;
  lobefx_pipe #(.W(SB_W + C_W), .MODE(lobefx_cfg_pkg::OUT_C)) u_out (
      clk, rst, v4, rd4, {sb4, c_next}, out_valid, out_ready, {sb_out, c});
  assign zero = sb_out.zero;
  assign k = sb_out.k;
  assign coef = sb_out.coef;
endmodule
