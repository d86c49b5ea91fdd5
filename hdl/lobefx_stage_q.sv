// Stage 1 (core/fixed/unit_model.hpp): q = |N-H|^2 (chord) or 2 - 2 N.H (dot),
// exact, then rounded (or exactly left-shifted) to uQ_W.QF and saturated;
// the flag t_le0 (q >= 2, N.H <= 0, or q past the R table's range) and the
// material's {k, s2, coef}, read from the generated material table, travel
// with it; for a per-pixel material (PP units) s2 and coef are computed here
// from the pixel's n. One register stage.
module lobefx_stage_q (
    input  logic                                   clk,
    input  logic                                   rst,
    input  logic                                   in_valid,
    output logic                                   in_ready,
    input  logic [lobefx_cfg_pkg::B-1:0]           nx,
    input  logic [lobefx_cfg_pkg::B-1:0]           ny,
    input  logic [lobefx_cfg_pkg::B-1:0]           nz,
    input  logic [lobefx_cfg_pkg::B-1:0]           hx,
    input  logic [lobefx_cfg_pkg::B-1:0]           hy,
    input  logic [lobefx_cfg_pkg::B-1:0]           hz,
    input  logic [lobefx_cfg_pkg::MAT_IDX_W-1:0]   mat,
    input  logic [lobefx_cfg_pkg::N_W-1:0]         n,
    output logic                                   out_valid,
    input  logic                                   out_ready,
    output logic [lobefx_cfg_pkg::Q_W-1:0]         q,
    output logic                                   t_le0,
    output logic [lobefx_cfg_pkg::K_BITS-1:0]      k,
    output logic [lobefx_cfg_pkg::S2_W-1:0]        s2,
    output logic [lobefx_cfg_pkg::COEF_W-1:0]      coef
);
  localparam int B = lobefx_cfg_pkg::B;
  localparam int F = lobefx_cfg_pkg::F;
  localparam int PW = lobefx_cfg_pkg::QFULL_W;  // 2B+3: every stage-1 value fits, signed
  localparam int QS = lobefx_cfg_pkg::QS;
  localparam int Q_W = lobefx_cfg_pkg::Q_W;
  localparam int QR_W = QS >= 0 ? PW + 1 - QS : PW - QS;
  localparam int K_BITS = lobefx_cfg_pkg::K_BITS;
  localparam int S2_W = lobefx_cfg_pkg::S2_W;
  localparam int COEF_W = lobefx_cfg_pkg::COEF_W;
  localparam int MAT_W = lobefx_cfg_pkg::MAT_W;
  localparam int N_MAT = lobefx_cfg_pkg::N_MAT;
  localparam logic signed [PW-1:0] TWO = {{(PW - 1) {1'b0}}, 1'b1} << (2 * F + 1);  // 2.0 at 2F

  // Sign-extend the six components to PW bits: all products and sums below
  // are exact in PW bits (|chord sum| < 2^(2B+2), |2 - 2p| < 2^(2B+2)).
  logic signed [PW-1:0] enx, eny, enz, ehx, ehy, ehz;
  assign enx = {{(PW - B) {nx[B-1]}}, nx};
  assign eny = {{(PW - B) {ny[B-1]}}, ny};
  assign enz = {{(PW - B) {nz[B-1]}}, nz};
  assign ehx = {{(PW - B) {hx[B-1]}}, hx};
  assign ehy = {{(PW - B) {hy[B-1]}}, hy};
  assign ehz = {{(PW - B) {hz[B-1]}}, hz};

  logic signed [PW-1:0] q_full;  // u(2B+3).2F, non-negative
  generate
    if (lobefx_cfg_pkg::CHORD) begin : g_chord
      logic signed [PW-1:0] d0, d1, d2;  // d_i = N_i - H_i, s(B+1).F
      assign d0 = enx - ehx;
      assign d1 = eny - ehy;
      assign d2 = enz - ehz;
      assign q_full = d0 * d0 + d1 * d1 + d2 * d2;
    end else begin : g_dot
      logic signed [PW-1:0] p0, p1, p2, two_m;  // p_i = N_i H_i, s(2B).2F
      assign p0 = enx * ehx;
      assign p1 = eny * ehy;
      assign p2 = enz * ehz;
      assign two_m = TWO - ((p0 + p1 + p2) <<< 1);
      assign q_full = two_m[PW-1] ? '0 : two_m;  // max(0, 2 - 2p)
    end
  endgenerate

  logic t_le0_next;
  assign t_le0_next = q_full >= TWO;

  logic [QR_W-1:0] q_r;  // q before saturation
  generate
    if (QS >= 0) begin : g_round
      lobefx_round #(
          .WI(PW),
          .S(QS),
          .SIGNED(1'b0),
          .HALF_UP(lobefx_cfg_pkg::HALF_UP)
      ) u_rnd (
          .v(q_full),
          .r(q_r)
      );
    end else begin : g_shift
      assign q_r = {q_full, {(-QS) {1'b0}}};  // exact left shift
    end
  endgenerate
  logic [Q_W-1:0] q_sat, q_next;
  assign q_sat = (|q_r[QR_W-1:Q_W]) ? '1 : q_r[Q_W-1:0];
  // R table range cut (RE > 0): q past the table's range is clamped to its
  // end and flagged with t_le0 (output 0: no material's lobe reaches it).
  localparam int RE = lobefx_cfg_pkg::RE;
  logic q_hi;
  generate
    if (RE > 0) begin : g_range
      assign q_hi = |q_sat[Q_W-1-:RE];
      // The top RE bits are 0 by construction (not only when q_hi is low).
      assign q_next = {{RE{1'b0}}, q_hi ? {(Q_W - RE) {1'b1}} : q_sat[Q_W-RE-1:0]};
    end else begin : g_full
      assign q_hi = 1'b0;
      assign q_next = q_sat;
    end
  endgenerate

  logic [MAT_W-1:0] mat_rom[N_MAT];
  initial $readmemh(lobefx_cfg_pkg::MAT_FILE, mat_rom);
  logic [MAT_W-1:0] mword;
  assign mword = mat_rom[mat];

  // s2 and coef: the table's, or for a per-pixel material
  //   s2   = min(rnd(n * s2_slope, PS), 2^S2_W - 1)
  //   coef = clamp(rnd(n * coef_slope, PS) + coef_offset, 0, 2^COEF_W - 1)
  logic [S2_W-1:0] s2_next;
  logic [COEF_W-1:0] coef_next;
  generate
    if (lobefx_cfg_pkg::PP) begin : g_pp
      localparam int N_W = lobefx_cfg_pkg::N_W;
      localparam int PS = lobefx_cfg_pkg::PS;
      localparam int S2S_W = lobefx_cfg_pkg::S2S_W;
      localparam int CS_W = lobefx_cfg_pkg::CS_W;
      localparam int CO_W = lobefx_cfg_pkg::CO_W;
      localparam int R2_W = N_W + S2S_W + 1 - PS;
      localparam int R3_W = N_W + CS_W + 1 - PS;
      localparam int SUM_W = (R3_W > CO_W ? R3_W : CO_W) + 2;
      logic pp;
      logic [S2S_W-1:0] s2s;
      logic [CS_W-1:0] cslope;
      logic [CO_W-1:0] coff;
      assign pp = mword[COEF_W+S2_W+CO_W+CS_W+S2S_W];
      assign s2s = mword[COEF_W+S2_W+CO_W+CS_W+:S2S_W];
      assign cslope = mword[COEF_W+S2_W+CO_W+:CS_W];
      assign coff = mword[COEF_W+S2_W+:CO_W];
      logic [N_W+S2S_W-1:0] ps2;
      logic [N_W+CS_W-1:0] pco;
      assign ps2 = {{S2S_W{1'b0}}, n} * {{N_W{1'b0}}, s2s};
      assign pco = {{CS_W{1'b0}}, n} * {{N_W{1'b0}}, cslope};
      logic [R2_W-1:0] s2_r;
      logic [R3_W-1:0] co_r;
      lobefx_round #(
          .WI(N_W + S2S_W),
          .S(PS),
          .SIGNED(1'b0),
          .HALF_UP(lobefx_cfg_pkg::HALF_UP)
      ) u_rnd_s2 (
          .v(ps2),
          .r(s2_r)
      );
      lobefx_round #(
          .WI(N_W + CS_W),
          .S(PS),
          .SIGNED(1'b0),
          .HALF_UP(lobefx_cfg_pkg::HALF_UP)
      ) u_rnd_co (
          .v(pco),
          .r(co_r)
      );
      logic [S2_W-1:0] s2_pp;
      if (R2_W > S2_W) begin : g_s2_sat
        assign s2_pp = (|s2_r[R2_W-1:S2_W]) ? '1 : s2_r[S2_W-1:0];
      end else begin : g_s2_fit
        assign s2_pp = {{(S2_W - R2_W) {1'b0}}, s2_r};
      end
      logic signed [SUM_W-1:0] csum;
      assign csum = $signed({{(SUM_W - R3_W) {1'b0}}, co_r}) + $signed({{(SUM_W - CO_W) {coff[CO_W-1]}}, coff});
      logic [COEF_W-1:0] coef_pp;
      if (SUM_W - 1 > COEF_W) begin : g_co_sat
        assign coef_pp = csum[SUM_W-1] ? '0 : (|csum[SUM_W-2:COEF_W]) ? '1 : csum[COEF_W-1:0];
      end else begin : g_co_fit
        assign coef_pp = csum[SUM_W-1] ? '0 : csum[COEF_W-1:0];
      end
      assign s2_next = pp ? s2_pp : mword[COEF_W+:S2_W];
      assign coef_next = (pp && lobefx_cfg_pkg::NORMALISE) ? coef_pp : mword[COEF_W-1:0];
    end else begin : g_table
      /* verilator lint_off UNUSEDSIGNAL */
      logic n_unused;  // no per-pixel material: the n input is not used
      /* verilator lint_on UNUSEDSIGNAL */
      assign n_unused = ^n;
      assign s2_next = mword[COEF_W+:S2_W];
      assign coef_next = mword[COEF_W-1:0];
    end
  endgenerate

  logic v_q;
  assign in_ready  = !v_q || out_ready;
  assign out_valid = v_q;
  always_ff @(posedge clk) begin
    if (rst) v_q <= 1'b0;
    else if (in_ready) v_q <= in_valid;
  end
  always_ff @(posedge clk) begin
    if (in_valid && in_ready) begin
      q <= q_next;
      t_le0 <= t_le0_next | q_hi;
      k <= mword[MAT_W-1-:K_BITS];
      s2 <= s2_next;
      coef <= coef_next;
    end
  end
endmodule
