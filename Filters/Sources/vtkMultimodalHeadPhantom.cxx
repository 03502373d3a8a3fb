// SPDX-License-Identifier: BSD-3-Clause
#include "vtkMultimodalHeadPhantom.h"

#include "HeadPhantom.h"
#include "vtkFusionOutput.h"

#include "vtkDataObject.h"
#include "vtkExecutive.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationIntegerKey.h"
#include "vtkInformationIntegerVectorKey.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkUnsignedCharArray.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <functional>
#include <string>

vtkStandardNewMacro(vtkMultimodalHeadPhantom);

namespace
{
constexpr int kCTPort = 0;
constexpr int kMRPort = 1;

/// The arrays made for one extent (CT or MR_T1 only where asked).
struct Generated
{
  vtkSmartPointer<vtkFloatArray> ct, mr, fraction;
  vtkSmartPointer<vtkUnsignedCharArray> label;
};

vtkSmartPointer<vtkFloatArray> NewFloatArray(const char* name, vtkIdType n)
{
  auto array = vtkSmartPointer<vtkFloatArray>::New();
  array->SetName(name);
  array->SetNumberOfValues(n);
  return array;
}

/// Makes the arrays of `extent`; `wantCT`/`wantMR` choose the scalars. Returns the
/// core's error, empty when it succeeded.
std::string Generate(const infofusion::HeadPhantomParameters& parameters, const int extent[6],
  bool wantCT, bool wantMR, const std::function<void(double)>& progress, Generated& out)
{
  infofusion::HeadPhantomBox box;
  std::copy(extent, extent + 6, box.extent);
  const vtkIdType n = static_cast<vtkIdType>(box.voxelCount());
  out.label = vtkSmartPointer<vtkUnsignedCharArray>::New();
  out.label->SetName("Label");
  out.label->SetNumberOfValues(n);
  out.fraction = NewFloatArray("LabelFraction", n);
  infofusion::HeadPhantomBuffers buffers;
  buffers.label = out.label->GetPointer(0);
  buffers.labelFraction = out.fraction->GetPointer(0);
  if (wantCT)
  {
    out.ct = NewFloatArray("CT", n);
    buffers.ct = out.ct->GetPointer(0);
  }
  if (wantMR)
  {
    out.mr = NewFloatArray("MR_T1", n);
    buffers.mr = out.mr->GetPointer(0);
  }
  if (n == 0)
  {
    return std::string();
  }
  try
  {
    infofusion::makeHeadPhantom(parameters, box, buffers, progress);
  }
  catch (const std::exception& e)
  {
    return e.what();
  }
  return std::string();
}

/// The extent asked of a port: its UPDATE_EXTENT (the whole grid where it has none), the
/// empty extent for an empty request.
void AskedExtent(vtkInformation* info, const int whole[6], int extent[6])
{
  int* wanted = info->Has(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT())
    ? info->Get(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT())
    : nullptr;
  bool empty = false;
  for (int axis = 0; axis < 3 && wanted; ++axis)
  {
    empty = empty || wanted[2 * axis + 1] < wanted[2 * axis];
  }
  const int none[6] = { 0, -1, 0, -1, 0, -1 };
  const int* from = empty ? none : (wanted ? wanted : whole);
  std::copy(from, from + 6, extent);
}

/// The other port's data answers the asked port's request: give its information the
/// asked port's piece request, so that the executive records it with that port's data
/// (MarkOutputsGenerated, ExecuteDataEnd) and a consumer asking the other port for the
/// same piece (the fusion filter asks both) finds it made instead of running the phantom
/// again.
void SharePieceRequest(vtkInformation* from, vtkInformation* to)
{
  using SDDP = vtkStreamingDemandDrivenPipeline;
  for (vtkInformationIntegerKey* key : { SDDP::UPDATE_PIECE_NUMBER(),
         SDDP::UPDATE_NUMBER_OF_PIECES(), SDDP::UPDATE_NUMBER_OF_GHOST_LEVELS() })
  {
    if (from->Has(key))
    {
      to->CopyEntry(from, key);
    }
  }
  if (from->Has(vtkDataObject::ALL_PIECES_EXTENT()))
  {
    to->CopyEntry(from, vtkDataObject::ALL_PIECES_EXTENT());
  }
  else
  {
    to->Remove(vtkDataObject::ALL_PIECES_EXTENT());
  }
}
} // namespace

