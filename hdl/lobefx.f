lobefx_round.sv
lobefx_stage_q.sv
lobefx_stage_angle.sv
lobefx_stage_scale.sv
lobefx_stage_cos.sv
lobefx_stage_power.sv
lobefx_stage_norm.sv
lobefx_top.sv
