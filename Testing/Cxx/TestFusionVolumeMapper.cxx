// SPDX-License-Identifier: BSD-3-Clause
// vtkFusionVolumeMapper in a real render window (run under xvfb-run): against VTK's own
// single-volume CPU ray caster where the fusion reduces to one model, against committed
// baselines, and for its invariances and refusals.
#include "ImageComparison.h"

#include "vtkFusionVolumeMapper.h"
#include "vtkInformationFusion.h"
#include "vtkMedicalImageReader.h"
#include "vtkMultimodalHeadPhantom.h"

#include "vtkCallbackCommand.h"
#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkFixedPointVolumeRayCastMapper.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkStringArray.h"
#include "vtkUnsignedCharArray.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>

namespace
{
constexpr int kSize = 300;

vtkSmartPointer<vtkImageData> PhantomFusion()
{
  static vtkSmartPointer<vtkImageData> cached;
  if (!cached)
  {
    vtkNew<vtkMultimodalHeadPhantom> phantom;
    phantom->SetDimensions(96, 96, 72);
    vtkNew<vtkInformationFusion> fusion;
    fusion->SetInputConnection(0, phantom->GetOutputPort(0));
    fusion->SetInputConnection(1, phantom->GetOutputPort(1));
    // The baselines were drawn from the thesis's rule on every voxel: pinned here, as the
    // defaults (AUTO, the automatic foreground) are not what these images test.
    fusion->SetStrategyName("MILTT");
    fusion->SetForeground(vtkInformationFusion::ForegroundAll);
    fusion->Update();
    cached = vtkSmartPointer<vtkImageData>::New();
    cached->ShallowCopy(fusion->GetOutput());
  }
  return cached;
}

/// Why the stroke pair cannot be read ("" when both files are there).
std::string MissingStrokePair()
{
  const std::string data = testing_images::Environment("INFOFUSION_DATA_DIR", INFOFUSION_DATA_DIR_DEFAULT);
  std::string missing;
  for (const char* name : { "/stroke_T1.nii.gz", "/stroke_FLAIR.nii.gz" })
  {
    if (!std::ifstream(data + name).good())
    {
      missing += (missing.empty() ? "" : ", ") + data + name;
    }
  }
  return missing.empty() ? missing
                         : "missing real data " + missing +
      " (../shared/data, or INFOFUSION_DATA_DIR): this test needs it";
}

vtkSmartPointer<vtkImageData> StrokeFusion(const char* strategy)
{
  const std::string data = testing_images::Environment("INFOFUSION_DATA_DIR", INFOFUSION_DATA_DIR_DEFAULT);
  vtkNew<vtkMedicalImageReader> t1, flair;
  t1->SetFileName((data + "/stroke_T1.nii.gz").c_str());
  flair->SetFileName((data + "/stroke_FLAIR.nii.gz").c_str());
  vtkNew<vtkInformationFusion> fusion;
  fusion->SetInputConnection(0, t1->GetOutputPort());
  fusion->SetInputConnection(1, flair->GetOutputPort());
  fusion->SetStrategyName(strategy);
  fusion->SetForeground(vtkInformationFusion::ForegroundAll); // as the baselines were drawn
  fusion->Update();
  auto out = vtkSmartPointer<vtkImageData>::New();
  out->ShallowCopy(fusion->GetOutput());
  return out;
}

/// A copy of `fused` whose weight array is `value` everywhere.
vtkSmartPointer<vtkImageData> WithConstantWeight(vtkImageData* fused, unsigned char value)
{
  auto copy = vtkSmartPointer<vtkImageData>::New();
  copy->ShallowCopy(fused);
  vtkNew<vtkUnsignedCharArray> source;
  source->SetName("Source");
  source->SetNumberOfValues(fused->GetNumberOfPoints());
  source->FillValue(value);
  copy->GetPointData()->RemoveArray("Source");
  copy->GetPointData()->AddArray(source);
  return copy;
}

/// A colour ramp and an opacity that is 0 below `start` of the array's range and rises
/// to `top` at its maximum: background transparent, structure visible.
void SetTransferFunctions(vtkVolumeProperty* property, int index, vtkDataArray* array,
  double start, double top, bool warm)
{
  double r[2];
  array->GetRange(r);
  const double span = r[1] - r[0];
  vtkNew<vtkColorTransferFunction> colors;
  if (warm)
  {
    colors->AddRGBPoint(r[0], 0.2, 0.05, 0.0);
    colors->AddRGBPoint(r[0] + 0.5 * span, 0.9, 0.5, 0.2);
    colors->AddRGBPoint(r[1], 1.0, 1.0, 0.85);
  }
  else
  {
    colors->AddRGBPoint(r[0], 0.0, 0.05, 0.2);
    colors->AddRGBPoint(r[0] + 0.5 * span, 0.2, 0.6, 0.9);
    colors->AddRGBPoint(r[1], 0.85, 1.0, 1.0);
  }
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(r[0], 0.0);
  opacity->AddPoint(r[0] + start * span, 0.0);
  opacity->AddPoint(r[1], top);
  property->SetColor(index, colors);
  property->SetScalarOpacity(index, opacity);
  property->SetScalarOpacityUnitDistance(index, 2.0);
}

struct Scene
{
  vtkNew<vtkRenderWindow> window;
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkVolume> volume;
  vtkNew<vtkVolumeProperty> property;
  vtkNew<vtkFusionVolumeMapper> mapper;

