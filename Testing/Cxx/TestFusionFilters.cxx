// SPDX-License-Identifier: BSD-3-Clause
// The VTK filters from C++: the measure cache, and refusals of bad parameters.
#include "vtkInformationFusion.h"
#include "vtkInformationMeasures.h"
#include "vtkIntensityQuantization.h"

#include "TwoModelInputs.h"

#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkOutputWindow.h"
#include "vtkPointData.h"
#include "vtkStringOutputWindow.h"
#include "vtkTrivialProducer.h"
#include "vtkVariant.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>
#include <string>

namespace
{
using two_model_inputs::ConnectedTo;
using two_model_inputs::SmoothPair;
using two_model_inputs::SmoothVolume;

/// Captures vtkErrorMacro text for the lifetime of the object.
struct Messages
{
  vtkNew<vtkStringOutputWindow> window;
  vtkOutputWindow* previous;
  Messages()
    : previous(vtkOutputWindow::GetInstance())
  {
    previous->Register(nullptr);
    vtkOutputWindow::SetInstance(window);
  }
  ~Messages()
  {
    vtkOutputWindow::SetInstance(previous);
    previous->UnRegister(nullptr);
  }
  std::string text() { return window->GetOutput(); }
};

/// The named point arrays of both outputs hold the same bytes.
void ExpectSameArrays(vtkImageData* mine,
  vtkImageData* theirs,
  const std::vector<std::string>& names)
{
  for (const std::string& name : names)
  {
    vtkDataArray* x = mine->GetPointData()->GetArray(name.c_str());
    vtkDataArray* y = theirs->GetPointData()->GetArray(name.c_str());
    ASSERT_TRUE(x && y) << name;
    ASSERT_EQ(x->GetNumberOfValues(), y->GetNumberOfValues()) << name;
    const size_t bytes = static_cast<size_t>(x->GetNumberOfValues()) * x->GetDataTypeSize();
    EXPECT_EQ(0, std::memcmp(x->GetVoidPointer(0), y->GetVoidPointer(0), bytes)) << name;
  }
}
} // namespace

TEST(FusionFilter, CacheIsUsedAndInvalidated)
{
  SmoothPair inputs(16);
  auto fusion = ConnectedTo<vtkInformationFusion>(inputs);
  fusion->SetStrategyName("NMCE");
  fusion->Update();
  EXPECT_EQ(fusion->GetQuantizationRuns(), 1);
  EXPECT_EQ(fusion->GetChannelMeasureRuns(), 1);

  // Decision-only changes: nothing expensive re-runs.
  fusion->SetStrategyName("MMI");
  fusion->Update();
  fusion->SetCollapseMinA(10);
  fusion->SetThreshold(0.5);
  fusion->SetReferenceModel(1);
  fusion->SetStrategyName("CELTT");
  fusion->Update();
  EXPECT_EQ(fusion->GetQuantizationRuns(), 1);
  EXPECT_EQ(fusion->GetChannelMeasureRuns(), 1);
  EXPECT_EQ(fusion->GetHigherOrderRuns(), 0);

  // A higher-order strategy computes ER/EE once; the next one reuses them.
  fusion->SetStrategyName("NMER");
  fusion->Update();
  fusion->SetStrategyName("EEMTT");
  fusion->Update();
  EXPECT_EQ(fusion->GetHigherOrderRuns(), 1);

  // Bins and inputs invalidate.
  fusion->SetBins(64);
  fusion->Update();
  EXPECT_EQ(fusion->GetQuantizationRuns(), 2);
  EXPECT_EQ(fusion->GetHigherOrderRuns(), 2);
  inputs.b->SetOutput(SmoothVolume(16, 2.0, "b"));
  fusion->Update();
  EXPECT_EQ(fusion->GetQuantizationRuns(), 3);
  EXPECT_EQ(fusion->GetHigherOrderRuns(), 3);
}

TEST(FusionFilter, RefusesUnknownStrategyNameAndKeepsTheOldOne)
{
  vtkNew<vtkInformationFusion> fusion;
  fusion->SetStrategyName("NMER");
  Messages messages;
  fusion->SetStrategyName("MAXENT");
  EXPECT_STREQ(fusion->GetStrategyName(), "NMER");
  EXPECT_NE(messages.text().find("MAXENT"), std::string::npos) << messages.text();
}

