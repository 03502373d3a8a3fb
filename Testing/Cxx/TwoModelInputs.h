// SPDX-License-Identifier: BSD-3-Clause
#pragma once
/// \file TwoModelInputs.h
/// Inputs for the tests of the two-model VTK filters (TestFusionFilters, TestOutputRanges):
/// a small smooth float volume, producers of two volumes (two smooth ones by default), and
/// a filter (vtkInformationFusion, vtkInformationMeasures) connected to two inputs.
#include "vtkAlgorithmOutput.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"
#include "vtkTrivialProducer.h"

#include <cmath>

namespace two_model_inputs
{

/// An n x n x n float volume, sin(0.3 x + phase) + 0.2 y cos(0.1 z), as its scalars `name`.
inline vtkSmartPointer<vtkImageData> SmoothVolume(int n, double phase, const char* name)
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(n, n, n);
  vtkNew<vtkFloatArray> values;
  values->SetName(name);
  values->SetNumberOfValues(static_cast<vtkIdType>(n) * n * n);
  for (vtkIdType i = 0; i < values->GetNumberOfValues(); ++i)
  {
    const double x = i % n, y = (i / n) % n, z = i / (n * n);
    values->SetValue(
      i, static_cast<float>(std::sin(0.3 * x + phase) + 0.2 * y * std::cos(0.1 * z)));
  }
  image->GetPointData()->SetScalars(values);
  return image;
}

/// Producers of model A's and model B's volumes.
struct InputPair
{
  vtkNew<vtkTrivialProducer> a, b;
  InputPair(vtkImageData* imageA, vtkImageData* imageB)
  {
    a->SetOutput(imageA);
    b->SetOutput(imageB);
  }
};

/// Model A, array "a" (phase 0), and model B, array "b" (phase 1): two smooth n^3 volumes.
struct SmoothPair : InputPair
{
  explicit SmoothPair(int n)
    : InputPair(SmoothVolume(n, 0.0, "a"), SmoothVolume(n, 1.0, "b"))
  {
  }
};

/// A new two-model filter with `a` as its input A and `b` as its input B.
template <typename Filter>
vtkSmartPointer<Filter> ConnectedTo(vtkAlgorithmOutput* a, vtkAlgorithmOutput* b)
{
  auto filter = vtkSmartPointer<Filter>::New();
  filter->SetInputAConnection(a);
  filter->SetInputBConnection(b);
  return filter;
}

/// A new two-model filter on the pair's A and B.
template <typename Filter>
vtkSmartPointer<Filter> ConnectedTo(const InputPair& pair)
{
  return ConnectedTo<Filter>(pair.a->GetOutputPort(), pair.b->GetOutputPort());
}

} // namespace two_model_inputs
