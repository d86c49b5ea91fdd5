// Stage 2 (core/fixed/unit_model.hpp): theta2 = q * R(q). R is read from the
// generated R table at i_r = q >> RS and i_r + 1 and interpolated with the
// RS low bits f_r; the exact product q * r is rounded to uT_W.TF and
// saturated. One register stage, and the cuts CUT_A_* the pipeline planner
// chose (lobefx_pipe): after the table reads, after r1 - r0, after the
// interpolation's partial products and their sums in groups, after r, after
// the partial products of q * r and their sums in groups (lobefx_mul_tail),
// after q * r (before its rounding); t_le0 and the material fields
// pass through.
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
  localparam int QB = lobefx_cfg_pkg::Q_BITS;  // q < 2^QB past stage 1's range clamp
  localparam int RA = lobefx_cfg_pkg::RA;
  localparam int RS = lobefx_cfg_pkg::RS;
  localparam int R_W = lobefx_cfg_pkg::R_W;
  localparam int T_W = lobefx_cfg_pkg::T_W;
  localparam int TS = lobefx_cfg_pkg::TS;
  localparam int DW = R_W + 1 + RS;  // (r1 - r0) * f_r, signed, exact
  localparam int PR_W = QB + R_W;  // q * r, exact
  localparam int TR_W = PR_W + 1 - TS;
  localparam int NBI = lobefx_cfg_pkg::NB_AI;
  localparam int IPP_W = NBI * (R_W + 1 + (RS + NBI - 1) / NBI);
  localparam int NBT = lobefx_cfg_pkg::NB_AT;
  localparam int TPP_W = NBT * (QB + (R_W + NBT - 1) / NBT);

  logic [R_W-1:0] r_rom[lobefx_cfg_pkg::R_ENTRIES];
  initial $readmemh(lobefx_cfg_pkg::R_FILE, r_rom);

  // The fields that travel with the sample through stage 2 (stage 1's
  // output; the stage's side band, one struct signal per level, fields read
  // by name).
  typedef struct packed {
    logic                              zero;
    logic [lobefx_cfg_pkg::K_BITS-1:0] k;
    logic [lobefx_cfg_pkg::S2_W-1:0]   s2;
    logic [lobefx_cfg_pkg::COEF_W-1:0] coef;
  } sb_zero_k_s2_coef_t;

  sb_zero_k_s2_coef_t sb0;  // zero = t_le0
`ifdef YOSYS  // Yosys 0.23 reads $bits of a signal only, Icarus 11 of a type only
  localparam int SB_W = $bits(sb0);
`else
  localparam int SB_W = $bits(sb_zero_k_s2_coef_t);
