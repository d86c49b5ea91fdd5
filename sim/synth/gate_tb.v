// Gate-level co-simulation of a mapped unit (lobefx synth --gate-level): the
// netlist Yosys mapped onto a standard-cell library, driven with one vector a
// clock (out_ready high, no gaps) from a text file, every result written to
// another; lobefx compares them with the C++ model and, with +vcd=FILE, counts
// each net's toggles in the waveform, dumped from reset release to the end.
// A template: lobefx fills the {{...}} widths and writes it beside the
// netlist; rerun with the command in the run's log.
//   +inputs=FILE   one vector a line: nx ny nz hx hy hz mat n, hex at the port widths
//   +outputs=FILE  one result a line: y out, hex
//   +count=N       vectors to send
//   +vcd=FILE      the waveform of lobefx_top (optional)
// It prints "LOBEFX_GATE DONE sent results cycles" and ends with $finish, or
// "LOBEFX_GATE FAIL why" and $fatal.
`timescale 1ns / 1ps
module lobefx_gate_tb;
  localparam int B = {{B}};
  localparam int MW = {{MW}};
  localparam int NW = {{NW}};
  localparam int YW = {{YW}};
  localparam int OW = {{OW}};

  logic clk = 1'b0;
  logic rst = 1'b1;
  logic in_valid = 1'b0, in_ready;
  logic [B-1:0] in_nx = '0, in_ny = '0, in_nz = '0, in_hx = '0, in_hy = '0, in_hz = '0;
  logic [MW-1:0] in_mat = '0;
  logic [NW-1:0] in_n = '0;
  logic out_valid, out_ready = 1'b1;
  logic [YW-1:0] out_y;
  logic [OW-1:0] out_val;

  // Every port by its name: the netlist keeps the RTL's ports (hdl/lobefx_top.sv).
  lobefx_top dut (.*);

  always #5 clk = ~clk;

  string inputs, outputs, vcd;
  int count = 0, sent = 0, got = 0, cycles = 0, fin = 0, fout = 0;
  logic [B-1:0] nx, ny, nz, hx, hy, hz;
  logic [MW-1:0] mat;
  logic [NW-1:0] n;

  initial begin
    if (!$value$plusargs("inputs=%s", inputs) || !$value$plusargs("outputs=%s", outputs) ||
        !$value$plusargs("count=%d", count)) begin
      $display("LOBEFX_GATE FAIL +inputs=FILE +outputs=FILE +count=N are required");
      $fatal(1);
    end
    fin = $fopen(inputs, "r");
    fout = $fopen(outputs, "w");
    if (fin == 0 || fout == 0) begin
      $display("LOBEFX_GATE FAIL cannot open %s or %s", inputs, outputs);
      $fatal(1);
    end
    repeat (3) @(posedge clk);
    @(negedge clk) rst = 1'b0;  // (away from the rising edge: no race)
    if ($value$plusargs("vcd=%s", vcd)) begin
      $dumpfile(vcd);
      $dumpvars(0, dut);
    end
  end

  // The next offer is made just after a rising edge (nonblocking), from what
  // was seen at it: no race with the unit's own flops.
  always @(posedge clk) begin
    if (!rst) begin
      cycles = cycles + 1;
      if (in_valid && in_ready) sent = sent + 1;
      if (out_valid && out_ready) begin
        $fwrite(fout, "%h %h\n", out_y, out_val);
        got = got + 1;
      end
      if (!(in_valid && !in_ready)) begin
        if (sent < count) begin
          if ($fscanf(fin, "%h %h %h %h %h %h %h %h\n", nx, ny, nz, hx, hy, hz, mat, n) != 8) begin
            $display("LOBEFX_GATE FAIL %s: vector %0d unreadable", inputs, sent);
            $fatal(1);
          end
          in_valid <= 1'b1;
          in_nx <= nx;
          in_ny <= ny;
          in_nz <= nz;
          in_hx <= hx;
          in_hy <= hy;
          in_hz <= hz;
          in_mat <= mat;
          in_n <= n;
        end else begin
          in_valid <= 1'b0;
        end
      end
      if (got >= count || cycles > 4 * count + 1000) begin
        $fclose(fout);
        $display("LOBEFX_GATE DONE %0d %0d %0d", sent, got, cycles);
        $finish;
      end
    end
  end
endmodule
