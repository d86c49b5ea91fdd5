# OpenSTA: the power of every cell of the mapped {{TOP}} at the clock, for
# lobefx synth --power to weigh by the activity the gate-level run measured.
# A template: lobefx fills the {{...}} fields; rerun with
#   sta -no_init -no_splash -exit THIS_FILE
#
# Why two global activities and not the measured ones: this OpenSTA (Debian
# 2.0.17, git c018cb2 of 2019-11) cannot hold an activity per pin:
# set_power_activity -pins fails (its Tcl calls a missing get_pins_error), and
# an activity set on a cell's pin with sta::set_power_pin_activity is
# overwritten when the activities are propagated from the inputs. Its power
# of a cell is linear in its pins' activities (transitions per clock period):
# switching 1/2 C V^2 a / T at each output, internal power energy(slew, load)
# a / T at each pin with an internal_power group, leakage constant, the clock
# pins at 2 transitions a period whatever the activity. So each cell's power
# at activity 0 (leakage, clock pins) and at 1 (plus one transition a period on
# every other pin) gives the line lobefx puts its measured activity on.
# Pre-layout: no wire load in these libraries, the inputs clocked and driven
# as by a flip-flop (as in the timing run), an ideal clock.
#
# Writes {{RESULT}}, tab-separated lines, watts:
#   design  A  INTERNAL  SWITCHING  LEAKAGE  TOTAL      the whole design at activity A
#   cell    A  NAME  INTERNAL  SWITCHING  LEAKAGE  TOTAL   every leaf cell (NAME: its full path)
read_liberty {{LIBERTY}}
read_verilog {{NETLIST}}
link_design {{TOP}}
set period {{PERIOD_NS}}
create_clock -name clk -period $period [get_ports {{CLOCK}}]
set ins [delete_from_list [all_inputs] [get_ports {{CLOCK}}]]
# Clocked inputs: a cell's activity is per period of the clock that reaches it
# (OpenSTA scales by that period; logic no clock reaches would count per second).
set_input_delay 0 -clock clk $ins
set_driving_cell -lib_cell {{DRIVE_CELL}} -pin Q -from_pin CLK $ins
set corner [sta::cmd_corner]

proc leaf_cells {inst} {
  set leaves {}
  set it [$inst child_iterator]
  while {[$it has_next]} {
    set c [$it next]
    if {[$c is_leaf]} {
      lappend leaves $c
    } else {
      set leaves [concat $leaves [leaf_cells $c]]
    }
  }
  $it finish
  return $leaves
}
set cells [leaf_cells [sta::top_instance]]

set out [open {{RESULT}} w]
foreach a {0 1} {
  set_power_activity -global -activity $a -duty 0.5
  puts $out [join [concat design $a [lrange [sta::design_power $corner] 0 3]] \t]
  foreach c $cells {
    puts $out [join [concat cell $a [list [get_full_name $c]] [sta::instance_power $c $corner]] \t]
  }
}
close $out
puts "[llength $cells] cells at a period of $period ns"
