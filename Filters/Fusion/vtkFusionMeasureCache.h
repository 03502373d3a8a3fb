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

#include "BlockHistogram.h"
#include "ChannelMeasures.h"
#include "HigherOrderMeasures.h"
#include "Quantization.h"
#include "vtkFusionInputs.h"

#include "vtkFloatArray.h"
#include "vtkSmartPointer.h"
#include "vtkType.h"

#include <functional>
#include <string>

class vtkFusionDistribution;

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
  /// (A distributed rank may ask only one kind of map, to hold less memory.)
  bool EnsureHigherOrderMeasures(const Progress& progress, std::string& error,
    bool entropyRate = true, bool erasureEntropy = true);

  /// A distributed run (nullptr: serial): the models then cover a rank's working extent,
  /// `ownedBox` (x0 x1 y0 y1 z0 z1, half-open, in the working extent's indices) is what
  /// this rank counts, and every histogram and range is combined over the ranks. The
  /// stages' collective calls are then made by every rank in the same order.
  /// The maps are then kept on this rank's output piece only (`working`, `output` are
  /// the extents of the models and of the output), so no map is held twice.
  void SetDistribution(vtkFusionDistribution* distribution, const int64_t ownedBox[6],
    const int working[6] = nullptr, const int output[6] = nullptr);
  /// The part of a model inside a box (x0 x1 y0 y1 z0 z1, half-open) of its grid.
  static infofusion::QuantizedModel CropModel(const infofusion::QuantizedModel& model,
    const infofusion::GridShape& shape, const int64_t box[6]);

  /// Voxels of the owned box that overlap B, over every rank (collective when distributed).
  int64_t GlobalOverlapCountOf(const vtkFusionInputs& inputs);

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
  bool HasEntropyRate = false;
  bool HasErasureEntropy = false;

  /// How often each stage actually ran (tests and benchmarks read these).
  int QuantizationRuns = 0;
  int ChannelRuns = 0;
  int HigherOrderRuns = 0;

private:
  bool QuantizeModels(vtkFusionInputs& inputs, int bins, std::string& error);
  /// The blocks this process counts: the owned box when distributed, else the grid.
  infofusion::CountRegion Region() const
  {
    if (!this->Distribution)
    {
      return infofusion::CountRegion::whole(this->Shape);
    }
    const int64_t* b = this->OwnedBox;
    return infofusion::CountRegion{ b[0], b[1], b[2], b[3], b[4], b[5] };
  }

  /// A map computed on the models' extent, cut to the output piece (distributed only).
  void CropToOutput(vtkSmartPointer<vtkFloatArray>& map) const;

  vtkFusionDistribution* Distribution = nullptr;
  int64_t OwnedBox[6] = { 0, 0, 0, 0, 0, 0 };
  bool CropMaps = false;
  int WorkingExtent[6] = { 0, -1, 0, -1, 0, -1 };
  int OutputExtent[6] = { 0, -1, 0, -1, 0, -1 };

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
