// SPDX-License-Identifier: BSD-3-Clause
/// \file InfoFusionBenchmarks.cxx
/// Timings of the core measures on real data: stroke_T1 and stroke_FLAIR resampled
/// trilinearly onto the thesis's grid (512x512x29 = 7.6 M voxels, "thesis") and onto
/// 1024x1024x58 ("8x"), stored as 12-bit int16: round(16 v), see kInt16Scale. The workloads
/// are built once, outside the timed loops. Peer: ITK's Mattes mutual information
/// (GetValue) on the thesis-size pair. The whole InformationFusion filter (VTK) is timed
/// for MCE and NMER: first execution of a fresh filter, re-execution with every measure
/// recomputed, and re-execution after only a decision parameter changed; and what the
/// ranges cached in the output arrays (issue 14) cost beside VTK's own range passes.
/// Data: $INFOFUSION_DATA_DIR, default ../shared/data beside the repository.
/// `--write-workloads` writes both pairs to $INFOFUSION_BENCH_DIR (default /tmp) as raw
/// int16 for Benchmarks/numpy_peer.py.
#include "AutoFusion.h"
#include "BlockHistogram.h"
#include "ChannelMeasures.h"
#include "Foreground.h"
#include "FusionRules.h"
#include "GridGeometry.h"
#include "HigherOrderMeasures.h"
#include "JointHistogram.h"
#include "Normalization.h"
#include "ParallelFor.h"
#include "Quantization.h"
#include "TrilinearResampler.h"
#include "vtkFusionOutput.h"
#include "vtkInformationFusion.h"

#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationDoubleVectorKey.h>
#include <vtkPointData.h>
#include <vtkShortArray.h>
#include <vtkSmartPointer.h>
#include <vtkTrivialProducer.h>

#include <itkIdentityTransform.h>
#include <itkImage.h>
#include <itkImageFileReader.h>
#include <itkMattesMutualInformationImageToImageMetricv4.h>
#include <itkMultiThreaderBase.h>
#include <itkNiftiImageIO.h>

#include <benchmark/benchmark.h>

#include <malloc.h>
#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <vector>

namespace
{
using namespace infofusion;
using FloatImage = itk::Image<float, 3>;

struct Source
{
  std::vector<float> values;
  GridGeometry grid;
};

std::string dataDir()
{
  const char* dir = std::getenv("INFOFUSION_DATA_DIR");
  return dir ? dir : INFOFUSION_BENCH_DEFAULT_DATA_DIR;
}

Source loadSource(const std::string& name)
{
  auto reader = itk::ImageFileReader<FloatImage>::New();
  reader->SetImageIO(itk::NiftiImageIO::New());
  reader->SetFileName(dataDir() + "/" + name);
  reader->Update();
  FloatImage* image = reader->GetOutput();
  const auto size = image->GetLargestPossibleRegion().GetSize();
  Source s;
  s.grid.shape = GridShape{
    static_cast<int64_t>(size[0]), static_cast<int64_t>(size[1]), static_cast<int64_t>(size[2])
  };
  for (int a = 0; a < 3; ++a)
  {
    s.grid.origin[a] = image->GetOrigin()[a];
    s.grid.spacing[a] = image->GetSpacing()[a];
    for (int b = 0; b < 3; ++b)
    {
      s.grid.direction[3 * a + b] = image->GetDirection()[a][b];
    }
  }
  const size_t n = static_cast<size_t>(s.grid.shape.voxelCount());
  s.values.assign(image->GetBufferPointer(), image->GetBufferPointer() + n);
  return s;
}

/// The resampled (float) intensities are stored as round(kInt16Scale * v). The stroke
/// volumes are uint8 (0..252 and 0..255); plain rounding would leave at most 256 integer
/// levels (232 in the resampled T1), so 1024 bins would sort the same levels as 256 and
/// measure nothing more. Times 16 gives 12-bit values (0..4080), as a scanner's int16
/// data, and keeps the interpolation's sub-integer detail: all 1024 bins get used.
constexpr double kInt16Scale = 16.0;

/// One resampled pair: int16 values, 1 where the point lies inside the source.
struct Workload
{
  GridShape shape;
  std::vector<int16_t> a; // T1
  std::vector<int16_t> b; // FLAIR
  std::vector<uint8_t> overlap;
  double spacing[3] = { 1, 1, 1 };
  double origin[3] = { 0, 0, 0 };
};

/// The source's physical box (first to last sample) sampled with nx x ny x nz points.
void resampleOnto(const Source& src,
  const GridShape& target,
  std::vector<int16_t>& values,
  std::vector<uint8_t>& overlap,
  GridGeometry& targetGrid)
{
  targetGrid = src.grid;
  targetGrid.shape = target;
  const int64_t srcN[3] = { src.grid.shape.nx, src.grid.shape.ny, src.grid.shape.nz };
  const int64_t dstN[3] = { target.nx, target.ny, target.nz };
  for (int a = 0; a < 3; ++a)
  {
    targetGrid.spacing[a] =
      src.grid.spacing[a] * static_cast<double>(srcN[a] - 1) / static_cast<double>(dstN[a] - 1);
  }
  ResampleResult r;
  resampleTrilinear(src.values.data(), src.grid, targetGrid, r);
  values.resize(r.values.size());
  overlap = r.overlap;
  for (size_t i = 0; i < values.size(); ++i)
  {
    const float v = r.values[i];
    values[i] = std::isfinite(v) ? static_cast<int16_t>(std::lround(kInt16Scale * v)) : int16_t(0);
  }
}

void writeRaw(const std::vector<int16_t>& v, const std::string& path)
{
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * 2));
}

