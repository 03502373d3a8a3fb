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
#include <limits>
#include <exception>
#include <string>

vtkStandardNewMacro(vtkInformationFusion);

namespace
{
template <typename TA, typename TB>
void ComposeTyped(const TA* a, const TB* b, const infofusion::QuantizedModel& modelA,
  const infofusion::QuantizedModel& modelB, const uint8_t* source, int64_t n, float* fused,
  uint8_t* redGreen)
{
  infofusion::composeFused(a, b, modelA, modelB, source, n, fused, redGreen);
}

template <typename TA>
bool ComposeWithB(const TA* a, vtkDataArray* b, const infofusion::QuantizedModel& modelA,
  const infofusion::QuantizedModel& modelB, const uint8_t* source, int64_t n, float* fused,
  uint8_t* redGreen)
{
  switch (b->GetDataType())
  {
    vtkTemplateMacro(ComposeTyped(a, static_cast<const VTK_TT*>(b->GetVoidPointer(0)), modelA,
      modelB, source, n, fused, redGreen));
    default:
      return false;
  }
  return true;
}

/// SPEC 11: background voxels show A's value normalized over A's (foreground) range.
template <typename T>
void FillBackgroundTyped(const T* a, const uint8_t* foreground, const infofusion::QuantizedModel& modelA,
  int64_t n, float* fused, uint8_t* redGreen)
{
  const double lo = modelA.lo;
  const double span = modelA.hi - modelA.lo;
  const double scale = span > 0.0 ? 1.0 / span : 0.0; // a constant A shows 0
  infofusion::parallelFor(0, n, [&](int64_t begin, int64_t end, int) {
    // Locals: the byte stores could alias anything reached through the captures, which
    // would then be reloaded per voxel.
    const T* __restrict values = a;
    const uint8_t* __restrict inForeground = foreground;
    float* __restrict outFused = fused;
    uint8_t* __restrict outRedGreen = redGreen;
    const double low = lo, unit = scale;
    for (int64_t v = begin; v < end; ++v)
    {
      if (inForeground[v])
      {
        continue;
      }
      const double value = static_cast<double>(values[v]);
      if (!(std::fabs(value) <= std::numeric_limits<double>::max()))
      {
        continue; // NaN or inf, not valid in A: Fused stays NaN
      }
      double f = (value - low) * unit;
      f = f < 0.0 ? 0.0 : (f > 1.0 ? 1.0 : f);
      outFused[v] = static_cast<float>(f);
      const uint8_t rgb[3] = { static_cast<uint8_t>(255.0 * f + 0.5), 0, 0 }; // f >= 0: round half up
      std::memcpy(outRedGreen + 3 * v, rgb, 3);
    }
  }, 1 << 16);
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
  const bool higherOrder = measure == infofusion::Measure::EntropyRate ||
    measure == infofusion::Measure::ErasureEntropy;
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
  const double collapses[4] = { this->CollapseMinA, this->CollapseMaxA, this->CollapseMinB,
    this->CollapseMaxB };
  const char* names[4] = { "CollapseMinA", "CollapseMaxA", "CollapseMinB", "CollapseMaxB" };
  for (int i = 0; i < 4; ++i)
  {
    if (!(collapses[i] >= 0.0 && collapses[i] <= 100.0))
    {
      vtkErrorMacro(<< names[i] << " = " << collapses[i] << " is outside [0, 100] percent.");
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

int vtkInformationFusion::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkImageData* output = vtkImageData::GetData(outputVector, 0);
  if (!this->CheckParameters())
  {
    return 0;
  }
  vtkFusionOutput::ThreadScope threads(this->NumberOfThreads);
  const infofusion::FusionStrategy strategy = infofusion::strategyFromIndex(this->Strategy);
  const infofusion::Measure measure = infofusion::measureOf(strategy);
  const bool higherOrder = measure == infofusion::Measure::EntropyRate ||
    measure == infofusion::Measure::ErasureEntropy;

  vtkFusionInputs inputs;
  this->HigherOrderMapsWanted = measure == infofusion::Measure::ErasureEntropy ? 2 : 1;
  if (!this->UpdateMeasures(inputVector, outputVector, !higherOrder, higherOrder, inputs))
  {
    return 0;
  }
  vtkFusionMeasureCache& cache = *this->Cache;
  vtkFusionDistribution* dist = this->Distribution();
  const bool distributed = dist->IsDistributed();
  // The specific-information maps (SPEC 11) are a pass of their own, made only for the
  // strategies that read them. Serially both kinds (a later I2 <-> I3 switch costs
  // nothing); a distributed rank only the kind asked, as for ER and EE.
  const bool second = measure == infofusion::Measure::SpecificInformation2;
  const bool third = measure == infofusion::Measure::SpecificInformation3;
  const int specificRunsBefore = cache.SpecificInformationRuns;
  if (second || third)
  {
    std::string error;
    bool ok = cache.EnsureSpecificInformationMaps(
      [this](double p) { this->UpdateProgress(p); }, error, second || !distributed,
      third || !distributed);
    ok = dist->Agree(ok) && ok;
    if (!ok)
    {
      vtkErrorMacro(<< (error.empty() ? std::string("Another MPI rank failed (see its error).")
                                      : error));
      return 0;
    }
  }

  vtkFloatArray* rawA = nullptr;
  vtkFloatArray* rawB = nullptr;
  const char* measureName = "CE";
  switch (measure)
  {
    case infofusion::Measure::ConditionalEntropy:
      rawA = cache.ConditionalEntropyA;
      rawB = cache.ConditionalEntropyB;
      measureName = "CE";
      break;
    case infofusion::Measure::MutualInformation:
      rawA = cache.MutualInformationA;
      rawB = cache.MutualInformationB;
      measureName = "MI";
      break;
    case infofusion::Measure::EntropyRate:
      rawA = cache.EntropyRateA;
      rawB = cache.EntropyRateB;
      measureName = "ER";
      break;
    case infofusion::Measure::ErasureEntropy:
      rawA = cache.ErasureEntropyA;
      rawB = cache.ErasureEntropyB;
      measureName = "EE";
      break;
    case infofusion::Measure::SpecificInformation2:
      rawA = cache.SpecificInformation2A;
      rawB = cache.SpecificInformation2B;
      measureName = "I2";
      break;
    case infofusion::Measure::SpecificInformation3:
      rawA = cache.SpecificInformation3A;
      rawB = cache.SpecificInformation3B;
      measureName = "I3";
      break;
  }

  // A distributed rank's models cover its piece and ghosts; the decision is made on its
  // output piece, with the normalization's statistics taken over all ranks' owned voxels.
  const bool cropped = this->OutputIsCropped();
  int64_t outputBox[6];
  this->OutputBox(outputBox);
  infofusion::QuantizedModel croppedA, croppedB;
  if (cropped)
  {
    croppedA = vtkFusionMeasureCache::CropModel(cache.ModelA, cache.Shape, outputBox);
    croppedB = vtkFusionMeasureCache::CropModel(cache.ModelB, cache.Shape, outputBox);
  }
  const infofusion::QuantizedModel& modelA = cropped ? croppedA : cache.ModelA;
  const infofusion::QuantizedModel& modelB = cropped ? croppedB : cache.ModelB;
  vtkFloatArray* outRawA = rawA; // the cache keeps the maps on the output piece
  vtkFloatArray* outRawB = rawB;
  vtkSmartPointer<vtkDataArray> outA = this->ToOutput(inputs.ArrayA);
  vtkSmartPointer<vtkDataArray> outB = this->ToOutput(inputs.ArrayBOnGridA);
  const vtkIdType n = static_cast<vtkIdType>(modelA.bins.size());
  const std::string nameA = std::string(measureName) + "_A_Normalized";
  const std::string nameB = std::string(measureName) + "_B_Normalized";
  // A normalized map that is not normalized again keeps its ranges (Reuse's Modified()
  // drops them from its information).
  const vtkFusionOutput::SavedRanges normalizedRanges[2] = {
    vtkFusionOutput::SaveRanges(this->NormalizedA), vtkFusionOutput::SaveRanges(this->NormalizedB)
  };
  bool renormalized[2] = { false, false };
  float* normalizedA = Reuse(this->NormalizedA, nameA.c_str(), 1, n)->GetPointer(0);
  float* normalizedB = Reuse(this->NormalizedB, nameB.c_str(), 1, n)->GetPointer(0);
  float* fused = Reuse(this->Fused, "Fused", 1, n)->GetPointer(0);
  uint8_t* source = Reuse(this->Source, "Source", 1, n)->GetPointer(0);
  uint8_t* redGreen = Reuse(this->FusedRedGreen, "FusedRedGreen", 3, n)->GetPointer(0);
  double thresholdUsed = this->Threshold;
  try
  {
    vtkFloatArray* raws[2] = { outRawA, outRawB };
    float* normalizedOut[2] = { normalizedA, normalizedB };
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
      uint64_t flags[4] = { (rawChanged || targets[m] != this->NormalizedInto[m] ||
                              collapse[m][0] != this->NormalizedCollapse[m][0] ||
                              collapse[m][1] != this->NormalizedCollapse[m][1] ||
                              raws[m] != this->NormalizedFrom[m] ||
                              raws[m]->GetMTime() != this->NormalizedTime[m])
          ? 1u
          : 0u,
        rawChanged ? 1u : 0u, of.valid ? 0u : 1u, of.valid && of.keyHistogram.empty() ? 1u : 0u };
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
      }
      else
      {
        // The statistics over the voxels this rank owns (a copy), applied to its piece.
        vtkSmartPointer<vtkDataArray> owned = this->ToOwned(raws[m]);
        const auto summary =
          infofusion::summarizeMap(static_cast<const float*>(owned->GetVoidPointer(0)),
            owned->GetNumberOfTuples(), collapse[m][0], collapse[m][1], dist, &of);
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
      renormalized[m] = true;
    }
    this->UpdateProgress(0.9);
    infofusion::FusionParameters parameters;
    parameters.strategy = strategy;
    parameters.reference = this->ReferenceModel == 1 ? infofusion::Model::B : infofusion::Model::A;
    parameters.threshold = this->AutomaticThreshold
      ? this->GlobalMeasureOf(static_cast<int>(measure), parameters.reference == infofusion::Model::A)
      : this->Threshold;
    thresholdUsed = parameters.threshold;
    const bool normalized = infofusion::isNormalized(strategy);
    if (strategy == infofusion::FusionStrategy::AUTO)
    {
      // The rule depends only on the (global) joint histogram: refitted when it changes.
      if (!this->AutoRule || this->AutoRuleOf != cache.ChannelRuns)
      {
        this->AutoRule.reset(new infofusion::AutoFusionRule(infofusion::fitAutoRule(cache.Joint)));
        this->AutoRuleOf = cache.ChannelRuns;
      }
      infofusion::decideAutoSource(*this->AutoRule, modelA, modelB, source);
    }
    else
    {
      infofusion::decideSource(parameters, normalized ? normalizedA : outRawA->GetPointer(0),
        normalized ? normalizedB : outRawB->GetPointer(0), modelA, modelB, source);
    }
    vtkDataArray* a = outA;
    vtkDataArray* b = outB;
    bool typed = false;
    switch (a->GetDataType())
    {
      vtkTemplateMacro(typed = ComposeWithB(static_cast<const VTK_TT*>(a->GetVoidPointer(0)), b,
                         modelA, modelB, source, n, fused, redGreen));
    }
    if (!typed)
    {
      vtkErrorMacro(<< "The inputs' array types are not numeric.");
      return 0;
    }
    if (cache.ForegroundIsAutomatic)
    {
      const std::vector<uint8_t>& mask = cache.ForegroundMask();
      std::vector<uint8_t> croppedMask;
      if (cropped)
      {
        croppedMask.resize(static_cast<size_t>(n));
        uint8_t* dst = croppedMask.data();
        for (int64_t z = outputBox[4]; z < outputBox[5]; ++z)
        {
          for (int64_t y = outputBox[2]; y < outputBox[3]; ++y)
          {
            const uint8_t* row = mask.data() + cache.Shape.index(outputBox[0], y, z);
            dst = std::copy(row, row + (outputBox[1] - outputBox[0]), dst);
          }
        }
      }
      const uint8_t* foreground = cropped ? croppedMask.data() : mask.data();
      switch (a->GetDataType())
      {
        vtkTemplateMacro(FillBackgroundTyped(static_cast<const VTK_TT*>(a->GetVoidPointer(0)),
          foreground, modelA, n, fused, redGreen));
      }
    }
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "Fusion failed: " << e.what());
    return 0;
  }

  this->WriteModels(output, inputs, !higherOrder, higherOrder);
  vtkPointData* pd = output->GetPointData();
  pd->AddArray(this->Fused);
  pd->SetActiveScalars("Fused");
  pd->AddArray(this->Source);
  pd->AddArray(this->FusedRedGreen);
  pd->AddArray(outRawA);
  pd->AddArray(outRawB);
  pd->AddArray(this->NormalizedA);
  pd->AddArray(this->NormalizedB);
  // Every output array carries its ranges, so that ParaView's data information costs no
  // pass: the arrays written here are measured; the measure maps and the inputs keep theirs
  // while unchanged (CacheMissingRanges).
  vtkFusionOutput::CacheRanges(this->Fused);
  vtkFusionOutput::CacheRanges(this->Source);
  vtkFusionOutput::CacheRanges(this->FusedRedGreen);
  vtkFloatArray* normalizedMaps[2] = { this->NormalizedA, this->NormalizedB };
  for (int m = 0; m < 2; ++m)
  {
    if (renormalized[m] || !vtkFusionOutput::RestoreRanges(normalizedMaps[m], normalizedRanges[m]))
    {
      vtkFusionOutput::CacheRanges(normalizedMaps[m]);
    }
  }
  vtkFusionOutput::CacheMissingRanges(pd);

  vtkFieldData* fd = output->GetFieldData();
  if (cache.SpecificInformationRuns != specificRunsBefore)
  {
    // WriteModels counts the other stages; the I2/I3 maps were computed here.
    vtkFusionOutput::SetFieldValue(fd, "MeasureCacheHit", 0);
  }
  vtkFusionOutput::SetFieldString(fd, "Strategy", this->GetStrategyName());
  if (strategy == infofusion::FusionStrategy::AUTO && this->AutoRule)
  {
    vtkFusionOutput::SetFieldString(fd, "AutoRule", this->AutoRule->describe().c_str());
  }
  if (infofusion::isAsymmetric(strategy) && this->AutomaticThreshold && this->ThresholdWasSet)
  {
    vtkWarningMacro(<< "Threshold = " << this->Threshold
                    << " is not used: AutomaticThreshold is on, so T is the reference model's "
                       "global measure ("
                    << thresholdUsed << " bits). Turn AutomaticThreshold off to use Threshold.");
  }
  if (infofusion::isAsymmetric(strategy))
  {
    vtkFusionOutput::SetFieldValue(fd, "ThresholdUsed", thresholdUsed);
    vtkFusionOutput::SetFieldString(fd, "ReferenceModel", this->ReferenceModel == 1 ? "B" : "A");
  }
  this->UpdateProgress(1.0);
  return 1;
}

void vtkInformationFusion::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Strategy: " << this->GetStrategyName() << "\n";
  os << indent << "ReferenceModel: " << (this->ReferenceModel == 1 ? "B" : "A") << "\n";
  os << indent << "Threshold: " << this->Threshold << "\n";
  os << indent << "AutomaticThreshold: " << this->AutomaticThreshold << "\n";
  os << indent << "CollapseMinA: " << this->CollapseMinA << " CollapseMaxA: " << this->CollapseMaxA
     << "\n";
  os << indent << "CollapseMinB: " << this->CollapseMinB << " CollapseMaxB: " << this->CollapseMaxB
     << "\n";
}
