// SPDX-License-Identifier: BSD-3-Clause
#include "vtkInformationFusion.h"

#include "AutoFusion.h"
#include "FusionRules.h"
#include "Normalization.h"
#include "ParallelFor.h"
#include "vtkFusionDistribution.h"
#include "vtkFusionInputs.h"
#include "vtkFusionMeasureCache.h"
#include "vtkFusionOutput.h"

#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkUnsignedCharArray.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <limits>
#include <string>

vtkStandardNewMacro(vtkInformationFusion);

namespace
{
template <typename TA, typename TB>
void ComposeTyped(const TA* a,
  const TB* b,
  const infofusion::QuantizedModel& modelA,
  const infofusion::QuantizedModel& modelB,
  const uint8_t* source,
  int64_t n,
  float* fused,
  uint8_t* redGreen,
  const uint8_t* foreground,
  infofusion::ComposedRanges* ranges)
{
  infofusion::composeFused(a, b, modelA, modelB, source, n, fused, redGreen, foreground, ranges);
}

template <typename TA>
bool ComposeWithB(const TA* a,
  vtkDataArray* b,
  const infofusion::QuantizedModel& modelA,
  const infofusion::QuantizedModel& modelB,
  const uint8_t* source,
  int64_t n,
  float* fused,
  uint8_t* redGreen,
  const uint8_t* foreground,
  infofusion::ComposedRanges* ranges)
{
  switch (b->GetDataType())
  {
    vtkTemplateMacro(ComposeTyped(a,
      static_cast<const VTK_TT*>(b->GetVoidPointer(0)),
      modelA,
      modelB,
      source,
      n,
      fused,
      redGreen,
      foreground,
      ranges));
    default:
      return false;
  }
  return true;
}

template <typename ArrayT>
ArrayT* Reuse(vtkSmartPointer<ArrayT>& array, const char* name, int components, vtkIdType n)
{
  if (!array || array->GetNumberOfTuples() != n || array->GetNumberOfComponents() != components)
  {
    array = vtkSmartPointer<ArrayT>::New();
    array->SetNumberOfComponents(components);
    array->SetNumberOfTuples(n);
  }
  array->SetName(name);
  array->Modified();
  return array;
}
/// The voxels of `mask` (on `shape`) inside the box [x0, x1) x [y0, y1) x [z0, z1), x
/// fastest, as vtkFusionMeasureCache::CropModel crops the models.
std::vector<uint8_t> CropMask(const std::vector<uint8_t>& mask,
  const infofusion::GridShape& shape,
  const int64_t box[6])
{
  const int64_t count = (box[1] - box[0]) * (box[3] - box[2]) * (box[5] - box[4]);
  std::vector<uint8_t> cropped(static_cast<size_t>(std::max<int64_t>(count, 0)));
  uint8_t* dst = cropped.data();
  for (int64_t z = box[4]; count > 0 && z < box[5]; ++z)
  {
    for (int64_t y = box[2]; y < box[3]; ++y)
    {
      const uint8_t* row = mask.data() + shape.index(box[0], y, z);
      dst = std::copy(row, row + (box[1] - box[0]), dst);
    }
  }
  return cropped;
}
} // namespace

struct vtkInformationFusion::RawMapStatistics
{
  infofusion::MapStatistics Of[2];
  const void* From[2] = { nullptr, nullptr };
  vtkMTimeType Time[2] = { 0, 0 };
};

vtkInformationFusion::vtkInformationFusion()
  : Statistics(new RawMapStatistics)
{
}

vtkInformationFusion::~vtkInformationFusion() = default;

void vtkInformationFusion::SetThreshold(double threshold)
{
  if (threshold != this->Threshold)
  {
    // Remembered so that a threshold set under AutomaticThreshold is reported, not ignored.
    this->ThresholdWasSet = true;
    this->Threshold = threshold;
    this->Modified();
  }
}

void vtkInformationFusion::SetStrategyName(const char* name)
{
  try
  {
    this->SetStrategy(static_cast<int>(infofusion::parseStrategy(name ? name : "")));
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
  }
}

