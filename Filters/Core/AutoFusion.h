// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file AutoFusion.h
/// SPEC section 11: AUTO, the strategy with no parameter.
///
/// 1. Classes. The foreground joint histogram n(i, j) is modelled as a mixture of
///    kAutoClasses Gaussians in bin coordinates, with one diagonal covariance shared by
///    every class (a scanner's noise is the same in every tissue), fitted by
///    EM to convergence (kAutoMeanTolerance) from a deterministic farthest-point start (the
///    fullest cell, then each time the cell maximising count x squared distance to the
///    chosen).
///    A class whose responsibility for a cell is below e^-60 of the best class's takes
///    none of it. Sharing the covariance keeps the partial-volume voxels between two
///    tissues from forming broad classes of their own that would swallow small tissues.
///    EM can leave two classes on one cluster (a CT/MR pair's body, most of the voxels
///    in a few bins of the CT), wasting a class a small tissue needs (the bone). So after
///    convergence the two classes closest together, when within kAutoDuplicateDistance
///    shared deviations, are merged (SMEM's merge, Ueda et al. 2000) and the freed class
///    restarts, in turn, at each of the kAutoReseedCandidates cells of the merged class's
///    territory (the cells nearest to it) with the largest count x squared Mahalanobis
///    distance to it; EM runs from each, and the restart of highest log-likelihood is
///    kept when it beats the fit before the merge (kAutoReseedRounds rounds, and
///    kAutoIterations EM steps in all). Classes still within kAutoDuplicateDistance of
///    each other are then merged for good: one cluster, one class.
/// 2. Which model shows each class. For class c and model M, the confusion of c in M
///    alone is the Bhattacharyya overlap of c's 1-D profile with every other class,
///    weighted by the classes' shares: sum_{c' != c} pi_c' exp(-(mu_c - mu_c')^2 / (8 var_M)).
///    The class shows the model in which it is less confused (ties: A): where a tissue
///    stands apart in one model and merges with its neighbours in the other, the model
///    where it stands apart carries the specific information about it.
///    The exception is the class that holds kAutoDominantShare or more of the foreground
///    (the body of a CT/MR pair) when its two confusions lie within a factor of two
///    (kAutoTie): it stands apart about as well in either model, so the decision goes to
///    what each model shows inside it, the class's own variance of the model over the
///    model's variance over the whole foreground (withinA, withinB; more wins, ties A).
///    A model of more than kAutoFitBins bins is fitted on its bins merged in groups of
///    ceil(bins / kAutoFitBins) (the merged cell at the centre of its bins, in the model's
///    own bin units), which bounds the cost to kAutoFitBins^2 cells; every fine cell then
///    takes its merged cell's decision. (At 256 bins, fitting on all of them gives the
///    same decisions on the phantoms and real pairs of the tests, 4 to 10 times slower.)
/// 3. Each joint cell takes the class whose Gaussian fits it best (the responsibilities
///    with equal shares: a class's size is no evidence at a cell, and with it the body
///    would take the edge of every small tissue beside it), and each voxel the model of
///    its cell's class. A voxel valid in one model only takes that model;
///    valid in neither, A (as every strategy).
///
/// Everything is computed serially from the integer histogram in a fixed order, so the
/// rule is deterministic and the same for any thread count and any MPI split.
#include "JointHistogram.h"
#include "Quantization.h"

#include <cstdint>
#include <string>
#include <vector>

namespace infofusion
{

constexpr int kAutoClasses = 6;
/// EM stops when no class mean moves by kAutoMeanTolerance bins or more and no share by
/// kAutoShareTolerance or more in a step, or after kAutoIterations steps.
constexpr int kAutoIterations = 2000;
constexpr double kAutoMeanTolerance = 1e-3;
constexpr double kAutoShareTolerance = 1e-6;
/// Bins per model the mixture is fitted on (the cost bound; see below).
constexpr int kAutoFitBins = 64;
/// Floor of the shared variance, in squared bins (a guard for a histogram with all
/// voxels in one bin per model; a bin's own quantization variance is 1/12).
constexpr double kAutoMinimumVariance = 0.25;
/// Two classes whose means lie within this many shared deviations of each other are one
/// cluster; at most kAutoReseedRounds merges and restarts follow the first convergence.
constexpr double kAutoDuplicateDistance = 1.0;
constexpr int kAutoReseedRounds = 1;
/// Cells tried for each restart, by each of two scores (see fitAutoRule).
constexpr int kAutoReseedCandidates = 8;
/// A class of at least kAutoDominantShare of the foreground whose confusions lie within
/// kAutoTie of the larger (a factor of 2) shows the model that varies more inside it.
constexpr double kAutoDominantShare = 0.5;
constexpr double kAutoTie = 0.5;
/// A rule that takes more than this share of the foreground from one model is doubtful
/// (vtkInformationFusion warns, and says so in field data FusionWarning).
constexpr double kAutoOneModelShare = 0.98;

struct AutoClass
{
  double share = 0.0; ///< the class's mixture weight (its share of the foreground)
  double meanA = 0.0; ///< in A's bins
  double meanB = 0.0; ///< in B's bins
  double confusionA = 0.0;
  double confusionB = 0.0;
  /// The class's own variance of A (of B) over A's (B's) variance over the foreground.
  double withinA = 0.0;
  double withinB = 0.0;
  uint8_t shows = 0; ///< 0 = A, 1 = B
};

struct AutoFusionRule
{
  std::vector<AutoClass> classes;
  double varianceA = 0.0; ///< the shared variance, squared bins of A
  double varianceB = 0.0;
  int binsA = 0;
  int binsB = 0;
  /// Per joint cell (i * binsB + j): 0 = A, 1 = B. Cells with no voxel show A (or their
  /// merged cell's model).
  std::vector<uint8_t> cellShows;
  /// Per joint cell: the index of its class (of highest responsibility), as cellShows.
  std::vector<uint8_t> cellClass;
  /// EM steps made (at most kAutoIterations).
  int iterations = 0;
  /// The share of the histogram's voxels shown from B.
  double shareFromB = 0.0;
  /// A readable statement of the rule and its classes (field data AutoRule).
  std::string describe() const;
};

/// The class label a voxel's segmentation output takes (vtkInformationFusion's Class
/// array): 0 for no class (valid in fewer than both models), c + 1 for class c.
constexpr uint8_t kNoAutoClass = 0;

/// Fits the rule. Fewer distinct cells than classes reduce the class count. Throws
/// std::invalid_argument for an empty histogram.
AutoFusionRule fitAutoRule(const JointHistogram& joint, int classes = kAutoClasses,
  int iterations = kAutoIterations);

/// Source per voxel from the rule (see the file comment for invalid voxels). Throws
/// std::invalid_argument when the models' sizes or bin counts differ from the rule's.
void decideAutoSource(
  const AutoFusionRule& rule, const QuantizedModel& a, const QuantizedModel& b, uint8_t* source);

/// Class per voxel from the rule: kNoAutoClass where a voxel is not valid in both models
/// (the background included, which quantizes to kInvalidBin), else its cell's class + 1.
/// Throws as decideAutoSource.
void decideAutoClass(
  const AutoFusionRule& rule, const QuantizedModel& a, const QuantizedModel& b, uint8_t* label);

} // namespace infofusion
