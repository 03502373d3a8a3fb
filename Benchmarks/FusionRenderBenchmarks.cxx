// SPDX-License-Identifier: BSD-3-Clause
/// Frame times of the fused volume mapper at a 512 x 512 viewport, beside VTK's
/// single-volume CPU ray caster (vtkFixedPointVolumeRayCastMapper, 2 threads) rendering
/// model A with the same transfer function, camera and sample distance. Workloads: the
/// stroke pair (124 x 160 x 140) and the same pair resampled trilinearly onto 512 x 512 x 29
/// over the same physical box (as int16), fused by InformationFusion (default strategy).
/// Needs an X display: scripts/benchmark.sh runs it under Testing/run-with-xvfb.sh.
#include "vtkFusionVolumeMapper.h"
#include "vtkInformationFusion.h"
#include "vtkMedicalImageReader.h"

#include "vtkCamera.h"
#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkFixedPointVolumeRayCastMapper.h"
#include "vtkImageData.h"
#include "vtkImageReslice.h"
#include "vtkNew.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkSmartPointer.h"
#include "vtkStringArray.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <map>
#include <string>

namespace
{
constexpr int kViewport = 512;
constexpr double kSampleDistance = 1.0; // mm; vtkFixedPointVolumeRayCastMapper's default

std::string DataDir()
{
  const char* dir = std::getenv("INFOFUSION_DATA_DIR");
  return dir && *dir ? dir : INFOFUSION_BENCH_DEFAULT_DATA_DIR;
}

/// 0: the stroke pair on its own grid; 1: resampled onto 512 x 512 x 29 (int16).
vtkImageData* Fused(int workload)
{
  static std::map<int, vtkSmartPointer<vtkImageData>> cache;
  auto& entry = cache[workload];
  if (entry)
  {
    return entry;
  }
  vtkNew<vtkMedicalImageReader> t1, flair;
  t1->SetFileName((DataDir() + "/stroke_T1.nii.gz").c_str());
  flair->SetFileName((DataDir() + "/stroke_FLAIR.nii.gz").c_str());
  vtkNew<vtkInformationFusion> fusion;
  if (workload == 0)
  {
    fusion->SetInputConnection(0, t1->GetOutputPort());
    fusion->SetInputConnection(1, flair->GetOutputPort());
  }
  else
  {
    t1->Update();
    double bounds[6];
    t1->GetOutput()->GetBounds(bounds);
    const int dims[3] = { 512, 512, 29 };
    vtkNew<vtkImageReslice> reslice[2];
    vtkMedicalImageReader* readers[2] = { t1, flair };
    for (int m = 0; m < 2; ++m)
    {
      reslice[m]->SetInputConnection(readers[m]->GetOutputPort());
      reslice[m]->SetInterpolationModeToLinear();
      reslice[m]->SetOutputScalarType(VTK_SHORT);
      reslice[m]->SetOutputOrigin(bounds[0], bounds[2], bounds[4]);
      reslice[m]->SetOutputSpacing((bounds[1] - bounds[0]) / (dims[0] - 1),
        (bounds[3] - bounds[2]) / (dims[1] - 1), (bounds[5] - bounds[4]) / (dims[2] - 1));
      reslice[m]->SetOutputExtent(0, dims[0] - 1, 0, dims[1] - 1, 0, dims[2] - 1);
    }
    fusion->SetInputConnection(0, reslice[0]->GetOutputPort());
    fusion->SetInputConnection(1, reslice[1]->GetOutputPort());
  }
  fusion->Update();
  if (fusion->GetOutput()->GetNumberOfPoints() == 0)
  {
    return nullptr; // the reader or the fusion said why
  }
  entry = vtkSmartPointer<vtkImageData>::New();
  entry->ShallowCopy(fusion->GetOutput());
  return entry;
}

std::string FieldName(vtkImageData* image, const char* key)
{
  auto* s = vtkStringArray::SafeDownCast(image->GetFieldData()->GetAbstractArray(key));
  return s ? s->GetValue(0) : std::string();
}

void SetTransferFunction(vtkVolumeProperty* property, int index, vtkDataArray* array)
{
  double r[2];
  array->GetRange(r);
  vtkNew<vtkColorTransferFunction> colors;
  colors->AddRGBPoint(r[0], 0.1, 0.05, 0.0);
  colors->AddRGBPoint(r[1], 1.0, 0.9, 0.7);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(r[0], 0.0);
  opacity->AddPoint(r[0] + 0.3 * (r[1] - r[0]), 0.0);
  opacity->AddPoint(r[1], 0.4);
  property->SetColor(index, colors);
  property->SetScalarOpacity(index, opacity);
  property->SetInterpolationTypeToLinear();
}

struct Scene
{
  vtkNew<vtkRenderWindow> window;
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkVolume> volume;
  vtkNew<vtkVolumeProperty> property;

