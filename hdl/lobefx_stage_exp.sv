// Stage 4 of the Blinn unit (lobe = blinn, core/fixed/unit_model.hpp): y = 2^-w.
// w's integer part e and fraction f: c = E(f) = 2^-f read from the generated
// table (C_FILE) at i_c = f >> CS and i_c + 1, interpolated with the CS low
// bits f_c, then y_pre = rnd(c, YS + e) (one rounding: the shift by e and the
// drop to YF bits together; e <= YF + 1 below W_CUT), y = 0 when the zero
// flag is set. No power stage follows. The interpolation is the cos stage's
// (lobefx_stage_cos.sv), with its cuts CUT_C_* (lobefx_pipe): after the table
// reads, after c1 - c0, after the interpolation's partial products, after
// their sums in groups, after the interpolated value (before the shift and
// rounding); e travels with the side band {zero, coef} to the shift. The
// registered c is a port for the harness's stage probe (unused otherwise).
module lobefx_stage_exp (
    input  logic                              clk,
    input  logic                              rst,
    input  logic                              in_valid,
    output logic                              in_ready,
    input  logic [lobefx_cfg_pkg::W_W-1:0]    w,
    input  logic                              zero_in,
    input  logic [lobefx_cfg_pkg::COEF_W-1:0] coef_in,
    output logic                              out_valid,
    input  logic                              out_ready,
    output logic [lobefx_cfg_pkg::C_W-1:0]    c,
    output logic [lobefx_cfg_pkg::Y_W-1:0]    y,
    output logic [lobefx_cfg_pkg::COEF_W-1:0] coef
);
  localparam int W_W = lobefx_cfg_pkg::W_W;
  localparam int WF = lobefx_cfg_pkg::WF;
  localparam int CA = lobefx_cfg_pkg::CA;
  localparam int CS = lobefx_cfg_pkg::CS;
  localparam int CE_W = lobefx_cfg_pkg::CE_W;
  localparam int C_W = lobefx_cfg_pkg::C_W;
  localparam int Y_W = lobefx_cfg_pkg::Y_W;
  localparam int YS = lobefx_cfg_pkg::YS;
  localparam int COEF_W = lobefx_cfg_pkg::COEF_W;
  localparam int EW = W_W - WF;  // bits of e
  localparam int DW = CE_W + 1 + CS;  // (c1 - c0) * f_c, signed, exact
  localparam int SW = 8;  // the shift YS + e <= CF + 1 <= 31
  localparam int AW = C_W + 1;  // c + half < 2^(CF+2)
  localparam int NBI = lobefx_cfg_pkg::NB_CI;
  localparam int IPP_W = NBI * (CE_W + 1 + (CS + NBI - 1) / NBI);

  logic [CE_W-1:0] e_rom[lobefx_cfg_pkg::C_ENTRIES];
  initial $readmemh(lobefx_cfg_pkg::C_FILE, e_rom);

  // The fields that travel with the sample through the stage (its side
  // band; one struct signal per level, fields read by name): e, w's integer
  // part, goes to the shift at the end.
  typedef struct packed {
    logic              zero;
    logic [EW-1:0]     e;
    logic [COEF_W-1:0] coef;
  } sb_zero_e_coef_t;

  sb_zero_e_coef_t sb0;
`ifdef YOSYS  // Yosys 0.23 reads $bits of a signal only, Icarus 11 of a type only
  localparam int SB_W = $bits(sb0);
`else
  localparam int SB_W = $bits(sb_zero_e_coef_t);