  explicit Scene(vtkImageData* fused)
  {
    window->SetSize(kSize, kSize);
    window->SetMultiSamples(0);
    window->OffScreenRenderingOn();
    window->AddRenderer(renderer);
    renderer->SetBackground(0, 0, 0);
    mapper->SetInputData(fused);
    mapper->SetSampleDistance(0.5);
    property->SetInterpolationTypeToLinear();
    vtkPointData* pd = fused->GetPointData();
    const std::string a = FieldName(fused, "ArrayA"), b = FieldName(fused, "ArrayB");
    SetTransferFunctions(property, 0, pd->GetArray(a.c_str()), 0.42, 0.6, true);
    SetTransferFunctions(property, 1, pd->GetArray(b.c_str()), 0.3, 0.35, false);
    volume->SetMapper(mapper);
    volume->SetProperty(property);
    renderer->AddVolume(volume);
    renderer->ResetCamera();
    vtkCamera* camera = renderer->GetActiveCamera();
    camera->Azimuth(35);
    camera->Elevation(25);
    camera->OrthogonalizeViewUp();
    camera->Zoom(1.3);
    renderer->ResetCameraClippingRange();
  }

  static std::string FieldName(vtkImageData* image, const char* key)
  {
    auto* s = vtkStringArray::SafeDownCast(image->GetFieldData()->GetAbstractArray(key));
    return s ? s->GetValue(0) : std::string();
  }

