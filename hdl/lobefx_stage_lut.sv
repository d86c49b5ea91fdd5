// Stage 2 of a lut unit (lobe = lut, core/fixed/unit_model.hpp): y = cos^n
// read from the material's table. The LUT table (R_FILE) holds every
// material's table one after the other; the material word's s2 field carries
// the material's base, so the address is s2 + i_r (i_r = q >> RS) and
// s2 + i_r + 1, interpolated with the RS low bits f_r, rounded to uY_W.YF
// (YS = RF - YF bits), 0 on t_le0 (which stage 1 also sets past the range
// cut). One register stage, and the angle stage's cuts (lobefx_pipe), which
// have the same shape: CUT_A_ROM after the table reads, CUT_A_DR after
// t1 - t0, CUT_A_IPP after the interpolation's partial products, CUT_A_ISUM
// after their sums in groups (lobefx_mul_tail), CUT_A_R after y_full; its
// output register is OUT_A. coef passes through.
module lobefx_stage_lut (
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
    output logic [lobefx_cfg_pkg::Y_W-1:0]    y,
    output logic [lobefx_cfg_pkg::COEF_W-1:0] coef
);
  localparam int QB = lobefx_cfg_pkg::Q_BITS;  // q < 2^QB past stage 1's range clamp
  localparam int RA = lobefx_cfg_pkg::RA;
  localparam int RS = lobefx_cfg_pkg::RS;
  localparam int R_W = lobefx_cfg_pkg::R_W;
  localparam int Y_W = lobefx_cfg_pkg::Y_W;
  localparam int YS = lobefx_cfg_pkg::YS;
  localparam int S2_W = lobefx_cfg_pkg::S2_W;
  localparam int ENTRIES = lobefx_cfg_pkg::R_ENTRIES;
  localparam int LA = $clog2(ENTRIES);  // a table address: base + i_r <= ENTRIES - 2
  localparam int DW = R_W + 1 + RS;  // (t1 - t0) * f_r, signed, exact
  localparam int NBI = lobefx_cfg_pkg::NB_AI;
  localparam int IPP_W = NBI * (R_W + 1 + (RS + NBI - 1) / NBI);

  logic [R_W-1:0] t_rom[ENTRIES];
  initial $readmemh(lobefx_cfg_pkg::R_FILE, t_rom);

  /* verilator lint_off UNUSEDSIGNAL */
  wire unused_in = ^{k_in, s2_in, q};  // k = 1; s2's bits above the address; q's above QB are 0
  /* verilator lint_on UNUSEDSIGNAL */

  // The fields that travel with the sample through the stage (its side
  // band; one struct signal per level, fields read by name).
  typedef struct packed {
    logic                              zero;
    logic [lobefx_cfg_pkg::COEF_W-1:0] coef;
  } sb_zero_coef_t;

  sb_zero_coef_t sb0;  // zero = t_le0
`ifdef YOSYS  // Yosys 0.23 reads $bits of a signal only, Icarus 11 of a type only
  localparam int SB_W = $bits(sb0);
`else
  localparam int SB_W = $bits(sb_zero_coef_t);