`endif
  assign sb0.zero = zero_in;
  assign sb0.e = w[W_W-1:WF];
  assign sb0.coef = coef_in;

  logic [CA-1:0] i_c;
  logic [CA:0] i_c1;
  logic [CS-1:0] f_c0;
  assign i_c = w[WF-1:CS];
  assign i_c1 = {1'b0, i_c} + 1'b1;
  assign f_c0 = w[CS-1:0];

  logic [CE_W-1:0] c0_0, c1_0;  // sCE_W.CF, in [1/2, 1]
  assign c0_0 = e_rom[{1'b0, i_c}];
  assign c1_0 = e_rom[i_c1];

  logic v1, rd1;
  sb_zero_e_coef_t sb1;
  logic [CS-1:0] f_c1;
  logic [CE_W-1:0] c0_1, c1_1;
  lobefx_pipe #(.W(SB_W + CS + 2 * CE_W), .MODE(lobefx_cfg_pkg::CUT_C_ROM)) u_cut_rom (
      clk, rst, in_valid, in_ready, {sb0, f_c0, c0_0, c1_0}, v1, rd1, {sb1, f_c1, c0_1, c1_1});

  logic [CE_W:0] dc1;  // c1 - c0 <= 0, signed
  assign dc1 = $signed({c1_1[CE_W-1], c1_1}) - $signed({c0_1[CE_W-1], c0_1});

  logic v2, rd2;
  sb_zero_e_coef_t sb2;
  logic [CS-1:0] f_c2;
  logic [CE_W-1:0] c0_2;
  logic [CE_W:0] dc2;
  lobefx_pipe #(.W(SB_W + CS + CE_W + CE_W + 1), .MODE(lobefx_cfg_pkg::CUT_C_DC)) u_cut_dc (
      clk, rst, v1, rd1, {sb1, f_c1, c0_1, dc1}, v2, rd2, {sb2, f_c2, c0_2, dc2});

  logic [IPP_W-1:0] ipp2;  // (c1 - c0) * f_c in partial products
  lobefx_mul_pp #(.WA(CE_W + 1), .WB(CS), .SA(1'b1), .SB(1'b0), .NB(NBI)) u_ipp (
      .a(dc2), .b(f_c2), .pp(ipp2));

  logic v3, rd3;
  sb_zero_e_coef_t sb3;
  logic [CE_W-1:0] c0_3;
  logic [IPP_W-1:0] ipp3;
  lobefx_pipe #(.W(SB_W + CE_W + IPP_W), .MODE(lobefx_cfg_pkg::CUT_C_IPP)) u_cut_ipp (
      clk, rst, v2, rd2, {sb2, c0_2, ipp2}, v3, rd3, {sb3, c0_3, ipp3});

  logic v3s, rd3s;
  sb_zero_e_coef_t sb3s;
  logic [CE_W-1:0] c0_3s;
  logic [DW-1:0] dprod;
  lobefx_mul_tail #(.WA(CE_W + 1), .WB(CS), .SA(1'b1), .SB(1'b0), .NB(NBI), .NG(lobefx_cfg_pkg::NG_CI),
                    .W(SB_W + CE_W), .MODE(lobefx_cfg_pkg::CUT_C_ISUM)) u_isum (
      clk, rst, v3, rd3, {sb3, c0_3}, ipp3, v3s, rd3s, {sb3s, c0_3s}, dprod);
  logic [DW-CS:0] dc_rnd;  // rnd((c1 - c0) * f_c, CS)
  lobefx_round #(
      .WI(DW),
      .S(CS),
      .SIGNED(1'b1),
      .HALF_UP(lobefx_cfg_pkg::HALF_UP)
  ) u_rnd_e (
      .v(dprod),
      .r(dc_rnd)
  );
  /* verilator lint_off UNUSEDSIGNAL */
  logic signed [CE_W+1:0] c_i3;  // c0 + rnd(...): between c1 and c0, positive
  /* verilator lint_on UNUSEDSIGNAL */
  assign c_i3 = $signed({{2{c0_3s[CE_W-1]}}, c0_3s}) + $signed(dc_rnd);

  // The interpolated c in [1/2, 1] needs its low C_W bits only.
  logic v4, rd4;
  sb_zero_e_coef_t sb4;
  logic [C_W-1:0] c_next;
  lobefx_pipe #(.W(SB_W + C_W), .MODE(lobefx_cfg_pkg::CUT_C_CI)) u_cut_ci (
      clk, rst, v3s, rd3s, {sb3s, c_i3[C_W-1:0]}, v4, rd4, {sb4, c_next});

  logic [EW-1:0] e;
  logic [COEF_W-1:0] coef4;
  assign e = sb4.e;
  assign coef4 = sb4.coef;

  // y_pre = (c + 2^(s-1)) >> s, s = YS + e (no half when s = 0 or truncating).
  logic [SW-1:0] s;
  assign s = SW'(YS) + SW'(e);
  logic [AW-1:0] half, sum;
  assign half = (lobefx_cfg_pkg::HALF_UP && s != '0) ? (AW'(1) << (s - 1'b1)) : '0;
  assign sum = {1'b0, c_next} + half;
  /* verilator lint_off UNUSEDSIGNAL */
  logic [AW-1:0] shifted;  // its top bit is 0: y_pre <= 2^YF
  /* verilator lint_on UNUSEDSIGNAL */
  assign shifted = sum >> s;
  logic [Y_W-1:0] y_next;
  assign y_next = sb4.zero ? '0 : shifted[Y_W-1:0];

  lobefx_pipe #(.W(C_W + Y_W + COEF_W), .MODE(lobefx_cfg_pkg::OUT_C)) u_out (
      clk, rst, v4, rd4, {c_next, y_next, coef4}, out_valid, out_ready, {c, y, coef});
endmodule