  vtkSmartPointer<vtkImageData> Shot()
  {
    window->Render();
    return testing_images::Capture(window);
  }
};

/// Renders one model with vtkFixedPointVolumeRayCastMapper in the same scene, with the
/// transfer function of `component` and the same sample distance.
vtkSmartPointer<vtkImageData> FixedPointShot(Scene& scene, vtkImageData* fused, const std::string& name,
  int component)
{
  auto single = vtkSmartPointer<vtkImageData>::New();
  single->ShallowCopy(fused);
  single->GetPointData()->SetScalars(fused->GetPointData()->GetArray(name.c_str()));
  vtkNew<vtkFixedPointVolumeRayCastMapper> fixed;
  fixed->SetInputData(single);
  fixed->SetSampleDistance(scene.mapper->GetSampleDistance());
  fixed->AutoAdjustSampleDistancesOff();
  fixed->SetImageSampleDistance(1.0);
  fixed->SetNumberOfThreads(2);
  vtkNew<vtkVolumeProperty> property;
  property->SetInterpolationTypeToLinear();
  property->SetColor(0, scene.property->GetRGBTransferFunction(component));
  property->SetScalarOpacity(0, scene.property->GetScalarOpacity(component));
  property->SetScalarOpacityUnitDistance(0, scene.property->GetScalarOpacityUnitDistance(component));
  scene.volume->SetMapper(fixed);
  scene.volume->SetProperty(property);
  auto shot = scene.Shot();
  scene.volume->SetMapper(scene.mapper);
  scene.volume->SetProperty(scene.property);
  return shot;
}

void ExpectCloseToFixedPoint(unsigned char weight)
{
  vtkSmartPointer<vtkImageData> fused = WithConstantWeight(PhantomFusion(), weight);
  Scene scene(fused);
  scene.mapper->JitteringOff(); // VTK's mapper samples on the regular lattice
  const auto ours = scene.Shot();
  const std::string shown = Scene::FieldName(fused, weight ? "ArrayB" : "ArrayA");
  const std::string hidden = Scene::FieldName(fused, weight ? "ArrayA" : "ArrayB");
  const auto vtk = FixedPointShot(scene, fused, shown, weight);
  const auto d = testing_images::Compare(ours, vtk, 16);
  std::cout << "[vs vtkFixedPointVolumeRayCastMapper, Source = " << int(weight) << "] mean "
            << d.mean << " max " << d.max << ", " << d.fractionOver * 100
            << "% of pixels over 16 levels; coverage " << testing_images::CoveredFraction(ours)
            << "\n";
  ASSERT_TRUE(d.comparable);
  EXPECT_GT(testing_images::CoveredFraction(ours), 0.15);
  EXPECT_LE(d.mean, 1.5);
  EXPECT_LE(d.fractionOver, 0.01);
  // The comparison can tell the models apart: the other model's rendering is far off.
  const auto other = FixedPointShot(scene, fused, hidden, weight ? 0 : 1);
  const auto wrong = testing_images::Compare(ours, other, 16);
  std::cout << "[negative control, the other model] mean " << wrong.mean << ", "
            << wrong.fractionOver * 100 << "% over 16\n";
  EXPECT_GT(wrong.mean, 4 * d.mean + 1.0);
  if (d.mean > 1.5 || d.fractionOver > 0.01)
  {
    const std::string out = testing_images::Environment("INFOFUSION_TEST_OUTPUT", INFOFUSION_TEST_OUTPUT_DEFAULT);
    testing_images::WritePng(ours, out + "/fixedpoint_ours.png");
    testing_images::WritePng(vtk, out + "/fixedpoint_vtk.png");
  }
}
} // namespace

TEST(FusionVolumeMapper, SourceZeroMatchesVtkFixedPointOnA)
{
  ExpectCloseToFixedPoint(0);
}

TEST(FusionVolumeMapper, SourceOneMatchesVtkFixedPointOnB)
{
  ExpectCloseToFixedPoint(1);
}

namespace
{
/// The largest of f(rgb) over the shot's pixels.
template <typename F>
int MaxOverPixels(vtkImageData* shot, F f)
{
  const unsigned char* p = testing_images::Bytes(shot);
  int largest = 0;
  for (int i = 0; i < kSize * kSize; ++i)
  {
    largest = std::max(largest, f(p + 3 * i));
  }
  return largest;
}
} // namespace

TEST(FusionVolumeMapper, PhantomRedGreenBaseline)
{
  Scene scene(PhantomFusion());
  scene.mapper->SetColorMode(vtkFusionVolumeMapper::RED_GREEN);
  const auto shot = scene.Shot();
  // Red/green: no blue at all.
  EXPECT_EQ(MaxOverPixels(shot, [](const unsigned char* rgb) { return int(rgb[2]); }), 0);
  testing_images::ExpectMatchesBaseline(shot, "Mapper_PhantomRedGreen");
}

TEST(FusionVolumeMapper, PhantomGreyBaseline)
{
  Scene scene(PhantomFusion());
  scene.mapper->SetColorMode(vtkFusionVolumeMapper::GREY);
  const auto shot = scene.Shot();
  const int spread = MaxOverPixels(shot,
    [](const unsigned char* rgb)
    { return std::max(std::abs(int(rgb[0]) - int(rgb[1])), std::abs(int(rgb[1]) - int(rgb[2]))); });
  EXPECT_LE(spread, 1); // grey: r = g = b
  testing_images::ExpectMatchesBaseline(shot, "Mapper_PhantomGrey");
}