`endif
  assign sb0.zero = zero_in;
  assign sb0.coef = coef_in;
  logic [RS-1:0] f0;
  assign f0 = q[RS-1:0];
  logic [LA-1:0] a0, a1;
  generate
    if (S2_W >= LA) begin : g_base
      assign a0 = s2_in[LA-1:0] + {{(LA - RA) {1'b0}}, q[QB-1:RS]};
    end else begin : g_base_narrow
      assign a0 = {{(LA - S2_W) {1'b0}}, s2_in} + {{(LA - RA) {1'b0}}, q[QB-1:RS]};
    end
  endgenerate
  assign a1 = a0 + 1'b1;
  logic [R_W-1:0] t0_0, t1_0;
  assign t0_0 = t_rom[a0];
  assign t1_0 = t_rom[a1];

  logic v1, rd1;
  sb_zero_coef_t sb1;
  logic [RS-1:0] f1;
  logic [R_W-1:0] t0_1, t1_1;
  lobefx_pipe #(.W(SB_W + RS + 2 * R_W), .MODE(lobefx_cfg_pkg::CUT_A_ROM)) u_cut_rom (
      clk, rst, in_valid, in_ready, {sb0, f0, t0_0, t1_0}, v1, rd1, {sb1, f1, t0_1, t1_1});

  logic [R_W:0] dt1;  // t1 - t0, signed (<= 0: cos^n falls with q)
  assign dt1 = $signed({1'b0, t1_1}) - $signed({1'b0, t0_1});

  logic v2, rd2;
  sb_zero_coef_t sb2;
  logic [RS-1:0] f2;
  logic [R_W-1:0] t0_2;
  logic [R_W:0] dt2;
  lobefx_pipe #(.W(SB_W + RS + R_W + R_W + 1), .MODE(lobefx_cfg_pkg::CUT_A_DR)) u_cut_dr (
      clk, rst, v1, rd1, {sb1, f1, t0_1, dt1}, v2, rd2, {sb2, f2, t0_2, dt2});

  logic [IPP_W-1:0] ipp2;  // (t1 - t0) * f_r in partial products
  lobefx_mul_pp #(.WA(R_W + 1), .WB(RS), .SA(1'b1), .SB(1'b0), .NB(NBI)) u_ipp (
      .a(dt2), .b(f2), .pp(ipp2));

  logic v3, rd3;
  sb_zero_coef_t sb3;
  logic [R_W-1:0] t0_3;
  logic [IPP_W-1:0] ipp3;
  lobefx_pipe #(.W(SB_W + R_W + IPP_W), .MODE(lobefx_cfg_pkg::CUT_A_IPP)) u_cut_ipp (
      clk, rst, v2, rd2, {sb2, t0_2, ipp2}, v3, rd3, {sb3, t0_3, ipp3});

  logic v3s, rd3s;
  sb_zero_coef_t sb3s;
  logic [R_W-1:0] t0_3s;
  logic [DW-1:0] dprod;
  lobefx_mul_tail #(.WA(R_W + 1), .WB(RS), .SA(1'b1), .SB(1'b0), .NB(NBI), .NG(lobefx_cfg_pkg::NG_AI),
                    .W(SB_W + R_W), .MODE(lobefx_cfg_pkg::CUT_A_ISUM)) u_isum (
      clk, rst, v3, rd3, {sb3, t0_3}, ipp3, v3s, rd3s, {sb3s, t0_3s}, dprod);
  logic [DW-RS:0] dt_rnd;  // s(R_W+2): rnd((t1 - t0) * f_r, RS)
  lobefx_round #(
      .WI(DW),
      .S(RS),
      .SIGNED(1'b1),
      .HALF_UP(lobefx_cfg_pkg::HALF_UP)
  ) u_rnd_i (
      .v(dprod),
      .r(dt_rnd)
  );
  /* verilator lint_off UNUSEDSIGNAL */
  logic [R_W+1:0] y_sum;  // between t1 and t0: the top bits are always 0
  /* verilator lint_on UNUSEDSIGNAL */
  assign y_sum = {2'b00, t0_3s} + dt_rnd;
  logic [R_W-1:0] yf3;
  assign yf3 = y_sum[R_W-1:0];

  logic v4, rd4;
  sb_zero_coef_t sb4;
  logic [R_W-1:0] yf4;
  lobefx_pipe #(.W(SB_W + R_W), .MODE(lobefx_cfg_pkg::CUT_A_R)) u_cut_r (
      clk, rst, v3s, rd3s, {sb3s, yf3}, v4, rd4, {sb4, yf4});

  /* verilator lint_off UNUSEDSIGNAL */
  logic [R_W-YS:0] y_r;  // rnd(y_full, YS) <= 2^YF: its top bit is always 0
  /* verilator lint_on UNUSEDSIGNAL */
  lobefx_round #(
      .WI(R_W),
      .S(YS),
      .SIGNED(1'b0),
      .HALF_UP(lobefx_cfg_pkg::HALF_UP)
  ) u_rnd_y (
      .v(yf4),
      .r(y_r)
  );
  logic [Y_W-1:0] y_next;
  logic [lobefx_cfg_pkg::COEF_W-1:0] coef4;
  assign y_next = sb4.zero ? '0 : y_r[Y_W-1:0];
  assign coef4 = sb4.coef;

  lobefx_pipe #(.W(lobefx_cfg_pkg::COEF_W + Y_W), .MODE(lobefx_cfg_pkg::OUT_A)) u_out (
      clk, rst, v4, rd4, {coef4, y_next}, out_valid, out_ready, {coef, y});
endmodule
