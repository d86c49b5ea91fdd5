// A cut between two pieces of a stage, or a stage's output register: the
// valid/ready handshake of every stage in one place, so that a split is one
// instance. MODE (from lobefx_cfg_pkg, chosen by the pipeline planner):
//   0  no register: wires (the cut is not taken)
//   1  a register: in_ready = !valid || out_ready (combinational, as a
//      chain through every register up to out_ready)
//   2  a skid buffer: the register and a second one that catches the value
//      arriving while the output stalls, so that in_ready is a flip-flop and
//      the ready chain stops here
// Data loads only on a handshake (or, in the skid buffer, from the skid
// register); reset (synchronous) clears the valid bits only. Latency one
// cycle with MODE 1 or 2, zero with MODE 0.
module lobefx_pipe #(
    parameter int W = 1,
    parameter int MODE = 1
) (
    input  logic         clk,
    input  logic         rst,
    input  logic         in_valid,
    output logic         in_ready,
    input  logic [W-1:0] in_data,
    output logic         out_valid,
    input  logic         out_ready,
    output logic [W-1:0] out_data
);
  generate
    if (MODE == 0) begin : g_wire
      /* verilator lint_off UNUSEDSIGNAL */
      wire unused_clk = clk ^ rst;
      /* verilator lint_on UNUSEDSIGNAL */
      assign in_ready  = out_ready;
      assign out_valid = in_valid;
      assign out_data  = in_data;
    end
    if (MODE == 1) begin : g_reg
      logic v_q;
      logic [W-1:0] d_q;
      assign in_ready  = !v_q || out_ready;
      assign out_valid = v_q;
      assign out_data  = d_q;
      always_ff @(posedge clk) begin
        if (rst) v_q <= 1'b0;
        else if (in_ready) v_q <= in_valid;
      end
      always_ff @(posedge clk) begin
        if (in_valid && in_ready) d_q <= in_data;
      end
    end
    if (MODE == 2) begin : g_skid
      logic v_q, s_q;  // the output register's and the skid register's valid bits
      logic [W-1:0] d_q, s_d;
      logic free;  // the output register is empty or hands its value on now
      assign free = !v_q || out_ready;
      assign in_ready = !s_q;
      assign out_valid = v_q;
      assign out_data = d_q;
      always_ff @(posedge clk) begin
        if (rst) begin
          v_q <= 1'b0;
          s_q <= 1'b0;
        end else if (free) begin
          v_q <= s_q || in_valid;
          s_q <= 1'b0;
        end else if (in_valid && !s_q) begin
          s_q <= 1'b1;
        end
      end
      always_ff @(posedge clk) begin
        if (free && s_q) d_q <= s_d;
        else if (free && in_valid) d_q <= in_data;
      end
      always_ff @(posedge clk) begin
        if (!free && in_valid && !s_q) s_d <= in_data;
      end
    end
  endgenerate
endmodule