TEST(FusionVolumeMapper, PhantomCroppedBaseline)
{
  Scene scene(PhantomFusion());
  const auto whole = scene.Shot();
  double b[6];
  PhantomFusion()->GetBounds(b);
  // Keep the back-left octant's complement: a corner cut out shows the interior.
  scene.mapper->CroppingOn();
  scene.mapper->SetCroppingRegionPlanes(b[0], 0.5 * (b[0] + b[1]), b[2], 0.5 * (b[2] + b[3]),
    0.5 * (b[4] + b[5]), b[5]);
  scene.mapper->SetCroppingRegionFlags(0x7FFFFFF & ~(1 << (1 + 3 * 1 + 9 * 1)) & ~(1 << (0 + 3 * 0 + 9 * 2)));
  const auto cut = scene.Shot();
  EXPECT_GT(testing_images::Compare(whole, cut, 16).fractionOver, 0.01);
  testing_images::ExpectMatchesBaseline(cut, "Mapper_PhantomCropped");
}

TEST(FusionVolumeMapper, PhantomShadedBaseline)
{
  Scene scene(PhantomFusion());
  const auto flat = scene.Shot();
  scene.property->ShadeOn(0);
  scene.property->SetAmbient(0, 0.25);
  scene.property->SetDiffuse(0, 0.75);
  scene.property->SetSpecular(0, 0.3);
  const auto shaded = scene.Shot();
  EXPECT_GT(testing_images::Compare(flat, shaded, 16).fractionOver, 0.05);
  testing_images::ExpectMatchesBaseline(shaded, "Mapper_PhantomShaded");
}

TEST(FusionVolumeMapper, StrokeTwoStrategiesBaselines)
{
  const std::string missing = MissingStrokePair();
  const char* required = std::getenv("INFOFUSION_REQUIRE_DATA"); // .ci/run: fail instead
  if (!missing.empty() && required && std::string(required) == "1")
  {
    FAIL() << missing << " (INFOFUSION_REQUIRE_DATA=1)";
  }
  if (!missing.empty())
  {
    GTEST_SKIP() << missing;
  }
  const auto miltt = StrokeFusion("MILTT");
  const auto nmer = StrokeFusion("NMER");
  Scene first(miltt);
  const auto shotMiltt = first.Shot();
  Scene second(nmer);
  const auto shotNmer = second.Shot();
  EXPECT_GT(testing_images::CoveredFraction(shotMiltt), 0.1);
  // Different strategies choose different voxels, so the pictures differ.
  EXPECT_GT(testing_images::Compare(shotMiltt, shotNmer, 16).fractionOver, 0.01);
  testing_images::ExpectMatchesBaseline(shotMiltt, "Mapper_StrokeMILTT");
  testing_images::ExpectMatchesBaseline(shotNmer, "Mapper_StrokeNMER");
}

TEST(FusionVolumeMapper, SameImageForAnyThreadCount)
{
  Scene scene(PhantomFusion());
  scene.property->ShadeOn(0);
  scene.mapper->SetNumberOfThreads(1);
  const auto one = scene.Shot();
  scene.mapper->SetNumberOfThreads(2);
  const auto two = scene.Shot();
  scene.mapper->SetNumberOfThreads(5);
  const auto five = scene.Shot();
  EXPECT_EQ(testing_images::Compare(one, two, 0).max, 0);
  EXPECT_EQ(testing_images::Compare(one, five, 0).max, 0);
}