vtkMultimodalHeadPhantom::vtkMultimodalHeadPhantom()
{
  this->SetNumberOfInputPorts(0);
  this->SetNumberOfOutputPorts(2);
}

vtkMultimodalHeadPhantom::~vtkMultimodalHeadPhantom() = default;

bool vtkMultimodalHeadPhantom::CheckParameters()
{
  infofusion::HeadPhantomParameters parameters;
  parameters.nx = this->Dimensions[0];
  parameters.ny = this->Dimensions[1];
  parameters.nz = this->Dimensions[2];
  try
  {
    infofusion::checkHeadPhantomParameters(parameters);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< "Dimensions " << this->Dimensions[0] << " x " << this->Dimensions[1] << " x "
                  << this->Dimensions[2] << " refused: " << e.what() << ".");
    return false;
  }
  for (int axis = 0; axis < 3; ++axis)
  {
    if (!(std::isfinite(this->Spacing[axis]) && this->Spacing[axis] > 0.0))
    {
      vtkErrorMacro(<< "Spacing must be positive, not " << this->Spacing[0] << " "
                    << this->Spacing[1] << " " << this->Spacing[2] << ".");
      return false;
    }
  }
  return true;
}

int vtkMultimodalHeadPhantom::RequestInformation(vtkInformation*,
  vtkInformationVector**,
  vtkInformationVector* outputVector)
{
  if (!this->CheckParameters())
  {
    // An empty extent, so no stale one outlives the refusal.
    const int empty[6] = { 0, -1, 0, -1, 0, -1 };
    for (int port : { kCTPort, kMRPort })
    {
      outputVector->GetInformationObject(port)->Set(
        vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), empty, 6);
    }
    return 0;
  }
  const int extent[6] = {
    0, this->Dimensions[0] - 1, 0, this->Dimensions[1] - 1, 0, this->Dimensions[2] - 1
  };
  double origin[3];
  for (int axis = 0; axis < 3; ++axis)
  {
    origin[axis] = -0.5 * (this->Dimensions[axis] - 1) * this->Spacing[axis];
  }
  for (int port : { kCTPort, kMRPort })
  {
    vtkInformation* info = outputVector->GetInformationObject(port);
    info->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
    info->Set(vtkDataObject::SPACING(), this->Spacing, 3);
    info->Set(vtkDataObject::ORIGIN(), origin, 3);
    vtkDataObject::SetPointDataActiveScalarInfo(info, VTK_FLOAT, 1);
    // Any sub-extent (a piece of a distributed run, a downstream crop) is made directly,
    // voxel for voxel equal to the whole grid's.
    info->Set(vtkAlgorithm::CAN_PRODUCE_SUB_EXTENT(), 1);
  }
  return 1;
}

bool vtkMultimodalHeadPhantom::ChooseExtents(
  vtkInformation* request, vtkInformationVector* outputVector, int extents[2][6])
{
  // The port asked makes the extent asked of it (CAN_PRODUCE_SUB_EXTENT: a piece request
  // arrives here as a sub-extent, possibly empty), and the other port the same extent:
  // its own UPDATE_EXTENT may be stale or the whole grid, and making that would cost a
  // distributed run the whole volume on every rank. A consumer of the other port that
  // wants another extent makes the source run again. When the request names no port,
  // each port makes its own UPDATE_EXTENT (the whole grid where it has none).
  const int whole[6] = {
    0, this->Dimensions[0] - 1, 0, this->Dimensions[1] - 1, 0, this->Dimensions[2] - 1
  };
  const int asked = request && request->Has(vtkExecutive::FROM_OUTPUT_PORT())
    ? request->Get(vtkExecutive::FROM_OUTPUT_PORT())
    : -1;
  const bool one = asked == kCTPort || asked == kMRPort;
  for (int port : { kCTPort, kMRPort })
  {
    if (one && port != asked)
    {
      continue; // copied from the port asked below
    }
    int* extent = extents[port];
    AskedExtent(outputVector->GetInformationObject(port), whole, extent);
    for (int axis = 0; axis < 3 && extent[0] <= extent[1]; ++axis)
    {
      if (extent[2 * axis] < whole[2 * axis] || extent[2 * axis + 1] > whole[2 * axis + 1])
      {
        vtkErrorMacro(<< "Requested extent " << extent[0] << " " << extent[1] << " "
                      << extent[2] << " " << extent[3] << " " << extent[4] << " " << extent[5]
                      << " of port " << port << " is outside the whole extent 0 " << whole[1]
                      << " 0 " << whole[3] << " 0 " << whole[5] << ".");
        return false;
      }
    }
  }
  if (one)
  {
    const int other = asked == kCTPort ? kMRPort : kCTPort;
    std::copy(extents[asked], extents[asked] + 6, extents[other]);
    SharePieceRequest(
      outputVector->GetInformationObject(asked), outputVector->GetInformationObject(other));
  }
  return true;
}