/// 0: thesis size (512x512x29), 1: 8x (1024x1024x58), 2: clinical size (512x512x300, the
/// issue 14 workload). Built once per process.
const Workload& workload(int which)
{
  static std::map<int, Workload> cache;
  auto found = cache.find(which);
  if (found != cache.end())
  {
    return found->second;
  }
  static const Source t1 = loadSource("stroke_T1.nii.gz");
  static const Source flair = loadSource("stroke_FLAIR.nii.gz");
  Workload w;
  w.shape = which == 0 ? GridShape{ 512, 512, 29 }
    : which == 1       ? GridShape{ 1024, 1024, 58 }
                       : GridShape{ 512, 512, 300 };
  GridGeometry g;
  std::vector<uint8_t> overlapB;
  resampleOnto(t1, w.shape, w.a, w.overlap, g);
  resampleOnto(flair, w.shape, w.b, overlapB, g);
  for (size_t i = 0; i < w.overlap.size(); ++i)
  {
    w.overlap[i] = static_cast<uint8_t>(w.overlap[i] && overlapB[i]);
  }
  for (int a = 0; a < 3; ++a)
  {
    w.spacing[a] = g.spacing[a];
    w.origin[a] = g.origin[a];
  }
  return cache.emplace(which, std::move(w)).first->second;
}

/// `--write-workloads`: both pairs as raw int16 for Benchmarks/numpy_peer.py, in
/// $INFOFUSION_BENCH_DIR (default /tmp): infofusion_{thesis,8x}_{T1,FLAIR}.i16, _shape.txt.
int writeWorkloads()
{
  const char* dir = std::getenv("INFOFUSION_BENCH_DIR");
  for (int which : { 0, 1 })
  {
    const Workload& w = workload(which);
    const std::string base =
      std::string(dir ? dir : "/tmp") + (which == 0 ? "/infofusion_thesis_" : "/infofusion_8x_");
    writeRaw(w.a, base + "T1.i16");
    writeRaw(w.b, base + "FLAIR.i16");
    std::ofstream(base + "shape.txt")
      << w.shape.nx << " " << w.shape.ny << " " << w.shape.nz << "\n";
    std::cout << "[infofusion] wrote " << base << "{T1,FLAIR}.i16" << std::endl;
  }
  return 0;
}

void setLabel(benchmark::State& state, const Workload& w)
{
  state.counters["voxels"] = static_cast<double>(w.shape.voxelCount());
}

long minorFaults()
{
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_minflt;
}

/// Minor page faults (first touches of fresh pages) per timed iteration, the process's
/// faults between `before` and now over the iterations.
void setFaults(benchmark::State& state, long before)
{
  state.counters["minor_faults_per_iter"] = static_cast<double>(minorFaults() - before) /
    static_cast<double>(std::max<benchmark::IterationCount>(1, state.iterations()));
}

/// The channel's state of a workload: both models quantized, their joint histogram and
/// the per-intensity tables.
struct Channel
{
  QuantizedModel qa, qb;
  JointHistogram joint;
  ChannelMeasures measures;

  /// Both models quantized to 256 bins, their joint histogram and the CE and MI tables.
  void compute(const Workload& w)
  {
    const int64_t n = w.shape.voxelCount();
    quantize(w.a.data(), w.overlap.data(), n, 256, qa);
    quantize(w.b.data(), w.overlap.data(), n, 256, qb);
    computeJointHistogram(qa, qb, joint);
    computeChannelMeasures(joint, measures);
  }
};

/// Times re-executions of body() (what it wrote kept by ClobberMemory) after an untimed
/// first one (which pays the first touch of the buffers it fills), with the workload's
/// voxels and, with `faults`, the minor page faults per iteration.
template <typename Body>
void timeReExecutions(benchmark::State& state, const Workload& w, bool faults, Body body)
{
  body();
  const long before = minorFaults();
  for (auto _ : state)
  {
    body();
    benchmark::ClobberMemory();
  }
  if (faults)
  {
    setFaults(state, before);
  }
  setLabel(state, w);
}

/// CE+MI tables: quantize both, joint histogram, per-intensity tables. Args: workload, threads.
void BM_ChannelTables(benchmark::State& state)
{
  const Workload& w = workload(static_cast<int>(state.range(0)));
  setThreadCount(static_cast<int>(state.range(1)));
  Channel c;
  // The first, untimed: the bin arrays' first-touch page faults belong to a first execution.
  timeReExecutions(state,
    w,
    true,
    [&]
    {
      c.compute(w);
      benchmark::DoNotOptimize(c.measures.mutualInformation);
    });
}