const char* vtkInformationFusion::GetStrategyName() const
{
  if (this->Strategy < 0 || this->Strategy >= infofusion::kStrategyCount)
  {
    return "unknown";
  }
  return infofusion::strategyName(infofusion::strategyFromIndex(this->Strategy));
}

double vtkInformationFusion::GlobalMeasureOf(int measure, bool referenceIsA) const
{
  const vtkFusionMeasureCache& cache = *this->Cache;
  switch (static_cast<infofusion::Measure>(measure))
  {
    case infofusion::Measure::ConditionalEntropy:
      // sum_i p(i) CE_A(i) = H(B|A) (SPEC 3): the voxel mean of CE_A.
      return referenceIsA ? cache.Channel.conditionalEntropyBgivenA
                          : cache.Channel.conditionalEntropyAgivenB;
    case infofusion::Measure::MutualInformation:
    case infofusion::Measure::SpecificInformation2: // each I_k averages to I(A;B) (SPEC 11)
    case infofusion::Measure::SpecificInformation3:
      return cache.Channel.mutualInformation;
    case infofusion::Measure::EntropyRate:
      return referenceIsA ? cache.HigherOrderA.entropyRate : cache.HigherOrderB.entropyRate;
    case infofusion::Measure::ErasureEntropy:
      return referenceIsA ? cache.HigherOrderA.erasureEntropy : cache.HigherOrderB.erasureEntropy;
  }
  return this->Threshold;
}

int vtkInformationFusion::GhostRadius() const
{
  if (this->Strategy < 0 || this->Strategy >= infofusion::kStrategyCount)
  {
    return 0; // refused in RequestData
  }
  const infofusion::Measure measure =
    infofusion::measureOf(infofusion::strategyFromIndex(this->Strategy));
  const bool higherOrder =
    measure == infofusion::Measure::EntropyRate || measure == infofusion::Measure::ErasureEntropy;
  return higherOrder ? 2 : 0; // CE and MI are per-voxel lookups: no neighbour is read
}

bool vtkInformationFusion::CheckParameters()
{
  if (this->Strategy < 0 || this->Strategy >= infofusion::kStrategyCount)
  {
    vtkErrorMacro(<< "Strategy " << this->Strategy << " is not one of the "
                  << infofusion::kStrategyCount << " strategies (0 to "
                  << infofusion::kStrategyCount - 1
                  << ": MCE NMCE MMI NMMI MER NMER MEE NMEE CEMTT CELTT MIMTT MILTT ERMTT ERLTT "
                     "EEMTT EELTT MI2 NMI2 MI3 NMI3 AUTO).");
    return false;
  }
  if (this->ReferenceModel != 0 && this->ReferenceModel != 1)
  {
    vtkErrorMacro(<< "ReferenceModel must be 0 (A) or 1 (B), not " << this->ReferenceModel << ".");
    return false;
  }
  const double collapses[4] = {
    this->CollapseMinA, this->CollapseMaxA, this->CollapseMinB, this->CollapseMaxB
  };
  const char* names[4] = { "CollapseMinA", "CollapseMaxA", "CollapseMinB", "CollapseMaxB" };
  for (int i = 0; i < 4; ++i)
  {
    if (!(collapses[i] >= 0.0 && collapses[i] <= 100.0))
    {
      vtkErrorMacro(<< names[i] << " = " << collapses[i] << " is outside [0, 100] percent.");
      return false;
    }
  }
  const double pairs[2][2] = { { this->CollapseMinA, this->CollapseMaxA },
    { this->CollapseMinB, this->CollapseMaxB } };
  for (int m = 0; m < 2; ++m)
  {
    if (pairs[m][0] + pairs[m][1] > 100.0)
    {
      const char* model = m ? "B" : "A";
      vtkErrorMacro(<< "CollapseMin" << model << " + CollapseMax" << model << " = "
                    << pairs[m][0] + pairs[m][1] << " percent: the voxels collapsed to 0 and to "
                    << "1 would overlap (together at most 100).");
      return false;
    }
  }
  if (!std::isfinite(this->Threshold))
  {
    vtkErrorMacro(<< "Threshold must be a finite number of bits.");
    return false;
  }
  return true;
}

