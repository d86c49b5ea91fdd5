/* The bit-accurate golden model of a lobefx unit with a C ABI, for a
 * SystemVerilog bench through DPI-C (lobefx_dpi_pkg.sv declares these) or any
 * C caller. A unit is a named configuration ("default", "narrow",
 * "minimal") or a scene file (TOML) whose plan is the unit, as `lobefx cosim
 * --config` / `--scene` take them. Thread-safe across handles; the last
 * error is per thread. */
#ifndef LOBEFX_DPI_H
#define LOBEFX_DPI_H
#ifdef __cplusplus
extern "C" {
#endif

/* A handle to the unit's model, or NULL (lobefx_dpi_error() says why). A
 * handle is an id the library looks up before each use: one it never
 * returned, or one closed (also closed twice), is refused like a bad code
 * (-1, "" from lobefx_dpi_unit_hash, nothing done by lobefx_dpi_close) with
 * a message naming it; a closed handle's id is never handed out again. */
void* lobefx_dpi_open(const char* config_or_plan_path);
/* y and out of one vector: the input codes (two's complement values of
 * B-bit ports), the material index and the per-pixel n code (0 for a fixed
 * material). 0 on success; -1 for a bad handle, code or material (nothing
 * written; lobefx_dpi_error() names it). */
int lobefx_dpi_eval(void* h, long long nx, long long ny, long long nz, long long hx, long long hy, long long hz,
                    int mat, int n, long long* y, long long* out);
/* The unit's latency in cycles, input bits B, material count, and the hash
 * of its package and tables (as `lobefx vectors` writes in its manifest). */
int lobefx_dpi_latency(void* h);
int lobefx_dpi_input_bits(void* h);
int lobefx_dpi_materials(void* h);
const char* lobefx_dpi_unit_hash(void* h); /* valid until h is closed */
void lobefx_dpi_close(void* h);            /* NULL: nothing (like free) */
/* The last error of this thread ("" none). */
const char* lobefx_dpi_error(void);

#ifdef __cplusplus
}
#endif
#endif