/// The pieces of BM_ChannelTables alone, for the 8x / thesis ratio. Args: workload, threads,
/// piece (0: quantize A, 1: the joint histogram of the two bin arrays, 2: the tables from
/// the joint histogram, 3: the specific-information tables I2, I3 from the same histogram).
void BM_ChannelPiece(benchmark::State& state)
{
  const Workload& w = workload(static_cast<int>(state.range(0)));
  setThreadCount(static_cast<int>(state.range(1)));
  const int piece = static_cast<int>(state.range(2));
  const int64_t n = w.shape.voxelCount();
  Channel c;
  c.compute(w);
  const long faults = minorFaults();
  for (auto _ : state)
  {
    switch (piece)
    {
      case 0:
        quantize(w.a.data(), w.overlap.data(), n, 256, c.qa);
        break;
      case 1:
        computeJointHistogram(c.qa, c.qb, c.joint);
        break;
      case 3:
        computeSpecificInformations(c.joint, c.measures);
        break;
      default:
        computeChannelMeasures(c.joint, c.measures);
        break;
    }
    benchmark::ClobberMemory();
  }
  setFaults(state, faults);
  setLabel(state, w);
}

/// CE+MI tables and the four voxel maps, re-executed into the same output buffers.
void BM_ChannelMaps(benchmark::State& state)
{
  const Workload& w = workload(static_cast<int>(state.range(0)));
  setThreadCount(static_cast<int>(state.range(1)));
  const int64_t n = w.shape.voxelCount();
  Channel c;
  std::vector<float> ceA(n), ceB(n), miA(n), miB(n);
  // Re-executions reuse every buffer.
  timeReExecutions(state,
    w,
    false,
    [&]
    {
      c.compute(w);
      mapChannelMeasuresToVoxels(
        c.qa, c.qb, c.measures, ceA.data(), ceB.data(), miA.data(), miB.data());
    });
}

/// The specific-information maps I2_A, I2_B, I3_A, I3_B (SPEC 11) from their tables (made
/// once, untimed), re-executed into the same output buffers: the pass the filter adds for
/// MI2 ... NMI3, apart from the CE/MI maps. Args: workload, threads.
void BM_SpecificInformationMaps(benchmark::State& state)
{
  const Workload& w = workload(static_cast<int>(state.range(0)));
  setThreadCount(static_cast<int>(state.range(1)));
  const int64_t n = w.shape.voxelCount();
  Channel c;
  c.compute(w);
  computeSpecificInformations(c.joint, c.measures);
  std::vector<float> i2A(n), i2B(n), i3A(n), i3B(n);
  // Re-executions reuse every buffer.
  timeReExecutions(state,
    w,
    false,
    [&]
    {
      mapSpecificInformationsToVoxels(
        c.qa, c.qb, c.measures, i2A.data(), i2B.data(), i3A.data(), i3B.data());
    });
}

/// Higher-order maps of one model (T1): block histogram built, then the ER map, the EE map
/// or both. Args: workload, threads, bins, which (0: ER, 1: EE, 2: both), cold (1: the
/// table memory that earlier histograms left for reuse is given back before each
/// iteration, untimed, so every iteration pays the first touch of fresh pages, as the first
/// histogram of a process does). Quantization is outside the timed loop.
void BM_HigherOrder(benchmark::State& state)
{
  const Workload& w = workload(static_cast<int>(state.range(0)));
  setThreadCount(static_cast<int>(state.range(1)));
  const int bins = static_cast<int>(state.range(2));
  const int which = static_cast<int>(state.range(3));
  const bool cold = state.range(4) != 0;
  const int64_t n = w.shape.voxelCount();
  QuantizedModel q;
  quantize(w.a.data(), w.overlap.data(), n, bins, q);
  std::vector<float> er(which != 1 ? n : 0), ee(which != 0 ? n : 0);
  uint64_t tableBytes = 0, triples = 0;
  for (auto _ : state)
  {
    if (cold)
    {
      state.PauseTiming();
      releaseRetainedMemory();
      state.ResumeTiming();
    }
    BlockHistogram h;
    h.build(q, w.shape);
    computeHigherOrderMaps(
      q, w.shape, h, er.empty() ? nullptr : er.data(), ee.empty() ? nullptr : ee.data(), nullptr);
    tableBytes = h.memoryBytes();
    triples = h.distinctTriples();
    benchmark::ClobberMemory();
  }
  state.counters["table_bytes"] = static_cast<double>(tableBytes);
  state.counters["distinct_triples"] = static_cast<double>(triples);
  setLabel(state, w);
}

