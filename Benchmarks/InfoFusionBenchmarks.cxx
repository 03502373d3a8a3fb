// SPDX-License-Identifier: BSD-3-Clause
/// \file InfoFusionBenchmarks.cxx
/// Timings of the core measures on real data: stroke_T1 and stroke_FLAIR resampled
/// trilinearly onto the thesis's grid (512x512x29 = 7.6 M voxels, "thesis") and onto
/// 1024x1024x58 ("8x"), rounded to int16. The workloads are built once, outside the timed
/// loops. Peer: ITK's Mattes mutual information (GetValue) on the thesis-size pair.
/// Data: $INFOFUSION_DATA_DIR, default ../shared/data beside the repository.
/// The thesis-size arrays are also written to $INFOFUSION_BENCH_DIR (default /tmp) as raw
/// int16 for Benchmarks/numpy_peer.py.
#include "BlockHistogram.h"
#include "ChannelMeasures.h"
#include "GridGeometry.h"
#include "HigherOrderMeasures.h"
#include "JointHistogram.h"
#include "ParallelFor.h"
#include "Quantization.h"
#include "TrilinearResampler.h"

#include <itkIdentityTransform.h>
#include <itkImage.h>
#include <itkImageFileReader.h>
#include <itkMattesMutualInformationImageToImageMetricv4.h>
#include <itkMultiThreaderBase.h>
#include <itkNiftiImageIO.h>

#include <benchmark/benchmark.h>

#include <sys/resource.h>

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

/// One resampled pair: int16 values (rounded), 1 where the point lies inside the source.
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
    values[i] = std::isfinite(v) ? static_cast<int16_t>(std::lround(v)) : int16_t(0);
  }
}

void writeRaw(const std::vector<int16_t>& v, const std::string& path)
{
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * 2));
}

/// 0: thesis size (512x512x29), 1: 8x (1024x1024x58). Built once per process.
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
  w.shape = which == 0 ? GridShape{ 512, 512, 29 } : GridShape{ 1024, 1024, 58 };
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
  if (which == 0)
  {
    const char* dir = std::getenv("INFOFUSION_BENCH_DIR");
    const std::string base = std::string(dir ? dir : "/tmp") + "/infofusion_thesis_";
    writeRaw(w.a, base + "T1.i16");
    writeRaw(w.b, base + "FLAIR.i16");
    std::ofstream(base + "shape.txt")
      << w.shape.nx << " " << w.shape.ny << " " << w.shape.nz << "\n";
  }
  return cache.emplace(which, std::move(w)).first->second;
}

void setLabel(benchmark::State& state, const Workload& w)
{
  state.counters["voxels"] = static_cast<double>(w.shape.voxelCount());
}

/// CE+MI tables: quantize both, joint histogram, per-intensity tables. Args: workload, threads.
void BM_ChannelTables(benchmark::State& state)
{
  const Workload& w = workload(static_cast<int>(state.range(0)));
  setThreadCount(static_cast<int>(state.range(1)));
  const int64_t n = w.shape.voxelCount();
  QuantizedModel qa, qb;
  JointHistogram joint;
  ChannelMeasures measures;
  auto body = [&]
  {
    quantize(w.a.data(), w.overlap.data(), n, 256, qa);
    quantize(w.b.data(), w.overlap.data(), n, 256, qb);
    computeJointHistogram(qa, qb, joint);
    computeChannelMeasures(joint, measures);
    benchmark::DoNotOptimize(measures.mutualInformation);
  };
  body(); // untimed: the bin arrays' first-touch page faults belong to a first execution
  for (auto _ : state)
  {
    body();
  }
  setLabel(state, w);
}

/// CE+MI tables and the four voxel maps, re-executed into the same output buffers.
void BM_ChannelMaps(benchmark::State& state)
{
  const Workload& w = workload(static_cast<int>(state.range(0)));
  setThreadCount(static_cast<int>(state.range(1)));
  const int64_t n = w.shape.voxelCount();
  QuantizedModel qa, qb;
  JointHistogram joint;
  ChannelMeasures measures;
  std::vector<float> ceA(n), ceB(n), miA(n), miB(n);
  auto body = [&]
  {
    quantize(w.a.data(), w.overlap.data(), n, 256, qa);
    quantize(w.b.data(), w.overlap.data(), n, 256, qb);
    computeJointHistogram(qa, qb, joint);
    computeChannelMeasures(joint, measures);
    mapChannelMeasuresToVoxels(qa, qb, measures, ceA.data(), ceB.data(), miA.data(), miB.data());
    benchmark::ClobberMemory();
  };
  body(); // untimed first execution: re-executions reuse every buffer
  for (auto _ : state)
  {
    body();
  }
  setLabel(state, w);
}

/// Higher-order maps of one model (T1): block histogram built, then the ER map, the EE map
/// or both. Args: workload, threads, bins, which (0: ER, 1: EE, 2: both). Quantization is
/// outside the timed loop.
void BM_HigherOrder(benchmark::State& state)
{
  const Workload& w = workload(static_cast<int>(state.range(0)));
  setThreadCount(static_cast<int>(state.range(1)));
  const int bins = static_cast<int>(state.range(2));
  const int which = static_cast<int>(state.range(3));
  const int64_t n = w.shape.voxelCount();
  QuantizedModel q;
  quantize(w.a.data(), w.overlap.data(), n, bins, q);
  std::vector<float> er(which != 1 ? n : 0), ee(which != 0 ? n : 0);
  uint64_t tableBytes = 0, triples = 0;
  for (auto _ : state)
  {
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
  b->ArgNames({ "size", "threads", "bins", "maps" });
  for (int t : { 1, 2 })
  {
    for (int bins : { 16, 64, 256, 1024 })
    {
      for (int which : { 0, 1 })
      {
        b->Args({ 0, t, bins, which });
      }
    }
    b->Args({ 1, t, 256, 0 }); // 8x, ER at 256 bins
  }
}

} // namespace

BENCHMARK(BM_ChannelTables)->Apply(channelArgs)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ChannelMaps)->Apply(channelArgs)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_HigherOrder)->Apply(higherOrderArgs)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ItkMattesGetValue)
  ->ArgName("threads")
  ->Arg(1)
  ->Arg(2)
  ->UseRealTime()
  ->Unit(benchmark::kMillisecond);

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