TEST(FusionVolumeMapper, InteractiveRendersCastFewerRays)
{
  Scene scene(PhantomFusion());
  scene.mapper->SetInteractiveFrameRate(0.0); // the fixed interactive distance
  scene.Shot();
  const vtkIdType still = scene.mapper->GetLastRayCount();
  scene.mapper->ForceInteractiveOn();
  scene.mapper->SetInteractiveImageSampleDistance(2);
  const auto coarse = scene.Shot();
  const vtkIdType interactive = scene.mapper->GetLastRayCount();
  EXPECT_GT(still, 0);
  EXPECT_LE(interactive, still / 3);
  EXPECT_GT(testing_images::CoveredFraction(coarse), 0.15); // still fills the same area
  // And the render window's desired update rate switches it the same way.
  scene.mapper->ForceInteractiveOff();
  scene.window->SetDesiredUpdateRate(15.0);
  scene.Shot();
  EXPECT_EQ(scene.mapper->GetLastRayCount(), interactive);
}

TEST(FusionVolumeMapper, InteractiveFramesAdaptAndLeaveStillFramesUnchanged)
{
  Scene scene(PhantomFusion());
  const auto still = scene.Shot();
  EXPECT_FALSE(scene.mapper->GetLastInteractive());
  EXPECT_FALSE(scene.mapper->GetLastUsedCoarseLevel());
  EXPECT_EQ(scene.mapper->GetLastImageSampleDistance(), 1.0);
  const vtkIdType stillRays = scene.mapper->GetLastRayCount();

  // As in a mouse drag: the window asks for more frames a second than the threshold.
  scene.window->SetDesiredUpdateRate(5.0);
  scene.mapper->SetInteractiveFrameRate(1000.0); // a budget of 0.7 ms no frame here meets
  const auto first = scene.Shot();
  EXPECT_TRUE(scene.mapper->GetLastInteractive());
  EXPECT_TRUE(scene.mapper->GetLastUsedCoarseLevel());
  EXPECT_EQ(scene.mapper->GetLastImageSampleDistance(), 2.0); // the first starts at 2
  const vtkIdType firstRays = scene.mapper->GetLastRayCount();
  EXPECT_LE(firstRays, stillRays / 3);
  EXPECT_GT(testing_images::CoveredFraction(first), 0.15);
  // The same picture, coarser: close to the still frame on average.
  EXPECT_LT(testing_images::Compare(still, first, 255).mean, 12.0);
  scene.Shot();
  const double adapted = scene.mapper->GetLastImageSampleDistance();
  EXPECT_GT(adapted, 2.0) << "the frame over its budget did not coarsen the next one";
  EXPECT_LE(adapted, scene.mapper->GetMaximumInteractiveImageSampleDistance());
  EXPECT_LT(scene.mapper->GetLastRayCount(), firstRays);
  // A generous budget brings the distance back down to InteractiveImageSampleDistance.
  scene.mapper->SetInteractiveFrameRate(0.001);
  scene.Shot();
  EXPECT_EQ(scene.mapper->GetLastImageSampleDistance(), 2.0);

  // Without the coarse level the interactive rays go through the full volume, and the
  // coarse level draws nearly the same picture (same place and size on screen).
  scene.mapper->SetInteractiveFrameRate(0.0);
  const auto coarse = scene.Shot();
  EXPECT_TRUE(scene.mapper->GetLastUsedCoarseLevel());
  scene.mapper->InteractiveCoarseLevelOff();
  const auto full = scene.Shot();
  EXPECT_TRUE(scene.mapper->GetLastInteractive());
  EXPECT_FALSE(scene.mapper->GetLastUsedCoarseLevel());
  // (7.1 levels here: the 96 x 96 x 72 phantom's thin shells blur at 49 x 49 x 37; a
  // misplaced level would also change the covered area, checked next.)
  EXPECT_LT(testing_images::Compare(coarse, full, 255).mean, 10.0);
  EXPECT_NEAR(testing_images::CoveredFraction(coarse), testing_images::CoveredFraction(full), 0.02);
  scene.mapper->InteractiveCoarseLevelOn();

  // The still frame after the drag is the still frame before it, to the byte.
  scene.window->SetDesiredUpdateRate(0.002);
  const auto after = scene.Shot();
  EXPECT_FALSE(scene.mapper->GetLastInteractive());
  EXPECT_FALSE(scene.mapper->GetLastUsedCoarseLevel());
  EXPECT_EQ(scene.mapper->GetLastImageSampleDistance(), 1.0);
  EXPECT_EQ(scene.mapper->GetLastRayCount(), stillRays);
  const testing_images::Difference unchanged = testing_images::Compare(still, after, 0);
  EXPECT_TRUE(unchanged.comparable);
  EXPECT_EQ(unchanged.max, 0);
}