TEST(FusionFilter, RefusesBadParametersAtExecution)
{
  SmoothPair inputs(8);
  struct Case
  {
    const char* expected;
    void (*apply)(vtkInformationFusion*);
  };
  const Case cases[] = {
    { "from 2 to 4096", [](vtkInformationFusion* f) { f->SetBins(4097); } },
    { "from 2 to 4096", [](vtkInformationFusion* f) { f->SetBins(1); } },
    { "Strategy 21", [](vtkInformationFusion* f) { f->SetStrategy(21); } },
    { "Strategy -1", [](vtkInformationFusion* f) { f->SetStrategy(-1); } },
    { "ReferenceModel", [](vtkInformationFusion* f) { f->SetReferenceModel(2); } },
    { "CollapseMaxB", [](vtkInformationFusion* f) { f->SetCollapseMaxB(101); } },
    { "CollapseMinA", [](vtkInformationFusion* f) { f->SetCollapseMinA(-1); } },
    { "CollapseMinB + CollapseMaxB = 120 percent", [](vtkInformationFusion* f) {
       f->SetCollapseMinB(60);
       f->SetCollapseMaxB(60);
     } },
    { "Threshold", [](vtkInformationFusion* f) { f->SetThreshold(std::nan("")); } },
  };
  for (const Case& c : cases)
  {
    auto fusion = ConnectedTo<vtkInformationFusion>(inputs);
    c.apply(fusion);
    Messages messages;
    fusion->Update();
    EXPECT_NE(messages.text().find(c.expected), std::string::npos) << messages.text();
    EXPECT_EQ(fusion->GetOutput()->GetNumberOfPoints(), 0) << c.expected;
  }
}

TEST(FusionFilter, AutoWarnsWhenOneModelTakesNearlyEverything)
{
  // B is A itself: no class stands apart in either model, every tie goes to A.
  auto a = two_model_inputs::SmoothVolume(12, 0.0, "a");
  auto b = two_model_inputs::SmoothVolume(12, 0.0, "b");
  two_model_inputs::InputPair same(a, b);
  auto fusion = ConnectedTo<vtkInformationFusion>(same);
  Messages messages;
  fusion->Update();
  EXPECT_NE(messages.text().find("AUTO took 100% of the foreground from model A"), std::string::npos)
    << messages.text();
  EXPECT_NE(fusion->GetOutput()->GetFieldData()->GetAbstractArray("FusionWarning"), nullptr);
  // Two models that differ: no warning.
  SmoothPair inputs(12);
  auto fine = ConnectedTo<vtkInformationFusion>(inputs);
  Messages quiet;
  fine->Update();
  EXPECT_EQ(quiet.text().find("AUTO took"), std::string::npos) << quiet.text();
  EXPECT_EQ(fine->GetOutput()->GetFieldData()->GetAbstractArray("FusionWarning"), nullptr);
}

TEST(MeasuresFilter, NamedArrayMustExist)
{
  SmoothPair inputs(8);
  auto measures = ConnectedTo<vtkInformationMeasures>(inputs);
  measures->SetArrayNameB("nope");
  Messages messages;
  measures->Update();
  EXPECT_NE(messages.text().find("no point array named 'nope'"), std::string::npos)
    << messages.text();
}