int vtkMultimodalHeadPhantom::RequestData(vtkInformation* request,
  vtkInformationVector**,
  vtkInformationVector* outputVector)
{
  vtkImageData* ctImage = vtkImageData::GetData(outputVector, kCTPort);
  vtkImageData* mrImage = vtkImageData::GetData(outputVector, kMRPort);
  if (!ctImage || !mrImage || !this->CheckParameters())
  {
    return 0;
  }
  infofusion::HeadPhantomParameters parameters;
  parameters.nx = this->Dimensions[0];
  parameters.ny = this->Dimensions[1];
  parameters.nz = this->Dimensions[2];
  parameters.seed = static_cast<uint64_t>(this->Seed);
  parameters.ctNoise = this->CTNoise;
  parameters.mrNoise = this->MRNoise;
  parameters.partialVolume = this->PartialVolume != 0;

  int extents[2][6];
  if (!this->ChooseExtents(request, outputVector, extents))
  {
    ctImage->Initialize();
    mrImage->Initialize();
    return 0;
  }
  // Ports with equal extents share their Label and LabelFraction arrays.
  const bool shared = std::equal(extents[0], extents[0] + 6, extents[1]);

  vtkFusionOutput::ThreadScope threads(this->NumberOfThreads);
  // The previous volumes go first, so a re-execution does not hold two of them.
  ctImage->Initialize();
  mrImage->Initialize();
  Generated forCT, forMR;
  std::string error;
  if (shared)
  {
    error = Generate(parameters, extents[0], true, true,
      [this](double done) { this->UpdateProgress(done); }, forCT);
    forMR = forCT;
  }
  else
  {
    error = Generate(parameters, extents[0], true, false,
      [this](double done) { this->UpdateProgress(0.5 * done); }, forCT);
    if (error.empty())
    {
      error = Generate(parameters, extents[1], false, true,
        [this](double done) { this->UpdateProgress(0.5 + 0.5 * done); }, forMR);
    }
  }
  if (!error.empty())
  {
    vtkErrorMacro(<< error);
    return 0;
  }

  double origin[3];
  for (int axis = 0; axis < 3; ++axis)
  {
    origin[axis] = -0.5 * (this->Dimensions[axis] - 1) * this->Spacing[axis];
  }
  struct
  {
    vtkImageData* image;
    vtkFloatArray* scalars;
    const Generated* arrays;
    const int* extent;
  } outputs[2] = { { ctImage, forCT.ct, &forCT, extents[0] },
    { mrImage, forMR.mr, &forMR, extents[1] } };
  for (const auto& output : outputs)
  {
    output.image->Initialize();
    output.image->SetExtent(const_cast<int*>(output.extent));
    output.image->SetSpacing(this->Spacing);
    output.image->SetOrigin(origin);
    vtkPointData* pd = output.image->GetPointData();
    pd->SetScalars(output.scalars);
    pd->AddArray(output.arrays->label);
    pd->AddArray(output.arrays->fraction);
    // Fresh arrays: their ranges for ParaView's data information (shared ones once).
    vtkFusionOutput::CacheMissingRanges(pd);
  }
  return 1;
}

void vtkMultimodalHeadPhantom::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Dimensions: " << this->Dimensions[0] << " " << this->Dimensions[1] << " "
     << this->Dimensions[2] << "\n";
  os << indent << "Spacing: " << this->Spacing[0] << " " << this->Spacing[1] << " "
     << this->Spacing[2] << "\n";
  os << indent << "Seed: " << this->Seed << "\n";
  os << indent << "CTNoise: " << this->CTNoise << "\n";
  os << indent << "MRNoise: " << this->MRNoise << "\n";
  os << indent << "PartialVolume: " << this->PartialVolume << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
}
