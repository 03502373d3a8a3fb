// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file Reduction.h
/// How the core combines statistics across the processes of a distributed run (ParaView's
/// MPI engine: each rank holds a sub-box of the grid). Every measure is built from integer
/// counts or from minima and maxima, so the combination is exact and a distributed run
/// gives bit for bit the serial result. The VTK layer implements this over
/// vtkMultiProcessController; the core stays MPI-free.
///
/// Every function is collective: all processes must call the same ones in the same order.
#include <cstdint>
#include <vector>

namespace infofusion
{

class Reduction
{
public:
  virtual ~Reduction() = default;
  virtual int processCount() const = 0;
  /// This process's index, 0 to processCount() - 1.
  virtual int processIndex() const = 0;
  /// In place: every process ends with the element-wise sum (or min, max) over processes.
  virtual void sum(uint64_t* values, int64_t count) = 0;
  virtual void minimum(double* values, int64_t count) = 0;
  virtual void maximum(double* values, int64_t count) = 0;
  /// Every process's `local`, concatenated in process order, on every process.
  virtual std::vector<uint64_t> gather(const std::vector<uint64_t>& local) = 0;
};

/// The only process: every reduction is the identity.
class SerialReduction final : public Reduction
{
public:
  int processCount() const override { return 1; }
  int processIndex() const override { return 0; }
  void sum(uint64_t*, int64_t) override {}
  void minimum(double*, int64_t) override {}
  void maximum(double*, int64_t) override {}
  std::vector<uint64_t> gather(const std::vector<uint64_t>& local) override { return local; }
};

/// True when `reduction` stands for more than one process.
inline bool isDistributed(const Reduction* reduction)
{
  return reduction && reduction->processCount() > 1;
}

} // namespace infofusion