TEST(FusionFilter, ReusedNormalizedMapsEqualAFreshFilter)
{
  // The filter keeps each normalized map until its raw map or collapse changes, and each
  // raw map's statistics until the raw map changes; every re-execution must give what a new
  // filter gives, including after model A's data changes under an unchanged collapse.
  SmoothPair inputs(20);
  vtkTrivialProducer* a = inputs.a;
  // Model A's two volumes: the pair's own, and one of another phase.
  vtkSmartPointer<vtkImageData> volumesA[2] = {
    vtkImageData::SafeDownCast(a->GetOutputDataObject(0)), SmoothVolume(20, 0.35, "a")
  };
  auto kept = ConnectedTo<vtkInformationFusion>(inputs);
  struct Step
  {
    const char* strategy;
    double collapseMinA, collapseMaxB, threshold;
    int volumeA;
  };
  const Step steps[] = { { "NMCE", 0, 0, 1, 0 },
    { "NMMI", 0, 0, 1, 0 },
    { "NMCE", 10, 0, 1, 0 },
    { "NMCE", 10, 5, 1, 0 },
    { "CEMTT", 10, 5, 0.4, 0 },
    { "NMCE", 0, 5, 0.4, 0 },
    { "NMCE", 10, 5, 0.4, 1 },
    { "NMCE", 12, 5, 0.4, 1 },
    { "NMER", 0, 5, 0.4, 1 },
    { "NMEE", 3, 5, 0.4, 1 },
    { "NMER", 3, 0, 0.4, 1 },
    { "NMER", 3, 0, 0.4, 0 },
    { "NMER", 7, 0, 0.4, 0 },
    { "NMI2", 3, 0, 0.4, 0 },
    { "NMI3", 3, 0, 0.4, 0 },
    { "NMI3", 5, 2, 0.4, 1 },
    { "NMI2", 5, 2, 0.4, 1 },
    { "NMCE", 5, 2, 0.4, 1 },
    { "NMI2", 5, 2, 0.4, 0 },
    { "NMI2", 0, 9, 0.4, 0 } };
  const char* arrays[] = { "Fused", "Source", "FusedRedGreen" };
  for (const Step& step : steps)
  {
    SCOPED_TRACE(std::string(step.strategy) + " min A " + std::to_string(step.collapseMinA) +
      " max B " + std::to_string(step.collapseMaxB) + " volume A " +
      std::to_string(step.volumeA));
    if (a->GetOutputDataObject(0) != volumesA[step.volumeA])
    {
      a->SetOutput(volumesA[step.volumeA]);
    }
    auto fresh = ConnectedTo<vtkInformationFusion>(inputs);
    for (vtkInformationFusion* f : { kept.GetPointer(), fresh.GetPointer() })
    {
      // Every map, so that each step's normalized maps are compared (CEMTT's too).
      f->SetOutputMeasureMaps(vtkInformationFusion::MeasureMapsAll);
      f->SetStrategyName(step.strategy);
      f->SetCollapseMinA(step.collapseMinA);
      f->SetCollapseMaxB(step.collapseMaxB);
      f->SetThreshold(step.threshold);
      f->SetAutomaticThreshold(0);
      f->Update();
    }
    const std::string code = std::string(step.strategy).substr(2, 2);
    const std::string measure = code == "ER" ? "ER"
      : code == "EE"                         ? "EE"
      : code == "MI"                         ? "MI"
      : code == "I2"                         ? "I2"
      : code == "I3"                         ? "I3"
                                             : "CE";
    const std::string normalizedA = measure + "_A_Normalized";
    const std::string normalizedB = measure + "_B_Normalized";
    std::vector<std::string> names(arrays, arrays + 3);
    names.push_back(normalizedA);
    names.push_back(normalizedB);
    ExpectSameArrays(kept->GetOutput(), fresh->GetOutput(), names);
  }
}

namespace
{
double FieldValue(vtkImageData* image, const char* name)
{
  vtkDataArray* array = image->GetFieldData()->GetArray(name);
  return array ? array->GetTuple1(0) : std::nan("");
}

double Mean(vtkDataArray* array)
{
  double sum = 0.0;
  for (vtkIdType i = 0; i < array->GetNumberOfValues(); ++i)
  {
    sum += array->GetComponent(i, 0);
  }
  return sum / static_cast<double>(array->GetNumberOfValues());
}
} // namespace