TEST(FusionVolumeMapper, RefusesInputWithoutItsArrays)
{
  vtkNew<vtkImageData> plain;
  plain->SetDimensions(8, 8, 8);
  plain->AllocateScalars(VTK_FLOAT, 1);
  Scene scene(PhantomFusion());
  scene.mapper->SetInputData(plain);
  int errors = 0;
  vtkNew<vtkCallbackCommand> counter;
  counter->SetClientData(&errors);
  counter->SetCallback([](vtkObject*, unsigned long, void* data, void*) { ++*static_cast<int*>(data); });
  scene.mapper->AddObserver(vtkCommand::ErrorEvent, counter);
  const auto shot = scene.Shot();
  EXPECT_GE(errors, 1);
  EXPECT_EQ(testing_images::CoveredFraction(shot), 0.0); // nothing drawn, no crash
  // A two-component weight is refused too.
  auto fused = WithConstantWeight(PhantomFusion(), 0);
  vtkNew<vtkUnsignedCharArray> wide;
  wide->SetName("Wide");
  wide->SetNumberOfComponents(2);
  wide->SetNumberOfTuples(fused->GetNumberOfPoints());
  wide->FillValue(0);
  fused->GetPointData()->AddArray(wide);
  scene.mapper->SetInputData(fused);
  scene.mapper->SetWeightArrayName("Wide");
  errors = 0;
  scene.Shot();
  EXPECT_GE(errors, 1);
}

TEST(FusionVolumeMapper, CameraInsideTheVolumeDrawsTheInside)
{
  // The eye inside the box, looking down -z, with the volume's centre just behind it, as
  // with ParaView's default camera on the stroke pair (eye at z 6.69, centre at z 7). The
  // rays all met the volume, but the image was drawn at the centre's depth, which lies
  // outside the clipping range there: clipped away, background only.
  Scene scene(PhantomFusion());
  double b[6];
  PhantomFusion()->GetBounds(b);
  const double c[3] = { 0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]) };
  const double depth = b[5] - b[4];
  vtkCamera* camera = scene.renderer->GetActiveCamera();
  auto shotFrom = [&](double shift) {
    camera->SetFocalPoint(c[0], c[1], c[2] - depth);
    camera->SetPosition(c[0], c[1], c[2] + shift * depth);
    camera->SetViewUp(0, 1, 0);
    scene.renderer->ResetCameraClippingRange();
    return scene.Shot();
  };
  // The centre behind the eye (the failing case), still and interactive (coarse).
  const auto behind = shotFrom(-0.05);
  EXPECT_EQ(scene.mapper->GetLastHitRayCount(), scene.mapper->GetLastRayCount());
  EXPECT_GT(testing_images::CoveredFraction(behind), 0.9) << "nothing drawn from inside";
  scene.mapper->ForceInteractiveOn();
  scene.mapper->SetInteractiveImageSampleDistance(2);
  EXPECT_GT(testing_images::CoveredFraction(shotFrom(-0.05)), 0.9);
  scene.mapper->ForceInteractiveOff();
  // The centre just in front of the eye drew before too: the two views see nearly the
  // same inside.
  const auto front = shotFrom(0.05);
  EXPECT_GT(testing_images::CoveredFraction(front), 0.9);
  EXPECT_LT(testing_images::Compare(behind, front, 16).mean, 16.0);
}

