// The RTL against the DPI-C golden model (lobefx_dpi_pkg, liblobefx_dpi.so)
// on seeded random vectors, in a bench of its own: each vector's expected y
// and out come from lobefx_dpi_eval when the unit takes it, and every result
// is compared in order. Random input codes (half of them with H a few codes
// from N, near the lobe), random materials, gaps and back-pressure from a
// xorshift32 pattern. +unit=NAME|SCENE.toml (the unit the RTL was emitted
// for), +count=N (default 20000), +seed=S. Prints "LOBEFX_DPI PASS ..." or
// the first mismatch and ends with $fatal.
module lobefx_dpi_tb;
  import lobefx_dpi_pkg::*;
  localparam int B = lobefx_cfg_pkg::B;
  localparam int MW = lobefx_cfg_pkg::MAT_IDX_W;
  localparam int NW = lobefx_cfg_pkg::N_W;

  logic clk = 1'b0, rst = 1'b1;
  logic in_valid = 1'b0, in_ready, out_valid, out_ready = 1'b0;
  logic [B-1:0] in_nx = '0, in_ny = '0, in_nz = '0, in_hx = '0, in_hy = '0, in_hz = '0;
  logic [MW-1:0] in_mat = '0;
  logic [NW-1:0] in_n = '0;
  logic [lobefx_cfg_pkg::Y_W-1:0] out_y;
  logic [lobefx_cfg_pkg::OUT_W-1:0] out_val;

  lobefx_top dut (.*);
  always #5 clk = ~clk;

  chandle u;
  string unit_name;
  int unsigned count, seed, rng, sent = 0, got = 0, cycles = 0;
  longint exp_y[$], exp_out[$];

  function automatic int unsigned next_rng();
    rng = rng ^ (rng << 13);
    rng = rng ^ (rng >> 17);
    rng = rng ^ (rng << 5);
    return rng;
  endfunction
  function automatic logic [B-1:0] near(input logic [B-1:0] c);
    return c + B'(next_rng() % 5) - B'(2);
  endfunction
  function automatic longint sx(input logic [B-1:0] c);  // sign-extended
    return longint'(signed'(c));
  endfunction

  initial begin
    if (!$value$plusargs("unit=%s", unit_name)) unit_name = "default";
    if (!$value$plusargs("count=%d", count)) count = 20000;
    if (!$value$plusargs("seed=%d", seed)) seed = 1;
    rng = seed == 0 ? 32'h9e3779b9 : seed;
    u = lobefx_dpi_open(unit_name);
    if (u == null) begin
      $display("LOBEFX_DPI FAIL %s", lobefx_dpi_error());
      $fatal(1);
    end
    if (lobefx_dpi_input_bits(u) != B || lobefx_dpi_latency(u) != lobefx_cfg_pkg::LATENCY) begin
      $display("LOBEFX_DPI FAIL the DPI unit %s (B = %0d, latency %0d) is not the RTL's (B = %0d, latency %0d)",
               unit_name, lobefx_dpi_input_bits(u), lobefx_dpi_latency(u), B, lobefx_cfg_pkg::LATENCY);
      $fatal(1);
    end
    repeat (3) @(posedge clk);
    @(negedge clk) rst = 1'b0;
  end

  always @(posedge clk) begin
    if (!rst) begin
      cycles = cycles + 1;
      if (in_valid && in_ready) begin
        longint y, o;
        if (lobefx_dpi_eval(u, sx(in_nx), sx(in_ny), sx(in_nz), sx(in_hx), sx(in_hy), sx(in_hz), int'(in_mat),
                            int'(in_n), y, o) != 0) begin
          $display("LOBEFX_DPI FAIL %s", lobefx_dpi_error());
          $fatal(1);
        end
        exp_y.push_back(y);
        exp_out.push_back(o);
        sent = sent + 1;
      end
      if (out_valid && out_ready) begin
        if (exp_y.size() == 0) begin
          $display("LOBEFX_DPI FAIL extra result at cycle %0d", cycles);
          $fatal(1);
        end
        if (longint'(out_y) != exp_y[0] || longint'(out_val) != exp_out[0]) begin
          $display("LOBEFX_DPI FAIL mismatch at vector %0d (cycle %0d): rtl y = %0d out = %0d, dpi model y = %0d out = %0d",
                   got, cycles, out_y, out_val, exp_y[0], exp_out[0]);
          $fatal(1);
        end
        void'(exp_y.pop_front());
        void'(exp_out.pop_front());
        got = got + 1;
      end
      if (!(in_valid && !in_ready)) begin
        if (sent < count && next_rng() % 100 >= 10) begin
          logic [B-1:0] nx, ny, nz;
          nx = B'(next_rng());
          ny = B'(next_rng());
          nz = B'(next_rng());
          in_valid <= 1'b1;
          in_nx <= nx;
          in_ny <= ny;
          in_nz <= nz;
          if (next_rng() % 2 == 0) begin
            in_hx <= near(nx);
            in_hy <= near(ny);
            in_hz <= near(nz);
          end else begin
            in_hx <= B'(next_rng());
            in_hy <= B'(next_rng());
            in_hz <= B'(next_rng());
          end
          in_mat <= MW'(next_rng() % lobefx_dpi_materials(u));
          in_n <= lobefx_cfg_pkg::PP ? NW'(next_rng()) : '0;
        end else begin
          in_valid <= 1'b0;
        end
      end
      out_ready <= next_rng() % 100 >= 20;
      if (got == count) begin
        $display("LOBEFX_DPI PASS %0d vectors, %0d cycles, unit %s (hash %s), seed %0d", count, cycles, unit_name,
                 lobefx_dpi_unit_hash(u), seed);
        lobefx_dpi_close(u);
        $finish;
      end
      if (cycles > 100 * count + 10000) begin
        $display("LOBEFX_DPI FAIL timeout: %0d of %0d results", got, count);
        $fatal(1);
      end
    end
  end
endmodule