/// What one execution works on, handed from stage to stage of RequestData.
struct vtkInformationFusion::Execution
{
  infofusion::FusionStrategy Strategy = infofusion::FusionStrategy::AUTO;
  infofusion::Measure Measure = infofusion::Measure::MutualInformation;
  bool HigherOrder = false;
  vtkFusionInputs Inputs;
  int SpecificRunsBefore = 0;
  // The strategy's raw maps (the cache keeps them on the output piece) and their prefix.
  vtkFloatArray* RawA = nullptr;
  vtkFloatArray* RawB = nullptr;
  const char* MeasureName = "CE";
  // A distributed rank's models cover its piece and ghosts; the decision is made on its
  // output piece.
  bool Cropped = false;
  int64_t OutputBox[6] = { 0, 0, 0, 0, 0, 0 };
  infofusion::QuantizedModel CroppedA, CroppedB;
  const infofusion::QuantizedModel* ModelA = nullptr;
  const infofusion::QuantizedModel* ModelB = nullptr;
  vtkSmartPointer<vtkDataArray> OutA, OutB;
  vtkIdType Count = 0;
  bool Renormalized[2] = { false, false };
  // The normalized maps' ranges before this execution: a map that is not normalized again
  // keeps them (Reuse's Modified() drops them from its information).
  vtkFusionOutput::SavedRanges NormalizedRanges[2];
  // A map normalized again in a serial run: its range, from the normalization's summary.
  bool NormalizedRangeKnown[2] = { false, false };
  double NormalizedRange[2][2] = { { 0.0, 0.0 }, { 0.0, 0.0 } };
  double ThresholdUsed = 0.0;
  // What this execution computes and outputs (OutputMeasureMaps): the normalized maps are
  // made when the decision reads them or they are output.
  bool Normalize = false;
  bool OutputRaw = false;
  bool OutputNormalized = false;
  // Fused's, Source's and FusedRedGreen's ranges, as the composition found them.
  infofusion::ComposedRanges Composed;
};

int vtkInformationFusion::RequestData(vtkInformation*,
  vtkInformationVector** inputVector,
  vtkInformationVector* outputVector)
{
  vtkImageData* output = vtkImageData::GetData(outputVector, 0);
  if (!this->CheckParameters())
  {
    return 0;
  }
  vtkFusionOutput::ThreadScope threads(this->NumberOfThreads);
  Execution run;
  run.Strategy = infofusion::strategyFromIndex(this->Strategy);
  run.Measure = infofusion::measureOf(run.Strategy);
  run.HigherOrder = run.Measure == infofusion::Measure::EntropyRate ||
    run.Measure == infofusion::Measure::ErasureEntropy;
  run.ThresholdUsed = this->Threshold;
  this->ChooseMeasureMaps(run);
  if (!this->PrepareMeasures(inputVector, outputVector, run))
  {
    return 0;
  }
  this->PrepareOutputModels(run);
  const vtkIdType n = run.Count;
  float* normalized[2] = { nullptr, nullptr };
  if (run.Normalize)
  {
    const std::string nameA = std::string(run.MeasureName) + "_A_Normalized";
    const std::string nameB = std::string(run.MeasureName) + "_B_Normalized";
    run.NormalizedRanges[0] = vtkFusionOutput::SaveRanges(this->NormalizedA);
    run.NormalizedRanges[1] = vtkFusionOutput::SaveRanges(this->NormalizedB);
    normalized[0] = Reuse(this->NormalizedA, nameA.c_str(), 1, n)->GetPointer(0);
    normalized[1] = Reuse(this->NormalizedB, nameB.c_str(), 1, n)->GetPointer(0);
  }
  float* fused = Reuse(this->Fused, "Fused", 1, n)->GetPointer(0);
  uint8_t* source = Reuse(this->Source, "Source", 1, n)->GetPointer(0);
  uint8_t* redGreen = Reuse(this->FusedRedGreen, "FusedRedGreen", 3, n)->GetPointer(0);
  try
  {
    if (run.Normalize)
    {
      this->NormalizeMaps(run, normalized);
    }
    this->UpdateProgress(0.9);
    this->DecideSource(run, normalized, source);
    if (!this->ComposeOutput(run, source, fused, redGreen))
    {
      return 0;
    }
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "Fusion failed: " << e.what());
    return 0;
  }
  this->AssembleOutput(output, run);
  if (this->OutputSegmentation)
  {
    this->WriteSegmentation(output, run);
  }
  this->WriteFieldData(output->GetFieldData(), run);
  this->UpdateProgress(1.0);
  return 1;
}

