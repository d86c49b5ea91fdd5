// Stage 5 (core/fixed/unit_model.hpp): y = c^k. Register stage s = 0 .. POWER_STAGES-1
// computes p_j, j = s + 2, = rnd(p_(j-1) * c, CF) when j <= k, else passes
// p_(j-1) on (K_MAX = 1: one register stage that holds p_1 = c). The output
// y = rnd(p_K_MAX, YS), forced to 0 when t_le0 | cut, is formed from the last
// register (no logic from the inputs).
module lobefx_stage_power (
    input  logic                              clk,
    input  logic                              rst,
    input  logic                              in_valid,
    output logic                              in_ready,
    input  logic [lobefx_cfg_pkg::C_W-1:0]    c,
    input  logic                              zero_in,
    input  logic [lobefx_cfg_pkg::K_BITS-1:0] k_in,
    input  logic [lobefx_cfg_pkg::COEF_W-1:0] coef_in,
    output logic                              out_valid,
    input  logic                              out_ready,
    output logic [lobefx_cfg_pkg::Y_W-1:0]    y,
    output logic [lobefx_cfg_pkg::COEF_W-1:0] coef
);
  localparam int NST = lobefx_cfg_pkg::POWER_STAGES;
  localparam int K_MAX = lobefx_cfg_pkg::K_MAX;
  localparam int K_BITS = lobefx_cfg_pkg::K_BITS;
  localparam int C_W = lobefx_cfg_pkg::C_W;
  localparam int CF = lobefx_cfg_pkg::CF;
  localparam int COEF_W = lobefx_cfg_pkg::COEF_W;
  localparam int Y_W = lobefx_cfg_pkg::Y_W;
  localparam int YS = lobefx_cfg_pkg::YS;

  // Slot 0 is the stage input, slot s + 1 register stage s's output; the
  // multi-bit slots are packed flat (Yosys 0.23 reads no 2-D packed arrays).
  logic [NST:0] v;
  logic [NST-1:0] vq;  // the valid registers
  logic [NST-1:0] rdy;  // stage s takes a value: some stage from s on is free, or the output moves
  logic [(NST+1)*C_W-1:0] p;
  logic [(NST+1)*C_W-1:0] cc;
  logic [(NST+1)*K_BITS-1:0] kk;
  logic [NST:0] z;
  logic [(NST+1)*COEF_W-1:0] co;

  assign v[0] = in_valid;
  assign p[(0)*C_W+:C_W] = c;
  assign cc[(0)*C_W+:C_W] = c;
  assign kk[(0)*K_BITS+:K_BITS] = k_in;
  assign z[0] = zero_in;
  assign co[(0)*COEF_W+:COEF_W] = coef_in;
  assign in_ready = rdy[0];

  genvar s;
  generate
    for (s = 0; s < NST; s++) begin : g_st
      logic [C_W-1:0] p_next;
      if (K_MAX >= 2) begin : g_mul
        localparam int J = s + 2;
        logic [2*C_W-1:0] prod;
        assign prod = {{C_W{1'b0}}, p[(s)*C_W+:C_W]} * {{C_W{1'b0}}, cc[(s)*C_W+:C_W]};
        /* verilator lint_off UNUSEDSIGNAL */
        logic [2*C_W-CF:0] pr;  // <= 2^CF: the top bits are 0
        /* verilator lint_on UNUSEDSIGNAL */
        lobefx_round #(
            .WI(2 * C_W),
            .S(CF),
            .SIGNED(1'b0),
            .HALF_UP(lobefx_cfg_pkg::HALF_UP)
        ) u_rnd_p (
            .v(prod),
            .r(pr)
        );
        assign p_next = ({{(32 - K_BITS) {1'b0}}, kk[(s)*K_BITS+:K_BITS]} >= J) ? pr[C_W-1:0] : p[(s)*C_W+:C_W];
      end else begin : g_pass
        assign p_next = p[(s)*C_W+:C_W];
      end
      logic v_q;
      assign vq[s] = v_q;
      assign rdy[s] = out_ready || !(&vq[NST-1:s]);
      assign v[s+1] = v_q;
      always_ff @(posedge clk) begin
        if (rst) v_q <= 1'b0;
        else if (rdy[s]) v_q <= v[s];
      end
      logic [C_W-1:0] p_q, c_q;
      logic [K_BITS-1:0] k_q;
      logic z_q;
      logic [COEF_W-1:0] co_q;
      always_ff @(posedge clk) begin
        if (v[s] && rdy[s]) begin
          p_q <= p_next;
          c_q <= cc[(s)*C_W+:C_W];
          k_q <= kk[(s)*K_BITS+:K_BITS];
          z_q <= z[s];
          co_q <= co[(s)*COEF_W+:COEF_W];
        end
      end
      assign p[(s+1)*C_W+:C_W] = p_q;
      assign cc[(s+1)*C_W+:C_W] = c_q;
      assign kk[(s+1)*K_BITS+:K_BITS] = k_q;
      assign z[s+1] = z_q;
      assign co[(s+1)*COEF_W+:COEF_W] = co_q;
    end
  endgenerate

  /* verilator lint_off UNUSEDSIGNAL */
  logic [C_W-YS:0] y_r;  // <= 2^YF: the top bit is 0
  wire unused_tail = ^{cc[(NST)*C_W+:C_W], kk[(NST)*K_BITS+:K_BITS]};
  /* verilator lint_on UNUSEDSIGNAL */
  lobefx_round #(
      .WI(C_W),
      .S(YS),
      .SIGNED(1'b0),
      .HALF_UP(lobefx_cfg_pkg::HALF_UP)
  ) u_rnd_y (
      .v(p[(NST)*C_W+:C_W]),
      .r(y_r)
  );
  assign y = z[NST] ? '0 : y_r[Y_W-1:0];
  assign coef = co[(NST)*COEF_W+:COEF_W];
  assign out_valid = v[NST];
endmodule
