// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkTwoModelAlgorithm
 * @brief   base of the filters that measure two co-registered models, A and B
 *
 * Input port 0 is model A, port 1 model B, each with one scalar point array; the
 * output lies on A's grid (B is resampled onto it when the grids differ). This class
 * owns what vtkInformationMeasures and vtkInformationFusion share: the Bins, array and
 * thread settings, the pipeline passes, and the cache of quantized models and measure
 * maps (vtkFusionMeasureCache), so an execution recomputes only what changed.
 */
#ifndef vtkTwoModelAlgorithm_h
#define vtkTwoModelAlgorithm_h

#include "InfoFusionFiltersModule.h"
#include "vtkImageAlgorithm.h"

#include <memory>

class vtkFusionInputs;
class vtkFusionMeasureCache;

class INFOFUSIONFILTERS_EXPORT vtkTwoModelAlgorithm : public vtkImageAlgorithm
{
public:
  vtkTypeMacro(vtkTwoModelAlgorithm, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Intensity bins per model, 2 to 4096 (default 256). Out-of-range values are
  /// refused at execution with an error, not clamped.
  vtkSetMacro(Bins, int);
  vtkGetMacro(Bins, int);
  ///@}

  ///@{
  /// The point array of each input to use; empty (default) takes the active scalars.
  vtkSetStringMacro(ArrayNameA);
  vtkGetStringMacro(ArrayNameA);
  vtkSetStringMacro(ArrayNameB);
  vtkGetStringMacro(ArrayNameB);
  ///@}

  ///@{
  /// Threads for the computation; 0 (default) uses INFOFUSION_NUM_THREADS or all
  /// cores. Results are identical for any value.
  vtkSetClampMacro(NumberOfThreads, int, 0, 1024);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

  ///@{
  /// How many times the expensive stages actually ran (the cache at work).
  int GetQuantizationRuns() const;
  int GetChannelMeasureRuns() const;
  int GetHigherOrderRuns() const;
  ///@}

  /// Convenience for C++: connect the two models.
  void SetInputAConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(0, output); }
  void SetInputBConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(1, output); }

protected:
  vtkTwoModelAlgorithm();
  ~vtkTwoModelAlgorithm() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  /// The output's whole extent, spacing, origin and direction are A's.
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  /// Both inputs are requested whole: the measures are global.
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  /// Gathers both inputs and brings the cached models and the requested measures up to
  /// date. Returns false after reporting the error with vtkErrorMacro.
  bool UpdateMeasures(vtkInformationVector** inputVector, bool channel, bool higherOrder,
    vtkFusionInputs& inputs);

  /// Puts A's grid and both models on the output, and in field data the global
  /// measures computed, Bins, ArrayA, ArrayB, ResampledB, OverlapFraction and
  /// MeasureCacheHit (1 when this execution recomputed nothing).
  void WriteModels(vtkImageData* output, const vtkFusionInputs& inputs, bool channel,
    bool higherOrder);

  int Bins = 256;
  int NumberOfThreads = 0;
  char* ArrayNameA = nullptr;
  char* ArrayNameB = nullptr;
  std::unique_ptr<vtkFusionMeasureCache> Cache;

private:
  vtkTwoModelAlgorithm(const vtkTwoModelAlgorithm&) = delete;
  void operator=(const vtkTwoModelAlgorithm&) = delete;

  int RunsBeforeUpdate = 0;
};

#endif