TEST(FusionFilter, SpecificInformationStrategies)
{
  SmoothPair inputs(16);
  auto fusion = ConnectedTo<vtkInformationFusion>(inputs);
  fusion->SetOutputMeasureMaps(vtkInformationFusion::MeasureMapsAll);
  fusion->SetStrategyName("MCE");
  fusion->Update();
  vtkImageData* out = fusion->GetOutput();
  // The I2/I3 maps are made only for the strategies that read them.
  EXPECT_EQ(out->GetPointData()->GetArray("I2_A"), nullptr);
  EXPECT_EQ(out->GetPointData()->GetArray("I3_A"), nullptr);

  struct Step
  {
    const char* strategy;
    const char* measure;
    int hit; // MeasureCacheHit: the first I2/I3 strategy computes both kinds of map
  };
  const Step steps[] = { { "MI2", "I2", 0 },
    { "MI3", "I3", 1 },
    { "NMI2", "I2", 1 },
    { "NMI3", "I3", 1 },
    { "MCE", "CE", 1 } };
  for (const Step& step : steps)
  {
    SCOPED_TRACE(step.strategy);
    fusion->SetStrategyName(step.strategy);
    fusion->SetCollapseMinA(std::string(step.strategy) == "NMI3" ? 10 : 0);
    fusion->Update();
    out = fusion->GetOutput();
    vtkPointData* pd = out->GetPointData();
    EXPECT_EQ(FieldValue(out, "MeasureCacheHit"), step.hit);
    EXPECT_EQ(fusion->GetQuantizationRuns(), 1);
    EXPECT_EQ(fusion->GetChannelMeasureRuns(), 1);
    const std::string m = step.measure;
    vtkDataArray* rawA = pd->GetArray((m + "_A").c_str());
    vtkDataArray* rawB = pd->GetArray((m + "_B").c_str());
    vtkDataArray* normA = pd->GetArray((m + "_A_Normalized").c_str());
    vtkDataArray* normB = pd->GetArray((m + "_B_Normalized").c_str());
    vtkDataArray* source = pd->GetArray("Source");
    ASSERT_TRUE(rawA && rawB && normA && normB && source);
    if (m == "CE")
    {
      continue;
    }
    // Each specific information averages to I(A;B) (every voxel is valid in both).
    EXPECT_NEAR(Mean(rawA), FieldValue(out, "MI_AB"), 1e-5);
    EXPECT_NEAR(Mean(rawB), FieldValue(out, "MI_AB"), 1e-5);
    // A where I_A >= I_B, on the raw maps or the normalized ones.
    const bool normalized = step.strategy[0] == 'N';
    vtkDataArray* ma = normalized ? normA : rawA;
    vtkDataArray* mb = normalized ? normB : rawB;
    int wrong = 0, fromB = 0;
    for (vtkIdType v = 0; v < source->GetNumberOfValues(); ++v)
    {
      const int expected = ma->GetComponent(v, 0) >= mb->GetComponent(v, 0) ? 0 : 1;
      wrong += static_cast<int>(source->GetComponent(v, 0)) != expected;
      fromB += expected;
    }
    EXPECT_EQ(wrong, 0);
    EXPECT_GT(fromB, 0);
    EXPECT_LT(fromB, source->GetNumberOfValues());
    EXPECT_EQ(out->GetFieldData()->GetAbstractArray("ThresholdUsed"), nullptr);
  }

  // A new input makes the maps stale: the next I2 strategy recomputes them.
  inputs.b->SetOutput(SmoothVolume(16, 2.0, "b"));
  fusion->SetStrategyName("MI2");
  fusion->Update();
  EXPECT_EQ(FieldValue(fusion->GetOutput(), "MeasureCacheHit"), 0);
  EXPECT_NEAR(Mean(fusion->GetOutput()->GetPointData()->GetArray("I2_A")),
    FieldValue(fusion->GetOutput(), "MI_AB"),
    1e-5);
  auto fresh = ConnectedTo<vtkInformationFusion>(inputs);
  fresh->SetOutputMeasureMaps(vtkInformationFusion::MeasureMapsAll);
  fresh->SetStrategyName("MI2");
  fresh->Update();
  ExpectSameArrays(fusion->GetOutput(),
    fresh->GetOutput(),
    { "I2_A", "I2_B", "I2_A_Normalized", "Source", "Fused" });
}

