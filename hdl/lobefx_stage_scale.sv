// Stage 3 (core/fixed/unit_model.hpp): w = s2 * theta2, the exact product rounded
// to w_r; w_r >= W_CUT (the generated (pi/2)^2) sets the cut flag and w = 0.
// One register stage; the zero flag becomes t_le0 | cut.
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

  logic [P_W-1:0] prod;
  assign prod = {{T_W{1'b0}}, s2} * {{S2_W{1'b0}}, theta2};
  logic [WR_W-1:0] w_r;
  lobefx_round #(
      .WI(P_W),
      .S(WS),
      .SIGNED(1'b0),
      .HALF_UP(lobefx_cfg_pkg::HALF_UP)
  ) u_rnd_w (
      .v(prod),
      .r(w_r)
  );
  logic cut;
  assign cut = w_r >= {{(WR_W - W_W) {1'b0}}, lobefx_cfg_pkg::W_CUT};

  logic v_q;
  assign in_ready  = !v_q || out_ready;
  assign out_valid = v_q;
  always_ff @(posedge clk) begin
    if (rst) v_q <= 1'b0;
    else if (in_ready) v_q <= in_valid;
  end
  always_ff @(posedge clk) begin
    if (in_valid && in_ready) begin
      w <= cut ? '0 : w_r[W_W-1:0];
      zero <= zero_in | cut;
      k <= k_in;
      coef <= coef_in;
    end
  end
endmodule
