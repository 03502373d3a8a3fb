// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file BlockHistogram.h
/// SPEC section 4: the triple histogram P3 of 3-voxel blocks along every grid axis,
/// read in both directions, and its pair marginals P12, P13 (P23(v,w) = P12(w,v) by the
/// symmetry P3(u,v,w) = P3(w,v,u)). Counts, not probabilities: every ratio the maps need
/// is a ratio of counts over the same total.
///
/// The triple table is sparse (memory in proportion to the distinct triples, never N^3),
/// keyed on the canonical orientation (min(u,w), v, max(u,w)).
#include "GridShape.h"
#include "Quantization.h"

#include <cstdint>
#include <memory>
#include <vector>

namespace infofusion
{

/// The big table buffers (1 MiB and more) of a histogram are not given back to the system
/// when it is destroyed: up to kRetainedMemoryLimit bytes of them are kept, and the next
/// histogram's tables reuse them (cleared with memset). On this project's VMs the first
/// touch of fresh memory costs about 2 ms per MB, more than the counting, so a histogram
/// built after another one (model B after model A, a re-execution) runs much faster.
/// releaseRetainedMemory() gives them back; retainedMemoryBytes() says how much is kept.
constexpr uint64_t kRetainedMemoryLimit = uint64_t(1) << 30;
void releaseRetainedMemory();
uint64_t retainedMemoryBytes();

class Reduction;

/// The voxels of `shape` whose blocks one process counts, [x0, x1) x [y0, y1) x [z0, z1):
/// a block is counted where its first voxel (lowest index) lies. In a distributed run the
/// processes' regions tile the grid, and each process's shape also holds the ghost voxels
/// its blocks reach into, so every block of the whole grid is counted exactly once.
struct CountRegion
{
  int64_t x0 = 0, x1 = 0, y0 = 0, y1 = 0, z0 = 0, z1 = 0;
  static CountRegion whole(const GridShape& shape)
  {
    return CountRegion{ 0, shape.nx, 0, shape.ny, 0, shape.nz };
  }
};

class BlockHistogram
{
public:
  BlockHistogram();
  ~BlockHistogram();
  BlockHistogram(BlockHistogram&&) noexcept;
  BlockHistogram& operator=(BlockHistogram&&) noexcept;

  /// Counts every block lying fully in the valid region of `model` on `shape`, and
  /// precomputes the per-triple log terms the maps need (BlockHistogramTables.h). Uses
  /// threadCount() threads; the counts do not depend on it.
  /// Throws std::invalid_argument if the model's size does not match the shape, if its bin
  /// count is outside [kMinBins, kMaxBins], or if a bin is >= N and not kInvalidBin.
  void build(const QuantizedModel& model, const GridShape& shape);
  /// The same over the blocks starting in `region` only, then, when `reduction` stands for
  /// several processes, merged with every other process's counts (collective): the tables
  /// are then those of the whole grid, bit for bit, on every process.
  void build(const QuantizedModel& model, const GridShape& shape, const CountRegion& region,
    Reduction* reduction);

  int binCount() const;
  /// Sum of P3 over all triples: twice the number of blocks (both directions).
  uint64_t total() const;
  uint64_t tripleCount(int u, int v, int w) const;
  /// P12(u,v) = sum_w P3(u,v,w)
  uint64_t pairCount12(int u, int v) const;
  /// P23(v,w) = sum_u P3(u,v,w)
  uint64_t pairCount23(int v, int w) const;
  /// P13(u,w) = sum_v P3(u,v,w), the pair at distance 2.
  uint64_t pairCount13(int u, int w) const;
  /// Stored (canonical) triples and the bytes all tables hold (about 45 to 90 bytes per
  /// canonical triple, plus the pair tables: dense N x N up to N = 1024, sparse above).
  /// The query functions return 0 outside [0, N) and before build().
  uint64_t distinctTriples() const;
  uint64_t memoryBytes() const;

  /// Implementation detail, exposed for HigherOrderMeasures.
  struct Tables;
  const Tables& tables() const;

private:
  std::unique_ptr<Tables> tables_;
};

} // namespace infofusion
