// Stage 4 (core/fixed/unit_model.hpp): c = C(w) = cos(sqrt(w)). C is read from the
// generated C table at i_c = w >> CS and i_c + 1, interpolated with the CS
// low bits f_c (signed entries), then clamped to [0, 1]. One register stage.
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

  logic [CE_W-1:0] c_rom[lobefx_cfg_pkg::C_ENTRIES];
  initial $readmemh(lobefx_cfg_pkg::C_FILE, c_rom);

  localparam int C_IDX_W = lobefx_cfg_pkg::C_IDX_W;
  // w < W_CUT keeps i_c + 1 below C_ENTRIES: the index needs C_IDX_W bits only.
  /* verilator lint_off UNUSEDSIGNAL */
  logic [CA:0] i_c, i_c1;
  /* verilator lint_on UNUSEDSIGNAL */
  logic [CS-1:0] f_c;
  assign i_c = {1'b0, w[W_W-1:CS]};
  assign i_c1 = i_c + 1'b1;
  assign f_c = w[CS-1:0];

  logic [CE_W-1:0] c0, c1;  // sCE_W.CF
  assign c0 = c_rom[i_c[C_IDX_W-1:0]];
  assign c1 = c_rom[i_c1[C_IDX_W-1:0]];

  logic signed [DW-1:0] dc, dprod;
  assign dc = $signed({{(DW - CE_W) {c1[CE_W-1]}}, c1}) - $signed({{(DW - CE_W) {c0[CE_W-1]}}, c0});
  assign dprod = dc * $signed({{(DW - CS) {1'b0}}, f_c});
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
  logic signed [CE_W+1:0] c_i;  // c0 + rnd(...): between c0 and c1
  assign c_i = $signed({{2{c0[CE_W-1]}}, c0}) + $signed(dc_rnd);
  localparam logic signed [CE_W+1:0] ONE = {{(CE_W + 1) {1'b0}}, 1'b1} << CF;
  logic [C_W-1:0] c_next;  // clamp(c_i, 0, 2^CF)
  assign c_next = c_i[CE_W+1] ? '0 : (c_i > ONE ? ONE[C_W-1:0] : c_i[C_W-1:0]);

  logic v_q;
  assign in_ready  = !v_q || out_ready;
  assign out_valid = v_q;
  always_ff @(posedge clk) begin
    if (rst) v_q <= 1'b0;
    else if (in_ready) v_q <= in_valid;
  end
  always_ff @(posedge clk) begin
    if (in_valid && in_ready) begin
      c <= c_next;
      zero <= zero_in;
      k <= k_in;
      coef <= coef_in;
    end
  end
endmodule
