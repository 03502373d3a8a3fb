// SPDX-License-Identifier: BSD-3-Clause
#include "vtkFusionDistribution.h"

#include "vtkCommunicator.h"
#include "vtkExtentTranslator.h"
#include "vtkInformation.h"
#include "vtkMultiProcessController.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include <algorithm>

namespace
{
using ULL = unsigned long long;
static_assert(sizeof(ULL) == sizeof(uint64_t), "uint64_t is 64 bits");

void PieceExtent(int piece, int pieces, int ghost, const int whole[6], int out[6])
{
  int w[6];
  std::copy(whole, whole + 6, w);
  vtkExtentTranslator* translator = vtkExtentTranslator::New();
  // The pipeline's own split (vtkStreamingDemandDrivenPipeline::ExecuteDataStart).
  translator->PieceToExtentThreadSafe(
    piece, pieces, ghost, w, out, vtkExtentTranslator::BLOCK_MODE, 0);
  translator->Delete();
}
} // namespace

void vtkFusionDistribution::Configure(vtkInformation* outInfo)
{
  using SDDP = vtkStreamingDemandDrivenPipeline;
  this->Distributed = false;
  this->Processes = 1;
  this->Rank = 0;
  this->Controller = vtkMultiProcessController::GetGlobalController();
  if (!outInfo || !outInfo->Has(SDDP::WHOLE_EXTENT()))
  {
    return;
  }
  outInfo->Get(SDDP::WHOLE_EXTENT(), this->Whole);
  std::copy(this->Whole, this->Whole + 6, this->Output);
  std::copy(this->Whole, this->Whole + 6, this->Owned);
  const int pieces =
    outInfo->Has(SDDP::UPDATE_NUMBER_OF_PIECES()) ? outInfo->Get(SDDP::UPDATE_NUMBER_OF_PIECES()) : 1;
  const int piece =
    outInfo->Has(SDDP::UPDATE_PIECE_NUMBER()) ? outInfo->Get(SDDP::UPDATE_PIECE_NUMBER()) : 0;
  const int ghost = outInfo->Has(SDDP::UPDATE_NUMBER_OF_GHOST_LEVELS())
    ? outInfo->Get(SDDP::UPDATE_NUMBER_OF_GHOST_LEVELS())
    : 0;
  if (pieces <= 1 || !this->Controller || this->Controller->GetNumberOfProcesses() != pieces ||
    this->Controller->GetLocalProcessId() != piece)
  {
    return;
  }
  this->Distributed = true;
  this->Processes = pieces;
  this->Rank = piece;
  PieceExtent(piece, pieces, ghost, this->Whole, this->Output);
  PieceExtent(piece, pieces, 0, this->Whole, this->Owned);
  if (!IsEmpty(this->Owned))
  {
    for (int axis = 0; axis < 3; ++axis)
    {
      // A face shared with the piece above belongs to that piece.
      if (this->Owned[2 * axis + 1] < this->Whole[2 * axis + 1])
      {
        --this->Owned[2 * axis + 1];
      }
    }
  }
}

void vtkFusionDistribution::WorkingExtent(int ghostRadius, int working[6]) const
{
  std::copy(this->Output, this->Output + 6, working);
  if (IsEmpty(working))
  {
    return;
  }
  for (int axis = 0; axis < 3; ++axis)
  {
    working[2 * axis] = std::max(this->Whole[2 * axis], working[2 * axis] - ghostRadius);
    working[2 * axis + 1] = std::min(this->Whole[2 * axis + 1], working[2 * axis + 1] + ghostRadius);
  }
}

bool vtkFusionDistribution::IsEmpty(const int e[6])
{
  return e[0] > e[1] || e[2] > e[3] || e[4] > e[5];
}

int64_t vtkFusionDistribution::VoxelCount(const int e[6])
{
  if (IsEmpty(e))
  {
    return 0;
  }
  return int64_t(e[1] - e[0] + 1) * (e[3] - e[2] + 1) * (e[5] - e[4] + 1);
}

void vtkFusionDistribution::LocalBox(const int outer[6], const int inner[6], int64_t box[6])
{
  if (IsEmpty(inner))
  {
    std::fill(box, box + 6, 0);
    return;
  }
  for (int axis = 0; axis < 3; ++axis)
  {
    box[2 * axis] = inner[2 * axis] - outer[2 * axis];
    box[2 * axis + 1] = inner[2 * axis + 1] - outer[2 * axis] + 1;
  }
}

bool vtkFusionDistribution::Agree(bool ok)
{
  if (!this->Distributed)
  {
    return ok;
  }
  uint64_t failures = ok ? 0 : 1;
  this->sum(&failures, 1);
  return failures == 0;
}

bool vtkFusionDistribution::CheckOwnedTiling(std::string& error)
{
  if (!this->Distributed)
  {
    return true;
  }
  uint64_t owned = static_cast<uint64_t>(VoxelCount(this->Owned));
  this->sum(&owned, 1);
  if (owned != static_cast<uint64_t>(VoxelCount(this->Whole)))
  {
    error = "The MPI ranks' pieces do not tile the whole extent (" + std::to_string(owned) +
      " voxels owned of " + std::to_string(VoxelCount(this->Whole)) +
      "): the fusion needs every voxel counted once.";
    return false;
  }
  return true;
}

void vtkFusionDistribution::sum(uint64_t* values, int64_t count)
{
  if (!this->Distributed || count <= 0)
  {
    return;
  }
  std::vector<ULL> in(values, values + count);
  this->Controller->AllReduce(
    in.data(), reinterpret_cast<ULL*>(values), count, vtkCommunicator::SUM_OP);
}

void vtkFusionDistribution::minimum(double* values, int64_t count)
{
  if (!this->Distributed || count <= 0)
  {
    return;
  }
  std::vector<double> in(values, values + count);
  this->Controller->AllReduce(in.data(), values, count, vtkCommunicator::MIN_OP);
}

void vtkFusionDistribution::maximum(double* values, int64_t count)
{
  if (!this->Distributed || count <= 0)
  {
    return;
  }
  std::vector<double> in(values, values + count);
  this->Controller->AllReduce(in.data(), values, count, vtkCommunicator::MAX_OP);
}

std::vector<uint64_t> vtkFusionDistribution::gather(const std::vector<uint64_t>& local)
{
  if (!this->Distributed)
  {
    return local;
  }
  const int n = this->Processes;
  std::vector<long long> lengths(n, 0);
  const long long mine = static_cast<long long>(local.size());
  this->Controller->AllGather(&mine, lengths.data(), 1);
  std::vector<vtkIdType> counts(n), offsets(n);
  vtkIdType total = 0;
  for (int p = 0; p < n; ++p)
  {
    counts[p] = static_cast<vtkIdType>(lengths[p]);
    offsets[p] = total;
    total += counts[p];
  }
  std::vector<uint64_t> all(static_cast<size_t>(std::max<vtkIdType>(total, 1)));
  ULL dummy = 0;
  this->Controller->AllGatherV(local.empty() ? &dummy : reinterpret_cast<const ULL*>(local.data()),
    reinterpret_cast<ULL*>(all.data()), static_cast<vtkIdType>(local.size()), counts.data(),
    offsets.data());
  all.resize(static_cast<size_t>(total));
  return all;
}
