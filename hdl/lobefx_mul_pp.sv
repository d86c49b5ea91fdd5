// The partial products of p = a * b (exact; lobefx_mul_sum adds them up): b
// cut into NB slices of CB = ceil(WB / NB) bits from the bottom (the top one
// narrower), pp_j = a * b_j, WA + WB_j bits, in slot j of PPW = WA + CB bits
// (the bits above a narrower product are 0). a is signed when SA, b when SB
// (then its top slice is signed, the others unsigned); pp_j is signed when a
// or b_j is. NB = 1: pp_0 = a * b. A register cut between the two modules
// (lobefx_pipe) splits the multiplier.
module lobefx_mul_pp #(
    parameter int WA = 8,
    parameter int WB = 8,
    parameter bit SA = 1'b0,
    parameter bit SB = 1'b0,
    parameter int NB = 1,
    localparam int CB = (WB + NB - 1) / NB,
    localparam int PPW = WA + CB
) (
    input  logic [WA-1:0]     a,
    input  logic [WB-1:0]     b,
    output logic [NB*PPW-1:0] pp
);
  genvar j;
  generate
    for (j = 0; j < NB; j++) begin : g_pp
      localparam int LO = j * CB;
      localparam int WJ = (j == NB - 1) ? WB - LO : CB;
      localparam bit SJ = SB && (j == NB - 1);  // the top slice of a signed b
      localparam int PW = WA + WJ;
      logic [WJ-1:0] bj;
      assign bj = b[LO+:WJ];
      logic [PW-1:0] p;
      if (SA || SJ) begin : g_signed
        // An unsigned operand gets a 0 sign bit; the product fits PW bits.
        logic signed [WA:0] ea;
        logic signed [WJ:0] eb;
        assign ea = SA ? $signed({a[WA-1], a}) : $signed({1'b0, a});
        assign eb = SJ ? $signed({bj[WJ-1], bj}) : $signed({1'b0, bj});
        /* verilator lint_off UNUSEDSIGNAL */
        logic signed [PW+1:0] full;  // the two extension bits repeat p's sign
        /* verilator lint_on UNUSEDSIGNAL */
        assign full = ea * eb;
        assign p = full[PW-1:0];
      end else begin : g_unsigned
        assign p = {{WJ{1'b0}}, a} * {{WA{1'b0}}, bj};
      end
      if (PW < PPW) begin : g_pad
        assign pp[j*PPW+:PPW] = {{(PPW - PW) {1'b0}}, p};
      end else begin : g_full
        assign pp[j*PPW+:PPW] = p;
      end
    end
  endgenerate
endmodule
