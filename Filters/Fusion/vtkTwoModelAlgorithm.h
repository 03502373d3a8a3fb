// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class   vtkTwoModelAlgorithm
 * @brief   base of the filters that measure two co-registered models, A and B
 *
 * Input port 0 is model A, port 1 model B, each with one scalar point array; the
 * output lies on A's grid (B is resampled onto it when the grids differ). This class
 * owns what vtkInformationMeasures and vtkInformationFusion share: the Bins, array and
 * thread settings, the pipeline passes, and the cache of quantized models and measure
 * maps (vtkFusionMeasureCache), so an execution recomputes only what changed.
 */
#ifndef vtkTwoModelAlgorithm_h
#define vtkTwoModelAlgorithm_h

#include "InfoFusionFusionModule.h"
#include "vtkImageAlgorithm.h"

#include "vtkSmartPointer.h"

#include <memory>
#include <string>

class vtkFusionDistribution;
class vtkFusionInputs;
class vtkFusionMeasureCache;
class vtkDataArray;

class INFOFUSIONFUSION_EXPORT vtkTwoModelAlgorithm : public vtkImageAlgorithm
{
public:
  vtkTypeMacro(vtkTwoModelAlgorithm, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Intensity bins per model, 2 to 4096 (default 256). Out-of-range values are
  /// refused at execution with an error, not clamped.
  vtkSetMacro(Bins, int);
  vtkGetMacro(Bins, int);
  ///@}

  /// SPEC 11: which voxels the statistics count.
  enum ForegroundModes
  {
    ForegroundAll = 0,      ///< every valid voxel (the thesis)
    ForegroundAutomatic = 1 ///< the background of both models is left out (default)
  };

  ///@{
  /// With Automatic (default), voxels at the background level in both models and
  /// connected to the grid's boundary through such voxels are left out of every
  /// histogram, global measure, threshold, normalization and collapse (see
  /// Filters/Core/Foreground.h for the level); they get NaN maps. All counts every voxel.
  vtkSetClampMacro(Foreground, int, ForegroundAll, ForegroundAutomatic);
  vtkGetMacro(Foreground, int);
  ///@}

  ///@{
  /// The point array of each input to use, by name; nullptr or empty (default) takes the
  /// input's active point scalars (else its first point array). These are the ArrayA and
  /// ArrayB properties' face of VTK's input-array information: index 0 is A's array on
  /// port 0, index 1 B's on port 1, and SetInputArrayToProcess may set them instead, e.g.
  /// SetInputArrayToProcess(1, 1, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "T2").
  /// Get returns the name selected, nullptr when the active scalars are.
  void SetArrayNameA(const char* name);
  const char* GetArrayNameA();
  void SetArrayNameB(const char* name);
  const char* GetArrayNameB();
  ///@}

  ///@{
  /// Threads for the computation; 0 (default) uses INFOFUSION_NUM_THREADS or all
  /// cores. Results are identical for any value.
  vtkSetClampMacro(NumberOfThreads, int, 0, 1024);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

  ///@{
  /// How many times the expensive stages actually ran (the cache at work).
  int GetQuantizationRuns() const;
  int GetChannelMeasureRuns() const;
  int GetHigherOrderRuns() const;
  ///@}

  /// Convenience for C++: connect the two models.
  void SetInputAConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(0, output); }
  void SetInputBConnection(vtkAlgorithmOutput* output) { this->SetInputConnection(1, output); }

protected:
  vtkTwoModelAlgorithm();
  ~vtkTwoModelAlgorithm() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  /// The output's whole extent, spacing, origin and direction are A's; the output can
  /// produce sub-extents (one per MPI rank).
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  /// Serial: both inputs are requested whole, as the measures are global. On several MPI
  /// ranks: this rank's piece grown by GhostRadius() (B whole when its grid differs).
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  /// How far the measures reach around a voxel: 2 for the block measures (ER, EE).
  virtual int GhostRadius() const { return 2; }

  /// Gathers both inputs and brings the cached models and the requested measures up to
  /// date. Returns false after reporting the error with vtkErrorMacro. Collective on
  /// several MPI ranks (every rank fails when one does).
  bool UpdateMeasures(vtkInformationVector** inputVector, vtkInformationVector* outputVector,
    bool channel, bool higherOrder, vtkFusionInputs& inputs);

  /// An input array on the models' extent, as it goes on the output: the same array
  /// serially, this rank's output piece of it when distributed. (The measure maps are
  /// already on the output piece.)
  vtkSmartPointer<vtkDataArray> ToOutput(vtkDataArray* array) const;
  /// The voxels of a measure map (on the output piece) that this rank counts
  /// (distributed only).
  vtkSmartPointer<vtkDataArray> ToOwned(vtkDataArray* array) const;
  /// True when the models cover more than the output (a distributed rank's ghosts).
  bool OutputIsCropped() const;
  /// The output piece inside the models' extent (x0 x1 y0 y1 z0 z1, half-open).
  void OutputBox(int64_t box[6]) const;
  /// The voxels this rank counts, inside the models' extent (the whole grid serially).
  void OwnedBox(int64_t box[6]) const;
  vtkFusionDistribution* Distribution() const { return this->Distributed.get(); }

  /// Puts A's grid and both models on the output, and in field data the global
  /// measures computed, Bins, ArrayA, ArrayB, ResampledB, OverlapFraction,
  /// ForegroundFraction, ForegroundRule and MeasureCacheHit (1 when this execution recomputed nothing).
  void WriteModels(vtkImageData* output, const vtkFusionInputs& inputs, bool channel,
    bool higherOrder);

  int Bins = 256;
  int Foreground = ForegroundAutomatic;
  int NumberOfThreads = 0;
  std::unique_ptr<vtkFusionMeasureCache> Cache;
  std::unique_ptr<vtkFusionDistribution> Distributed;
  /// A distributed rank's inputs cropped to its working extent, kept while unchanged (so
  /// the measure cache sees the same images).
  struct WorkingInputs;
  std::unique_ptr<WorkingInputs> Working;

private:
  vtkTwoModelAlgorithm(const vtkTwoModelAlgorithm&) = delete;
  void operator=(const vtkTwoModelAlgorithm&) = delete;

  /// Both input images and, unless `withArrays` is false, the arrays that input-array
  /// indices 0 and 1 select (GetInputArrayToProcess). False with a message when an
  /// input is missing or a named array is not there.
  bool SelectedInputs(vtkInformationVector** inputVector,
    bool withArrays,
    vtkImageData*& a,
    vtkImageData*& b,
    vtkDataArray*& arrayA,
    vtkDataArray*& arrayB,
    std::string& error);
  /// A distributed rank's inputs on its working extent; false with a message.
  bool GatherWorkingInputs(
    vtkInformationVector** inputVector, vtkFusionInputs& inputs, std::string& error);

  int RunsBeforeUpdate = 0;

protected:
  /// Which higher-order maps a distributed rank needs: 1 ER, 2 EE, 3 both (the default).
  int HigherOrderMapsWanted = 3;
  /// Whether the channel measures' voxel maps (CE_A, CE_B, MI_A, MI_B) are made; without
  /// them only the joint histogram and its tables are (all AUTO needs).
  bool ChannelMapsWanted = true;
};

#endif
