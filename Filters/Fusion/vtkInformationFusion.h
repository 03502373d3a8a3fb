// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkInformationFusion
 * @brief   voxel-by-voxel fusion of two co-registered volumes by an information measure
 *
 * Input port 0 is model A, port 1 model B (B is resampled onto A's grid when the
 * grids differ). At each voxel one of the strategies of SPEC sections 6 and 11 picks
 * the model that shows. Output point arrays on A's grid:
 * - Fused (float): the chosen model's intensity normalized to [0,1] over its range;
 * - Source (uint8): 0 where A was chosen, 1 where B was;
 * - FusedRedGreen (3 x uint8): A in a red scale, B in a green scale;
 * - A and B under their own names;
 * - the measure maps the strategy used (OutputMeasureMaps 'Used', the default): the raw
 *   maps for a raw strategy (e.g. CE_A, CE_B for MCE), the normalized, collapsed ones for
 *   a normalized strategy (CE_A_Normalized, CE_B_Normalized for NMCE), none for AUTO;
 *   with 'All' both, for every strategy (AUTO: the MI maps); with 'None' no map.
 *   MI2/NMI2 use I2_A, I2_B and MI3/NMI3 I3_A, I3_B (the specific informations).
 *
 * The quantized models and the measure maps are cached: changing only Strategy,
 * ReferenceModel, Threshold or a collapse re-runs the decision, not the measures.
 */
#ifndef vtkInformationFusion_h
#define vtkInformationFusion_h

#include "InfoFusionFusionModule.h"
#include "vtkSmartPointer.h"
#include "vtkTwoModelAlgorithm.h"

#include <memory> // for std::unique_ptr

class vtkFieldData;
class vtkFloatArray;
class vtkImageData;
namespace infofusion
{
struct AutoFusionRule;
struct ComposedRanges;
}
class vtkUnsignedCharArray;