  Scene(vtkImageData* fused, vtkVolumeMapper* mapper)
  {
    window->SetSize(kViewport, kViewport);
    window->SetMultiSamples(0);
    window->OffScreenRenderingOn();
    window->AddRenderer(renderer);
    SetTransferFunction(property, 0, fused->GetPointData()->GetArray(FieldName(fused, "ArrayA").c_str()));
    SetTransferFunction(property, 1, fused->GetPointData()->GetArray(FieldName(fused, "ArrayB").c_str()));
    volume->SetMapper(mapper);
    volume->SetProperty(property);
    renderer->AddVolume(volume);
    renderer->ResetCamera();
    renderer->GetActiveCamera()->Azimuth(30);
    renderer->GetActiveCamera()->Elevation(20);
    renderer->GetActiveCamera()->OrthogonalizeViewUp();
    renderer->ResetCameraClippingRange();
  }

  /// One frame, from a slightly turned camera (as while orbiting).
  void Frame()
  {
    renderer->GetActiveCamera()->Azimuth(0.5);
    window->Render();
  }
};

/// The fused stroke pair of the benchmark's workload (its first argument), or nullptr with
/// the benchmark skipped.
vtkImageData* FusedOrSkip(benchmark::State& state)
{
  vtkImageData* fused = Fused(static_cast<int>(state.range(0)));
  if (!fused)
  {
    state.SkipWithError("could not read or fuse the stroke pair (INFOFUSION_DATA_DIR?)");
  }
  return fused;
}

/// The frames of one benchmark: the first untimed (it builds the mapper's copy of the
/// volume), then one a timed iteration, each followed by afterFrame(); the workload's label
/// and the frames per second.
template <typename AfterFrame>
void TimeFrames(benchmark::State& state, Scene& scene, AfterFrame afterFrame)
{
  scene.Frame();
  for (auto _ : state)
  {
    scene.Frame();
    afterFrame();
  }
  state.SetLabel(state.range(0) == 0 ? "stroke 124x160x140" : "thesis-size 512x512x29");
  state.counters["fps"] =
    benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

/// Args: workload, threads, interactive (0 still, 1 interactive: 2x2 image sampling and
/// twice the sample distance).
void BM_FusedMapperFrame(benchmark::State& state)
{
  vtkImageData* fused = FusedOrSkip(state);
  if (!fused)
  {
    return;
  }
  vtkNew<vtkFusionVolumeMapper> mapper;
  mapper->SetInputData(fused);
  mapper->SetSampleDistance(kSampleDistance);
  mapper->SetNumberOfThreads(static_cast<int>(state.range(1)));
  mapper->SetForceInteractive(state.range(2) != 0);
  Scene scene(fused, mapper);
  double castSeconds = 0.0;
  TimeFrames(state, scene, [&] { castSeconds += mapper->GetLastRayCastSeconds(); });
  state.counters["ray_cast_ms"] = benchmark::Counter(1e3 * castSeconds / state.iterations());
  state.counters["rays"] = static_cast<double>(mapper->GetLastRayCount());
}

/// Args: workload. VTK's single-volume CPU ray caster on model A, 2 threads.
void BM_VtkFixedPointFrame(benchmark::State& state)
{
  vtkImageData* fused = FusedOrSkip(state);
  if (!fused)
  {
    return;
  }
  auto single = vtkSmartPointer<vtkImageData>::New();
  single->ShallowCopy(fused);
  single->GetPointData()->SetScalars(fused->GetPointData()->GetArray(FieldName(fused, "ArrayA").c_str()));
  vtkNew<vtkFixedPointVolumeRayCastMapper> mapper;
  mapper->SetInputData(single);
  mapper->SetSampleDistance(kSampleDistance);
  mapper->AutoAdjustSampleDistancesOff();
  mapper->SetImageSampleDistance(1.0);
  mapper->SetNumberOfThreads(2);
  Scene scene(fused, mapper);
  TimeFrames(state, scene, [] {});
}

} // namespace

BENCHMARK(BM_FusedMapperFrame)
  ->ArgNames({ "workload", "threads", "interactive" })
  ->Args({ 1, 1, 0 })
  ->Args({ 1, 2, 0 })
  ->Args({ 1, 2, 1 })
  ->Args({ 0, 1, 0 })
  ->Args({ 0, 2, 0 })
  ->Args({ 0, 2, 1 })
  ->UseRealTime()
  ->Unit(benchmark::kMillisecond)
  ->MinTime(2.0);
BENCHMARK(BM_VtkFixedPointFrame)
  ->ArgNames({ "workload" })
  ->Arg(1)
  ->Arg(0)
  ->UseRealTime()
  ->Unit(benchmark::kMillisecond)
  ->MinTime(2.0);

BENCHMARK_MAIN();