`endif
  assign sb0.zero = zero_in;
  assign sb0.k = k_in;
  assign sb0.s2 = s2_in;
  assign sb0.coef = coef_in;
  logic [QB-1:0] q0;
  assign q0 = q[QB-1:0];
  generate
    if (QB < Q_W) begin : g_q_top
      /* verilator lint_off UNUSEDSIGNAL */
      wire unused_q_top = ^q[Q_W-1:QB];  // 0: stage 1 clamps q to the table's range
      /* verilator lint_on UNUSEDSIGNAL */
    end
  endgenerate

  logic [RA:0] i_r, i_r1;
  assign i_r = {1'b0, q0[RS+RA-1:RS]};
  assign i_r1 = i_r + 1'b1;
  logic [R_W-1:0] r0_0, r1_0;
  assign r0_0 = r_rom[i_r];
  assign r1_0 = r_rom[i_r1];

  logic v1, rd1;
  sb_zero_k_s2_coef_t sb1;
  logic [QB-1:0] q1;
  logic [R_W-1:0] r0_1, r1_1;
  lobefx_pipe #(.W(SB_W + QB + 2 * R_W), .MODE(lobefx_cfg_pkg::CUT_A_ROM)) u_cut_rom (
      clk, rst, in_valid, in_ready, {sb0, q0, r0_0, r1_0}, v1, rd1, {sb1, q1, r0_1, r1_1});

  logic [R_W:0] dr1;  // r1 - r0, signed
  assign dr1 = $signed({1'b0, r1_1}) - $signed({1'b0, r0_1});

  logic v2, rd2;
  sb_zero_k_s2_coef_t sb2;
  logic [QB-1:0] q2;
  logic [R_W-1:0] r0_2;
  logic [R_W:0] dr2;
  lobefx_pipe #(.W(SB_W + QB + R_W + R_W + 1), .MODE(lobefx_cfg_pkg::CUT_A_DR)) u_cut_dr (
      clk, rst, v1, rd1, {sb1, q1, r0_1, dr1}, v2, rd2, {sb2, q2, r0_2, dr2});

  logic [IPP_W-1:0] ipp2;  // (r1 - r0) * f_r in partial products
  lobefx_mul_pp #(.WA(R_W + 1), .WB(RS), .SA(1'b1), .SB(1'b0), .NB(NBI)) u_ipp (
      .a(dr2), .b(q2[RS-1:0]), .pp(ipp2));

  logic v3, rd3;
  sb_zero_k_s2_coef_t sb3;
  logic [QB-1:0] q3;
  logic [R_W-1:0] r0_3;
  logic [IPP_W-1:0] ipp3;
  lobefx_pipe #(.W(SB_W + QB + R_W + IPP_W), .MODE(lobefx_cfg_pkg::CUT_A_IPP)) u_cut_ipp (
      clk, rst, v2, rd2, {sb2, q2, r0_2, ipp2}, v3, rd3, {sb3, q3, r0_3, ipp3});

  logic v3s, rd3s;
  sb_zero_k_s2_coef_t sb3s;
  logic [QB-1:0] q3s;
  logic [R_W-1:0] r0_3s;
  logic [DW-1:0] dprod;
  lobefx_mul_tail #(.WA(R_W + 1), .WB(RS), .SA(1'b1), .SB(1'b0), .NB(NBI), .NG(lobefx_cfg_pkg::NG_AI),
                    .W(SB_W + QB + R_W), .MODE(lobefx_cfg_pkg::CUT_A_ISUM)) u_isum (
      clk, rst, v3, rd3, {sb3, q3, r0_3}, ipp3, v3s, rd3s, {sb3s, q3s, r0_3s}, dprod);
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
  assign r_sum = {2'b00, r0_3s} + dr_rnd;
  logic [R_W-1:0] r3;
  assign r3 = r_sum[R_W-1:0];

  logic v4, rd4;
  sb_zero_k_s2_coef_t sb4;
  logic [QB-1:0] q4;
  logic [R_W-1:0] r4;
  lobefx_pipe #(.W(SB_W + QB + R_W), .MODE(lobefx_cfg_pkg::CUT_A_R)) u_cut_r (
      clk, rst, v3s, rd3s, {sb3s, q3s, r3}, v4, rd4, {sb4, q4, r4});

  logic [TPP_W-1:0] tpp4;  // q * r in partial products
  lobefx_mul_pp #(.WA(QB), .WB(R_W), .SA(1'b0), .SB(1'b0), .NB(NBT)) u_tpp (
      .a(q4), .b(r4), .pp(tpp4));

  logic v5, rd5;
  sb_zero_k_s2_coef_t sb5;
  logic [TPP_W-1:0] tpp5;
  lobefx_pipe #(.W(SB_W + TPP_W), .MODE(lobefx_cfg_pkg::CUT_A_PP)) u_cut_pp (
      clk, rst, v4, rd4, {sb4, tpp4}, v5, rd5, {sb5, tpp5});

  logic v5s, rd5s;
  sb_zero_k_s2_coef_t sb5s;
  logic [PR_W-1:0] prod5;
  lobefx_mul_tail #(.WA(QB), .WB(R_W), .SA(1'b0), .SB(1'b0), .NB(NBT), .NG(lobefx_cfg_pkg::NG_AT),
                    .W(SB_W), .MODE(lobefx_cfg_pkg::CUT_A_SUM)) u_tsum (
      clk, rst, v5, rd5, sb5, tpp5, v5s, rd5s, sb5s, prod5);

  logic v6, rd6;
  sb_zero_k_s2_coef_t sb6;
  logic [PR_W-1:0] prod;
  lobefx_pipe #(.W(SB_W + PR_W), .MODE(lobefx_cfg_pkg::CUT_A_PROD)) u_cut_prod (
      clk, rst, v5s, rd5s, {sb5s, prod5}, v6, rd6, {sb6, prod});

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
  generate
    if (TR_W > T_W) begin : g_sat
      assign theta2_next = (|t_r[TR_W-1:T_W]) ? '1 : t_r[T_W-1:0];
    end else begin : g_fits  // q < 2^(1-RE), RE >= 1: q * r < 4 always fits
      assign theta2_next = {{(T_W - TR_W) {1'b0}}, t_r};
    end
  endgenerate

  sb_zero_k_s2_coef_t sb_out;
  lobefx_pipe #(.W(SB_W + T_W), .MODE(lobefx_cfg_pkg::OUT_A)) u_out (
      clk, rst, v6, rd6, {sb6, theta2_next}, out_valid, out_ready, {sb_out, theta2});
  assign zero = sb_out.zero;
  assign k = sb_out.k;
  assign s2 = sb_out.s2;
  assign coef = sb_out.coef;
endmodule
