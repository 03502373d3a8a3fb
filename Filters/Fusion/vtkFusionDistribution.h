// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkFusionDistribution
 * @brief   one rank's share of a fusion run on ParaView's MPI engine
 *
 * When pvbatch or pvserver runs on several MPI ranks, each rank's pipeline asks for piece
 * p of n. The fusion filters then work on sub-extents: each rank reads its piece grown by
 * the ghost voxels its measures reach (2 for the block measures), counts the voxels it owns
 * (the pieces' shared faces go to the lower piece), and combines every histogram, range and
 * quantile with the other ranks through the global vtkMultiProcessController. The counts
 * are integers, so the gathered output equals the serial one bit for bit.
 *
 * Implements the core's infofusion::Reduction over the controller. Not wrapped.
 */
#ifndef vtkFusionDistribution_h
#define vtkFusionDistribution_h

#include "Reduction.h"

#include <cstdint>
#include <string>
#include <vector>

class vtkInformation;
class vtkMultiProcessController;

class vtkFusionDistribution final : public infofusion::Reduction
{
public:
  /// Reads the output's piece request. The run is distributed when more than one piece is
  /// asked, and the pieces are the global controller's ranks (piece = this rank). Anything
  /// else (serial, or a serial streaming request) computes on the whole extent.
  void Configure(vtkInformation* outInfo);
  bool IsDistributed() const { return this->Distributed; }

  /// The extents, in the whole extent's index space; empty ones have min > max.
  int Whole[6] = { 0, -1, 0, -1, 0, -1 };
  /// The piece asked of the output, with the ghost levels the consumer asked.
  int Output[6] = { 0, -1, 0, -1, 0, -1 };
  /// The voxels this rank counts: the piece without ghosts and without the faces it
  /// shares with the pieces above it.
  int Owned[6] = { 0, -1, 0, -1, 0, -1 };

  /// Output grown by `ghostRadius` voxels on every side, clipped to Whole.
  void WorkingExtent(int ghostRadius, int working[6]) const;

  /// Collective: true on every rank when `ok` is true on every rank.
  bool Agree(bool ok);
  /// Collective: checks that the owned boxes tile the whole extent; false with a message.
  bool CheckOwnedTiling(std::string& error);

  static bool IsEmpty(const int extent[6]);
  static int64_t VoxelCount(const int extent[6]);
  /// `inner` (which must lie in `outer`) as a box of outer's local indices: x0 x1 y0 y1 z0 z1
  /// (half-open).
  static void LocalBox(const int outer[6], const int inner[6], int64_t box[6]);

  // infofusion::Reduction
  int processCount() const override { return this->Processes; }
  int processIndex() const override { return this->Rank; }
  void sum(uint64_t* values, int64_t count) override;
  void minimum(double* values, int64_t count) override;
  void maximum(double* values, int64_t count) override;
  std::vector<uint64_t> gather(const std::vector<uint64_t>& local) override;

private:
  vtkMultiProcessController* Controller = nullptr;
  bool Distributed = false;
  int Processes = 1;
  int Rank = 0;
};

#endif
