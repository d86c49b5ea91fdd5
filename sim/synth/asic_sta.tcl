# OpenSTA: static timing of the mapped lobefx_top (lobefx synth --target asic-*).
# A template: lobefx fills the {{...}} fields; rerun with
#   sta -no_init -no_splash -exit THIS_FILE
# Pre-layout: the libraries have no wire-load model, so wires add no
# capacitance; the clock is ideal. Times in ns.
#
# Writes {{RESULT}}, tab-separated lines:
#   period   P
#   worst    MIN_PERIOD  FROM  TO        the worst path of the design
#   slack    S                           worst setup slack at period P
#   stage    INSTANCE  MODULE  REGISTERS  MIN_PERIOD  FROM  TO
#   outputs  MIN_PERIOD  FROM  TO        the worst path ending at an output port
# MIN_PERIOD is the period at which the path has zero slack (arrival + setup,
# or + output delay). A stage is an instance lobefx_top holds (its registers
# are the ones under INSTANCE/); INSTANCE "" gathers registers of lobefx_top's
# own. FROM and TO are pins (FROM the launching register's Q or an input).
read_liberty {{LIBERTY}}
read_verilog {{NETLIST}}
link_design lobefx_top
set period {{PERIOD_NS}}
create_clock -name clk -period $period [get_ports clk]
set ins [delete_from_list [all_inputs] [get_ports clk]]
set_input_delay 0 -clock clk $ins
set_output_delay 0 -clock clk [all_outputs]
# Inputs driven as by a flip-flop (its CLK->Q arc into the real load), so that
# an input-to-register path costs what a register-to-register path does.
set_driving_cell -lib_cell {{DRIVE_CELL}} -pin Q -from_pin CLK $ins

# PathEnd methods return seconds (not the liberty's ns); [$path pins] runs
# from the endpoint back to the clock source.
proc path_info {pe} {
  global period
  set pins [[$pe path] pins]
  set to [get_full_name [lindex $pins 0]]
  set from ""
  foreach p [lreverse $pins] {
    set n [get_full_name $p]
    if {$n eq "clk" || [string match */CLK $n]} continue
    set from $n
    break
  }
  return [list [format %.4f [expr {$period - [$pe slack] * 1e9}]] $from $to]
}
# The worst of the path ends find_timing_paths returns (one per path group).
proc worst_of {pes} {
  set best ""
  set best_slack 1e30
  foreach pe $pes {
    if {[$pe slack] < $best_slack} { set best_slack [$pe slack]; set best $pe }
  }
  if {$best eq ""} { return [list "" "" ""] }
  return [path_info $best]
}

set out [open {{RESULT}} w]
puts $out [join [list period $period] \t]
puts $out [join [concat worst [worst_of [find_timing_paths -path_delay max -group_count 1]]] \t]
puts $out [join [list slack [format %.4f [worst_slack -max]]] \t]

# Stages: the hierarchical instances of lobefx_top.
set stages {}
foreach c [get_cells *] {
  if {![$c is_leaf]} { lappend stages [list [get_full_name $c] [get_property $c ref_name]] }
}
set data_pins [all_registers -data_pins]
foreach st [concat $stages [list [list "" lobefx_top]]] {
  lassign $st inst module
  set pins {}
  foreach p $data_pins {
    set n [get_full_name $p]
    set slash [string last / $n]
    set owner [string range $n 0 [expr {$slash - 1}]]
    set owner_inst [expr {[string first / $owner] < 0 ? "" : [string range $owner 0 [expr {[string first / $owner] - 1}]]}]
    if {$owner_inst eq $inst} { lappend pins $p }
  }
  if {$inst eq "" && [llength $pins] == 0} continue
  if {[llength $pins] == 0} {
    puts $out [join [list stage $inst $module 0 "" "" ""] \t]
    continue
  }
  set w [worst_of [find_timing_paths -path_delay max -to $pins -group_count 1]]
  puts $out [join [concat [list stage $inst $module [llength $pins]] $w] \t]
}
set outs [all_outputs]
if {[llength $outs]} {
  puts $out [join [concat outputs [worst_of [find_timing_paths -path_delay max -to $outs -group_count 1]]] \t]
}
close $out

report_checks -path_delay max -digits 3 -fields {fanout cap slew}
report_wns
report_tns