/// ITK 5.2 Mattes MI, GetValue() only: thesis-size pair, 256 bins, all voxels, identity.
void BM_ItkMattesGetValue(benchmark::State& state)
{
  const Workload& w = workload(0);
  const int threads = static_cast<int>(state.range(0));
  itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(threads);
  auto makeImage = [&](const std::vector<int16_t>& v)
  {
    auto image = FloatImage::New();
    FloatImage::RegionType region;
    FloatImage::SizeType size = { { static_cast<itk::SizeValueType>(w.shape.nx),
      static_cast<itk::SizeValueType>(w.shape.ny),
      static_cast<itk::SizeValueType>(w.shape.nz) } };
    region.SetSize(size);
    image->SetRegions(region);
    image->SetSpacing(w.spacing);
    image->SetOrigin(w.origin);
    image->Allocate();
    std::copy(v.begin(), v.end(), image->GetBufferPointer());
    return image;
  };
  auto fixed = makeImage(w.a);
  auto moving = makeImage(w.b);
  using Metric = itk::MattesMutualInformationImageToImageMetricv4<FloatImage, FloatImage>;
  auto metric = Metric::New();
  metric->SetNumberOfHistogramBins(256);
  metric->SetUseSampledPointSet(false);
  metric->SetFixedImage(fixed);
  metric->SetMovingImage(moving);
  metric->SetFixedTransform(itk::IdentityTransform<double, 3>::New());
  metric->SetMovingTransform(itk::IdentityTransform<double, 3>::New());
  metric->SetMaximumNumberOfWorkUnits(threads);
  metric->Initialize();
  double value = 0;
  for (auto _ : state)
  {
    value = metric->GetValue();
    benchmark::DoNotOptimize(value);
  }
  state.counters["mattes_value"] = value;
  setLabel(state, w);
}

/// The stages of a decision-only re-execution, each alone, on the thesis-size pair at 256
/// bins with the real CE maps (built once, untimed). Args: threads, stage (0: decideSource
/// MCE on the raw CE maps, 1: decideSource NMER's rule (A when M_A > M_B) on the normalized
/// maps, 2: decideSource CEMTT (reference A, T = 1 bit), 3: composeFused on the int16
/// values with both outputs, 4: normalizeAndCollapse of CE_A without collapse, 5: the
/// same with CollapseMin 10 %, 6: the same with CollapseMax 10 %). The filter runs stage 4
/// (or 5/6) twice, one decideSource and one composeFused per execution.
void BM_FusionStage(benchmark::State& state)
{
  const Workload& w = workload(0);
  setThreadCount(static_cast<int>(state.range(0)));
  const int stage = static_cast<int>(state.range(1));
  const int64_t n = w.shape.voxelCount();
  static Channel channel; // its tables are made once, untimed
  const QuantizedModel& qa = channel.qa;
  const QuantizedModel& qb = channel.qb;
  static std::vector<float> ceA, ceB, nA, nB;
  static std::vector<uint8_t> source;
  if (ceA.empty())
  {
    channel.compute(w);
    ceA.resize(n);
    ceB.resize(n);
    nA.resize(n);
    nB.resize(n);
    source.resize(n);
    mapChannelMeasuresToVoxels(qa, qb, channel.measures, ceA.data(), ceB.data(), nullptr, nullptr);
    normalizeAndCollapse(ceA.data(), n, 0.0, 0.0, nA.data());
    normalizeAndCollapse(ceB.data(), n, 0.0, 0.0, nB.data());
    FusionParameters p;
    p.strategy = FusionStrategy::MCE;
    decideSource(p, ceA.data(), ceB.data(), qa, qb, source.data());
  }
  std::vector<float> fused(n), out(n);
  std::vector<uint8_t> decided(n), redGreen(3 * static_cast<size_t>(n));
  FusionParameters p;
  p.strategy = stage == 0 ? FusionStrategy::MCE
    : stage == 1          ? FusionStrategy::NMER
                          : FusionStrategy::CEMTT;
  p.threshold = 1.0;
  auto body = [&]
  {
    switch (stage)
    {
      case 0:
        decideSource(p, ceA.data(), ceB.data(), qa, qb, decided.data());
        break;
      case 1:
        decideSource(p, nA.data(), nB.data(), qa, qb, decided.data());
        break;
      case 2:
        decideSource(p, ceA.data(), ceB.data(), qa, qb, decided.data());
        break;
      case 3:
        composeFused(w.a.data(), w.b.data(), qa, qb, source.data(), n, fused.data(),
          redGreen.data());
        break;
      default:
        normalizeAndCollapse(ceA.data(), n, stage == 5 ? 10.0 : 0.0, stage == 6 ? 10.0 : 0.0,
          out.data());
        break;
    }
  };
  timeReExecutions(state, w, true, body); // the first, untimed: first touch of the output pages
}

/// The workload as two vtkImageData on one grid (A = T1, B = FLAIR), arrays borrowed from
/// the workload (no copy), each behind a trivial producer as a pipeline source.
struct FusionInputs
{
  vtkSmartPointer<vtkTrivialProducer> a, b;
};