void vtkInformationFusion::ChooseMeasureMaps(Execution& run)
{
  const bool automatic = run.Strategy == infofusion::FusionStrategy::AUTO;
  const bool normalizedRule = !automatic && infofusion::isNormalized(run.Strategy);
  const bool all = this->OutputMeasureMaps == MeasureMapsAll;
  const bool used = this->OutputMeasureMaps == MeasureMapsUsed;
  run.OutputRaw = all || (used && !automatic && !normalizedRule);
  run.OutputNormalized = all || (used && normalizedRule);
  run.Normalize = normalizedRule || run.OutputNormalized;
  // AUTO reads only the joint histogram: its voxel maps are made when they are output.
  this->ChannelMapsWanted = !automatic || all;
}

bool vtkInformationFusion::PrepareMeasures(vtkInformationVector** inputVector,
  vtkInformationVector* outputVector,
  Execution& run)
{
  this->HigherOrderMapsWanted = run.Measure == infofusion::Measure::ErasureEntropy ? 2 : 1;
  if (!this->UpdateMeasures(
        inputVector, outputVector, !run.HigherOrder, run.HigherOrder, run.Inputs))
  {
    return false;
  }
  vtkFusionMeasureCache& cache = *this->Cache;
  vtkFusionDistribution* dist = this->Distribution();
  // The specific-information maps (SPEC 11) are a pass of their own, made only for the
  // strategies that read them. Serially both kinds (a later I2 <-> I3 switch costs
  // nothing); a distributed rank only the kind asked, as for ER and EE.
  const bool second = run.Measure == infofusion::Measure::SpecificInformation2;
  const bool third = run.Measure == infofusion::Measure::SpecificInformation3;
  run.SpecificRunsBefore = cache.SpecificInformationRuns;
  if (second || third)
  {
    std::string error;
    const bool distributed = dist->IsDistributed();
    bool ok = cache.EnsureSpecificInformationMaps([this](double p) { this->UpdateProgress(p); },
      error,
      second || !distributed,
      third || !distributed);
    ok = dist->Agree(ok) && ok;
    if (!ok)
    {
      vtkErrorMacro(<< (error.empty() ? std::string("Another MPI rank failed (see its error).")
                                      : error));
      return false;
    }
  }
  // Each measure's raw maps in the cache, and the prefix of their names.
  struct RawMaps
  {
    infofusion::Measure Measure;
    vtkSmartPointer<vtkFloatArray> vtkFusionMeasureCache::*A;
    vtkSmartPointer<vtkFloatArray> vtkFusionMeasureCache::*B;
    const char* Name;
  };
  // clang-format off: one row per measure
  static const RawMaps maps[] = {
    { infofusion::Measure::ConditionalEntropy, &vtkFusionMeasureCache::ConditionalEntropyA,
      &vtkFusionMeasureCache::ConditionalEntropyB, "CE" },
    { infofusion::Measure::MutualInformation, &vtkFusionMeasureCache::MutualInformationA,
      &vtkFusionMeasureCache::MutualInformationB, "MI" },
    { infofusion::Measure::EntropyRate, &vtkFusionMeasureCache::EntropyRateA,
      &vtkFusionMeasureCache::EntropyRateB, "ER" },
    { infofusion::Measure::ErasureEntropy, &vtkFusionMeasureCache::ErasureEntropyA,
      &vtkFusionMeasureCache::ErasureEntropyB, "EE" },
    { infofusion::Measure::SpecificInformation2, &vtkFusionMeasureCache::SpecificInformation2A,
      &vtkFusionMeasureCache::SpecificInformation2B, "I2" },
    { infofusion::Measure::SpecificInformation3, &vtkFusionMeasureCache::SpecificInformation3A,
      &vtkFusionMeasureCache::SpecificInformation3B, "I3" },
  };
  // clang-format on
  for (const RawMaps& m : maps)
  {
    if (m.Measure == run.Measure)
    {
      run.RawA = cache.*m.A;
      run.RawB = cache.*m.B;
      run.MeasureName = m.Name;
    }
  }
  return true;
}

