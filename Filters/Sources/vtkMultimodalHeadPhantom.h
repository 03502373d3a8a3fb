// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkMultimodalHeadPhantom
 * @brief   a CT-like and an MR-T1-like head volume with known tissues
 *
 * The 3D Shepp-Logan head of Gach et al. (2008) with added sinuses and orbits, each
 * ellipsoid a tissue with literature intensities (infofusion::makeHeadPhantom in
 * Filters/Sources/Core/HeadPhantom.h holds the geometry, the table and the sources). Two
 * outputs on the same grid, centred on the origin:
 * - port 0: "CT" (float32, Hounsfield units, the active scalars), "Label", "LabelFraction";
 * - port 1: "MR_T1" (float32, T1-weighted signal with fat = 1, the active scalars),
 *   "Label", "LabelFraction".
 * "Label" (uint8) is the tissue (0 background, 1 scalp, 2 fat, 3 bone, 4 sinus,
 * 5 ventricles, 6 grey matter, 7 white matter, 8 lesion); "LabelFraction" (float32) is
 * the part of the voxel in that tissue, 1 where there is no partial volume. The two
 * ports feed InformationFusion's InputA and InputB directly.
 *
 * Sub-extents (CAN_PRODUCE_SUB_EXTENT): the port asked makes exactly its UPDATE_EXTENT
 * (a piece of a distributed run arrives as vtkExtentTranslator's block of the whole
 * extent; it may be empty), and the other port the same extent. Every voxel depends only
 * on its index, the parameters and the seed, so a sub-extent equals the same voxels of
 * the whole grid bit for bit, and memory scales with the extent made.
 */
#ifndef vtkMultimodalHeadPhantom_h
#define vtkMultimodalHeadPhantom_h

#include "InfoFusionSourcesModule.h"
#include "vtkImageAlgorithm.h"

class INFOFUSIONSOURCES_EXPORT vtkMultimodalHeadPhantom : public vtkImageAlgorithm
{
public:
  static vtkMultimodalHeadPhantom* New();
  vtkTypeMacro(vtkMultimodalHeadPhantom, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Voxels along x, y and z (default 128 x 128 x 96). Each must be 3 to 2048 and the
  /// total at most 2^28; other values are refused with an error at execution. The head
  /// spans the grid whatever its size.
  vtkSetVector3Macro(Dimensions, int);
  vtkGetVector3Macro(Dimensions, int);
  ///@}

  ///@{
  /// Voxel size in mm (default 1.5 mm: a head 18 cm long, 14 cm wide). Must be positive.
  vtkSetVector3Macro(Spacing, double);
  vtkGetVector3Macro(Spacing, double);
  ///@}

  ///@{
  /// Seed of the noise (default 1). The same seed gives the same volumes, bit for bit.
  vtkSetClampMacro(Seed, int, 0, VTK_INT_MAX);
  vtkGetMacro(Seed, int);
  ///@}

  ///@{
  /// Standard deviation of the CT noise in HU, 0 to 500 (default 6).
  vtkSetClampMacro(CTNoise, double, 0.0, 500.0);
  vtkGetMacro(CTNoise, double);
  ///@}

  ///@{
  /// Standard deviation of the MR noise on each channel of the complex signal, as a
  /// fraction of the fat signal, 0 to 1 (default 0.02). The magnitude is Rician.
  vtkSetClampMacro(MRNoise, double, 0.0, 1.0);
  vtkGetMacro(MRNoise, double);
  ///@}

  ///@{
  /// Average the tissues over 3 x 3 x 3 points per voxel (default on), so voxels on a
  /// boundary mix their tissues as a scanner's do. Off samples the voxel centres.
  vtkSetMacro(PartialVolume, vtkTypeBool);
  vtkGetMacro(PartialVolume, vtkTypeBool);
  vtkBooleanMacro(PartialVolume, vtkTypeBool);
  ///@}

  ///@{
  /// Threads; 0 (default) uses INFOFUSION_NUM_THREADS or all cores. The output is
  /// identical for any value.
  vtkSetClampMacro(NumberOfThreads, int, 0, 1024);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

protected:
  vtkMultimodalHeadPhantom();
  ~vtkMultimodalHeadPhantom() override;

  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int Dimensions[3] = { 128, 128, 96 };
  double Spacing[3] = { 1.5, 1.5, 1.5 };
  int Seed = 1;
  double CTNoise = 6.0;
  double MRNoise = 0.02;
  vtkTypeBool PartialVolume = true;
  int NumberOfThreads = 0;

private:
  vtkMultimodalHeadPhantom(const vtkMultimodalHeadPhantom&) = delete;
  void operator=(const vtkMultimodalHeadPhantom&) = delete;

  /// False, with an error, when the dimensions or spacing are refused.
  bool CheckParameters();
  /// The extent each port makes (CT, MR); copies the asked port's piece request to the
  /// other port's information. False, with an error, when an extent is outside the grid.
  bool ChooseExtents(vtkInformation* request, vtkInformationVector* outputVector, int extents[2][6]);
};

#endif
