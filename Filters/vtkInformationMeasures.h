// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkInformationMeasures
 * @brief   per-voxel information measures of two co-registered volumes
 *
 * Input port 0 is model A, port 1 model B (one scalar array each; B is resampled
 * onto A's grid when the grids differ). The output is A's grid with both models and
 * the per-voxel maps of SPEC sections 3 and 4, in bits:
 * CE_A, CE_B, MI_A, MI_B (registration channel), and with HigherOrder on also
 * ER_A, ER_B, EE_A, EE_B (entropy rate, erasure entropy). Field data carries the
 * global entropies H_A H_B H_AB H_B_given_A H_A_given_B MI_AB.
 */
#ifndef vtkInformationMeasures_h
#define vtkInformationMeasures_h

#include "InfoFusionFiltersModule.h"
#include "vtkImageAlgorithm.h"

#include <memory>

class vtkFusionMeasureCache;

class INFOFUSIONFILTERS_EXPORT vtkInformationMeasures : public vtkImageAlgorithm
{
public:
  static vtkInformationMeasures* New();
  vtkTypeMacro(vtkInformationMeasures, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Intensity bins per model, 2 to 4096 (default 256). Out-of-range values are
  /// refused at execution with an error, not clamped.
  vtkSetMacro(Bins, int);
  vtkGetMacro(Bins, int);
  ///@}

  ///@{
  /// Also compute the entropy-rate and erasure-entropy maps (default off).
  vtkSetMacro(HigherOrder, vtkTypeBool);
  vtkGetMacro(HigherOrder, vtkTypeBool);
  vtkBooleanMacro(HigherOrder, vtkTypeBool);
  ///@}

  ///@{
  /// Threads for the computation; 0 (default) uses INFOFUSION_NUM_THREADS or all
  /// cores. Results are identical for any value.
  vtkSetClampMacro(NumberOfThreads, int, 0, 1024);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

  /// Convenience for C++: connect the two models.
  ///@{
  /// The point array of each input to use; empty (default) takes the active scalars.
  vtkSetStringMacro(ArrayNameA);
  vtkGetStringMacro(ArrayNameA);
  vtkSetStringMacro(ArrayNameB);
  vtkGetStringMacro(ArrayNameB);
  ///@}

  void SetInputAConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(0, output); }
  void SetInputBConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(1, output); }

protected:
  vtkInformationMeasures();
  ~vtkInformationMeasures() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int Bins = 256;
  vtkTypeBool HigherOrder = false;
  int NumberOfThreads = 0;
  char* ArrayNameA = nullptr;
  char* ArrayNameB = nullptr;

private:
  vtkInformationMeasures(const vtkInformationMeasures&) = delete;
  void operator=(const vtkInformationMeasures&) = delete;

  std::unique_ptr<vtkFusionMeasureCache> Cache;
};

#endif