void vtkInformationFusion::PrepareOutputModels(Execution& run)
{
  const vtkFusionMeasureCache& cache = *this->Cache;
  run.Cropped = this->OutputIsCropped();
  this->OutputBox(run.OutputBox);
  if (run.Cropped)
  {
    run.CroppedA = vtkFusionMeasureCache::CropModel(cache.ModelA, cache.Shape, run.OutputBox);
    run.CroppedB = vtkFusionMeasureCache::CropModel(cache.ModelB, cache.Shape, run.OutputBox);
  }
  run.ModelA = run.Cropped ? &run.CroppedA : &cache.ModelA;
  run.ModelB = run.Cropped ? &run.CroppedB : &cache.ModelB;
  run.OutA = this->ToOutput(run.Inputs.ArrayA);
  run.OutB = this->ToOutput(run.Inputs.ArrayBOnGridA);
  run.Count = static_cast<vtkIdType>(run.ModelA->bins.size());
}

void vtkInformationFusion::NormalizeMaps(Execution& run, float* normalizedOut[2])
{
  vtkFusionDistribution* dist = this->Distribution();
  const bool distributed = dist->IsDistributed();
  const vtkIdType n = run.Count;
  vtkFloatArray* raws[2] = { run.RawA, run.RawB };
  const void* targets[2] = { this->NormalizedA.GetPointer(), this->NormalizedB.GetPointer() };
  const double collapse[2][2] = { { this->CollapseMinA, this->CollapseMaxA },
    { this->CollapseMinB, this->CollapseMaxB } };
  RawMapStatistics& statistics = *this->Statistics;
  for (int m = 0; m < 2; ++m)
  {
    infofusion::MapStatistics& of = statistics.Of[m];
    const bool rawChanged =
      raws[m] != statistics.From[m] || raws[m]->GetMTime() != statistics.Time[m];
    // [0]: the normalized map is stale; [1]: the raw map changed; [2]: no statistics;
    // [3]: statistics without the key histogram. Summed over ranks, so that every rank
    // normalizes, and keeps or drops its (global) statistics, together (collective).
    const bool stale = rawChanged || targets[m] != this->NormalizedInto[m] ||
      collapse[m][0] != this->NormalizedCollapse[m][0] ||
      collapse[m][1] != this->NormalizedCollapse[m][1] || raws[m] != this->NormalizedFrom[m] ||
      raws[m]->GetMTime() != this->NormalizedTime[m];
    uint64_t flags[4] = { stale ? 1u : 0u,
      rawChanged ? 1u : 0u,
      of.valid ? 0u : 1u,
      of.valid && of.keyHistogram.empty() ? 1u : 0u };
    const uint64_t ranks = distributed ? static_cast<uint64_t>(dist->processCount()) : 1;
    if (distributed)
    {
      dist->sum(flags, 4);
    }
    if (!flags[0])
    {
      continue;
    }
    this->NormalizedFrom[m] = nullptr; // until it succeeds
    if (flags[1] || flags[2])
    {
      of.clear();
    }
    else if (flags[3] > 0 && flags[3] < ranks)
    {
      of.keyHistogram.clear();
    }
    statistics.From[m] = nullptr;
    if (!distributed)
    {
      const float* raw = raws[m]->GetPointer(0);
      const auto summary =
        infofusion::summarizeMap(raw, n, collapse[m][0], collapse[m][1], nullptr, &of);
      infofusion::applyNormalization(raw, n, summary, normalizedOut[m]);
      run.NormalizedRangeKnown[m] = infofusion::normalizedRange(summary, run.NormalizedRange[m]);
    }
    else
    {
      // The statistics over the voxels this rank owns (a copy), applied to its piece.
      vtkSmartPointer<vtkDataArray> owned = this->ToOwned(raws[m]);
      const auto summary =
        infofusion::summarizeMap(static_cast<const float*>(owned->GetVoidPointer(0)),
          owned->GetNumberOfTuples(),
          collapse[m][0],
          collapse[m][1],
          dist,
          &of);
      owned = nullptr;
      infofusion::applyNormalization(raws[m]->GetPointer(0), n, summary, normalizedOut[m]);
    }
    statistics.From[m] = raws[m];
    statistics.Time[m] = raws[m]->GetMTime();
    this->NormalizedFrom[m] = raws[m];
    this->NormalizedInto[m] = targets[m];
    this->NormalizedTime[m] = raws[m]->GetMTime();
    this->NormalizedCollapse[m][0] = collapse[m][0];
    this->NormalizedCollapse[m][1] = collapse[m][1];
    run.Renormalized[m] = true;
  }
}

