// rnd(v, S) of core/fixed/unit_model.hpp: drops S >= 0 low bits of the WI-bit value
// v (two's complement when SIGNED), adding 2^(S-1) first when HALF_UP, then
// shifting arithmetically (floor). The result keeps WI + 1 - S bits, so the
// rounding itself never overflows; S = 0 is the exact (extended) value.
module lobefx_round #(
    parameter int WI = 8,
    parameter int S = 1,
    parameter bit SIGNED = 1'b0,
    parameter bit HALF_UP = 1'b1
) (
    input  logic [WI-1:0] v,
    output logic [WI-S:0] r
);
  logic ext;
  assign ext = SIGNED ? v[WI-1] : 1'b0;
  generate
    if (S == 0) begin : g_exact
      assign r = {ext, v};
    end else begin : g_round
      localparam logic [WI:0] HALF = HALF_UP ? ({{WI{1'b0}}, 1'b1} << (S - 1)) : '0;
      /* verilator lint_off UNUSEDSIGNAL */
      logic [WI:0] sum;  // the S dropped bits are unused by design
      /* verilator lint_on UNUSEDSIGNAL */
      assign sum = {ext, v} + HALF;
      assign r = sum[WI:S];
    end
  endgenerate
endmodule