TEST(MeasuresFilter, OutputsTheSpecificInformations)
{
  SmoothPair inputs(12);
  auto measures = ConnectedTo<vtkInformationMeasures>(inputs);
  measures->Update();
  vtkImageData* out = measures->GetOutput();
  EXPECT_EQ(FieldValue(out, "MeasureCacheHit"), 0);
  for (const char* name : { "CE_A", "MI_A", "I2_A", "I2_B", "I3_A", "I3_B" })
  {
    vtkDataArray* map = out->GetPointData()->GetArray(name);
    ASSERT_NE(map, nullptr) << name;
    EXPECT_EQ(map->GetNumberOfValues(), 12 * 12 * 12) << name;
    if (name[0] == 'I' || name[0] == 'M')
    {
      EXPECT_NEAR(Mean(map), FieldValue(out, "MI_AB"), 1e-5) << name;
    }
  }
  measures->Modified();
  measures->Update();
  EXPECT_EQ(FieldValue(measures->GetOutput(), "MeasureCacheHit"), 1);
  measures->SetHigherOrder(1);
  measures->Update();
  EXPECT_NE(measures->GetOutput()->GetPointData()->GetArray("I3_B"), nullptr);
  EXPECT_NE(measures->GetOutput()->GetPointData()->GetArray("ER_A"), nullptr);
}

namespace
{
/// The output's point array names, sorted.
std::vector<std::string> ArrayNames(vtkImageData* image)
{
  std::vector<std::string> names;
  for (int i = 0; i < image->GetPointData()->GetNumberOfArrays(); ++i)
  {
    names.emplace_back(image->GetPointData()->GetArrayName(i));
  }
  std::sort(names.begin(), names.end());
  return names;
}

/// A deep copy of an output, to compare with a later execution's.
vtkSmartPointer<vtkImageData> Kept(vtkImageData* image)
{
  auto copy = vtkSmartPointer<vtkImageData>::New();
  copy->DeepCopy(image);
  return copy;
}
} // namespace

TEST(FusionFilter, OutputMeasureMapsChoosesTheMapsNotTheFusion)
{
  SmoothPair inputs(16);
  const std::vector<std::string> always = { "Fused", "FusedRedGreen", "Source", "a", "b" };
  auto fusion = ConnectedTo<vtkInformationFusion>(inputs);
  ASSERT_EQ(fusion->GetOutputMeasureMaps(), vtkInformationFusion::MeasureMapsUsed);
  fusion->Update(); // AUTO reads no voxel map: none is output (nor made)
  EXPECT_EQ(ArrayNames(fusion->GetOutput()), always);
  auto autoUsed = Kept(fusion->GetOutput());

  // The option adds the maps back: MI's raw and normalized pairs, from the same joint
  // histogram (not counted again), and the same fusion.
  fusion->SetOutputMeasureMaps(vtkInformationFusion::MeasureMapsAll);
  fusion->Update();
  std::vector<std::string> withMaps = always;
  withMaps.insert(withMaps.end(), { "MI_A", "MI_A_Normalized", "MI_B", "MI_B_Normalized" });
  std::sort(withMaps.begin(), withMaps.end());
  EXPECT_EQ(ArrayNames(fusion->GetOutput()), withMaps);
  EXPECT_EQ(FieldValue(fusion->GetOutput(), "MeasureCacheHit"), 0); // the maps were made
  EXPECT_EQ(fusion->GetChannelMeasureRuns(), 1);
  ExpectSameArrays(fusion->GetOutput(), autoUsed, { "Fused", "Source", "FusedRedGreen" });
  // ... equal to the maps a filter that always had them gives.
  auto mmi = ConnectedTo<vtkInformationFusion>(inputs);
  mmi->SetStrategyName("MMI");
  mmi->Update();
  ExpectSameArrays(fusion->GetOutput(), mmi->GetOutput(), { "MI_A", "MI_B" });

  // A raw strategy outputs its raw pair, a normalized one its normalized pair; None
  // neither, with the same Source.
  struct Case
  {
    const char* strategy;
    int option;
    std::vector<std::string> maps;
  };
  const Case cases[] = { { "MCE", vtkInformationFusion::MeasureMapsUsed, { "CE_A", "CE_B" } },
    { "NMCE", vtkInformationFusion::MeasureMapsUsed, { "CE_A_Normalized", "CE_B_Normalized" } },
    { "NMCE", vtkInformationFusion::MeasureMapsNone, {} },
    { "MCE", vtkInformationFusion::MeasureMapsNone, {} },
    { "NMER", vtkInformationFusion::MeasureMapsUsed, { "ER_A_Normalized", "ER_B_Normalized" } },
    { "MCE", vtkInformationFusion::MeasureMapsAll,
      { "CE_A", "CE_A_Normalized", "CE_B", "CE_B_Normalized" } } };
  for (const Case& c : cases)
  {
    SCOPED_TRACE(std::string(c.strategy) + " option " + std::to_string(c.option));
    fusion->SetStrategyName(c.strategy);
    fusion->SetOutputMeasureMaps(c.option);
    fusion->Update();
    std::vector<std::string> want = always;
    want.insert(want.end(), c.maps.begin(), c.maps.end());
    std::sort(want.begin(), want.end());
    EXPECT_EQ(ArrayNames(fusion->GetOutput()), want);
    auto fresh = ConnectedTo<vtkInformationFusion>(inputs);
    fresh->SetStrategyName(c.strategy);
    fresh->SetOutputMeasureMaps(vtkInformationFusion::MeasureMapsAll);
    fresh->Update();
    ExpectSameArrays(fusion->GetOutput(), fresh->GetOutput(), want);
  }
  EXPECT_EQ(fusion->GetQuantizationRuns(), 1);
  EXPECT_EQ(fusion->GetChannelMeasureRuns(), 1);
}

