// Stage 1 (core/fixed/unit_model.hpp): q = |N-H|^2 (chord) or 2 - 2 N.H (dot),
// exact, then rounded (or exactly left-shifted) to uQ_W.QF and saturated;
// the flag t_le0 (q >= 2, N.H <= 0, or q past the R table's range) and the
// material's {k, s2, coef}, read from the generated material table, travel
// with it; for a per-pixel material (PP units) s2 and coef are computed here
// from the pixel's n. One register stage, and the cuts CUT_Q_* the
// pipeline planner chose (lobefx_pipe): after the operands (N - H), after
// the partial products, after their sums in groups, after the three
// products, after q_full.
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
  localparam int N_W = lobefx_cfg_pkg::N_W;
  localparam bit PP = lobefx_cfg_pkg::PP;
  localparam logic signed [PW-1:0] TWO = {{(PW - 1) {1'b0}}, 1'b1} << (2 * F + 1);  // 2.0 at 2F
  // The three products: chord d_i * d_i with d_i = N_i - H_i, s(B+1).F; dot N_i * H_i.
  localparam bit CHORD = lobefx_cfg_pkg::CHORD;
  localparam int OW = CHORD ? B + 1 : B;
  localparam int OPS_W = CHORD ? 3 * OW : 6 * OW;
  localparam int M_W = 2 * OW;
  localparam int NBQ = lobefx_cfg_pkg::NB_Q;
  localparam int PPQ_W = 3 * NBQ * (OW + (OW + NBQ - 1) / NBQ);  // lobefx_mul_pp's slots
  // Per pixel (PP): s2 = n * s2_slope and coef = n * coef_slope, n cut in NB_PPN slices.
  // Without PP the per-pixel fields are one constant bit (synthesis drops it).
  localparam int S2S_W = lobefx_cfg_pkg::S2S_W;
  localparam int CS_W = lobefx_cfg_pkg::CS_W;
  localparam int CO_W = lobefx_cfg_pkg::CO_W;
  localparam int NBN = lobefx_cfg_pkg::NB_PPN;
  localparam int CBN = (N_W + NBN - 1) / NBN;
  localparam int PPF_W = PP ? 1 + S2S_W + CS_W + CO_W : 1;  // {pp, s2_slope, coef_slope, coef_offset}
  localparam int PPT_W = PP ? 1 + CO_W : 1;                 // {pp, coef_offset}
  localparam int NC_W = PP ? N_W : 1;
  localparam int PPX_W = PP ? NBN * (S2S_W + CBN) + NBN * (CS_W + CBN) : 1;
  localparam int PXP_W = PP ? (N_W + S2S_W) + (N_W + CS_W) : 1;
  // The material table's fields, carried with the sample through stage 1's
  // cuts (one struct signal per level, fields read by name).
  typedef struct packed {
    logic [K_BITS-1:0] k;
    logic [S2_W-1:0]   s2;
    logic [COEF_W-1:0] coef;
  } sb_k_s2_coef_t;
  // Stage 1's output: the fields that travel with the sample through stage 2
  // (lobefx_stage_angle carries the same).
  typedef struct packed {
    logic              zero;
    logic [K_BITS-1:0] k;
    logic [S2_W-1:0]   s2;
    logic [COEF_W-1:0] coef;
  } sb_zero_k_s2_coef_t;

  logic [MAT_W-1:0] mat_rom[N_MAT];
  initial $readmemh(lobefx_cfg_pkg::MAT_FILE, mat_rom);
  logic [MAT_W-1:0] mword;
  assign mword = mat_rom[mat];

  // The operands, the table's fields and (PP) the per-pixel fields and n.
  logic [OPS_W-1:0] ops0;
  generate
    if (CHORD) begin : g_chord
      logic [OW-1:0] d0, d1, d2;  // d_i = N_i - H_i, exact
      assign d0 = {nx[B-1], nx} - {hx[B-1], hx};
      assign d1 = {ny[B-1], ny} - {hy[B-1], hy};
      assign d2 = {nz[B-1], nz} - {hz[B-1], hz};
      assign ops0 = {d2, d1, d0};
    end else begin : g_dot
      assign ops0 = {hz, hy, hx, nz, ny, nx};
    end
  endgenerate
  sb_k_s2_coef_t sb0;
`ifdef YOSYS  // Yosys 0.23 reads $bits of a signal only, Icarus 11 of a type only
  localparam int SB_W = $bits(sb0);
`else
  localparam int SB_W = $bits(sb_k_s2_coef_t);
`endif
  assign sb0.k = mword[MAT_W-1-:K_BITS];
  assign sb0.s2 = mword[COEF_W+:S2_W];
  assign sb0.coef = mword[COEF_W-1:0];
  logic [PPF_W-1:0] ppf0;
  logic [NC_W-1:0] n0;
  generate
    if (PP) begin : g_ppf
      assign ppf0 = mword[MAT_W-K_BITS-1-:PPF_W];
      assign n0 = n;
    end else begin : g_no_ppf
      /* verilator lint_off UNUSEDSIGNAL */
      logic n_unused;  // no per-pixel material: the n input is not used
      /* verilator lint_on UNUSEDSIGNAL */
      assign n_unused = ^n;
      assign ppf0 = 1'b0;
      assign n0 = 1'b0;
    end
  endgenerate

  logic v1, r1;
  logic [OPS_W-1:0] ops1;
  sb_k_s2_coef_t sb1;
  logic [PPF_W-1:0] ppf1;
  logic [NC_W-1:0] n1;
  lobefx_pipe #(.W(PPF_W + NC_W + SB_W + OPS_W), .MODE(lobefx_cfg_pkg::CUT_Q_D)) u_cut_d (
      clk, rst, in_valid, in_ready, {ppf0, n0, sb0, ops0}, v1, r1, {ppf1, n1, sb1, ops1});

  // The partial products.
  logic [PPQ_W-1:0] pp1;
  genvar i;
  generate
    for (i = 0; i < 3; i++) begin : g_pp
      localparam int SLOT = PPQ_W / 3;
      logic [OW-1:0] a, b;
      assign a = ops1[i*OW+:OW];
      if (CHORD) begin : g_sq
        assign b = a;
      end else begin : g_nh
        assign b = ops1[(3+i)*OW+:OW];
      end
      lobefx_mul_pp #(.WA(OW), .WB(OW), .SA(1'b1), .SB(1'b1), .NB(NBQ)) u_pp (
          .a(a), .b(b), .pp(pp1[i*SLOT+:SLOT]));
    end
  endgenerate
  logic [PPX_W-1:0] ppx1;
  logic [PPT_W-1:0] ppt1;
  generate
    if (PP) begin : g_ppx
      localparam int PPS_W = NBN * (S2S_W + CBN);
      lobefx_mul_pp #(.WA(S2S_W), .WB(N_W), .SA(1'b0), .SB(1'b0), .NB(NBN)) u_pp_s2 (
          .a(ppf1[CS_W+CO_W+:S2S_W]), .b(n1), .pp(ppx1[0+:PPS_W]));
      lobefx_mul_pp #(.WA(CS_W), .WB(N_W), .SA(1'b0), .SB(1'b0), .NB(NBN)) u_pp_co (
          .a(ppf1[CO_W+:CS_W]), .b(n1), .pp(ppx1[PPS_W+:NBN*(CS_W+CBN)]));
      assign ppt1 = {ppf1[PPF_W-1], ppf1[CO_W-1:0]};
    end else begin : g_no_ppx
      /* verilator lint_off UNUSEDSIGNAL */
      wire unused_pp = ^{ppf1, n1};
      /* verilator lint_on UNUSEDSIGNAL */
      assign ppx1 = 1'b0;
      assign ppt1 = 1'b0;
    end
  endgenerate

  logic v2, r2;
  logic [PPQ_W-1:0] pp2;
  logic [PPX_W-1:0] ppx2;
  logic [PPT_W-1:0] ppt2;
  sb_k_s2_coef_t sb2;
  lobefx_pipe #(.W(PPT_W + SB_W + PPX_W + PPQ_W), .MODE(lobefx_cfg_pkg::CUT_Q_PP)) u_cut_pp (
      clk, rst, v1, r1, {ppt1, sb1, ppx1, pp1}, v2, r2, {ppt2, sb2, ppx2, pp2});

  // The partial products' sums in groups (lobefx_mul_group), then the cut
  // CUT_Q_SUM inside the adder trees.
  localparam int NGQ = lobefx_cfg_pkg::NG_Q;
  localparam int GSQ = (NBQ + NGQ - 1) / NGQ;
  localparam int GPQ_W = 3 * NGQ * (OW + GSQ * ((OW + NBQ - 1) / NBQ));
  localparam int NGN = lobefx_cfg_pkg::NG_PPN;
  localparam int GSN = (NBN + NGN - 1) / NGN;
  localparam int GPX_W = PP ? NGN * (S2S_W + GSN * CBN) + NGN * (CS_W + GSN * CBN) : 1;
  logic [GPQ_W-1:0] gp2;
  generate
    for (i = 0; i < 3; i++) begin : g_g
      lobefx_mul_group #(.WA(OW), .WB(OW), .SA(1'b1), .SB(1'b1), .NB(NBQ), .NG(NGQ)) u_grp (
          .pp(pp2[i*(PPQ_W/3)+:PPQ_W/3]), .gp(gp2[i*(GPQ_W/3)+:GPQ_W/3]));
    end
  endgenerate
  logic [GPX_W-1:0] gpx2;
  generate
    if (PP) begin : g_gpx
      localparam int PPS_W = NBN * (S2S_W + CBN);
      localparam int GPS_W = NGN * (S2S_W + GSN * CBN);
      lobefx_mul_group #(.WA(S2S_W), .WB(N_W), .SA(1'b0), .SB(1'b0), .NB(NBN), .NG(NGN)) u_grp_s2 (
          .pp(ppx2[0+:PPS_W]), .gp(gpx2[0+:GPS_W]));
      lobefx_mul_group #(.WA(CS_W), .WB(N_W), .SA(1'b0), .SB(1'b0), .NB(NBN), .NG(NGN)) u_grp_co (
          .pp(ppx2[PPS_W+:NBN*(CS_W+CBN)]), .gp(gpx2[GPS_W+:NGN*(CS_W+GSN*CBN)]));
    end else begin : g_no_gpx
      /* verilator lint_off UNUSEDSIGNAL */
      wire unused_ppx = ^ppx2;
      /* verilator lint_on UNUSEDSIGNAL */
      assign gpx2 = 1'b0;
    end
  endgenerate

  logic v2s, r2s;
  logic [GPQ_W-1:0] gp2s;
  logic [GPX_W-1:0] gpx2s;
  logic [PPT_W-1:0] ppt2s;
  sb_k_s2_coef_t sb2s;
  lobefx_pipe #(.W(PPT_W + SB_W + GPX_W + GPQ_W), .MODE(lobefx_cfg_pkg::CUT_Q_SUM)) u_cut_sum (
      clk, rst, v2, r2, {ppt2, sb2, gpx2, gp2}, v2s, r2s, {ppt2s, sb2s, gpx2s, gp2s});

  // The products: the groups' sums.
  logic [3*M_W-1:0] m2;
  generate
    for (i = 0; i < 3; i++) begin : g_m
      lobefx_mul_sum #(.WA(OW), .WB(OW), .SA(1'b1), .SB(1'b1), .NB(NGQ), .CB(GSQ * ((OW + NBQ - 1) / NBQ))) u_sum (
          .pp(gp2s[i*(GPQ_W/3)+:GPQ_W/3]), .p(m2[i*M_W+:M_W]));
    end
  endgenerate
  logic [PXP_W-1:0] pxp2;  // {n * coef_slope, n * s2_slope}
  generate
    if (PP) begin : g_pxp
      localparam int GPS_W = NGN * (S2S_W + GSN * CBN);
      lobefx_mul_sum #(.WA(S2S_W), .WB(N_W), .SA(1'b0), .SB(1'b0), .NB(NGN), .CB(GSN * CBN)) u_sum_s2 (
          .pp(gpx2s[0+:GPS_W]), .p(pxp2[0+:N_W+S2S_W]));
      lobefx_mul_sum #(.WA(CS_W), .WB(N_W), .SA(1'b0), .SB(1'b0), .NB(NGN), .CB(GSN * CBN)) u_sum_co (
          .pp(gpx2s[GPS_W+:NGN*(CS_W+GSN*CBN)]), .p(pxp2[N_W+S2S_W+:N_W+CS_W]));
    end else begin : g_no_pxp
      /* verilator lint_off UNUSEDSIGNAL */
      wire unused_gpx = ^gpx2s;
      /* verilator lint_on UNUSEDSIGNAL */
      assign pxp2 = 1'b0;
    end
  endgenerate

  logic v3, r3;
  logic [3*M_W-1:0] m3;
  logic [PXP_W-1:0] pxp3;
  logic [PPT_W-1:0] ppt3;
  sb_k_s2_coef_t sb3;
  lobefx_pipe #(.W(PPT_W + SB_W + PXP_W + 3 * M_W), .MODE(lobefx_cfg_pkg::CUT_Q_M)) u_cut_m (
      clk, rst, v2s, r2s, {ppt2s, sb2s, pxp2, m2}, v3, r3, {ppt3, sb3, pxp3, m3});

  // q_full, u(2B+2).2F, non-negative (its sign bit is 0: not carried).
  logic signed [PW-1:0] e0, e1, e2;  // the products, sign-extended: the sums below are exact
  assign e0 = {{(PW - M_W) {m3[M_W-1]}}, m3[0+:M_W]};
  assign e1 = {{(PW - M_W) {m3[2*M_W-1]}}, m3[M_W+:M_W]};
  assign e2 = {{(PW - M_W) {m3[3*M_W-1]}}, m3[2*M_W+:M_W]};
  logic signed [PW-1:0] q_full3;
  generate
    if (CHORD) begin : g_chord_sum
      assign q_full3 = e0 + e1 + e2;
    end else begin : g_dot_sum
      logic signed [PW-1:0] two_m;
      assign two_m = TWO - ((e0 + e1 + e2) <<< 1);
      assign q_full3 = two_m[PW-1] ? '0 : two_m;  // max(0, 2 - 2p)
    end
  endgenerate

  logic v4, r4;
  logic [PW-2:0] qf4;
  logic [PXP_W-1:0] pxp4;
  logic [PPT_W-1:0] ppt4;
  sb_k_s2_coef_t sb4;
  /* verilator lint_off UNUSEDSIGNAL */
  wire unused_sign = q_full3[PW-1];
  /* verilator lint_on UNUSEDSIGNAL */
  lobefx_pipe #(.W(PPT_W + SB_W + PXP_W + PW - 1), .MODE(lobefx_cfg_pkg::CUT_Q_FULL)) u_cut_full (
      clk, rst, v3, r3, {ppt3, sb3, pxp3, q_full3[PW-2:0]}, v4, r4, {ppt4, sb4, pxp4, qf4});
  logic signed [PW-1:0] q_full;
  assign q_full = {1'b0, qf4};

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

  // s2 and coef: the table's, or for a per-pixel material
  //   s2   = min(rnd(n * s2_slope, PS), 2^S2_W - 1)
  //   coef = clamp(rnd(n * coef_slope, PS) + coef_offset, 0, 2^COEF_W - 1)
  logic [K_BITS-1:0] k_next;
  logic [S2_W-1:0] s2_next;
  logic [COEF_W-1:0] coef_next;
  assign k_next = sb4.k;
  generate
    if (PP) begin : g_pp_sc
      localparam int PS = lobefx_cfg_pkg::PS;
      localparam int R2_W = N_W + S2S_W + 1 - PS;
      localparam int R3_W = N_W + CS_W + 1 - PS;
      localparam int SUM_W = (R3_W > CO_W ? R3_W : CO_W) + 2;
      logic pp;
      logic [CO_W-1:0] coff;
      logic [N_W+S2S_W-1:0] ps2;
      logic [N_W+CS_W-1:0] pco;
      assign pp = ppt4[PPT_W-1];
      assign coff = ppt4[CO_W-1:0];
      assign ps2 = pxp4[0+:N_W+S2S_W];
      assign pco = pxp4[N_W+S2S_W+:N_W+CS_W];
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
      assign s2_next = pp ? s2_pp : sb4.s2;
      assign coef_next = (pp && lobefx_cfg_pkg::NORMALISE) ? coef_pp : sb4.coef;
    end else begin : g_table
      /* verilator lint_off UNUSEDSIGNAL */
      wire unused_pxp = ^{pxp4, ppt4};
      /* verilator lint_on UNUSEDSIGNAL */
      assign s2_next = sb4.s2;
      assign coef_next = sb4.coef;
    end
  endgenerate

  sb_zero_k_s2_coef_t sb_next, sb_out;
`ifdef YOSYS
  localparam int OSB_W = $bits(sb_next);
`else
  localparam int OSB_W = $bits(sb_zero_k_s2_coef_t);
`endif
  assign sb_next.zero = t_le0_next | q_hi;
  assign sb_next.k = k_next;
  assign sb_next.s2 = s2_next;
  assign sb_next.coef = coef_next;
  lobefx_pipe #(.W(Q_W + OSB_W), .MODE(lobefx_cfg_pkg::OUT_Q)) u_out (
      clk, rst, v4, r4, {q_next, sb_next}, out_valid, out_ready, {q, sb_out});
  assign t_le0 = sb_out.zero;
  assign k = sb_out.k;
  assign s2 = sb_out.s2;
  assign coef = sb_out.coef;
endmodule