void vtkInformationFusion::DecideSource(Execution& run, float* const normalized[2], uint8_t* source)
{
  vtkFusionMeasureCache& cache = *this->Cache;
  infofusion::FusionParameters parameters;
  parameters.strategy = run.Strategy;
  parameters.reference = this->ReferenceModel == 1 ? infofusion::Model::B : infofusion::Model::A;
  parameters.threshold = this->AutomaticThreshold
    ? this->GlobalMeasureOf(
        static_cast<int>(run.Measure), parameters.reference == infofusion::Model::A)
    : this->Threshold;
  run.ThresholdUsed = parameters.threshold;
  if (run.Strategy == infofusion::FusionStrategy::AUTO)
  {
    // The rule depends only on the (global) joint histogram: refitted when it changes.
    if (!this->AutoRule || this->AutoRuleOf != cache.ChannelRuns)
    {
      this->AutoRule.reset(new infofusion::AutoFusionRule(infofusion::fitAutoRule(cache.Joint)));
      this->AutoRuleOf = cache.ChannelRuns;
    }
    infofusion::decideAutoSource(*this->AutoRule, *run.ModelA, *run.ModelB, source);
    return;
  }
  const bool useNormalized = infofusion::isNormalized(run.Strategy);
  infofusion::decideSource(parameters,
    useNormalized ? normalized[0] : run.RawA->GetPointer(0),
    useNormalized ? normalized[1] : run.RawB->GetPointer(0),
    *run.ModelA,
    *run.ModelB,
    source);
}

bool vtkInformationFusion::ComposeOutput(Execution& run,
  const uint8_t* source,
  float* fused,
  uint8_t* redGreen)
{
  vtkFusionMeasureCache& cache = *this->Cache;
  // SPEC 11: background voxels show A normalized over A's (foreground) range, written by
  // the composition itself (one pass over the outputs).
  std::vector<uint8_t> croppedMask;
  const uint8_t* foreground = nullptr;
  if (cache.ForegroundIsAutomatic)
  {
    const std::vector<uint8_t>& mask = cache.ForegroundMask();
    foreground = mask.data();
    if (run.Cropped)
    {
      croppedMask = CropMask(mask, cache.Shape, run.OutputBox);
      foreground = croppedMask.data();
    }
  }
  bool typed = false;
  const bool rangeCache = vtkFusionOutput::RangeCachingEnabled();
  switch (run.OutA->GetDataType())
  {
    vtkTemplateMacro(typed = ComposeWithB(static_cast<const VTK_TT*>(run.OutA->GetVoidPointer(0)),
                       run.OutB,
                       *run.ModelA,
                       *run.ModelB,
                       source,
                       run.Count,
                       fused,
                       redGreen,
                       foreground,
                       rangeCache ? &run.Composed : nullptr));
  }
  if (!typed)
  {
    vtkErrorMacro(<< "The inputs' array types are not numeric.");
  }
  return typed;
}

