# sta.tcl -- OpenSTA 2.0.17 (2019) batch timing of a Yosys osu018 netlist.
# Usage:  NET=net.v [TOP=lobefx_top] [PERIOD=10] [LIB=...] [DRIVE=1] [PATHS=1] \
#         sta -no_init -no_splash -exit scripts/sta.tcl
# Prints (grep-able "key value" lines, times in ns):
#   worst_path start end arrival slack   -- over all groups, inputs and outputs included
#   min_period / fmax_mhz                 -- PERIOD - worst slack (ideal clock)
#   slack_at_period                       -- worst slack at PERIOD
#   stage NAME regs N r2r <ns> from S to E in2r <ns> ... ctrl <ns> from S
#       min period (ns, arrival + setup) of the worst path ending in that
#       stage's registers: r2r from data registers, in2r from data inputs,
#       ctrl from the valid registers / in_valid / out_ready / rst
#   r2out <ns>                            -- register -> output port
proc envor {n d} { if {[info exists ::env($n)]} { return $::env($n) } { return $d } }
set LIB    [envor LIB /usr/share/qflow/tech/osu018/osu018_stdcells.lib]
set NET    [envor NET net.v]
set TOP    [envor TOP lobefx_top]
set PERIOD [envor PERIOD 10]
set DRIVE  [envor DRIVE 1]
set PATHS  [envor PATHS 1]

read_liberty $LIB
read_verilog $NET
link_design $TOP
create_clock -name clk -period $PERIOD [get_ports clk]
set ins [delete_from_list [all_inputs] [get_ports clk]]
set_input_delay 0 -clock clk $ins
set_output_delay 0 -clock clk [all_outputs]
# Inputs as if driven by a DFFPOSX1 (its CLK->Q arc, load-dependent): an
# input->reg path then costs what a reg->reg path costs.  DRIVE=0: ideal inputs.
if {$DRIVE} { set_driving_cell -lib_cell DFFPOSX1 -pin Q -from_pin CLK $ins }

# PathEnd methods return SI seconds (not the liberty's ns): scale by 1e9.
# [$path pins] runs endpoint -> startpoint and includes the clock pins.
proc pe_info {pe} {
  set pins [[$pe path] pins]
  set e [get_full_name [lindex $pins 0]]
  set s ""
  foreach p [lreverse $pins] {
    set n [get_full_name $p]
    if {$n eq "clk" || [string match */CLK $n]} continue
    set s $n; break
  }
  return [list $s $e [expr {[$pe data_arrival_time] * 1e9}] [expr {[$pe slack] * 1e9}]]
}
proc fmt {x} { return [format %.3f $x] }

set pes [find_timing_paths -path_delay max -group_count 1]
if {[llength $pes] == 0} { puts "worst_path none"; exit }
lassign [pe_info [lindex $pes 0]] s e arr sl
set minp [expr {$PERIOD - $sl}]
puts "worst_path start $s end $e arrival [fmt $arr] slack [fmt $sl]"
puts "min_period [fmt $minp]"
puts "fmax_mhz [format %.1f [expr {1000.0 / $minp}]]"
puts "slack_at_period $PERIOD [fmt $sl]"

# Group the register data pins by stage (flat: u_x.name_reg, hier: u_x/name_reg).
set groups {}
foreach p [all_registers -data_pins] {
  set n [get_full_name $p]
  if {[regexp {^(?:g_norm[./])?(u_[a-z]+)[./](?:g_st\[(\d+)\])?} $n -> st sub]} {
    if {$sub ne ""} { set st "$st\[$sub\]" }
  } else { set st other }
  dict lappend groups $st $p
}
# Data startpoints: every register but the valid bits (v_q) and the data
# inputs; control startpoints: the valid registers, in_valid, out_ready, rst
# (the ready chain in_ready = !v_q || out_ready ripples through all stages
# into every register's load enable).
set dregs {}; set cregs {}
foreach p [all_registers -clock_pins] {
  if {[string match *v_q_reg/CLK [get_full_name $p]]} { lappend cregs $p } { lappend dregs $p }
}
set dins {}; set cins {}
foreach p $ins {
  if {[lsearch -exact {rst in_valid out_ready} [get_full_name $p]] >= 0} { lappend cins $p } { lappend dins $p }
}
proc worst {from to} {
  global PERIOD
  if {[llength $from] == 0 || [llength $to] == 0} { return "" }
  set r [find_timing_paths -path_delay max -from $from -to $to -group_count 1]
  if {[llength $r] == 0} { return "" }
  lassign [pe_info [lindex $r 0]] s e arr sl
  return [list [fmt [expr {$PERIOD - $sl}]] $s $e]
}
# per stage: data path into its registers (from registers: r2r; from the unit's
# inputs: in2r), and the control path (ready/valid) into them
foreach st [lsort [dict keys $groups]] {
  set to [dict get $groups $st]
  set line "stage $st regs [llength $to]"
  set w [worst $dregs $to]; if {$w ne ""} { append line " r2r [lindex $w 0] from [lindex $w 1] to [lindex $w 2]" }
  set w [worst $dins $to];  if {$w ne ""} { append line " in2r [lindex $w 0] from [lindex $w 1] to [lindex $w 2]" }
  set w [worst [concat $cregs $cins] $to]; if {$w ne ""} { append line " ctrl [lindex $w 0] from [lindex $w 1]" }
  puts $line
}
set w [worst [concat $dregs $cregs] [all_outputs]]; if {$w ne ""} { puts "r2out [lindex $w 0] from [lindex $w 1] to [lindex $w 2]" }
set w [worst $ins [all_outputs]]; if {$w ne ""} { puts "in2out [lindex $w 0] from [lindex $w 1] to [lindex $w 2]" }
if {$PATHS} {
  report_checks -path_delay max -digits 3 -fields {fanout cap slew}
  report_wns
  report_tns
}
