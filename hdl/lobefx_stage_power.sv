// Stage 5 (core/fixed/unit_model.hpp): y = c^k. Register stage s = 0 .. POWER_STAGES-1
// computes p_j, j = s + 2, = rnd(p_(j-1) * c, CF) when j <= k, else passes
// p_(j-1) on (K_MAX = 1: one register stage that holds p_1 = c); with
// CUT_P_PP each multiplier's partial products get a register of their own
// (lobefx_pipe), with CUT_P_SUM their sums in groups (lobefx_mul_tail). The output y = rnd(p_K_MAX, YS), forced to 0 when
// t_le0 | cut, is formed from the last register (no logic from the inputs).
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
  localparam int NBP = lobefx_cfg_pkg::NB_P;
  localparam int PP_W = NBP * (C_W + (C_W + NBP - 1) / NBP);
  // A slot: what travels with the sample through stage 5's registers, the
  // side band {k, zero, coef} of stages 3 to 5 with c and the power p_j so
  // far; c and k on top, so that the last register's (never read) are its
  // top bits, which synthesis drops.
  typedef struct packed {
    logic [C_W-1:0]    c;
    logic [K_BITS-1:0] k;
    logic              zero;
    logic [COEF_W-1:0] coef;
    logic [C_W-1:0]    p;
  } power_slot_t;
  power_slot_t sl_in, sl_out;  // slot 0 and slot NST
`ifdef YOSYS  // Yosys 0.23 reads $bits of a signal only, Icarus 11 of a type only
  localparam int SL_W = $bits(sl_in);
`else
  localparam int SL_W = $bits(power_slot_t);
`endif

  // Slot 0 is the stage input, slot s + 1 register stage s's output; the
  // slots are packed flat (Yosys 0.23 reads no 2-D packed arrays), and inside
  // the loop they are unpacked by position in power_slot_t's order (Yosys
  // 0.23 cannot read a member of a struct signal declared in a generate loop,
  // Icarus 11 one of an array element).
  logic [NST:0] v;
  logic [NST:0] rdy;  // rdy[s]: register stage s takes a value (rdy[NST] = out_ready)
  logic [(NST+1)*SL_W-1:0] sl;

  assign v[0] = in_valid;
  assign in_ready = rdy[0];
  assign rdy[NST] = out_ready;
  assign sl_in.c = c;
  assign sl_in.k = k_in;
  assign sl_in.zero = zero_in;
  assign sl_in.coef = coef_in;
  assign sl_in.p = c;  // p_1
  assign sl[0+:SL_W] = sl_in;

  genvar s;
  generate
    for (s = 0; s < NST; s++) begin : g_st
      logic [C_W-1:0] p_in, c_in;
      logic [K_BITS-1:0] k_s;
      logic [COEF_W:0] zc;  // {zero, coef}
      assign {c_in, k_s, zc, p_in} = sl[s*SL_W+:SL_W];
      logic [SL_W-1:0] next;
      logic vn, rn;  // into the stage's register
      if (K_MAX >= 2) begin : g_mul
        localparam int J = s + 2;
        logic [PP_W-1:0] pp, pp_m;
        lobefx_mul_pp #(.WA(C_W), .WB(C_W), .SA(1'b0), .SB(1'b0), .NB(NBP)) u_pp (
            .a(p_in), .b(c_in), .pp(pp));
        logic [C_W-1:0] p_m, c_m;
        logic [K_BITS-1:0] k_m;
        logic [COEF_W:0] zc_m;
        logic vm, rm;  // between the partial products and their sums
        lobefx_pipe #(.W(SL_W + PP_W), .MODE(lobefx_cfg_pkg::CUT_P_PP)) u_cut_pp (
            clk, rst, v[s], rdy[s], {c_in, k_s, zc, p_in, pp}, vm, rm, {c_m, k_m, zc_m, p_m, pp_m});
        logic [C_W-1:0] p_s, c_s;
        logic [K_BITS-1:0] k_s2;
        logic [COEF_W:0] zc_s;
        logic vs, rs;
        logic [2*C_W-1:0] prod;
        lobefx_mul_tail #(.WA(C_W), .WB(C_W), .SA(1'b0), .SB(1'b0), .NB(NBP), .NG(lobefx_cfg_pkg::NG_P),
                          .W(SL_W), .MODE(lobefx_cfg_pkg::CUT_P_SUM)) u_sum (
            clk, rst, vm, rm, {c_m, k_m, zc_m, p_m}, pp_m, vs, rs, {c_s, k_s2, zc_s, p_s}, prod);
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
        logic [C_W-1:0] p_next;
        assign p_next = ({{(32 - K_BITS) {1'b0}}, k_s2} >= J) ? pr[C_W-1:0] : p_s;
        assign next = {c_s, k_s2, zc_s, p_next};
        assign vn = vs;
        assign rs = rn;
      end else begin : g_pass
        assign vn = v[s];
        assign rdy[s] = rn;
        assign next = sl[s*SL_W+:SL_W];
      end
      lobefx_pipe #(.W(SL_W), .MODE(s == NST - 1 ? lobefx_cfg_pkg::OUT_P : 1)) u_reg (
          clk, rst, vn, rn, next, v[s+1], rdy[s+1], sl[(s+1)*SL_W+:SL_W]);
    end
  endgenerate

  /* verilator lint_off UNUSEDSIGNAL */
  logic [C_W+K_BITS-1:0] unused_tail;  // the last register's c and k
  logic [C_W-YS:0] y_r;  // <= 2^YF: the top bit is 0
  /* verilator lint_on UNUSEDSIGNAL */
  assign sl_out = sl[NST*SL_W+:SL_W];
  assign unused_tail = {sl_out.c, sl_out.k};
  assign coef = sl_out.coef;
  lobefx_round #(
      .WI(C_W),
      .S(YS),
      .SIGNED(1'b0),
      .HALF_UP(lobefx_cfg_pkg::HALF_UP)
  ) u_rnd_y (
      .v(sl_out.p),
      .r(y_r)
  );
  assign y = sl_out.zero ? '0 : y_r[Y_W-1:0];
  assign out_valid = v[NST];
endmodule