vtkSmartPointer<vtkImageData> imageOf(const Workload& w, const std::vector<int16_t>& v,
  const char* name)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(static_cast<int>(w.shape.nx), static_cast<int>(w.shape.ny),
    static_cast<int>(w.shape.nz));
  image->SetSpacing(w.spacing);
  image->SetOrigin(w.origin);
  auto array = vtkSmartPointer<vtkShortArray>::New();
  array->SetName(name);
  array->SetArray(const_cast<int16_t*>(v.data()), static_cast<vtkIdType>(v.size()), 1);
  image->GetPointData()->SetScalars(array);
  return image;
}

const FusionInputs& fusionInputs(int which)
{
  static std::map<int, FusionInputs> cache;
  auto found = cache.find(which);
  if (found != cache.end())
  {
    return found->second;
  }
  const Workload& w = workload(which);
  FusionInputs in;
  in.a = vtkSmartPointer<vtkTrivialProducer>::New();
  in.b = vtkSmartPointer<vtkTrivialProducer>::New();
  in.a->SetOutput(imageOf(w, w.a, "T1"));
  in.b->SetOutput(imageOf(w, w.b, "FLAIR"));
  return cache.emplace(which, std::move(in)).first->second;
}

/// Marks both inputs modified: the next Update recomputes every measure (the filter's
/// cache keys on the inputs' modification times) into the arrays it already holds.
void touchInputs(const FusionInputs& in)
{
  for (vtkTrivialProducer* p : { in.a.Get(), in.b.Get() })
  {
    vtkImageData* image = vtkImageData::SafeDownCast(p->GetOutputDataObject(0));
    image->GetPointData()->GetScalars()->Modified();
    image->Modified();
  }
}

vtkSmartPointer<vtkInformationFusion> makeFusion(const FusionInputs& in, int strategy, int threads)
{
  auto f = vtkSmartPointer<vtkInformationFusion>::New();
  f->SetInputAConnection(in.a->GetOutputPort());
  f->SetInputBConnection(in.b->GetOutputPort());
  f->SetStrategy(strategy);
  f->SetBins(256);
  f->SetNumberOfThreads(threads);
  return f;
}

bool measureCacheHit(vtkInformationFusion* f)
{
  vtkDataArray* hit = f->GetOutput()->GetFieldData()->GetArray("MeasureCacheHit");
  return hit && hit->GetTuple1(0) == 1.0;
}

/// Whole InformationFusion filter, first execution: a fresh filter each iteration, so every
/// measure and output array is new. Between iterations (untimed) the previous filter is
/// deleted and malloc_trim hands its freed memory back to the system, so that the new
/// arrays pay their first-touch page faults as in a fresh process. Args: workload,
/// threads, strategy (vtkInformationFusion::Strategies).
void BM_FusionFirstExecution(benchmark::State& state)
{
  const FusionInputs& in = fusionInputs(static_cast<int>(state.range(0)));
  const int threads = static_cast<int>(state.range(1));
  const int strategy = static_cast<int>(state.range(2));
  vtkSmartPointer<vtkInformationFusion> f;
  for (auto _ : state)
  {
    state.PauseTiming();
    f = nullptr;
    malloc_trim(0);
    touchInputs(in);
    state.ResumeTiming();
    f = makeFusion(in, strategy, threads);
    f->Update();
  }
  if (measureCacheHit(f))
  {
    state.SkipWithError("a fresh filter reported a cache hit");
  }
  state.counters["voxels"] = static_cast<double>(workload(static_cast<int>(state.range(0))).shape.voxelCount());
}

/// Whole filter, re-executed after its inputs changed: every measure recomputed, into the
/// output and measure arrays of the previous execution. Args as above.
void BM_FusionReExecution(benchmark::State& state)
{
  const FusionInputs& in = fusionInputs(static_cast<int>(state.range(0)));
  auto f = makeFusion(in, static_cast<int>(state.range(2)), static_cast<int>(state.range(1)));
  f->Update();
  const int runsBefore = f->GetQuantizationRuns();
  for (auto _ : state)
  {
    state.PauseTiming();
    touchInputs(in);
    state.ResumeTiming();
    f->Update();
  }
  if (f->GetQuantizationRuns() - runsBefore != static_cast<int>(state.iterations()))
  {
    state.SkipWithError("the measures were not recomputed at every iteration");
  }
  state.counters["voxels"] = static_cast<double>(workload(static_cast<int>(state.range(0))).shape.voxelCount());
}