// Issue 13: the filters choose their arrays by VTK's idiom, the input-array information.
// The string properties (ArrayA / ArrayB, Array) and SetInputArrayToProcess set the same
// thing, and a bad choice either way is refused with a clear message.
namespace
{
using two_model_inputs::InputPair;

/// `image` with a second point array `name` (not the active scalars): another phase of
/// the smooth volume, or three components.
vtkSmartPointer<vtkImageData> WithArray(vtkSmartPointer<vtkImageData> image,
  double phase,
  const char* name,
  int components = 1)
{
  const int n = image->GetDimensions()[0];
  vtkSmartPointer<vtkImageData> other = SmoothVolume(n, phase, name);
  vtkDataArray* values = other->GetPointData()->GetScalars();
  if (components == 1)
  {
    image->GetPointData()->AddArray(values);
    return image;
  }
  vtkNew<vtkFloatArray> vectors;
  vectors->SetName(name);
  vectors->SetNumberOfComponents(components);
  vectors->SetNumberOfTuples(values->GetNumberOfTuples());
  for (vtkIdType i = 0; i < values->GetNumberOfTuples(); ++i)
  {
    for (int c = 0; c < components; ++c)
    {
      vectors->SetComponent(i, c, values->GetComponent(i, 0) + c);
    }
  }
  image->GetPointData()->AddArray(vectors);
  return image;
}

/// A's arrays "a" (its scalars) and "a2", B's "b" and "b2".
struct TwoArrayPair : InputPair
{
  explicit TwoArrayPair(int n)
    : InputPair(WithArray(SmoothVolume(n, 0.0, "a"), 0.7, "a2"),
        WithArray(SmoothVolume(n, 1.0, "b"), 1.9, "b2"))
  {
  }
};

bool SameBytes(vtkDataArray* x, vtkDataArray* y)
{
  return x && y && x->GetDataType() == y->GetDataType() &&
    x->GetNumberOfValues() == y->GetNumberOfValues() &&
    std::memcmp(x->GetVoidPointer(0),
      y->GetVoidPointer(0),
      static_cast<size_t>(x->GetNumberOfValues()) * x->GetDataTypeSize()) == 0;
}

std::string FieldString(vtkImageData* image, const char* name)
{
  vtkAbstractArray* array = image->GetFieldData()->GetAbstractArray(name);
  return array && array->GetNumberOfValues() > 0 ? array->GetVariantValue(0).ToString() : "";
}

const int kPoints = vtkDataObject::FIELD_ASSOCIATION_POINTS;
} // namespace