void vtkInformationFusion::AssembleOutput(vtkImageData* output, const Execution& run)
{
  this->WriteModels(output, run.Inputs, !run.HigherOrder, run.HigherOrder);
  vtkPointData* pd = output->GetPointData();
  pd->AddArray(this->Fused);
  pd->SetActiveScalars("Fused");
  pd->AddArray(this->Source);
  pd->AddArray(this->FusedRedGreen);
  if (run.OutputRaw)
  {
    pd->AddArray(run.RawA);
    pd->AddArray(run.RawB);
  }
  if (run.OutputNormalized)
  {
    pd->AddArray(this->NormalizedA);
    pd->AddArray(this->NormalizedB);
  }
  // Every output array carries its ranges, so that ParaView's data information costs no
  // pass: the arrays written here are measured; the measure maps and the inputs keep theirs
  // while unchanged (CacheMissingRanges).
  this->CacheComposedRanges(run.Composed);
  vtkFloatArray* normalizedMaps[2] = { this->NormalizedA, this->NormalizedB };
  for (int m = 0; run.Normalize && m < 2; ++m)
  {
    if (run.Renormalized[m] && run.NormalizedRangeKnown[m] &&
      vtkFusionOutput::RangeCachingEnabled())
    {
      // No pass: the normalization's summary gives the range, NaN aside, and the map holds
      // no infinity, so range and finite range are the same.
      const double* r = run.NormalizedRange[m];
      vtkFusionOutput::SetCachedRanges(normalizedMaps[m], r, r, nullptr, nullptr);
    }
    else if (run.Renormalized[m] ||
      !vtkFusionOutput::RestoreRanges(normalizedMaps[m], run.NormalizedRanges[m]))
    {
      vtkFusionOutput::CacheRanges(normalizedMaps[m]);
    }
  }
  vtkFusionOutput::CacheMissingRanges(pd);
}

void vtkInformationFusion::WriteSegmentation(vtkImageData* output, const Execution& run)
{
  vtkFusionMeasureCache& cache = *this->Cache;
  const vtkIdType n = run.Count;
  uint8_t* foreground = Reuse(this->ForegroundLabel, "Foreground", 1, n)->GetPointer(0);
  if (cache.ForegroundIsAutomatic)
  {
    const std::vector<uint8_t>& mask = cache.ForegroundMask();
    if (run.Cropped)
    {
      const std::vector<uint8_t> cropped = CropMask(mask, cache.Shape, run.OutputBox);
      std::copy(cropped.begin(), cropped.end(), foreground);
    }
    else
    {
      // The uncropped output covers the cache's grid, voxel for voxel.
      std::copy(mask.begin(), mask.begin() + std::min<vtkIdType>(n, mask.size()), foreground);
    }
  }
  else
  {
    std::fill(foreground, foreground + n, uint8_t(1));
  }
  vtkPointData* pd = output->GetPointData();
  pd->AddArray(this->ForegroundLabel);
  vtkFusionOutput::CacheRanges(this->ForegroundLabel);
  if (run.Strategy == infofusion::FusionStrategy::AUTO && this->AutoRule)
  {
    uint8_t* label = Reuse(this->ClassLabel, "Class", 1, n)->GetPointer(0);
    infofusion::decideAutoClass(*this->AutoRule, *run.ModelA, *run.ModelB, label);
    pd->AddArray(this->ClassLabel);
    vtkFusionOutput::CacheRanges(this->ClassLabel);
  }
}

