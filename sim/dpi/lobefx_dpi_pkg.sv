// The DPI-C declarations of the lobefx golden model (lobefx_dpi.h, the shared
// library liblobefx_dpi.so): import this package in a bench, open the unit
// once, and call lobefx_dpi_eval for each vector's expected y and out.
//   chandle u = lobefx_dpi_pkg::lobefx_dpi_open("narrow");  // or "my_scene.toml"
//   if (u == null) $fatal(1, "%s", lobefx_dpi_pkg::lobefx_dpi_error());
//   rc = lobefx_dpi_pkg::lobefx_dpi_eval(u, nx, ny, nz, hx, hy, hz, mat, n, y, out);
// Input codes are passed as signed values (sign-extend a B-bit port).
package lobefx_dpi_pkg;
  import "DPI-C" function chandle lobefx_dpi_open(input string config_or_plan_path);
  import "DPI-C" function int lobefx_dpi_eval(
    input chandle h,
    input longint nx, input longint ny, input longint nz,
    input longint hx, input longint hy, input longint hz,
    input int mat, input int n,
    output longint y, output longint out
  );
  import "DPI-C" function int lobefx_dpi_latency(input chandle h);
  import "DPI-C" function int lobefx_dpi_input_bits(input chandle h);
  import "DPI-C" function int lobefx_dpi_materials(input chandle h);
  import "DPI-C" function string lobefx_dpi_unit_hash(input chandle h);
  import "DPI-C" function void lobefx_dpi_close(input chandle h);
  import "DPI-C" function string lobefx_dpi_error();
endpackage