namespace
{
/// The CPU and the GPU path's pictures of one scene, within the baselines' tolerance (at
/// most 0.5 % of the pixels over 24 levels, a mean of at most 1 level).
vtkSmartPointer<vtkImageData> ExpectGpuMatchesCpu(Scene& scene, const std::string& what)
{
  scene.mapper->SetRenderPath(vtkFusionVolumeMapper::CPU_PATH);
  const auto cpu = scene.Shot();
  EXPECT_FALSE(scene.mapper->GetLastUsedGPU());
  scene.mapper->SetRenderPath(vtkFusionVolumeMapper::GPU_PATH);
  const auto gpu = scene.Shot();
  EXPECT_TRUE(scene.mapper->GetLastUsedGPU()) << what;
  const auto d = testing_images::Compare(cpu, gpu, 24);
  std::cout << "[GPU vs CPU path, " << what << "] mean " << d.mean << " max " << d.max << ", "
            << d.fractionOver * 100 << "% of pixels over 24 levels; coverage "
            << testing_images::CoveredFraction(gpu) << "\n";
  EXPECT_TRUE(d.comparable);
  EXPECT_GT(testing_images::CoveredFraction(gpu), 0.1) << what;
  EXPECT_LE(d.mean, 1.0) << what;
  EXPECT_LE(d.fractionOver, 0.005) << what;
  if (d.mean > 1.0 || d.fractionOver > 0.005)
  {
    const std::string out =
      testing_images::Environment("INFOFUSION_TEST_OUTPUT", INFOFUSION_TEST_OUTPUT_DEFAULT);
    testing_images::WritePng(cpu, out + "/gpu_path_" + what + "_cpu.png");
    testing_images::WritePng(gpu, out + "/gpu_path_" + what + "_gpu.png");
  }
  scene.mapper->SetRenderPath(vtkFusionVolumeMapper::CPU_PATH);
  return gpu;
}
} // namespace

TEST(FusionVolumeMapper, GpuPathMatchesTheCpuPath)
{
  auto fused = PhantomFusion();
  Scene scene(fused);
  const auto tf = ExpectGpuMatchesCpu(scene, "transfer_functions");
  // Negative control: the comparison sees a wrong weight (B everywhere).
  Scene onlyB(WithConstantWeight(fused, 1));
  const auto wrong = testing_images::Compare(tf, onlyB.Shot(), 24);
  std::cout << "[negative control, Source = 1 on the CPU] mean " << wrong.mean << ", "
            << wrong.fractionOver * 100 << "% over 24\n";
  EXPECT_GT(wrong.mean, 3.0);

  scene.mapper->SetColorMode(vtkFusionVolumeMapper::RED_GREEN);
  const auto redGreen = ExpectGpuMatchesCpu(scene, "red_green");
  EXPECT_EQ(MaxOverPixels(redGreen, [](const unsigned char* rgb) { return int(rgb[2]); }), 0);
  scene.mapper->SetColorMode(vtkFusionVolumeMapper::GREY);
  ExpectGpuMatchesCpu(scene, "grey");
  scene.mapper->SetColorMode(vtkFusionVolumeMapper::TRANSFER_FUNCTIONS);

  double b[6];
  fused->GetBounds(b);
  scene.mapper->CroppingOn();
  scene.mapper->SetCroppingRegionPlanes(b[0], 0.5 * (b[0] + b[1]), b[2], 0.5 * (b[2] + b[3]),
    0.5 * (b[4] + b[5]), b[5]);
  scene.mapper->SetCroppingRegionFlags(
    0x7FFFFFF & ~(1 << (1 + 3 * 1 + 9 * 1)) & ~(1 << (0 + 3 * 0 + 9 * 2)));
  ExpectGpuMatchesCpu(scene, "cropped");
  scene.mapper->CroppingOff();

  scene.property->ShadeOn(0);
  scene.property->SetAmbient(0, 0.25);
  scene.property->SetDiffuse(0, 0.75);
  scene.property->SetSpecular(0, 0.3);
  ExpectGpuMatchesCpu(scene, "shaded");
  // On the regular lattice too (VTK's fixed-point mapper's sample positions).
  scene.mapper->JitteringOff();
  ExpectGpuMatchesCpu(scene, "shaded_unjittered");
}