TEST(FusionFilter, ArraysByNameOrSetInputArrayToProcessAreTheSame)
{
  TwoArrayPair inputs(12);
  auto byName = ConnectedTo<vtkInformationFusion>(inputs);
  byName->SetArrayNameA("a2");
  byName->SetArrayNameB("b2");
  auto byVtk = ConnectedTo<vtkInformationFusion>(inputs);
  byVtk->SetInputArrayToProcess(0, 0, 0, kPoints, "a2");
  byVtk->SetInputArrayToProcess(1, 1, 0, kPoints, "b2");
  auto byDefault = ConnectedTo<vtkInformationFusion>(inputs);
  for (vtkInformationFusion* f :
    { byName.GetPointer(), byVtk.GetPointer(), byDefault.GetPointer() })
  {
    f->SetStrategyName("NMCE");
    f->Update();
  }
  // Both ways set the same information, which the name getters read.
  EXPECT_STREQ(byVtk->GetArrayNameA(), "a2");
  EXPECT_STREQ(byVtk->GetArrayNameB(), "b2");
  EXPECT_STREQ(byName->GetArrayNameA(), "a2");
  EXPECT_EQ(byDefault->GetArrayNameA(), nullptr);
  EXPECT_EQ(byDefault->GetArrayNameB(), nullptr);

  vtkImageData* outName = byName->GetOutput();
  vtkImageData* outVtk = byVtk->GetOutput();
  vtkImageData* outDefault = byDefault->GetOutput();
  ASSERT_GT(outName->GetNumberOfPoints(), 0);
  ExpectSameArrays(outName, outVtk, { "Fused", "Source", "FusedRedGreen", "a2", "b2" });
  EXPECT_EQ(FieldString(outName, "ArrayA"), "a2");
  EXPECT_EQ(FieldString(outVtk, "ArrayA"), "a2");
  EXPECT_EQ(FieldString(outVtk, "ArrayB"), "b2");
  // The choice mattered: the active scalars give another fusion.
  EXPECT_EQ(FieldString(outDefault, "ArrayA"), "a");
  EXPECT_EQ(FieldString(outDefault, "ArrayB"), "b");
  EXPECT_FALSE(SameBytes(
    outDefault->GetPointData()->GetArray("Fused"), outName->GetPointData()->GetArray("Fused")));

  // Back to the active scalars: "" or nullptr by name, the SCALARS attribute the VTK way.
  byName->SetArrayNameA("");
  byName->SetArrayNameB(nullptr);
  byVtk->SetInputArrayToProcess(0, 0, 0, kPoints, vtkDataSetAttributes::SCALARS);
  byVtk->SetInputArrayToProcess(1, 1, 0, kPoints, vtkDataSetAttributes::SCALARS);
  byName->Update();
  byVtk->Update();
  EXPECT_EQ(byName->GetArrayNameA(), nullptr);
  EXPECT_EQ(byVtk->GetArrayNameB(), nullptr);
  for (vtkInformationFusion* f : { byName.GetPointer(), byVtk.GetPointer() })
  {
    EXPECT_EQ(FieldString(f->GetOutput(), "ArrayA"), "a");
    ExpectSameArrays(f->GetOutput(), outDefault, { "Fused", "Source", "FusedRedGreen", "a", "b" });
  }
}

TEST(FusionFilter, UnchangedArrayNameDoesNotModifyTheFilter)
{
  // As with the string properties before: setting the same choice again re-executes nothing.
  vtkNew<vtkInformationFusion> fusion;
  vtkNew<vtkIntensityQuantization> quantization;
  for (vtkAlgorithm* filter : { static_cast<vtkAlgorithm*>(fusion.GetPointer()),
         static_cast<vtkAlgorithm*>(quantization.GetPointer()) })
  {
    auto set = [&](const char* name)
    {
      if (filter == fusion.GetPointer())
      {
        fusion->SetArrayNameA(name);
      }
      else
      {
        quantization->SetArrayName(name);
      }
    };
    const vtkMTimeType start = filter->GetMTime();
    set(nullptr);
    set("");
    EXPECT_EQ(filter->GetMTime(), start) << filter->GetClassName();
    set("x");
    const vtkMTimeType named = filter->GetMTime();
    EXPECT_GT(named, start) << filter->GetClassName();
    set("x");
    EXPECT_EQ(filter->GetMTime(), named) << filter->GetClassName();
    set("");
    EXPECT_GT(filter->GetMTime(), named) << filter->GetClassName();
  }
}