/// Whole filter, re-executed after only a decision parameter changed: the measures come
/// from the filter's cache (checked: MeasureCacheHit = 1 and no stage re-ran), and the
/// normalization, collapse, decision and fused output are recomputed. Args: workload,
/// threads, strategy, change (0: Strategy toggled within the measure, MCE <-> NMCE or
/// NMER <-> MER; 1: CollapseMinA and CollapseMaxB toggled 0 <-> 10 %; 2: Threshold;
/// 3: CollapseMinA and CollapseMaxB set to a new percentage every time, 1 % to 20 % by
/// 0.5 %, as when a slider is dragged: no normalized map and no cut can be reused, only
/// the raw maps' statistics).
void BM_FusionDecisionOnly(benchmark::State& state)
{
  const FusionInputs& in = fusionInputs(static_cast<int>(state.range(0)));
  const int strategy = static_cast<int>(state.range(2));
  const int change = static_cast<int>(state.range(3));
  auto f = makeFusion(in, strategy, static_cast<int>(state.range(1)));
  touchInputs(in);
  f->Update();
  if (change == 4)
  {
    // AUTO's rule is fitted at the first switch and kept: that switch is timed apart, by
    // BM_FusionFirstSwitchToAuto.
    f->SetStrategy(vtkInformationFusion::AUTO);
    f->Update();
    f->SetStrategy(strategy);
    f->Update();
  }
  const int runs =
    f->GetQuantizationRuns() + f->GetChannelMeasureRuns() + f->GetHigherOrderRuns();
  // The other strategy of the same measure.
  const int partner = strategy == vtkInformationFusion::MCE ? vtkInformationFusion::NMCE
    : strategy == vtkInformationFusion::NMER                ? vtkInformationFusion::MER
                                                            : strategy;
  int64_t i = 0;
  bool allHits = true;
  const long faults = minorFaults();
  for (auto _ : state)
  {
    const bool odd = (i++ % 2) == 0;
    switch (change)
    {
      case 0:
        f->SetStrategy(odd ? partner : strategy);
        break;
      case 1:
        f->SetCollapseMinA(odd ? 10.0 : 0.0);
        f->SetCollapseMaxB(odd ? 10.0 : 0.0);
        break;
      case 4: // to and from AUTO (its rule, fitted at the first switch, is kept)
        f->SetStrategy(odd ? vtkInformationFusion::AUTO : vtkInformationFusion::MCE);
        break;
      case 3:
      {
        const double percent = 1.0 + 0.5 * static_cast<double>(i % 39);
        f->SetCollapseMinA(percent);
        f->SetCollapseMaxB(percent);
        break;
      }
      default:
        f->SetThreshold(odd ? 0.5 : 1.0);
        break;
    }
    f->Update();
    allHits = allHits && measureCacheHit(f);
  }
  if (!allHits ||
    f->GetQuantizationRuns() + f->GetChannelMeasureRuns() + f->GetHigherOrderRuns() != runs)
  {
    state.SkipWithError("a decision-only change recomputed a measure");
  }
  setFaults(state, faults);
  state.counters["voxels"] = static_cast<double>(workload(static_cast<int>(state.range(0))).shape.voxelCount());
}

/// The first switch to AUTO after a first execution with another strategy: the measures
/// come from the cache, and AUTO's rule is fitted to the cached joint histogram. Each
/// iteration starts from a fresh filter (not timed). Args: workload, threads, strategy.
void BM_FusionFirstSwitchToAuto(benchmark::State& state)
{
  const FusionInputs& in = fusionInputs(static_cast<int>(state.range(0)));
  bool allHits = true;
  for (auto _ : state)
  {
    state.PauseTiming();
    auto f = makeFusion(in, static_cast<int>(state.range(2)), static_cast<int>(state.range(1)));
    touchInputs(in);
    f->Update();
    state.ResumeTiming();
    f->SetStrategy(vtkInformationFusion::AUTO);
    f->Update();
    allHits = allHits && measureCacheHit(f);
    state.PauseTiming();
    f = nullptr;
    state.ResumeTiming();
  }
  if (!allHits)
  {
    state.SkipWithError("the switch to AUTO recomputed a measure");
  }
}

/// What the ranges every output array carries (issue 14: vtkFusionOutput::CacheRanges, so
/// that ParaView's data information makes no pass) cost at most in an execution: each point
/// array of a fused output (inputs, raw and normalized maps, Fused, Source, FusedRedGreen)
/// measured again. An execution measures only the arrays it wrote, and keeps the ranges of
/// the inputs and unchanged maps. Args: workload, threads, strategy.
void BM_OutputRanges(benchmark::State& state)
{
  const FusionInputs& in = fusionInputs(static_cast<int>(state.range(0)));
  auto f = makeFusion(in, static_cast<int>(state.range(2)), static_cast<int>(state.range(1)));
  f->Update();
  vtkPointData* pd = f->GetOutput()->GetPointData();
  setThreadCount(static_cast<int>(state.range(1)));
  double values = 0;
  for (int i = 0; i < pd->GetNumberOfArrays(); ++i)
  {
    values += static_cast<double>(pd->GetArray(i)->GetNumberOfValues());
  }
  for (auto _ : state)
  {
    for (int i = 0; i < pd->GetNumberOfArrays(); ++i)
    {
      vtkFusionOutput::CacheRanges(pd->GetArray(i));
    }
  }
  setThreadCount(0);
  state.counters["arrays"] = pd->GetNumberOfArrays();
  state.counters["values"] = values;
}

