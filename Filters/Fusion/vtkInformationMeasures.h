// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkInformationMeasures
 * @brief   per-voxel information measures of two co-registered volumes
 *
 * Input port 0 is model A, port 1 model B (one scalar array each; B is resampled
 * onto A's grid when the grids differ). The output is A's grid with both models and
 * the per-voxel maps of SPEC sections 3 and 4, in bits:
 * CE_A, CE_B, MI_A, MI_B (registration channel), the specific informations
 * I2_A, I2_B, I3_A, I3_B (SPEC section 11; I2 can be negative, and each averages to
 * I(A;B) over the voxels), and with HigherOrder on also ER_A, ER_B, EE_A, EE_B (entropy
 * rate, erasure entropy). Field data carries the global entropies H_A H_B H_AB
 * H_B_given_A H_A_given_B MI_AB.
 */
#ifndef vtkInformationMeasures_h
#define vtkInformationMeasures_h

#include "InfoFusionFusionModule.h"
#include "vtkTwoModelAlgorithm.h"

class INFOFUSIONFUSION_EXPORT vtkInformationMeasures : public vtkTwoModelAlgorithm
{
public:
  static vtkInformationMeasures* New();
  vtkTypeMacro(vtkInformationMeasures, vtkTwoModelAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Also compute the entropy-rate and erasure-entropy maps (default off).
  vtkSetMacro(HigherOrder, vtkTypeBool);
  vtkGetMacro(HigherOrder, vtkTypeBool);
  vtkBooleanMacro(HigherOrder, vtkTypeBool);
  ///@}

protected:
  vtkInformationMeasures() = default;
  ~vtkInformationMeasures() override = default;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  vtkTypeBool HigherOrder = false;

private:
  vtkInformationMeasures(const vtkInformationMeasures&) = delete;
  void operator=(const vtkInformationMeasures&) = delete;
};

#endif
