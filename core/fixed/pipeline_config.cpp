#include "pipeline_config.hpp"

namespace lobefx {

const CutInfo& cut_info(Cut c) {
  static const CutInfo table[kCuts] = {
      {"q.operands", "CUT_Q_D", PipeStage::q, "after N - H (dot: the inputs) and the material read"},
      {"q.partial", "CUT_Q_PP", PipeStage::q, "after the partial products of the three products"},
      {"q.sum", "CUT_Q_SUM", PipeStage::q, "after the partial products' sums in groups"},
      {"q.products", "CUT_Q_M", PipeStage::q, "after the three products"},
      {"q.full", "CUT_Q_FULL", PipeStage::q, "after q_full, before its rounding"},
      {"angle.tables", "CUT_A_ROM", PipeStage::angle, "after the R table reads"},
      {"angle.diff", "CUT_A_DR", PipeStage::angle, "after r1 - r0"},
      {"angle.ipartial", "CUT_A_IPP", PipeStage::angle, "after the interpolation's partial products"},
      {"angle.isum", "CUT_A_ISUM", PipeStage::angle, "after the interpolation's partial products' sums in groups"},
      {"angle.r", "CUT_A_R", PipeStage::angle, "after r"},
      {"angle.partial", "CUT_A_PP", PipeStage::angle, "after the partial products of q * r"},
      {"angle.sum", "CUT_A_SUM", PipeStage::angle, "after q * r's partial products' sums in groups"},
      {"angle.product", "CUT_A_PROD", PipeStage::angle, "after q * r, before its rounding"},
      {"scale.partial", "CUT_S_PP", PipeStage::scale, "after the partial products of s2 * theta2"},
      {"scale.sum", "CUT_S_SUM", PipeStage::scale, "after s2 * theta2's partial products' sums in groups"},
      {"scale.product", "CUT_S_PROD", PipeStage::scale, "after w_r, before the cut test"},
      {"cos.tables", "CUT_C_ROM", PipeStage::cos, "after the C table reads"},
      {"cos.diff", "CUT_C_DC", PipeStage::cos, "after c1 - c0"},
      {"cos.ipartial", "CUT_C_IPP", PipeStage::cos, "after the interpolation's partial products"},
      {"cos.isum", "CUT_C_ISUM", PipeStage::cos, "after the interpolation's partial products' sums in groups"},
      {"cos.interp", "CUT_C_CI", PipeStage::cos, "after the interpolated value, before its clamp"},
      {"power.partial", "CUT_P_PP", PipeStage::power, "after p * c's partial products, in every power stage"},
      {"power.sum", "CUT_P_SUM", PipeStage::power, "after p * c's partial products' sums in groups, in every power stage"},
      {"norm.y", "CUT_N_Y", PipeStage::norm, "after y's rounding, before coef * y"},
      {"norm.partial", "CUT_N_PP", PipeStage::norm, "after the partial products of coef * y"},
      {"norm.sum", "CUT_N_SUM", PipeStage::norm, "after coef * y's partial products' sums in groups"},
  };
  return table[static_cast<int>(c)];
}

const PipeStageInfo& stage_info(PipeStage s) {
  static const PipeStageInfo table[kPipeStages] = {
      {"q", "OUT_Q"}, {"angle", "OUT_A"}, {"scale", "OUT_S"}, {"cos", "OUT_C"}, {"power", "OUT_P"}, {"norm", "OUT_N"},
  };
  return table[static_cast<int>(s)];
}

const MulInfo& mul_info(Mul m) {
  static const MulInfo table[kMuls] = {
      {"q.square", "NB_Q", "d_i (chord) or H_i (dot)", "NG_Q"},
      {"q.per_pixel", "NB_PPN", "n", "NG_PPN"},
      {"angle.interp", "NB_AI", "f_r", "NG_AI"},
      {"angle.product", "NB_AT", "r", "NG_AT"},
      {"scale", "NB_S", "theta2", "NG_S"},
      {"cos.interp", "NB_CI", "f_c", "NG_CI"},
      {"power", "NB_P", "c", "NG_P"},
      {"norm", "NB_N", "y", "NG_N"},
  };
  return table[static_cast<int>(m)];
}

const char* name(Reg r) {
  switch (r) {
    case Reg::none: return "none";
    case Reg::reg: return "reg";
    case Reg::skid: return "skid";
  }
  return "?";
}

}  // namespace lobefx
