// p = a * b from the partial products of lobefx_mul_pp (the same parameters)
// or the group sums of lobefx_mul_group (NB its NG, CB its GS * CB):
// p = sum of pp_j << (j * CB), each pp_j sign-extended when signed, in
// WA + WB bits (two's complement when SA or SB), exact.
module lobefx_mul_sum #(
    parameter int WA = 8,
    parameter int WB = 8,
    parameter bit SA = 1'b0,
    parameter bit SB = 1'b0,
    parameter int NB = 1,
    parameter int CB = (WB + NB - 1) / NB,  // lobefx_mul_group's sums: GS * its CB
    localparam int PPW = WA + CB
) (
    /* verilator lint_off UNUSEDSIGNAL */
    input  logic [NB*PPW-1:0]  pp,  // the padding above a narrower product is 0
    /* verilator lint_on UNUSEDSIGNAL */
    output logic [WA+WB-1:0]   p
);
  localparam int P_W = WA + WB;
  logic [NB*P_W-1:0] terms;  // slot j: pp_j extended and shifted into place
  genvar j;
  generate
    for (j = 0; j < NB; j++) begin : g_sum
      localparam int LO = j * CB;
      localparam int WJ = (j == NB - 1) ? WB - LO : CB;
      localparam bit SJ = SA || (SB && (j == NB - 1));
      localparam int PW = WA + WJ;  // pp_j's width; LO + PW = P_W for the top slice
      logic [PW-1:0] pj;
      assign pj = pp[j*PPW+:PW];
      logic [P_W-1:0] term;
      if (LO + PW < P_W && LO > 0) begin : g_mid
        assign term = {{(P_W - LO - PW) {SJ & pj[PW-1]}}, pj, {LO{1'b0}}};
      end else if (LO + PW < P_W) begin : g_low
        assign term = {{(P_W - PW) {SJ & pj[PW-1]}}, pj};
      end else if (LO > 0) begin : g_top
        assign term = {pj, {LO{1'b0}}};
      end else begin : g_one
        assign term = pj;
      end
      assign terms[j*P_W+:P_W] = term;
    end
  endgenerate
  always_comb begin
    p = '0;
    for (int i = 0; i < NB; i++) p = p + terms[i*P_W+:P_W];
  end
endmodule
