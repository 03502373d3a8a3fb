// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkIntensityQuantization
 * @brief   the thesis's segmentation module: a volume quantized into N bins
 *
 * SPEC section 2: bin(v) = min(N-1, floor((v - lo) / (hi - lo) * N)) over the range
 * of the finite voxels; a constant volume is all bin 0. The output keeps the input's
 * arrays and adds "<array>_Bins" (int16, -1 where the voxel is NaN or infinite) as
 * the active scalars, with BinsLow, BinsHigh and Bins in field data.
 */
#ifndef vtkIntensityQuantization_h
#define vtkIntensityQuantization_h

#include "InfoFusionFusionModule.h"
#include "vtkImageAlgorithm.h"

class INFOFUSIONFUSION_EXPORT vtkIntensityQuantization : public vtkImageAlgorithm
{
public:
  static vtkIntensityQuantization* New();
  vtkTypeMacro(vtkIntensityQuantization, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Number of bins, 2 to 4096 (default 256); refused at execution, not clamped.
  vtkSetMacro(Bins, int);
  vtkGetMacro(Bins, int);
  ///@}

  ///@{
  /// The point array to quantize, by name; nullptr or empty (default) takes the active
  /// point scalars (else the first point array). The Array property's face of VTK's
  /// input-array information, index 0: SetInputArrayToProcess(0, 0, 0,
  /// vtkDataObject::FIELD_ASSOCIATION_POINTS, name) does the same. Get returns the name
  /// selected, nullptr when the active scalars are.
  void SetArrayName(const char* name);
  const char* GetArrayName();
  ///@}

  ///@{
  /// Threads; 0 (default) uses INFOFUSION_NUM_THREADS or all cores.
  vtkSetClampMacro(NumberOfThreads, int, 0, 1024);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

protected:
  vtkIntensityQuantization();
  ~vtkIntensityQuantization() override = default;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int Bins = 256;
  int NumberOfThreads = 0;

private:
  vtkIntensityQuantization(const vtkIntensityQuantization&) = delete;
  void operator=(const vtkIntensityQuantization&) = delete;
};

#endif
