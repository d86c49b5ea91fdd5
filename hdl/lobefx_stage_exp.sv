// Stage 4 of the Blinn unit (lobe = blinn, core/fixed/unit_model.hpp): y = 2^-w.
// w's integer part e and fraction f: c = E(f) = 2^-f read from the generated
// table (C_FILE) at i_c = f >> CS and i_c + 1, interpolated with the CS low
// bits f_c, then y_pre = rnd(c, YS + e) (one rounding: the shift by e and the
// drop to YF bits together; e <= YF + 1 below W_CUT), y = 0 when the zero
// flag is set. No power stage follows. Only the output register (OUT_C) for
// now: the pipeline planner knows no cut inside this stage. The registered c
// is a port for the harness's stage probe (unused otherwise).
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

  logic [CE_W-1:0] e_rom[lobefx_cfg_pkg::C_ENTRIES];
  initial $readmemh(lobefx_cfg_pkg::C_FILE, e_rom);

  logic [EW-1:0] e;
  logic [CA-1:0] i_c;
  logic [CA:0] i_c1;
  logic [CS-1:0] f_c;
  assign e = w[W_W-1:WF];
  assign i_c = w[WF-1:CS];
  assign i_c1 = {1'b0, i_c} + 1'b1;
  assign f_c = w[CS-1:0];

  logic [CE_W-1:0] c0, c1;  // sCE_W.CF, in [1/2, 1]
  assign c0 = e_rom[{1'b0, i_c}];
  assign c1 = e_rom[i_c1];

  logic signed [CE_W:0] dc;  // c1 - c0 <= 0
  assign dc = $signed({c1[CE_W-1], c1}) - $signed({c0[CE_W-1], c0});
  logic signed [DW-1:0] dprod;
  assign dprod = DW'(dc) * $signed({{(DW - CS) {1'b0}}, f_c});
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
  logic signed [CE_W+1:0] c_i;  // c0 + rnd(...): between c1 and c0, positive
  /* verilator lint_on UNUSEDSIGNAL */
  assign c_i = $signed({{2{c0[CE_W-1]}}, c0}) + $signed(dc_rnd);
  logic [C_W-1:0] c_next;
  assign c_next = c_i[C_W-1:0];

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
  assign y_next = zero_in ? '0 : shifted[Y_W-1:0];

  lobefx_pipe #(.W(C_W + Y_W + COEF_W), .MODE(lobefx_cfg_pkg::OUT_C)) u_out (
      clk, rst, in_valid, in_ready, {c_next, y_next, coef_in}, out_valid, out_ready, {c, y, coef});
endmodule
