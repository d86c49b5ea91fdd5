// The partial products of lobefx_mul_pp (the same parameters) summed in NG
// groups of GS = ceil(NB / NG) slices from the bottom (the top group the
// rest): group g is a * b_g exactly, b_g the bits of b its slices cover
// (signed for the top group when SB, every group when SA), in WA + the bits
// of b_g, in slot g of GPW = WA + GS * CB bits (the bits above a narrower
// sum are 0). That is lobefx_mul_pp's layout for NG slices of GS * CB bits,
// so lobefx_mul_sum #(.NB(NG), .CB(GS * CB)) adds the groups up: a register
// between the two (lobefx_pipe) is a level inside the adder tree.
module lobefx_mul_group #(
    parameter int WA = 8,
    parameter int WB = 8,
    parameter bit SA = 1'b0,
    parameter bit SB = 1'b0,
    parameter int NB = 1,
    parameter int NG = 1,
    localparam int CB = (WB + NB - 1) / NB,
    localparam int PPW = WA + CB,
    localparam int GS = (NB + NG - 1) / NG,
    localparam int GPW = WA + GS * CB
) (
    /* verilator lint_off UNUSEDSIGNAL */
    input  logic [NB*PPW-1:0] pp,  // the padding above a narrower product is 0
    /* verilator lint_on UNUSEDSIGNAL */
    output logic [NG*GPW-1:0] gp
);
  genvar g, j;
  generate
    for (g = 0; g < NG; g++) begin : g_grp
      localparam int J0 = g * GS;
      localparam int NJ = (g == NG - 1) ? NB - J0 : GS;  // its slices
      localparam int WG = (g == NG - 1) ? WB - J0 * CB : GS * CB;  // b's bits it covers
      localparam int GW = WA + WG;  // a * b_g fits: the sum below is exact
      logic [NJ*GW-1:0] terms;  // slot j: pp_(J0+j) extended and shifted into place
      for (j = 0; j < NJ; j++) begin : g_t
        localparam int JJ = J0 + j;
        localparam int WJ = (JJ == NB - 1) ? WB - JJ * CB : CB;
        localparam bit SJ = SA || (SB && (JJ == NB - 1));
        localparam int PW = WA + WJ;
        localparam int SH = j * CB;  // SH + PW = GW for the group's top slice
        logic [PW-1:0] pj;
        assign pj = pp[JJ*PPW+:PW];
        logic [GW-1:0] term;
        if (SH + PW < GW && SH > 0) begin : g_mid
          assign term = {{(GW - SH - PW) {SJ & pj[PW-1]}}, pj, {SH{1'b0}}};
        end else if (SH + PW < GW) begin : g_low
          assign term = {{(GW - PW) {SJ & pj[PW-1]}}, pj};
        end else if (SH > 0) begin : g_top
          assign term = {pj, {SH{1'b0}}};
        end else begin : g_one
          assign term = pj;
        end
        assign terms[j*GW+:GW] = term;
      end
      logic [GW-1:0] s;
      always_comb begin
        s = '0;
        for (int i = 0; i < NJ; i++) s = s + terms[i*GW+:GW];
      end
      if (GW < GPW) begin : g_pad
        assign gp[g*GPW+:GPW] = {{(GPW - GW) {1'b0}}, s};
      end else begin : g_full
        assign gp[g*GPW+:GPW] = s;
      end
    end
  endgenerate
endmodule