/// The peer: what ParaView's data information costs VTK on the same arrays without the
/// cache (GetRange and GetFiniteRange of every component, and of the magnitude for
/// several components, on fresh copies; VTK's SMP backend as the environment sets it).
void BM_OutputRangesVtk(benchmark::State& state)
{
  const FusionInputs& in = fusionInputs(static_cast<int>(state.range(0)));
  auto f = makeFusion(in, static_cast<int>(state.range(1)), 1);
  f->Update();
  vtkPointData* pd = f->GetOutput()->GetPointData();
  for (auto _ : state)
  {
    state.PauseTiming();
    std::vector<vtkSmartPointer<vtkDataArray>> fresh;
    for (int i = 0; i < pd->GetNumberOfArrays(); ++i)
    {
      vtkSmartPointer<vtkDataArray> copy;
      copy.TakeReference(pd->GetArray(i)->NewInstance());
      copy->DeepCopy(pd->GetArray(i));
      copy->Modified(); // no cached range
      copy->GetInformation()->Remove(vtkDataArray::L2_NORM_FINITE_RANGE());
      fresh.push_back(copy);
    }
    state.ResumeTiming();
    for (vtkDataArray* array : fresh)
    {
      const int nc = array->GetNumberOfComponents();
      double range[2];
      for (int c = nc > 1 ? -1 : 0; c < nc; ++c)
      {
        array->GetRange(range, c);
        array->GetFiniteRange(range, c);
      }
    }
  }
}

/// SPEC 11's foreground alone at thesis size: both models' levels and the fill from the
/// boundary (what Foreground 'Automatic' adds to a first execution). Args: threads.
void BM_Foreground(benchmark::State& state)
{
  const Workload& w = workload(0);
  setThreadCount(static_cast<int>(state.range(0)));
  std::vector<uint8_t> low(w.a.size()), foreground(w.a.size());
  int64_t count = 0;
  for (auto _ : state)
  {
    std::fill(low.begin(), low.end(), uint8_t(1));
    markBackgroundLevel(w.a.data(), w.overlap.data(), w.shape, low.data());
    markBackgroundLevel(w.b.data(), w.overlap.data(), w.shape, low.data());
    count = fillBackgroundFromBoundary(low.data(), w.shape, foreground.data());
    benchmark::DoNotOptimize(count);
  }
  setThreadCount(0);
  state.counters["foreground"] = static_cast<double>(count) / static_cast<double>(w.a.size());
  setLabel(state, w);
}

/// AUTO's rule alone: the EM fit to the thesis workload's foreground joint histogram at 256
/// bins (what the first switch to AUTO adds). Args: threads.
void BM_AutoRuleFit(benchmark::State& state)
{
  const Workload& w = workload(0);
  setThreadCount(static_cast<int>(state.range(0)));
  std::vector<uint8_t> low(w.a.size(), 1), valid(w.a.size());
  markBackgroundLevel(w.a.data(), w.overlap.data(), w.shape, low.data());
  markBackgroundLevel(w.b.data(), w.overlap.data(), w.shape, low.data());
  fillBackgroundFromBoundary(low.data(), w.shape, valid.data());
  for (size_t v = 0; v < valid.size(); ++v)
  {
    valid[v] = static_cast<uint8_t>(valid[v] & w.overlap[v]);
  }
  QuantizedModel qa, qb;
  quantize(w.a.data(), valid.data(), static_cast<int64_t>(w.a.size()), 256, qa);
  quantize(w.b.data(), valid.data(), static_cast<int64_t>(w.b.size()), 256, qb);
  JointHistogram joint;
  computeJointHistogram(qa, qb, joint);
  size_t cells = 0;
  for (uint64_t n : joint.counts)
  {
    cells += n ? 1 : 0;
  }
  int steps = 0;
  for (auto _ : state)
  {
    AutoFusionRule rule = fitAutoRule(joint);
    benchmark::DoNotOptimize(rule.shareFromB);
    steps = rule.iterations;
  }
  setThreadCount(0);
  state.counters["cells"] = static_cast<double>(cells);
  state.counters["steps"] = steps;
}

void fusionArgs(benchmark::internal::Benchmark* b)
{
  b->ArgNames({ "size", "threads", "strategy" });
  for (int t : { 1, 2 })
  {
    for (int strategy : { vtkInformationFusion::MCE, vtkInformationFusion::NMER,
           vtkInformationFusion::MI2, vtkInformationFusion::AUTO })
    {
      b->Args({ 0, t, strategy });
    }
  }
}

void decisionArgs(benchmark::internal::Benchmark* b)
{
  b->ArgNames({ "size", "threads", "strategy", "change" });
  for (int t : { 1, 2 })
  {
    for (int strategy : { vtkInformationFusion::MCE, vtkInformationFusion::NMER })
    {
      for (int change : { 0, 1, 2, 3 })
      {
        b->Args({ 0, t, strategy, change });
      }
    }
    b->Args({ 0, t, vtkInformationFusion::MCE, 4 });
  }
}

void channelArgs(benchmark::internal::Benchmark* b)
{
  b->ArgNames({ "size", "threads" });
  for (int size : { 0, 1 })
  {
    for (int t : { 1, 2 })
    {
      b->Args({ size, t });
    }
  }
}

