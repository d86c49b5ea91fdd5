// Stage 6 (core/fixed/unit_model.hpp, normalise on): out = coef * y, the exact
// product rounded to uOUT_W.OF and saturated. One register stage holding y
// and out.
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

  logic [P_W-1:0] prod;
  assign prod = {{Y_W{1'b0}}, coef} * {{COEF_W{1'b0}}, y_in};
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

  logic v_q;
  assign in_ready  = !v_q || out_ready;
  assign out_valid = v_q;
  always_ff @(posedge clk) begin
    if (rst) v_q <= 1'b0;
    else if (in_ready) v_q <= in_valid;
  end
  always_ff @(posedge clk) begin
    if (in_valid && in_ready) begin
      y   <= y_in;
      out <= out_next;
    end
  end
endmodule
