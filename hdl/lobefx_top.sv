// The specular unit: stages 1-6 of core/fixed/unit_model.hpp, one module each,
// joined by valid/ready handshakes (a stage holds its result until the next
// one takes it; ready is !valid || ready of the next stage, so bubbles
// collapse and the unit accepts one input per clock while out_ready is high).
// Synchronous active-high reset clears the valid bits only. Latency:
// lobefx_cfg_pkg::LATENCY register stages from the input handshake to the
// output handshake. Without the normalise stage out_val is 0. A Blinn unit
// (lobefx_cfg_pkg::BLINN) has lobefx_stage_exp in place of stages 4 and 5; a lut
// unit (lobefx_cfg_pkg::LUT) has lobefx_stage_lut in place of stages 2 to 5.
module lobefx_top (
    input  logic                                 clk,
    input  logic                                 rst,
    input  logic                                 in_valid,
    output logic                                 in_ready,
    input  logic [lobefx_cfg_pkg::B-1:0]         in_nx,
    input  logic [lobefx_cfg_pkg::B-1:0]         in_ny,
    input  logic [lobefx_cfg_pkg::B-1:0]         in_nz,
    input  logic [lobefx_cfg_pkg::B-1:0]         in_hx,
    input  logic [lobefx_cfg_pkg::B-1:0]         in_hy,
    input  logic [lobefx_cfg_pkg::B-1:0]         in_hz,
    input  logic [lobefx_cfg_pkg::MAT_IDX_W-1:0] in_mat,
    input  logic [lobefx_cfg_pkg::N_W-1:0]       in_n,  // per-pixel n (PP units; else unused)
    output logic                                 out_valid,
    input  logic                                 out_ready,
    output logic [lobefx_cfg_pkg::Y_W-1:0]       out_y,
    output logic [lobefx_cfg_pkg::OUT_W-1:0]     out_val
);
  localparam int Q_W = lobefx_cfg_pkg::Q_W;
  localparam int T_W = lobefx_cfg_pkg::T_W;
  localparam int W_W = lobefx_cfg_pkg::W_W;
  localparam int C_W = lobefx_cfg_pkg::C_W;
  localparam int Y_W = lobefx_cfg_pkg::Y_W;
  localparam int K_BITS = lobefx_cfg_pkg::K_BITS;
  localparam int S2_W = lobefx_cfg_pkg::S2_W;
  localparam int COEF_W = lobefx_cfg_pkg::COEF_W;

  // The stage outputs are readable from the harness (public_flat_rd) for its
  // mismatch reports; Yosys ignores the comments.
  logic v1  /*verilator public_flat_rd*/;
  logic r1  /*verilator public_flat_rd*/;
  logic z1  /*verilator public_flat_rd*/;
  logic [Q_W-1:0] q1  /*verilator public_flat_rd*/;
  logic [K_BITS-1:0] k1;
  logic [S2_W-1:0] s2_1;
  logic [COEF_W-1:0] co1;
  lobefx_stage_q u_q (
      .clk(clk),
      .rst(rst),
      .in_valid(in_valid),
      .in_ready(in_ready),
      .nx(in_nx),
      .ny(in_ny),
      .nz(in_nz),
      .hx(in_hx),
      .hy(in_hy),
      .hz(in_hz),
      .mat(in_mat),
      .n(in_n),
      .out_valid(v1),
      .out_ready(r1),
      .q(q1),
      .t_le0(z1),
      .k(k1),
      .s2(s2_1),
      .coef(co1)
  );

  logic v2  /*verilator public_flat_rd*/;
  logic r2  /*verilator public_flat_rd*/;
  logic z2;
  logic [T_W-1:0] t2  /*verilator public_flat_rd*/;
  logic [K_BITS-1:0] k2;
  logic [S2_W-1:0] s2_2;
  logic [COEF_W-1:0] co2;
  logic v3  /*verilator public_flat_rd*/;
  logic r3  /*verilator public_flat_rd*/;
  logic z3  /*verilator public_flat_rd*/;
  logic [W_W-1:0] w3  /*verilator public_flat_rd*/;
  logic [K_BITS-1:0] k3;
  logic [COEF_W-1:0] co3;
  logic [Y_W-1:0] y5  /*verilator public_flat_rd*/;
  logic [COEF_W-1:0] co5;
  logic v5  /*verilator public_flat_rd*/;
  logic r5  /*verilator public_flat_rd*/;
  // lobe = lut: stage 2 is lobefx_stage_lut (cos^n from the material's table)
  // and goes straight to stage 6; v2..v4 then mirror its output handshake
  // for the stage probe, the values they would carry held at 0.
  generate
    if (!lobefx_cfg_pkg::LUT) begin : g_angle
    lobefx_stage_angle u_angle (
        .clk(clk),
        .rst(rst),
        .in_valid(v1),
        .in_ready(r1),
        .q(q1),
        .zero_in(z1),
        .k_in(k1),
        .s2_in(s2_1),
        .coef_in(co1),
        .out_valid(v2),
        .out_ready(r2),
        .theta2(t2),
        .zero(z2),
        .k(k2),
        .s2(s2_2),
        .coef(co2)
    );

    lobefx_stage_scale u_scale (
        .clk(clk),
        .rst(rst),
        .in_valid(v2),
        .in_ready(r2),
        .theta2(t2),
        .zero_in(z2),
        .k_in(k2),
        .s2(s2_2),
        .coef_in(co2),
        .out_valid(v3),
        .out_ready(r3),
        .w(w3),
        .zero(z3),
        .k(k3),
        .coef(co3)
    );
    end else begin : g_lut
      lobefx_stage_lut u_lut (
          .clk(clk),
          .rst(rst),
          .in_valid(v1),
          .in_ready(r1),
          .q(q1),
          .zero_in(z1),
          .k_in(k1),
          .s2_in(s2_1),
          .coef_in(co1),
          .out_valid(v5),
          .out_ready(r5),
          .y(y5),
          .coef(co5)
      );
      assign v2 = v5;
      assign r2 = r5;
      assign z2 = 1'b0;
      assign t2 = '0;
      assign k2 = k1;
      assign s2_2 = '0;
      assign co2 = co5;
      assign v3 = v5;
      assign r3 = r5;
      assign z3 = 1'b0;
      assign w3 = '0;
      assign k3 = k2;
      assign co3 = co5;
      /* verilator lint_off UNUSEDSIGNAL */
      wire unused_lut = ^{z2, s2_2, co2, co3};  // no scale stage reads them
      /* verilator lint_on UNUSEDSIGNAL */
    end
  endgenerate

  logic v4  /*verilator public_flat_rd*/;
  logic r4  /*verilator public_flat_rd*/;
  logic z4;
  logic [C_W-1:0] c4  /*verilator public_flat_rd*/;
  logic [K_BITS-1:0] k4;
  logic [COEF_W-1:0] co4;
  // lobe = blinn: stage 4 is lobefx_stage_exp (2^-w) and there is no power
  // stage; v4/r4/c4 then mirror its output handshake for the stage probe.
  generate
    if (lobefx_cfg_pkg::LUT) begin : g_lut_tail
      assign v4 = v5;
      assign r4 = r5;
      assign z4 = 1'b0;
      assign c4 = '0;
      assign k4 = k3;
      assign co4 = co5;
      /* verilator lint_off UNUSEDSIGNAL */
      wire unused_lut_tail = ^{z4, k4, co4};  // no power stage reads them
      /* verilator lint_on UNUSEDSIGNAL */
    end else if (!lobefx_cfg_pkg::BLINN) begin : g_fmod
  lobefx_stage_cos u_cos (
      .clk(clk),
      .rst(rst),
      .in_valid(v3),
      .in_ready(r3),
      .w(w3),
      .zero_in(z3),
      .k_in(k3),
      .coef_in(co3),
      .out_valid(v4),
      .out_ready(r4),
      .c(c4),
      .zero(z4),
      .k(k4),
      .coef(co4)
  );

  lobefx_stage_power u_power (
      .clk(clk),
      .rst(rst),
      .in_valid(v4),
      .in_ready(r4),
      .c(c4),
      .zero_in(z4),
      .k_in(k4),
      .coef_in(co4),
      .out_valid(v5),
      .out_ready(r5),
      .y(y5),
      .coef(co5)
  );
    end else begin : g_blinn
      lobefx_stage_exp u_exp (
          .clk(clk),
          .rst(rst),
          .in_valid(v3),
          .in_ready(r3),
          .w(w3),
          .zero_in(z3),
          .coef_in(co3),
          .out_valid(v5),
          .out_ready(r5),
          .c(c4),
          .y(y5),
          .coef(co5)
      );
      assign v4 = v5;
      assign r4 = r5;
      assign z4 = 1'b0;
      assign k4 = k3;
      assign co4 = co5;
      /* verilator lint_off UNUSEDSIGNAL */
      wire unused_blinn = ^{z4, k4, co4};  // no power stage reads them
      /* verilator lint_on UNUSEDSIGNAL */
    end
  endgenerate

  generate
    if (lobefx_cfg_pkg::NORMALISE) begin : g_norm
      lobefx_stage_norm u_norm (
          .clk(clk),
          .rst(rst),
          .in_valid(v5),
          .in_ready(r5),
          .y_in(y5),
          .coef(co5),
          .out_valid(out_valid),
          .out_ready(out_ready),
          .y(out_y),
          .out(out_val)
      );
    end else begin : g_no_norm
      /* verilator lint_off UNUSEDSIGNAL */
      wire unused_coef = ^co5;
      /* verilator lint_on UNUSEDSIGNAL */
      assign r5 = out_ready;
      assign out_valid = v5;
      assign out_y = y5;
      assign out_val = '0;
    end
  endgenerate
endmodule
