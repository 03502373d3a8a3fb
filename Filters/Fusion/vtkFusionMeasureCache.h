// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkFusionMeasureCache
 * @brief   quantized models and measure maps, kept between executions
 *
 * The thesis (section 4.4) precomputes the measures so that "the other clicks only
 * update the transfer functions". This cache holds B on A's grid, both quantized
 * models, the channel maps (CE, MI), the specific-information maps (I2, I3) and the
 * higher-order maps (ER, EE), and recomputes each only when an input, its array or Bins
 * changes. Maps are computed lazily: a strategy that needs only CE never pays for ER or I2.
 */
#ifndef vtkFusionMeasureCache_h
#define vtkFusionMeasureCache_h

#include "BlockHistogram.h"
#include "ChannelMeasures.h"
#include "HigherOrderMeasures.h"
#include "Quantization.h"
#include "vtkFusionForeground.h"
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
  /// With `automaticForeground` (SPEC 11), the background of both models is found and
  /// left out: it is then not valid in either model, so no statistic counts it.
  bool Prepare(vtkFusionInputs& inputs, int bins, bool automaticForeground,
    const Progress& progress, std::string& error);
  /// The joint histogram, the global entropies and the per-bin tables of CE, MI, I2 and I3
  /// (summed over the ranks when distributed), and with `maps` the voxel maps CE_A, CE_B,
  /// MI_A and MI_B. Without `maps` no voxel is written (AUTO reads only the histogram); the
  /// maps are made from the same tables when a later call asks for them.
  bool EnsureChannelMeasures(const Progress& progress, std::string& error, bool maps = true);
  /// Whether CE_A, CE_B, MI_A and MI_B are those of the current channel measures.
  bool HasChannelMaps() const { return this->HasChannel && this->ChannelMapsOf == this->ChannelRuns; }
  /// I2_A, I2_B (second) and I3_A, I3_B (third), SPEC 11, from the channel's tables; the
  /// channel measures first if they are not up to date. A separate pass over the voxels,
  /// made only when asked. (A distributed rank may ask only one kind, to hold less memory.)
  bool EnsureSpecificInformationMaps(const Progress& progress, std::string& error,
    bool second = true, bool third = true);
  /// Whether the I2 (I3) maps are those of the current channel measures.
  bool HasSpecificInformation2() const
  {
    return this->HasChannel && this->SpecificInformation2Of == this->ChannelRuns;
  }
  bool HasSpecificInformation3() const
  {
    return this->HasChannel && this->SpecificInformation3Of == this->ChannelRuns;
  }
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

  /// SPEC 11's foreground of the last Prepare (with Foreground 'All': every voxel, an
  /// empty mask).
  vtkFusionForeground Foreground;
  /// The foreground's voxel count over the whole grid (every rank), and whether the
  /// automatic rule made it.
  int64_t ForegroundCount = 0;
  bool ForegroundIsAutomatic = false;
  /// True when the automatic rule left no foreground voxel inside the overlap: every voxel
  /// was then counted (the filters warn).
  bool ForegroundFallback = false;
  /// The foreground mask on the models' extent, empty when every voxel is foreground.
  const std::vector<uint8_t>& ForegroundMask() const { return this->Foreground.Mask; }

  infofusion::QuantizedModel ModelA;
  infofusion::QuantizedModel ModelB;
  infofusion::GridShape Shape;
  infofusion::ChannelMeasures Channel;
  /// The (global) joint histogram of the last channel run.
  infofusion::JointHistogram Joint;
  infofusion::HigherOrderGlobals HigherOrderA;
  infofusion::HigherOrderGlobals HigherOrderB;
  vtkSmartPointer<vtkFloatArray> ConditionalEntropyA, ConditionalEntropyB;
  vtkSmartPointer<vtkFloatArray> MutualInformationA, MutualInformationB;
  vtkSmartPointer<vtkFloatArray> SpecificInformation2A, SpecificInformation2B;
  vtkSmartPointer<vtkFloatArray> SpecificInformation3A, SpecificInformation3B;
  vtkSmartPointer<vtkFloatArray> EntropyRateA, EntropyRateB;
  vtkSmartPointer<vtkFloatArray> ErasureEntropyA, ErasureEntropyB;
  bool HasChannel = false;
  bool HasEntropyRate = false;
  bool HasErasureEntropy = false;

  /// How often each stage actually ran (tests and benchmarks read these).
  int QuantizationRuns = 0;
  int ChannelRuns = 0;
  int HigherOrderRuns = 0;
  int SpecificInformationRuns = 0;
  int ChannelMapRuns = 0;
  /// The runs of the stages MeasureCacheHit counts (0 new runs: nothing recomputed).
  int StageRuns() const
  {
    return this->QuantizationRuns + this->ChannelRuns + this->ChannelMapRuns +
      this->HigherOrderRuns;
  }

private:
  bool QuantizeModels(vtkFusionInputs& inputs, int bins, std::string& error);
  /// The foreground and CachedValid for the current inputs (collective when distributed).
  bool FindForeground(vtkFusionInputs& inputs, bool automatic, std::string& error);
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

  /// CE_A, CE_B, MI_A, MI_B from the current channel tables.
  void MapChannelMeasures();
  /// A map computed on the models' extent, cut to the output piece (distributed only).
  void CropToOutput(vtkSmartPointer<vtkFloatArray>& map) const;

  // The ChannelRuns whose tables the I2 (I3) maps were made from (-1: none). Every
  // recomputation of the channel measures (a new joint histogram) counts a run, so the
  // maps are stale exactly when this differs from ChannelRuns.
  int SpecificInformation2Of = -1;
  int SpecificInformation3Of = -1;
  // The same for the CE and MI maps.
  int ChannelMapsOf = -1;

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
    bool automaticForeground = false;
  };
  Key Current;
  // B on A's grid, kept with its key so an unchanged B is not resampled again.
  vtkSmartPointer<vtkDataArray> CachedBOnGridA;
  std::vector<uint8_t> CachedOverlap;
  /// What the models count: the overlap and (automatic) the foreground; empty = all.
  std::vector<uint8_t> CachedValid;
  bool CachedResampled = false;
  int64_t CachedOverlapCount = 0;
};

#endif
