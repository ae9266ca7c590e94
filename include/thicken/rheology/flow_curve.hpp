#pragma once
// One steady-state point of a flow curve: what a run measured, with standard errors (M9).
#include <string>

#include "thicken/rheology/wyart_cates.hpp"

namespace thicken {

struct FlowCurvePoint {
  double sigma = 0.0;  // mean shear stress sigma_xz / sigma0
  double xi = 0.0;     // small-particle volume fraction
  double phi = 0.0;    // total volume fraction
  double eta_r = 0.0, eta_r_sem = 0.0;
  double f = 0.0, f_sem = 0.0;
  int contact_types = 3;             // of its size classes: 3 for two, 6 for three, ...
  ByContactType f_ij{}, f_ij_sem{};  // 11, 12, 22, ... (paper normalisation, f = sum f_ij)
  // The frictional contacts' contact stress by type, normal and tangential parts of sigma_xz,
  // and of the pressure (sigma0); zero where the table has no such columns.
  ByContactType frictional_stress{}, frictional_stress_sem{};
  ByContactType frictional_pressure{}, frictional_pressure_sem{};
};

}  // namespace thicken
