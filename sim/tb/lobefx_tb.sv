// A self-checking testbench of the unit for any simulator (Icarus Verilog
// -g2012, Verilator --binary --timing, and commercial ones): reads the golden
// vectors `lobefx vectors` writes ($readmemh files, one per port), drives the
// unit with input gaps and back-pressure from a seeded pattern of its own
// (xorshift32, so every simulator sees the same cycles), and compares every
// result in order with the expected y and out. The first mismatch is reported
// with its index and the run fails; so do a result with nothing expected, and
// results still missing when the run times out.
//
// Compile with the unit's RTL (its lobefx.f, package first) and this file;
// COUNT is the manifest's "count" (vectors.json):
//   iverilog -g2012 -s lobefx_tb -Plobefx_tb.COUNT=N -o tb.vvp $(sources) lobefx_tb.sv
//   vvp tb.vvp +vectors=DIR [+seed=S] [+gap=PCT] [+stall=PCT]
//   (Verilator) --binary --timing -GCOUNT=N --top-module lobefx_tb $(sources) lobefx_tb.sv
// +define+LOBEFX_TB_DUT=my_top checks another top module with lobefx_top's
// ports (hdl/README.md). It prints "LOBEFX_TB PASS ..." or "LOBEFX_TB FAIL ..."
// and ends with $finish (pass) or $fatal (fail: a non-zero exit code).
`ifndef LOBEFX_TB_DUT
`define LOBEFX_TB_DUT lobefx_top
`endif
module lobefx_tb;
  parameter int COUNT = 1;  // vectors in the files
  localparam int B = lobefx_cfg_pkg::B;
  localparam int MW = lobefx_cfg_pkg::MAT_IDX_W;
  localparam int NW = lobefx_cfg_pkg::N_W;
  localparam int YW = lobefx_cfg_pkg::Y_W;
  localparam int OW = lobefx_cfg_pkg::OUT_W;

  logic [B-1:0] nx_m[COUNT], ny_m[COUNT], nz_m[COUNT], hx_m[COUNT], hy_m[COUNT], hz_m[COUNT];
  logic [MW-1:0] mat_m[COUNT];
  logic [NW-1:0] n_m[COUNT];
  logic [YW-1:0] y_m[COUNT];
  logic [OW-1:0] out_m[COUNT];

  logic clk = 1'b0;
  logic rst = 1'b1;
  logic in_valid = 1'b0, in_ready;
  logic [B-1:0] in_nx = '0, in_ny = '0, in_nz = '0, in_hx = '0, in_hy = '0, in_hz = '0;
  logic [MW-1:0] in_mat = '0;
  logic [NW-1:0] in_n = '0;
  logic out_valid, out_ready = 1'b0;
  logic [YW-1:0] out_y;
  logic [OW-1:0] out_val;

  `LOBEFX_TB_DUT dut (
      .clk(clk),
      .rst(rst),
      .in_valid(in_valid),
      .in_ready(in_ready),
      .in_nx(in_nx),
      .in_ny(in_ny),
      .in_nz(in_nz),
      .in_hx(in_hx),
      .in_hy(in_hy),
      .in_hz(in_hz),
      .in_mat(in_mat),
      .in_n(in_n),
      .out_valid(out_valid),
      .out_ready(out_ready),
      .out_y(out_y),
      .out_val(out_val)
  );

  always #5 clk = ~clk;

  string dir;
  int unsigned seed, gap, stall;  // gap and stall in percent (defaults 1, 10, 20)
  int unsigned rng;
  // xorshift32: the pattern of gaps, stalls and garbage payload.
  function automatic int unsigned next_rng();
    rng = rng ^ (rng << 13);
    rng = rng ^ (rng >> 17);
    rng = rng ^ (rng << 5);
    return rng;
  endfunction

  int unsigned sent = 0, got = 0, cycles = 0, idle = 0;
  bit failed = 1'b0;

  task automatic fail(input string why);
    $display("LOBEFX_TB FAIL %s", why);
    failed = 1'b1;
  endtask

  initial begin
    if (!$value$plusargs("vectors=%s", dir)) begin
      $display("LOBEFX_TB FAIL no +vectors=DIR (the directory lobefx vectors wrote)");
      $fatal(1);
    end
    // (set here, not by initialisers, which one simulator ran after this block)
    if (!$value$plusargs("seed=%d", seed)) seed = 1;
    if (!$value$plusargs("gap=%d", gap)) gap = 10;
    if (!$value$plusargs("stall=%d", stall)) stall = 20;
    if (gap > 99 || stall > 99) begin
      $display("LOBEFX_TB FAIL +gap=%0d +stall=%0d: percentages in 0..99", gap, stall);
      $fatal(1);
    end
    rng = seed == 0 ? 32'h9e3779b9 : seed;
    $readmemh({dir, "/nx.memh"}, nx_m);
    $readmemh({dir, "/ny.memh"}, ny_m);
    $readmemh({dir, "/nz.memh"}, nz_m);
    $readmemh({dir, "/hx.memh"}, hx_m);
    $readmemh({dir, "/hy.memh"}, hy_m);
    $readmemh({dir, "/hz.memh"}, hz_m);
    $readmemh({dir, "/mat.memh"}, mat_m);
    $readmemh({dir, "/n.memh"}, n_m);
    $readmemh({dir, "/y.memh"}, y_m);
    $readmemh({dir, "/out.memh"}, out_m);
    if ($isunknown(y_m[COUNT-1]) || $isunknown(nx_m[COUNT-1])) begin
      $display("LOBEFX_TB FAIL %s holds fewer than COUNT = %0d vectors", dir, COUNT);
      $fatal(1);
    end
    repeat (3) @(posedge clk);
    @(negedge clk) rst = 1'b0;  // (away from the rising edge: no race)
  end

  // All the testbench's signals change just after a rising edge (nonblocking),
  // from what was seen at it: no race with the unit's own flops.
  always @(posedge clk) begin
    if (!rst) begin
      cycles = cycles + 1;
      if (in_valid && in_ready) sent = sent + 1;
      if (out_valid && out_ready) begin
        if (got >= COUNT) begin
          fail($sformatf("extra result y = %0h out = %0h after all %0d vectors (cycle %0d)", out_y, out_val,
                         COUNT, cycles));
        end else if (out_y !== y_m[got] || out_val !== out_m[got]) begin
          fail($sformatf(
               "mismatch at vector %0d (cycle %0d): nx ny nz hx hy hz = %0h %0h %0h %0h %0h %0h, mat %0h, n %0h; rtl y = %0h out = %0h, expected y = %0h out = %0h",
               got, cycles, nx_m[got], ny_m[got], nz_m[got], hx_m[got], hy_m[got], hz_m[got], mat_m[got], n_m[got],
               out_y, out_val, y_m[got], out_m[got]));
        end
        got = got + 1;
      end
      // The next cycle's offer: an offered vector stays until taken.
      if (!(in_valid && !in_ready)) begin
        if (sent < COUNT && next_rng() % 100 >= gap) begin
          in_valid <= 1'b1;
          in_nx <= nx_m[sent];
          in_ny <= ny_m[sent];
          in_nz <= nz_m[sent];
          in_hx <= hx_m[sent];
          in_hy <= hy_m[sent];
          in_hz <= hz_m[sent];
          in_mat <= mat_m[sent];
          in_n <= n_m[sent];
        end else begin  // no offer: garbage on the payload
          in_valid <= 1'b0;
          in_nx <= B'(next_rng());
          in_ny <= B'(next_rng());
          in_nz <= B'(next_rng());
          in_hx <= B'(next_rng());
          in_hy <= B'(next_rng());
          in_hz <= B'(next_rng());
          in_mat <= MW'(next_rng());
          in_n <= NW'(next_rng());
        end
      end
      out_ready <= next_rng() % 100 >= stall;
      idle = (got >= COUNT) ? idle + 1 : 0;
      if (failed) begin
        $display("LOBEFX_TB FAIL after %0d of %0d results", got, COUNT);
        $fatal(1);
      end
      if (idle > 4 * lobefx_cfg_pkg::LATENCY + 20) begin
        $display("LOBEFX_TB PASS %0d vectors, %0d cycles, seed %0d, gap %0d %%, stall %0d %%", COUNT, cycles, seed,
                 gap, stall);
        $finish;
      end
      if (cycles > 100 * COUNT + 10000) begin
        $display("LOBEFX_TB FAIL timeout after %0d cycles: %0d of %0d results, %0d vectors taken", cycles, got,
                 COUNT, sent);
        $fatal(1);
      end
    end
  end
endmodule