TEST(FusionFilter, WithoutActiveScalarsTheFirstPointArrayIsUsed)
{
  // PickArray's fallback, kept: no name and no active scalars take the first point array.
  auto a = SmoothVolume(10, 0.0, "a");
  vtkSmartPointer<vtkDataArray> values = a->GetPointData()->GetScalars();
  a->GetPointData()->Initialize();
  a->GetPointData()->AddArray(values);
  ASSERT_EQ(a->GetPointData()->GetScalars(), nullptr);
  InputPair inputs(a, SmoothVolume(10, 1.0, "b"));
  auto fusion = ConnectedTo<vtkInformationFusion>(inputs);
  fusion->Update();
  ASSERT_GT(fusion->GetOutput()->GetNumberOfPoints(), 0);
  EXPECT_EQ(FieldString(fusion->GetOutput(), "ArrayA"), "a");

  vtkNew<vtkIntensityQuantization> quantization;
  quantization->SetInputConnection(inputs.a->GetOutputPort());
  quantization->Update();
  EXPECT_NE(quantization->GetOutput()->GetPointData()->GetArray("a_Bins"), nullptr);
}

TEST(MeasuresFilter, BadArraySelectionsAreRefusedClearly)
{
  // The SetInputArrayToProcess way, including what the string properties cannot set.
  InputPair inputs(WithArray(SmoothVolume(8, 0.0, "a"), 0.0, "v", 3), SmoothVolume(8, 1.0, "b"));
  struct Case
  {
    int idx, port, connection;
    const char* name;
    const char* expected;
  };
  const Case cases[] = {
    { 0, 0, 0, "nope", "Input A has no point array named 'nope'." },
    { 1, 1, 0, "a", "Input B has no point array named 'a'." },
    { 0, 0, 0, "v", "Input A's array 'v' has 3 components" },
    { 0, 2, 0, "a", "Input array 0 is selected on input port 2, but the filter has 2" },
    { 1, 1, 3, "b", "Input array 1 is selected on connection 3 of input port 1, which has 1" },
  };
  for (const Case& c : cases)
  {
    SCOPED_TRACE(c.expected);
    auto measures = ConnectedTo<vtkInformationMeasures>(inputs);
    measures->SetInputArrayToProcess(c.idx, c.port, c.connection, kPoints, c.name);
    Messages messages;
    measures->Update();
    EXPECT_NE(messages.text().find(c.expected), std::string::npos) << messages.text();
    EXPECT_EQ(measures->GetOutput()->GetNumberOfPoints(), 0);
  }
}

TEST(QuantizationFilter, ArrayByNameOrSetInputArrayToProcessAreTheSame)
{
  vtkNew<vtkTrivialProducer> source;
  source->SetOutput(WithArray(SmoothVolume(10, 0.0, "a"), 0.9, "a2"));
  vtkNew<vtkIntensityQuantization> byName, byVtk, byDefault;
  for (vtkIntensityQuantization* q :
    { byName.GetPointer(), byVtk.GetPointer(), byDefault.GetPointer() })
  {
    q->SetInputConnection(source->GetOutputPort());
    q->SetBins(16);
  }
  byName->SetArrayName("a2");
  byVtk->SetInputArrayToProcess(0, 0, 0, kPoints, "a2");
  byName->Update();
  byVtk->Update();
  byDefault->Update();
  EXPECT_STREQ(byVtk->GetArrayName(), "a2");
  vtkDataArray* binsName = byName->GetOutput()->GetPointData()->GetScalars();
  vtkDataArray* binsVtk = byVtk->GetOutput()->GetPointData()->GetScalars();
  ASSERT_NE(binsName, nullptr);
  EXPECT_STREQ(binsName->GetName(), "a2_Bins");
  EXPECT_TRUE(SameBytes(binsName, binsVtk));
  EXPECT_EQ(FieldValue(byName->GetOutput(), "BinsLow"), FieldValue(byVtk->GetOutput(), "BinsLow"));
  EXPECT_STREQ(byDefault->GetOutput()->GetPointData()->GetScalars()->GetName(), "a_Bins");

  vtkNew<vtkIntensityQuantization> wrong;
  wrong->SetInputConnection(source->GetOutputPort());
  wrong->SetInputArrayToProcess(0, 0, 0, kPoints, "nope");
  Messages messages;
  wrong->Update();
  EXPECT_NE(messages.text().find("The input has no point array named 'nope'."), std::string::npos)
    << messages.text();
  EXPECT_EQ(wrong->GetOutput()->GetNumberOfPoints(), 0);
}