class INFOFUSIONFUSION_EXPORT vtkInformationFusion : public vtkTwoModelAlgorithm
{
public:
  static vtkInformationFusion* New();
  vtkTypeMacro(vtkInformationFusion, vtkTwoModelAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// The strategies, in the order of SPEC section 6, then those of SPEC section 11.
  // clang-format off: one line per family of SPEC 6 and 11
  enum Strategies
  {
    MCE, NMCE, MMI, NMMI, MER, NMER, MEE, NMEE,
    CEMTT, CELTT, MIMTT, MILTT, ERMTT, ERLTT, EEMTT, EELTT,
    MI2, NMI2, MI3, NMI3,
    AUTO
  };
  // clang-format on

  ///@{
  /// The fusion strategy (default AUTO, SPEC 11: no parameter). Out-of-range values are
  /// refused at execution.
  vtkSetMacro(Strategy, int);
  vtkGetMacro(Strategy, int);
  /// By name ("MCE" ... "EELTT", "MI2" ... "NMI3", "AUTO"); an unknown name is an error
  /// and leaves it unchanged.
  void SetStrategyName(const char* name);
  const char* GetStrategyName() const;
  ///@}

  /// Which measure maps the output carries (the decision itself is the same).
  enum MeasureMapOutputs
  {
    MeasureMapsNone = 0, ///< Fused, Source, FusedRedGreen and both models only
    MeasureMapsUsed = 1, ///< and the maps the decision read (AUTO reads none)
    MeasureMapsAll = 2   ///< and the raw and normalized maps of the strategy's measure
  };
  ///@{
  /// Default MeasureMapsUsed. Each float map costs 4 bytes a voxel; the maps a strategy
  /// does not read are not even computed unless asked (with 'All', AUTO computes the four
  /// channel maps and normalizes two).
  vtkSetClampMacro(OutputMeasureMaps, int, MeasureMapsNone, MeasureMapsAll);
  vtkGetMacro(OutputMeasureMaps, int);
  ///@}

  ///@{
  /// Off (default) or on: the output also carries the segmentation behind the fusion, for
  /// the user's next step (SPEC 11): `Foreground` (unsigned char, 1 for the voxels the
  /// statistics counted, 0 for the background; every voxel 1 with Foreground 'All') and,
  /// under AUTO, `Class` (unsigned char, c + 1 for the voxels of AUTO's class c in the
  /// order of field data AutoRule, 0 for the background and voxels valid in one model
  /// only). One byte a voxel each.
  vtkSetMacro(OutputSegmentation, vtkTypeBool);
  vtkGetMacro(OutputSegmentation, vtkTypeBool);
  vtkBooleanMacro(OutputSegmentation, vtkTypeBool);
  ///@}

  ///@{
  /// The reference model R of the asymmetric strategies: 0 = A (default), 1 = B.
  vtkSetMacro(ReferenceModel, int);
  vtkGetMacro(ReferenceModel, int);
  ///@}

  ///@{
  /// Threshold T in bits on the raw measure, for the asymmetric strategies. Used when
  /// AutomaticThreshold is off.
  /// Setting it while AutomaticThreshold is on is reported by a warning at execution (the
  /// GUI greys the field out).
  void SetThreshold(double threshold);
  vtkGetMacro(Threshold, double);
  ///@}

  ///@{
  /// When on (default), T is the reference model's global value of the measure, i.e.
  /// its average: H(O|R) for CE (the mean of CE_R over the voxels), I(A;B) for MI (the
  /// mean of MI_R), H(X3|X1,X2) of R for ER and H^- of R for EE. The asymmetric
  /// strategies then read "R where its measure is above (below) its average".
  vtkSetMacro(AutomaticThreshold, vtkTypeBool);
  vtkGetMacro(AutomaticThreshold, vtkTypeBool);
  vtkBooleanMacro(AutomaticThreshold, vtkTypeBool);
  ///@}

  ///@{
  /// Percent of voxels collapsed to 0 (Min) and to 1 (Max) in each model's
  /// normalized map (SPEC section 5), 0 to 100.
  vtkSetMacro(CollapseMinA, double);
  vtkGetMacro(CollapseMinA, double);
  vtkSetMacro(CollapseMaxA, double);
  vtkGetMacro(CollapseMaxA, double);
  vtkSetMacro(CollapseMinB, double);
  vtkGetMacro(CollapseMinB, double);
  vtkSetMacro(CollapseMaxB, double);
  vtkGetMacro(CollapseMaxB, double);
  ///@}

protected:
  vtkInformationFusion();
  ~vtkInformationFusion() override;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  /// CE, MI, I2 and I3 strategies read no neighbour; ER and EE read 2 voxels around.
  int GhostRadius() const override;

  // AUTO needs no parameter and shows both models on real pairs (README).
  int Strategy = AUTO;
  int ReferenceModel = 0;
  double Threshold = 1.0;
  vtkTypeBool AutomaticThreshold = true;
  double CollapseMinA = 0.0;
  double CollapseMaxA = 0.0;
  double CollapseMinB = 0.0;
  double CollapseMaxB = 0.0;
  int OutputMeasureMaps = MeasureMapsUsed;
  vtkTypeBool OutputSegmentation = false;

private:
  vtkInformationFusion(const vtkInformationFusion&) = delete;
  void operator=(const vtkInformationFusion&) = delete;

  bool CheckParameters();

  /// RequestData's stages, in order (one execution's state is an Execution):
  /// the measures (from the cache, or computed) and the strategy's raw maps;
  struct Execution;
  /// which maps are computed and output (OutputMeasureMaps and the strategy);
  void ChooseMeasureMaps(Execution& run);
  bool PrepareMeasures(vtkInformationVector** inputVector,
    vtkInformationVector* outputVector,
    Execution& run);
  /// the models and input arrays on the output piece;
  void PrepareOutputModels(Execution& run);
  /// the normalized maps that are stale (collective under MPI); throws on failure;
  void NormalizeMaps(Execution& run, float* normalizedOut[2]);
  /// Source, by AUTO's rule (fitted when the joint histogram changed) or the strategy's;
  void DecideSource(Execution& run, float* const normalized[2], unsigned char* source);
  /// Fused and FusedRedGreen, the background (SPEC 11) included; false for non-numeric input;
  bool ComposeOutput(Execution& run,
    const unsigned char* source,
    float* fused,
    unsigned char* redGreen);
  /// Foreground and Class (OutputSegmentation);
  void WriteSegmentation(vtkImageData* output, const Execution& run);
  /// the output's point arrays and their cached ranges;
  void AssembleOutput(vtkImageData* output, const Execution& run);
  /// Fused's, Source's and FusedRedGreen's ranges into their information, as the
  /// composition found them (measured where it could not tell);
  void CacheComposedRanges(const infofusion::ComposedRanges& composed);
  /// the field data (Strategy, AutoRule, ThresholdUsed, ...) and the unused-Threshold warning.
  void WriteFieldData(vtkFieldData* fieldData, const Execution& run);

  /// The reference model's global value of a measure (the automatic threshold);
  /// `measure` is an infofusion::Measure (kept out of this wrapped header).
  double GlobalMeasureOf(int measure, bool referenceIsA) const;

  // Output arrays kept across executions: refilling touched memory is far cheaper
  // than faulting in fresh pages.
  vtkSmartPointer<vtkFloatArray> Fused;
  vtkSmartPointer<vtkUnsignedCharArray> Source;
  vtkSmartPointer<vtkUnsignedCharArray> FusedRedGreen;
  vtkSmartPointer<vtkUnsignedCharArray> ForegroundLabel;
  vtkSmartPointer<vtkUnsignedCharArray> ClassLabel;
  vtkSmartPointer<vtkFloatArray> NormalizedA;
  vtkSmartPointer<vtkFloatArray> NormalizedB;
  // What NormalizedA/B were made from (raw map, its time, the collapse values): a change
  // of Strategy or Threshold alone normalizes nothing again, a change of one model's
  // collapse only that model.
  const void* NormalizedFrom[2] = { nullptr, nullptr };
  const void* NormalizedInto[2] = { nullptr, nullptr };
  vtkMTimeType NormalizedTime[2] = { 0, 0 };
  double NormalizedCollapse[2][2] = { { -1, -1 }, { -1, -1 } };
  // Each raw map's statistics (range, first radix level), kept while the raw map is
  // unchanged: a collapse change then skips two full passes. Opaque here, being a core type.
  struct RawMapStatistics;
  std::unique_ptr<RawMapStatistics> Statistics;
  // AUTO's rule, fitted to the joint histogram of channel run AutoRuleOf.
  std::unique_ptr<infofusion::AutoFusionRule> AutoRule;
  int AutoRuleOf = -1;
  bool ThresholdWasSet = false;
};

#endif
