// Stage 2 (core/fixed/unit_model.hpp): theta2 = q * R(q). R is read from the
// generated R table at i_r = q >> RS and i_r + 1 and interpolated with the
// RS low bits f_r; the exact product q * r is rounded to uT_W.TF and
// saturated. One register stage; t_le0 and the material fields pass through.
module lobefx_stage_angle (
    input  logic                              clk,
    input  logic                              rst,
    input  logic                              in_valid,
    output logic                              in_ready,
    input  logic [lobefx_cfg_pkg::Q_W-1:0]    q,
    input  logic                              zero_in,
    input  logic [lobefx_cfg_pkg::K_BITS-1:0] k_in,
    input  logic [lobefx_cfg_pkg::S2_W-1:0]   s2_in,
    input  logic [lobefx_cfg_pkg::COEF_W-1:0] coef_in,
    output logic                              out_valid,
    input  logic                              out_ready,
    output logic [lobefx_cfg_pkg::T_W-1:0]    theta2,
    output logic                              zero,
    output logic [lobefx_cfg_pkg::K_BITS-1:0] k,
    output logic [lobefx_cfg_pkg::S2_W-1:0]   s2,
    output logic [lobefx_cfg_pkg::COEF_W-1:0] coef
);
  localparam int Q_W = lobefx_cfg_pkg::Q_W;
  localparam int RA = lobefx_cfg_pkg::RA;
  localparam int RS = lobefx_cfg_pkg::RS;
  localparam int R_W = lobefx_cfg_pkg::R_W;
  localparam int T_W = lobefx_cfg_pkg::T_W;
  localparam int TS = lobefx_cfg_pkg::TS;
  localparam int DW = R_W + 1 + RS;  // (r1 - r0) * f_r, signed, exact
  localparam int PR_W = Q_W + R_W;  // q * r, exact
  localparam int TR_W = PR_W + 1 - TS;

  logic [R_W-1:0] r_rom[lobefx_cfg_pkg::R_ENTRIES];
  initial $readmemh(lobefx_cfg_pkg::R_FILE, r_rom);

  logic [RA:0] i_r, i_r1;
  logic [RS-1:0] f_r;
  assign i_r = {1'b0, q[RS+RA-1:RS]};  // q < 2^(RS+RA): stage 1 clamps it to the table's range
  assign i_r1 = i_r + 1'b1;
  assign f_r = q[RS-1:0];

  logic [R_W-1:0] r0, r1;
  assign r0 = r_rom[i_r];
  assign r1 = r_rom[i_r1];

  logic signed [DW-1:0] dr, dprod;
  assign dr = $signed({{(DW - R_W) {1'b0}}, r1}) - $signed({{(DW - R_W) {1'b0}}, r0});
  assign dprod = dr * $signed({{(DW - RS) {1'b0}}, f_r});
  logic [DW-RS:0] dr_rnd;  // s(R_W+2): rnd((r1 - r0) * f_r, RS)
  lobefx_round #(
      .WI(DW),
      .S(RS),
      .SIGNED(1'b1),
      .HALF_UP(lobefx_cfg_pkg::HALF_UP)
  ) u_rnd_r (
      .v(dprod),
      .r(dr_rnd)
  );
  /* verilator lint_off UNUSEDSIGNAL */
  logic [R_W+1:0] r_sum;  // between r0 and r1: the top bit is always 0
  /* verilator lint_on UNUSEDSIGNAL */
  assign r_sum = {2'b00, r0} + dr_rnd;
  logic [R_W-1:0] r;
  assign r = r_sum[R_W-1:0];

  logic [PR_W-1:0] prod;
  assign prod = {{R_W{1'b0}}, q} * {{Q_W{1'b0}}, r};
  logic [TR_W-1:0] t_r;
  lobefx_round #(
      .WI(PR_W),
      .S(TS),
      .SIGNED(1'b0),
      .HALF_UP(lobefx_cfg_pkg::HALF_UP)
  ) u_rnd_t (
      .v(prod),
      .r(t_r)
  );
  logic [T_W-1:0] theta2_next;
  assign theta2_next = (|t_r[TR_W-1:T_W]) ? '1 : t_r[T_W-1:0];

  logic v_q;
  assign in_ready  = !v_q || out_ready;
  assign out_valid = v_q;
  always_ff @(posedge clk) begin
    if (rst) v_q <= 1'b0;
    else if (in_ready) v_q <= in_valid;
  end
  always_ff @(posedge clk) begin
    if (in_valid && in_ready) begin
      theta2 <= theta2_next;
      zero <= zero_in;
      k <= k_in;
      s2 <= s2_in;
      coef <= coef_in;
    end
  end
endmodule