void higherOrderArgs(benchmark::internal::Benchmark* b)
{
  b->ArgNames({ "size", "threads", "bins", "maps", "cold" });
  for (int t : { 1, 2 })
  {
    for (int bins : { 16, 64, 256, 1024 })
    {
      for (int which : { 0, 1 })
      {
        b->Args({ 0, t, bins, which, 0 });
      }
    }
    b->Args({ 0, t, 256, 0, 1 }); // ER with fresh table memory
    b->Args({ 0, t, 1024, 0, 1 });
    b->Args({ 1, t, 256, 0, 0 }); // 8x, ER and EE at 256 bins
    b->Args({ 1, t, 256, 1, 0 });
  }
}

} // namespace

// Every benchmark here is timed on the wall clock (the work is multi-threaded), in ms.
#define INFOFUSION_BENCHMARK(function)                                                             \
  BENCHMARK(function)->UseRealTime()->Unit(benchmark::kMillisecond)

INFOFUSION_BENCHMARK(BM_ChannelTables)->Apply(channelArgs);
INFOFUSION_BENCHMARK(BM_ChannelPiece)
  ->ArgNames({ "size", "threads", "piece" })
  ->ArgsProduct({ { 0, 1 }, { 1 }, { 0, 1, 2, 3 } });
INFOFUSION_BENCHMARK(BM_ChannelMaps)->Apply(channelArgs);
INFOFUSION_BENCHMARK(BM_SpecificInformationMaps)->Apply(channelArgs);
INFOFUSION_BENCHMARK(BM_HigherOrder)->Apply(higherOrderArgs);
INFOFUSION_BENCHMARK(BM_FusionFirstExecution)->Apply(fusionArgs);
// Clinical size (issue 14, item 5: NMER at most 6 s at 2 threads): one iteration, since
// one takes seconds (and building the workload as long).
INFOFUSION_BENCHMARK(BM_FusionFirstExecution)
  ->ArgNames({ "size", "threads", "strategy" })
  ->Args({ 2, 2, vtkInformationFusion::NMER })
  ->Iterations(1);
INFOFUSION_BENCHMARK(BM_FusionReExecution)->Apply(fusionArgs);
INFOFUSION_BENCHMARK(BM_FusionDecisionOnly)->Apply(decisionArgs);
INFOFUSION_BENCHMARK(BM_FusionFirstSwitchToAuto)
  ->ArgNames({ "size", "threads", "strategy" })
  ->ArgsProduct({ { 0 }, { 1, 2 }, { vtkInformationFusion::MCE } });
INFOFUSION_BENCHMARK(BM_OutputRanges)
  ->ArgNames({ "size", "threads", "strategy" })
  ->ArgsProduct({ { 0, 1 }, { 1, 2 }, { vtkInformationFusion::AUTO } });
INFOFUSION_BENCHMARK(BM_OutputRangesVtk)
  ->ArgNames({ "size", "strategy" })
  ->Args({ 0, vtkInformationFusion::AUTO })
  ->Iterations(1);
INFOFUSION_BENCHMARK(BM_Foreground)->ArgName("threads")->Arg(1)->Arg(2);
INFOFUSION_BENCHMARK(BM_AutoRuleFit)->ArgName("threads")->Arg(1)->Arg(2);
INFOFUSION_BENCHMARK(BM_FusionStage)
  ->ArgNames({ "threads", "stage" })
  ->ArgsProduct({ { 1, 2 }, { 0, 1, 2, 3, 4, 5, 6 } });
INFOFUSION_BENCHMARK(BM_ItkMattesGetValue)->ArgName("threads")->Arg(1)->Arg(2);

namespace
{
long maxRssKiB()
{
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

/// `--peak-rss=<bins>`: in this fresh process, the peak resident set of one ER+EE
/// computation (block histogram and both maps of T1, thesis size), beside the peak before it
/// (the workload and its sources). One JSON line.
int peakRss(int bins)
{
  const Workload& w = workload(0);
  const int64_t n = w.shape.voxelCount();
  QuantizedModel q;
  quantize(w.a.data(), w.overlap.data(), n, bins, q);
  const long before = maxRssKiB();
  std::vector<float> er(n), ee(n);
  BlockHistogram h;
  h.build(q, w.shape);
  computeHigherOrderMaps(q, w.shape, h, er.data(), ee.data(), nullptr);
  const long after = maxRssKiB();
  std::cout << "{\"peak_rss\": {\"bins\": " << bins << ", \"voxels\": " << n
            << ", \"maxrss_before_kib\": " << before << ", \"maxrss_after_kib\": " << after
            << ", \"table_bytes\": " << h.memoryBytes() << "}}" << std::endl;
  return 0;
}
} // namespace

int main(int argc, char** argv)
{
  for (int i = 1; i < argc; ++i)
  {
    if (std::strncmp(argv[i], "--peak-rss=", 11) == 0)
    {
      return peakRss(std::atoi(argv[i] + 11));
    }
    if (std::strcmp(argv[i], "--write-workloads") == 0)
    {
      return writeWorkloads();
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv))
  {
    return 1;
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