void vtkInformationFusion::CacheComposedRanges(const infofusion::ComposedRanges& composed)
{
  if (!composed.found || !vtkFusionOutput::RangeCachingEnabled())
  {
    // Measured instead (or, with the cache off, left to VTK).
    vtkFusionOutput::CacheRanges(this->Fused);
    vtkFusionOutput::CacheRanges(this->Source);
    vtkFusionOutput::CacheRanges(this->FusedRedGreen);
    return;
  }
  // Fused holds no infinity (its values are in [0, 1], or NaN), Source and FusedRedGreen
  // are integers: their finite ranges are their ranges.
  vtkFusionOutput::SetCachedRanges(this->Fused, composed.fused, composed.fused);
  vtkFusionOutput::SetCachedRanges(this->Source, composed.source, composed.source);
  double rgb[6];
  for (int c = 0; c < 3; ++c)
  {
    rgb[2 * c] = composed.redGreen[c][0];
    rgb[2 * c + 1] = composed.redGreen[c][1];
  }
  vtkFusionOutput::SetCachedRanges(
    this->FusedRedGreen, rgb, rgb, composed.redGreenNorm, composed.redGreenNorm);
}

void vtkInformationFusion::WriteFieldData(vtkFieldData* fd, const Execution& run)
{
  if (this->Cache->SpecificInformationRuns != run.SpecificRunsBefore)
  {
    // WriteModels counts the other stages; the I2/I3 maps were computed here.
    vtkFusionOutput::SetFieldValue(fd, "MeasureCacheHit", 0);
  }
  vtkFusionOutput::SetFieldString(fd, "Strategy", this->GetStrategyName());
  fd->RemoveArray("FusionWarning"); // none left from an earlier execution
  if (run.Strategy == infofusion::FusionStrategy::AUTO && this->AutoRule)
  {
    vtkFusionOutput::SetFieldString(fd, "AutoRule", this->AutoRule->describe().c_str());
    // The rule is global (the joint histogram's), so every MPI rank says the same.
    const double fromB = this->AutoRule->shareFromB;
    if (fromB < 1.0 - infofusion::kAutoOneModelShare || fromB > infofusion::kAutoOneModelShare)
    {
      const std::string warning = "AUTO took " +
        std::to_string(static_cast<int>(std::lround(100.0 * std::max(fromB, 1.0 - fromB)))) +
        "% of the foreground from model " + (fromB > 0.5 ? "B" : "A") +
        ": its classes hardly tell the models apart. Check that B is registered onto A and "
        "what the foreground holds (field data ForegroundRule), or pick a strategy.";
      vtkFusionOutput::SetFieldString(fd, "FusionWarning", warning.c_str());
      vtkWarningMacro(<< warning);
    }
  }
  if (!infofusion::isAsymmetric(run.Strategy))
  {
    return;
  }
  if (this->AutomaticThreshold && this->ThresholdWasSet)
  {
    vtkWarningMacro(<< "Threshold = " << this->Threshold
                    << " is not used: AutomaticThreshold is on, so T is the reference model's "
                       "global measure ("
                    << run.ThresholdUsed
                    << " bits). Turn AutomaticThreshold off to use Threshold.");
  }
  vtkFusionOutput::SetFieldValue(fd, "ThresholdUsed", run.ThresholdUsed);
  vtkFusionOutput::SetFieldString(fd, "ReferenceModel", this->ReferenceModel == 1 ? "B" : "A");
}

void vtkInformationFusion::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Strategy: " << this->GetStrategyName() << "\n";
  os << indent << "ReferenceModel: " << (this->ReferenceModel == 1 ? "B" : "A") << "\n";
  os << indent << "Threshold: " << this->Threshold << "\n";
  os << indent << "AutomaticThreshold: " << this->AutomaticThreshold << "\n";
  os << indent << "OutputSegmentation: " << this->OutputSegmentation << "\n";
  os << indent << "CollapseMinA: " << this->CollapseMinA << " CollapseMaxA: " << this->CollapseMaxA
     << "\n";
  os << indent << "CollapseMinB: " << this->CollapseMinB << " CollapseMaxB: " << this->CollapseMaxB
     << "\n";
}
