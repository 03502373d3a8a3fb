// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkFusionMeasureCache
 * @brief   quantized models and measure maps, kept between executions
 *
 * The thesis (section 4.4) precomputes the measures so that "the other clicks only
 * update the transfer functions". This cache holds B on A's grid, both quantized
 * models, the channel maps (CE, MI) and the higher-order maps (ER, EE), and
 * recomputes each only when an input, its array or Bins changes. Maps are computed
 * lazily: a strategy that needs only CE never pays for ER.
 */
#ifndef vtkFusionMeasureCache_h
#define vtkFusionMeasureCache_h

#include "ChannelMeasures.h"
#include "HigherOrderMeasures.h"
#include "Quantization.h"
#include "vtkFusionInputs.h"

#include "vtkFloatArray.h"
#include "vtkSmartPointer.h"
#include "vtkType.h"

#include <functional>
#include <string>

class vtkFusionMeasureCache
{
public:
  using Progress = std::function<void(double)>;

  /// Brings B onto A's grid and quantizes both, unless the same inputs, arrays and
  /// bin count were prepared last time. `inputs` must have been gathered; on a cache
  /// hit its resampled B is replaced by the cached one.
  bool Prepare(vtkFusionInputs& inputs, int bins, const Progress& progress, std::string& error);
  /// CE_A, CE_B, MI_A, MI_B and the global entropies.
  bool EnsureChannelMeasures(const Progress& progress, std::string& error);
  /// ER_A, ER_B, EE_A, EE_B and the higher-order globals.
  bool EnsureHigherOrderMeasures(const Progress& progress, std::string& error);

  /// True when the last Prepare reused the models (nothing recomputed).
  bool LastPrepareWasHit() const { return this->LastHit; }

  infofusion::QuantizedModel ModelA;
  infofusion::QuantizedModel ModelB;
  infofusion::GridShape Shape;
  infofusion::ChannelMeasures Channel;
  infofusion::HigherOrderGlobals HigherOrderA;
  infofusion::HigherOrderGlobals HigherOrderB;
  vtkSmartPointer<vtkFloatArray> ConditionalEntropyA, ConditionalEntropyB;
  vtkSmartPointer<vtkFloatArray> MutualInformationA, MutualInformationB;
  vtkSmartPointer<vtkFloatArray> EntropyRateA, EntropyRateB;
  vtkSmartPointer<vtkFloatArray> ErasureEntropyA, ErasureEntropyB;
  bool HasChannel = false;
  bool HasHigherOrder = false;

  /// How often each stage actually ran (tests and benchmarks read these).
  int QuantizationRuns = 0;
  int ChannelRuns = 0;
  int HigherOrderRuns = 0;

private:
  struct Key
  {
    const void* imageA = nullptr;
    const void* imageB = nullptr;
    const void* arrayA = nullptr;
    const void* arrayB = nullptr;
    vtkMTimeType timeA = 0;
    vtkMTimeType timeB = 0;
    int bins = 0;
    bool operator==(const Key& o) const;
  };
  Key Current;
  bool LastHit = false;
  // B on A's grid, kept with its key so an unchanged B is not resampled again.
  vtkSmartPointer<vtkDataArray> CachedBOnGridA;
  std::vector<uint8_t> CachedOverlap;
  bool CachedResampled = false;
  int64_t CachedOverlapCount = 0;
};

#endif
